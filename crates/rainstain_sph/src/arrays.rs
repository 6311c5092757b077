//! The hot particle data: plain arrays in cell order, rebuilt from the components each step.

use bevy_ecs::prelude::*;
use glam::Vec3A;

use crate::components::{Acceleration, Density, FluidParticle, Position, Pressure, Velocity};
use crate::grid::{NeighbourGrid, bounds_of};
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
    /// 1/density, m³/kg (written by the equation of state, so the force loops multiply).
    pub inv_density: Vec<f32>,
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
            + (self.density.capacity() + self.pressure.capacity() + self.inv_density.capacity()) * 4
    }
}

/// Grid stage: copies every particle into [`FluidArrays`], sorted by grid cell, and builds the
/// neighbour lists.
///
/// Three passes over the query (bounds, cells, scatter into the sorted slots) rather than a
/// copy of the particles to sort: the query is already contiguous memory, and no second copy of
/// every particle is kept (it was 40 bytes per particle).
pub fn gather_and_sort(
    particles: Query<(Entity, &Position, &Velocity), With<FluidParticle>>,
    params: Res<SphParams>,
    mut grid: ResMut<NeighbourGrid>,
    mut arrays: ResMut<FluidArrays>,
) {
    let h = params.support_radius_m;
    let n = particles.iter().len();
    let (lo, hi) = bounds_of(particles.iter().map(|(_, p, _)| Vec3A::from(p.0)));
    grid.lay_out(lo, hi, n, h);
    // The keys live in the grid's own per-slot buffer until the sort has used them.
    let mut keys = grid.take_cell_buffer();
    keys.extend(particles.iter().map(|(_, p, _)| grid.cell_key(p.0.into())));
    grid.counting_sort(&keys);
    grid.return_cell_buffer(keys);
    grid.fill_sorted_cells();
    let a = &mut *arrays;
    a.entity.clear();
    a.entity.resize(n, Entity::PLACEHOLDER);
    a.position.resize(n, Vec3A::ZERO);
    a.velocity.resize(n, Vec3A::ZERO);
    for ((e, p, v), &slot) in particles.iter().zip(&grid.rank) {
        let slot = slot as usize;
        a.entity[slot] = e;
        a.position[slot] = p.0.into();
        a.velocity[slot] = v.0.into();
    }
    a.density.clear();
    a.density.resize(n, 0.0);
    a.pressure.clear();
    a.pressure.resize(n, 0.0);
    a.inv_density.clear();
    a.inv_density.resize(n, 0.0);
    a.acceleration.clear();
    a.acceleration.resize(n, Vec3A::ZERO);
    grid.build_neighbour_lists(&a.position, h);
}

/// The particle state the write-back fills.
type ParticleState<'a> = (
    Entity,
    &'a mut Position,
    &'a mut Velocity,
    &'a mut Density,
    &'a mut Pressure,
    &'a mut Acceleration,
);

/// Integrate stage, last: copies the arrays back into the particles' components.
pub fn write_back(
    mut particles: Query<ParticleState, With<FluidParticle>>,
    arrays: Res<FluidArrays>,
    grid: Res<NeighbourGrid>,
) {
    // Fast path: the query still has the order it had in the grid stage, so `rank` gives each
    // particle's slot directly. Any structural change since then falls back to lookups.
    let a = &*arrays;
    if particles.iter().len() == a.len() && grid.rank.len() == a.len() {
        let mut same = true;
        for ((e, mut p, mut v, mut d, mut pr, mut acc), &slot) in
            particles.iter_mut().zip(&grid.rank)
        {
            let slot = slot as usize;
            if a.entity[slot] != e {
                same = false;
                break;
            }
            p.0 = a.position[slot].into();
            v.0 = a.velocity[slot].into();
            d.0 = a.density[slot];
            pr.0 = a.pressure[slot];
            acc.0 = a.acceleration[slot].into();
        }
        if same {
            return;
        }
    }
    for (slot, &e) in arrays.entity.iter().enumerate() {
        if let Ok((_, mut p, mut v, mut d, mut pr, mut acc)) = particles.get_mut(e) {
            p.0 = arrays.position[slot].into();
            v.0 = arrays.velocity[slot].into();
            d.0 = arrays.density[slot];
            pr.0 = arrays.pressure[slot];
            acc.0 = arrays.acceleration[slot].into();
        }
    }
}
