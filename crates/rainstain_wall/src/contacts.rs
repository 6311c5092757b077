//! Grid stage, boundary: each particle's distance and normal to the nearest wall.

use std::sync::Arc;

use bevy_ecs::prelude::*;
use glam::{Vec3, Vec3A};
use rainstain_mesh::SignedDistance;
use rainstain_sph::{FluidArrays, SphParams};
use rayon::prelude::*;

use crate::components::Wall;

/// Slots per parallel work item (fixed, so the work split never depends on the thread count;
/// each slot is computed alone, so results would not either).
const CHUNK: usize = 1024;

/// `nearest` of a slot with no wall within h.
pub const NO_WALL: u32 = u32::MAX;

/// A wall's SDF, shared.
pub type SharedSdf = Arc<dyn SignedDistance + Send + Sync>;

/// Per sorted slot of [`FluidArrays`]: the signed distance (metres) and unit normal (into the
/// fluid) of the nearest wall, over all [`Wall`] entities, at the positions of the start of the
/// step. Rebuilt every step in [`GridSet::Boundary`](rainstain_sph::GridSet::Boundary).
#[derive(Resource, Debug, Default, Clone)]
pub struct WallContacts {
    /// Signed distance to the nearest wall, metres (`f32::INFINITY` with no walls).
    pub distance_m: Vec<f32>,
    /// Unit normal of that wall at the particle, pointing into the fluid.
    pub normal: Vec<Vec3A>,
    /// Index into [`walls`](Self::walls) of the nearest wall when it is closer than h, else
    /// [`NO_WALL`]. Dirt models use it to find the wall entity (and its dirt volume).
    pub nearest: Vec<u32>,
    /// The wall entities, in query order.
    pub walls: Vec<Entity>,
    /// The support radius h these contacts were computed with, metres.
    pub support_radius_m: f32,
}

impl WallContacts {
    /// Number of slots.
    pub fn len(&self) -> usize {
        self.distance_m.len()
    }

    /// True with no slots.
    pub fn is_empty(&self) -> bool {
        self.distance_m.is_empty()
    }

    /// True when slot `i` is within h of a wall.
    #[inline]
    pub fn in_contact(&self, i: usize) -> bool {
        self.nearest.get(i).is_some_and(|&w| w != NO_WALL)
    }

    /// The wall entity slot `i` touches (within h), if any.
    pub fn wall_of(&self, i: usize) -> Option<Entity> {
        let w = *self.nearest.get(i)?;
        self.walls.get(w as usize).copied()
    }

    /// Bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.distance_m.capacity() * 4
            + self.normal.capacity() * std::mem::size_of::<Vec3A>()
            + self.nearest.capacity() * 4
            + self.walls.capacity() * std::mem::size_of::<Entity>()
    }
}

/// The nearest of `sdfs` at `p`: `(index, distance, normal)`; the first wins a tie.
/// `(NO_WALL, ∞, +Y)` when there are none.
#[inline]
pub fn nearest_wall(sdfs: &[SharedSdf], p: Vec3) -> (u32, f32, Vec3) {
    let mut best = (NO_WALL, f32::INFINITY, Vec3::Y);
    for (w, sdf) in sdfs.iter().enumerate() {
        let (d, n) = sdf.distance_and_normal(p);
        // NaN distances (a broken SDF) never win.
        if d < best.1 {
            best = (w as u32, d, n);
        }
    }
    best
}

/// The walls' SDFs and entities in query order (cheap: clones `Arc`s).
pub fn collect_walls(walls: &Query<(Entity, &Wall)>) -> (Vec<Entity>, Vec<SharedSdf>) {
    walls.iter().map(|(e, w)| (e, w.sdf.clone())).unzip()
}

/// Fills [`WallContacts`] for every slot, in parallel.
pub fn compute_wall_contacts(
    walls: Query<(Entity, &Wall)>,
    params: Res<SphParams>,
    arrays: Res<FluidArrays>,
    mut contacts: ResMut<WallContacts>,
) {
    let (entities, sdfs) = collect_walls(&walls);
    let h = params.support_radius_m;
    let n = arrays.len();
    let c = &mut *contacts;
    c.walls = entities;
    c.support_radius_m = h;
    c.distance_m.resize(n, f32::INFINITY);
    c.normal.resize(n, Vec3A::Y);
    c.nearest.resize(n, NO_WALL);
    c.distance_m
        .par_iter_mut()
        .zip(c.normal.par_iter_mut())
        .zip(c.nearest.par_iter_mut())
        .zip(arrays.position.par_iter())
        .with_min_len(CHUNK)
        .for_each(|(((d, nrm), near), p)| {
            let (w, dist, normal) = nearest_wall(&sdfs, Vec3::from(*p));
            *d = dist;
            *nrm = normal.into();
            *near = if dist < h { w } else { NO_WALL };
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use rainstain_mesh::Plane;
    use rainstain_sph::testing::{run_system, world_with_particles};

    #[test]
    fn nearest_of_two_planes_per_slot() {
        let params = SphParams {
            spacing_m: 0.01,
            support_radius_m: 0.02,
            ..Default::default()
        };
        let pts = [
            Vec3::new(0.0, 0.005, 0.5),
            Vec3::new(0.0, 0.5, 0.5),
            Vec3::new(0.0, 0.5, 0.99),
        ];
        let mut world = world_with_particles(params, &pts, Vec3::ZERO);
        world.init_resource::<WallContacts>();
        let floor = world
            .spawn(Wall::analytic("floor", Plane::through(Vec3::ZERO, Vec3::Y)))
            .id();
        let back = world
            .spawn(Wall::analytic("back", Plane::through(Vec3::Z, -Vec3::Z)))
            .id();
        run_system(&mut world, rainstain_sph::arrays::gather_and_sort);
        run_system(&mut world, compute_wall_contacts);
        let arrays = world.resource::<FluidArrays>().clone();
        let c = world.resource::<WallContacts>();
        assert_eq!(c.len(), 3);
        for i in 0..3 {
            let p = arrays.position[i];
            let (d, wall) = if p.y < 0.1 {
                (p.y, Some(floor))
            } else if p.z > 0.9 {
                (1.0 - p.z, Some(back))
            } else {
                (0.5, None)
            };
            assert!((c.distance_m[i] - d).abs() < 1e-6, "slot {i}");
            assert_eq!(c.wall_of(i), wall, "slot {i}");
        }
    }
}
