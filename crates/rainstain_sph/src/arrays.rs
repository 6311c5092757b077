//! The hot particle data: plain arrays in cell order, rebuilt from the components each step.

use bevy_ecs::prelude::*;
use glam::Vec3A;
use rayon::prelude::*;

use crate::components::{Acceleration, Density, FluidParticle, Position, Pressure, Velocity};
use crate::grid::NeighbourGrid;
use crate::params::SphParams;

/// Particle state in sorted (cell) order, for the density, force and integration stages.
///
/// Index `i` here is a *slot*; `entity[i]` says which particle it is. Slots change every step.
/// Stages add to `acceleration`; nothing else should resize the arrays.
#[derive(Resource, Debug, Default, Clone)]
pub struct FluidArrays {
    /// The particle at each slot.
    pub entity: Vec<Entity>,
    /// Position, metres.
    pub position: Vec<Vec3A>,
    /// Velocity, m/s.
    pub velocity: Vec<Vec3A>,
    /// Density, kg/m³ (written in the density stage).
    pub density: Vec<f32>,
    /// Pressure, Pa (written by the equation of state).
    pub pressure: Vec<f32>,
    /// Acceleration, m/s² (zeroed by the grid stage, summed by the force systems).
    pub acceleration: Vec<Vec3A>,
}

impl FluidArrays {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Bytes held by the arrays.
    pub fn heap_bytes(&self) -> usize {
        self.entity.capacity() * std::mem::size_of::<Entity>()
            + (self.position.capacity() + self.velocity.capacity() + self.acceleration.capacity())
                * std::mem::size_of::<Vec3A>()
            + (self.density.capacity() + self.pressure.capacity()) * 4
    }
}

/// Scratch of the gather system, kept between steps to avoid reallocating.
#[derive(Default)]
pub struct GatherScratch {
    entity: Vec<Entity>,
    position: Vec<Vec3A>,
    velocity: Vec<Vec3A>,
}

/// Grid stage: copies every particle into [`FluidArrays`], sorted by grid cell, and builds the
/// neighbour lists.
pub fn gather_and_sort(
    particles: Query<(Entity, &Position, &Velocity), With<FluidParticle>>,
    params: Res<SphParams>,
    mut grid: ResMut<NeighbourGrid>,
    mut arrays: ResMut<FluidArrays>,
    mut scratch: Local<GatherScratch>,
) {
    let h = params.support_radius_m;
    let s = &mut *scratch;
    s.entity.clear();
    s.position.clear();
    s.velocity.clear();
    for (e, p, v) in &particles {
        s.entity.push(e);
        s.position.push(p.0.into());
        s.velocity.push(v.0.into());
    }
    grid.sort(&s.position, h);
    let order = &grid.order;
    let a = &mut *arrays;
    let n = order.len();
    a.entity.clear();
    a.entity.extend(order.iter().map(|&i| s.entity[i as usize]));
    a.position.resize(n, Vec3A::ZERO);
    a.velocity.resize(n, Vec3A::ZERO);
    a.position
        .par_iter_mut()
        .zip(a.velocity.par_iter_mut())
        .zip(order.par_iter())
        .with_min_len(4096)
        .for_each(|((p, v), &i)| {
            *p = s.position[i as usize];
            *v = s.velocity[i as usize];
        });
    a.density.clear();
    a.density.resize(n, 0.0);
    a.pressure.clear();
    a.pressure.resize(n, 0.0);
    a.acceleration.clear();
    a.acceleration.resize(n, Vec3A::ZERO);
    grid.build_neighbour_lists(&a.position, h);
}

/// Integrate stage, last: copies the arrays back into the particles' components.
pub fn write_back(
    mut particles: Query<
        (
            &mut Position,
            &mut Velocity,
            &mut Density,
            &mut Pressure,
            &mut Acceleration,
        ),
        With<FluidParticle>,
    >,
    arrays: Res<FluidArrays>,
) {
    for (slot, &e) in arrays.entity.iter().enumerate() {
        if let Ok((mut p, mut v, mut d, mut pr, mut acc)) = particles.get_mut(e) {
            p.0 = arrays.position[slot].into();
            v.0 = arrays.velocity[slot].into();
            d.0 = arrays.density[slot];
            pr.0 = arrays.pressure[slot];
            acc.0 = arrays.acceleration[slot].into();
        }
    }
}
