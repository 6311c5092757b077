//! The domain box: particles that leave it are removed and counted; faces marked as walls hold
//! them in instead.
//!
//! A wall face here is the simplest possible wall: a particle past it is put back on the face
//! and its outward velocity removed (an inelastic, frictionless wall). It adds no density or
//! pressure of its own; the wall-weight boundary of `rainstain_wall` does that for objects.

use bevy_ecs::prelude::*;
use glam::{Vec3, Vec3A};
use serde::{Deserialize, Serialize};

use crate::arrays::FluidArrays;
use crate::clock::ParticleCounters;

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

/// The particles to remove at the end of this step.
#[derive(Resource, Debug, Default, Clone)]
pub struct PendingRemovals {
    /// Particles that left the domain (counted in [`ParticleCounters::left_domain`]).
    pub left_domain: Vec<Entity>,
    /// Particles removed for another reason (counted in [`ParticleCounters::removed_other`]).
    pub other: Vec<Entity>,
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

/// End of the integrate stage: despawns the pending removals and counts them.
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
