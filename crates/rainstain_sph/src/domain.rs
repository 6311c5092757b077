//! The domain box: particles that leave it are removed and counted; faces marked as walls hold
//! them in instead.
//!
//! A wall face is a plane wall with Harada's wall weights, each face on its own (so a corner
//! gets both faces' share): it adds its density Z_rho(d) in the density stage
//! ([`add_domain_wall_density`]) and its pressure force (p/ρ²)·Z_press(d) in the force stage
//! ([`apply_domain_wall_force`]), with a damped penalty spring within half a spacing as a
//! backstop (frictionless); a particle that still ends a step past the face is put back on it
//! with its outward velocity removed ([`constrain_to_domain`]). The tables are the same as the
//! object walls' ([`WallTables`]). Do not also add the domain box as a `Wall` object: its
//! density would count twice.

use bevy_ecs::prelude::*;
use glam::{Vec3, Vec3A};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::arrays::FluidArrays;
use crate::clock::ParticleCounters;
use crate::params::SphParams;
use crate::wall_table::WallTables;

/// Which faces of the domain box hold particles in. Open faces remove particles that cross them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DomainWalls {
    /// The face at min y.
    pub floor: bool,
    /// The face at max y.
    pub ceiling: bool,
    /// The four faces at min/max x and z.
    pub sides: bool,
}

/// The simulation domain, metres.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DomainBox {
    /// Minimum corner, metres.
    pub min: Vec3,
    /// Maximum corner, metres.
    pub max: Vec3,
    /// Faces that are walls.
    pub walls: DomainWalls,
}

impl DomainBox {
    /// A box that removes whatever leaves it through any face.
    pub fn open(min: Vec3, max: Vec3) -> Self {
        Self {
            min,
            max,
            walls: DomainWalls {
                floor: false,
                ceiling: false,
                sides: false,
            },
        }
    }

    /// A tank: floor and sides are walls, the top is open.
    pub fn tank(min: Vec3, max: Vec3) -> Self {
        Self {
            min,
            max,
            walls: DomainWalls {
                floor: true,
                ceiling: false,
                sides: true,
            },
        }
    }

    fn is_wall(&self, axis: usize, at_max: bool) -> bool {
        match axis {
            1 if at_max => self.walls.ceiling,
            1 => self.walls.floor,
            _ => self.walls.sides,
        }
    }
}

/// The particles to remove: the one path by which particles leave the world. Push an entity
/// here; [`remove_pending_particles`] despawns and counts it (at the end of the integrate stage,
/// and wherever a later stage runs it again, as the dirt stage does after evaporation), after
/// the systems in [`IntegrateSet::BookRemovals`](crate::IntegrateSet::BookRemovals) booked
/// what it carried.
#[derive(Resource, Debug, Default, Clone)]
pub struct PendingRemovals {
    /// Particles that left the domain (counted in [`ParticleCounters::left_domain`]).
    pub left_domain: Vec<Entity>,
    /// Particles removed for another reason (counted in [`ParticleCounters::removed_other`]).
    pub other: Vec<Entity>,
}

/// Calls `f(axis, d, sign)` for each wall face within h of `x`: the distance `d` (metres) and
/// the face's inward normal, `sign` (±1) along `axis`.
#[inline]
pub fn for_each_near_face(walls: &DomainBox, x: Vec3A, h: f32, mut f: impl FnMut(usize, f32, f32)) {
    for axis in 0..3 {
        if walls.is_wall(axis, false) {
            let d = x[axis] - walls.min[axis];
            if d < h {
                f(axis, d, 1.0);
            }
        }
        if walls.is_wall(axis, true) {
            let d = walls.max[axis] - x[axis];
            if d < h {
                f(axis, d, -1.0);
            }
        }
    }
}

/// Samples of the domain faces' wall-weight tables over [0, h].
const DOMAIN_TABLE_SAMPLES: usize = 64;

/// The domain faces' wall-weight tables (the same as the object walls'), rebuilt when the
/// parameters change.
#[derive(Resource, Debug, Default, Clone)]
pub struct DomainWallTable {
    table: Option<WallTables>,
}

impl DomainWallTable {
    /// The tables for `params`, built on first use and whenever the parameters change.
    pub fn get(&mut self, params: &SphParams) -> &WallTables {
        if !self.table.as_ref().is_some_and(|t| t.matches(params)) {
            self.table = Some(WallTables::build(params, DOMAIN_TABLE_SAMPLES));
        }
        self.table.as_ref().expect("table was just built")
    }
}

/// Density stage (boundary): the wall faces' density Z_rho(d), so particles next to a face are
/// not under-dense (which would let the fluid pile into the wall and pump energy).
pub fn add_domain_wall_density(
    domain: Option<Res<DomainBox>>,
    params: Res<SphParams>,
    mut table: ResMut<DomainWallTable>,
    mut arrays: ResMut<FluidArrays>,
) {
    let Some(domain) = domain else { return };
    let table = table.get(&params);
    let h = params.support_radius_m;
    let walls = *domain;
    let a = &mut *arrays;
    a.density
        .par_iter_mut()
        .zip(a.position.par_iter())
        .with_min_len(4096)
        .for_each(|(rho, x)| {
            for_each_near_face(&walls, *x, h, |_, d, _| *rho += table.z_rho(d));
        });
}

/// Forces stage (boundary): the wall faces' pressure force (p_i/ρ_i²)·Z_press(d) along the
/// inward normal, and a damped penalty spring within half a spacing as a backstop.
///
/// Spring stiffness ω² with ω = 0.6·c/h, so that ω·dt stays near 0.25 at the CFL step (stable
/// with the explicit integrator); damping at half the critical rate absorbs impacts.
pub fn apply_domain_wall_force(
    domain: Option<Res<DomainBox>>,
    params: Res<SphParams>,
    mut table: ResMut<DomainWallTable>,
    mut arrays: ResMut<FluidArrays>,
) {
    let Some(domain) = domain else { return };
    let table = table.get(&params);
    let h = params.support_radius_m;
    let rest = 0.5 * params.spacing_m;
    let omega = 0.6 * params.speed_of_sound_m_s() / h;
    let (stiffness, damping) = (omega * omega, omega);
    let walls = *domain;
    let a = &mut *arrays;
    a.acceleration
        .par_iter_mut()
        .zip(a.position.par_iter())
        .zip(a.velocity.par_iter())
        .zip(a.pressure.par_iter().zip(a.density.par_iter()))
        .with_min_len(4096)
        .for_each(|(((acc, x), v), (p, rho))| {
            for_each_near_face(&walls, *x, h, |axis, d, sign| {
                let mut push = p / (rho * rho) * table.z_press(d);
                if d < rest {
                    // The velocity component towards the wall is −sign·v.
                    let into = (-sign * v[axis]).max(0.0);
                    push += stiffness * (rest - d) + damping * into;
                }
                acc[axis] += sign * push;
            });
        });
}

/// Integrate stage, constrain: applies the box walls and marks particles past open faces.
pub fn constrain_to_domain(
    domain: Option<Res<DomainBox>>,
    mut arrays: ResMut<FluidArrays>,
    mut pending: ResMut<PendingRemovals>,
) {
    let Some(domain) = domain else { return };
    let (lo, hi) = (Vec3A::from(domain.min), Vec3A::from(domain.max));
    let a = &mut *arrays;
    for i in 0..a.len() {
        let (mut x, mut v) = (a.position[i], a.velocity[i]);
        if x.cmpge(lo).all() && x.cmple(hi).all() {
            continue;
        }
        let mut leaves = false;
        for axis in 0..3 {
            if x[axis] < lo[axis] {
                if domain.is_wall(axis, false) {
                    x[axis] = lo[axis];
                    v[axis] = v[axis].max(0.0);
                } else {
                    leaves = true;
                }
            } else if x[axis] > hi[axis] {
                if domain.is_wall(axis, true) {
                    x[axis] = hi[axis];
                    v[axis] = v[axis].min(0.0);
                } else {
                    leaves = true;
                }
            }
        }
        a.position[i] = x;
        a.velocity[i] = v;
        if leaves {
            pending.left_domain.push(a.entity[i]);
        }
    }
}

/// [`IntegrateSet::Remove`](crate::IntegrateSet::Remove): despawns the pending removals and
/// counts them (the despawns take effect at the next `ApplyDeferred`).
pub fn remove_pending_particles(
    mut commands: Commands,
    mut pending: ResMut<PendingRemovals>,
    mut counters: ResMut<ParticleCounters>,
    arrays: Res<FluidArrays>,
) {
    let alive = arrays.len() as u64;
    counters.alive_max = counters.alive_max.max(alive);
    counters.left_domain += pending.left_domain.len() as u64;
    counters.removed_other += pending.other.len() as u64;
    let pending = &mut *pending;
    for e in pending.left_domain.drain(..).chain(pending.other.drain(..)) {
        commands.entity(e).despawn();
    }
}
