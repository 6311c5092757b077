//! Grid stage, boundary: each particle's walls within h (every one of them, nearest first) and
//! the nearest wall's distance and normal.
//!
//! The wall terms read the contacts through one iteration, [`WallContacts::for_each_slot`] (or
//! [`wall_acceleration`] for a force): it checks that the contacts belong to these slots,
//! splits the work in fixed chunks and visits only the slots with a wall within h, so a new wall
//! term is one closure:
//!
//! ```
//! # use rainstain_wall::contacts::{WallContacts, wall_acceleration};
//! # use rainstain_sph::FluidArrays;
//! # fn film(contacts: &WallContacts, arrays: &mut FluidArrays) {
//! // A push of 1 m/s² off every wall within h, divided by nothing else.
//! wall_acceleration(contacts, arrays, |_slot, near| {
//!     near.iter().map(|c| c.normal).sum()
//! });
//! # }
//! ```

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

/// One wall within h of a particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallContact {
    /// Index into [`WallContacts::walls`].
    pub wall: u32,
    /// Signed distance to this wall, metres (< h).
    pub distance_m: f32,
    /// Unit normal of this wall at the particle, pointing into the fluid.
    pub normal: Vec3A,
}

/// What a wall term may read of a slot besides its contacts.
#[derive(Clone, Copy, Debug)]
pub struct SlotState {
    /// The slot.
    pub index: usize,
    /// Density, kg/m³ (> 0: slots without a density are skipped).
    pub density: f32,
    /// Pressure, Pa.
    pub pressure: f32,
    /// Velocity, m/s.
    pub velocity: Vec3A,
}

/// Per sorted slot of [`FluidArrays`]: every wall within h (distance, normal), over all [`Wall`]
/// entities, and the nearest wall at any distance, at the positions of the start of the step.
/// Rebuilt every step in [`GridSet::Boundary`](rainstain_sph::GridSet::Boundary).
#[derive(Resource, Debug, Default, Clone)]
pub struct WallContacts {
    /// Signed distance to the nearest wall, metres (`f32::INFINITY` with no walls).
    pub distance_m: Vec<f32>,
    /// Unit normal of that wall at the particle, pointing into the fluid.
    pub normal: Vec<Vec3A>,
    /// Index into [`walls`](Self::walls) of the nearest wall when it is closer than h, else
    /// [`NO_WALL`]. Dirt models use it to find the wall entity (and its dirt volume).
    pub nearest: Vec<u32>,
    /// Every wall within h of each slot, nearest first (a tie: the first wall first):
    /// slot `i`'s are `near[near_start[i]..near_start[i + 1]]`. Read them with [`near`](Self::near).
    pub near: Vec<WallContact>,
    /// Offsets into [`near`](Self::near), one per slot plus one.
    pub near_start: Vec<u32>,
    /// The wall entities, in query order.
    pub walls: Vec<Entity>,
    /// The support radius h these contacts were computed with, metres.
    pub support_radius_m: f32,
    /// Where each slot was when these contacts were computed, metres: the collision skips a
    /// particle that has not moved far enough since to reach a wall.
    pub position: Vec<Vec3A>,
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

    /// The walls within h of slot `i`, nearest first (empty for a slot out of range).
    #[inline]
    pub fn near(&self, i: usize) -> &[WallContact] {
        match (self.near_start.get(i), self.near_start.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.near[a as usize..b as usize],
            _ => &[],
        }
    }

    /// The wall entity slot `i` touches (within h), if any: the nearest one.
    pub fn wall_of(&self, i: usize) -> Option<Entity> {
        let w = *self.nearest.get(i)?;
        self.walls.get(w as usize).copied()
    }

    /// Bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.distance_m.capacity() * 4
            + self.normal.capacity() * std::mem::size_of::<Vec3A>()
            + self.nearest.capacity() * 4
            + self.near.capacity() * std::mem::size_of::<WallContact>()
            + self.near_start.capacity() * 4
            + self.walls.capacity() * std::mem::size_of::<Entity>()
    }

    /// The one contact iteration of the wall terms: `f(i, &mut out[i], walls within h of i)` for
    /// every slot with a wall within h, in parallel (fixed chunks). Does nothing and returns
    /// false when the contacts were not computed for these slots (no collision plugin, or
    /// `out` is another length).
    pub fn for_each_slot<T: Send>(
        &self,
        out: &mut [T],
        f: impl Fn(usize, &mut T, &[WallContact]) + Send + Sync,
    ) -> bool {
        if self.len() != out.len() || self.near_start.len() != out.len() + 1 {
            return false;
        }
        out.par_iter_mut()
            .enumerate()
            .with_min_len(4 * CHUNK)
            .for_each(|(i, o)| {
                let near = self.near(i);
                if !near.is_empty() {
                    f(i, o, near);
                }
            });
        true
    }
}

/// The iteration of the terms that change a velocity after the motion and move the particle
/// with it (pinning, the film contact): `f(slot, &mut velocity, &mut position, walls within h)`
/// for every slot with a wall within h and a positive density, in parallel (fixed chunks). Does
/// nothing and returns false when the contacts were not computed for these slots.
pub fn for_each_moving_slot(
    contacts: &WallContacts,
    arrays: &mut FluidArrays,
    f: impl Fn(&SlotState, &mut Vec3A, &mut Vec3A, &[WallContact]) + Send + Sync,
) -> bool {
    let a = &mut *arrays;
    let (rho, p) = (&a.density, &a.pressure);
    let n = a.velocity.len();
    if contacts.len() != n
        || a.position.len() != n
        || rho.len() != n
        || p.len() != n
        || contacts.near_start.len() != n + 1
    {
        return false;
    }
    a.velocity
        .par_iter_mut()
        .zip(a.position.par_iter_mut())
        .enumerate()
        .with_min_len(4 * CHUNK)
        .for_each(|(i, (v, x))| {
            let near = contacts.near(i);
            if near.is_empty() || !(rho[i] > 0.0) {
                return;
            }
            let slot = SlotState {
                index: i,
                density: rho[i],
                pressure: p[i],
                velocity: *v,
            };
            f(&slot, v, x, near);
        });
    true
}

/// The force iteration: `a_i += term(slot, walls within h)` for every slot with a wall within h
/// and a positive density. The acceleration is the term's own (a force density divides by ρ
/// itself).
pub fn wall_acceleration(
    contacts: &WallContacts,
    arrays: &mut FluidArrays,
    term: impl Fn(&SlotState, &[WallContact]) -> Vec3A + Send + Sync,
) {
    let a = &mut *arrays;
    let (rho, p, v) = (&a.density, &a.pressure, &a.velocity);
    if rho.len() != a.acceleration.len() || p.len() != rho.len() || v.len() != rho.len() {
        return;
    }
    contacts.for_each_slot(&mut a.acceleration, |i, acc, near| {
        if !(rho[i] > 0.0) {
            return;
        }
        let slot = SlotState {
            index: i,
            density: rho[i],
            pressure: p[i],
            velocity: v[i],
        };
        *acc += term(&slot, near);
    });
}

/// Calls `visit(index, distance, normal)`, in index order, for every wall of `sdfs` at `p`
/// that may be the nearest or closer than `reach` metres; the others are not looked up.
///
/// The wall with the smallest [`SignedDistance::distance_lower_bound`] is looked up first;
/// a wall whose bound is above the nearest distance found so far and not below `reach` can
/// be neither, so it is skipped. The visited walls and their answers are the same as
/// without the skipping, so every result built from them is, bit for bit. (A raindrop over
/// the ground is far outside the facade's SDF box and a film on the facade far above the
/// ground's: in the default scene this halves the lookups, the largest single cost of its
/// wall stages.)
#[inline]
pub fn for_each_candidate_wall(
    sdfs: &[SharedSdf],
    p: Vec3,
    reach: f32,
    mut visit: impl FnMut(usize, f32, Vec3),
) {
    if let [only] = sdfs {
        let (d, n) = only.distance_and_normal(p);
        visit(0, d, n);
        return;
    }
    // The bounds of the first walls are kept for the second pass (a bound costs about as
    // much as a box wall's lookup, so taking it twice doubled the box walls' cost); past
    // `KEPT` walls they are taken again.
    const KEPT: usize = 16;
    let mut bounds = [0.0f32; KEPT];
    let mut first = (0, f32::INFINITY);
    for (w, sdf) in sdfs.iter().enumerate() {
        let b = sdf.distance_lower_bound(p);
        if let Some(kept) = bounds.get_mut(w) {
            *kept = b;
        }
        if b < first.1 {
            first = (w, b);
        }
    }
    let Some(sdf) = sdfs.get(first.0) else {
        return;
    };
    let looked_up = sdf.distance_and_normal(p);
    // `min` ignores a NaN: a broken answer lowers nothing, so it skips nothing.
    let mut nearest = f32::INFINITY.min(looked_up.0);
    for (w, sdf) in sdfs.iter().enumerate() {
        if w == first.0 {
            visit(w, looked_up.0, looked_up.1);
            continue;
        }
        let b = match bounds.get(w) {
            Some(&kept) => kept,
            None => sdf.distance_lower_bound(p),
        };
        if b > nearest && b >= reach {
            continue;
        }
        let (d, n) = sdf.distance_and_normal(p);
        if d < nearest {
            nearest = d;
        }
        visit(w, d, n);
    }
}

/// The nearest of `sdfs` at `p`: `(index, distance, normal)`; the first wins a tie.
/// `(NO_WALL, ∞, +Y)` when there are none.
#[inline]
pub fn nearest_wall(sdfs: &[SharedSdf], p: Vec3) -> (u32, f32, Vec3) {
    let mut best = (NO_WALL, f32::INFINITY, Vec3::Y);
    for_each_candidate_wall(sdfs, p, f32::NEG_INFINITY, |w, d, n| {
        // NaN distances (a broken SDF) never win.
        if d < best.1 {
            best = (w as u32, d, n);
        }
    });
    best
}

/// The walls' SDFs and entities in query order (cheap: clones `Arc`s).
pub fn collect_walls(walls: &Query<(Entity, &Wall)>) -> (Vec<Entity>, Vec<SharedSdf>) {
    walls.iter().map(|(e, w)| (e, w.sdf.clone())).unzip()
}

/// One slot's contacts: the nearest wall `(index, distance, normal)` and, appended to `near`,
/// every wall closer than `h`, nearest first.
#[inline]
fn slot_contacts(
    sdfs: &[SharedSdf],
    p: Vec3,
    h: f32,
    near: &mut Vec<WallContact>,
) -> (u32, f32, Vec3) {
    let first = near.len();
    let mut best = (NO_WALL, f32::INFINITY, Vec3::Y);
    for_each_candidate_wall(sdfs, p, h, |w, d, n| {
        if d < best.1 {
            best = (w as u32, d, n);
        }
        if d < h {
            near.push(WallContact {
                wall: w as u32,
                distance_m: d,
                normal: n.into(),
            });
        }
    });
    // A stable sort: equal distances keep the query order.
    near[first..].sort_by(|a, b| a.distance_m.total_cmp(&b.distance_m));
    best
}

/// Fills [`WallContacts`] for every slot, in parallel (fixed chunks, joined in slot order).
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
    c.position.clear();
    c.position.extend_from_slice(&arrays.position);
    c.distance_m.resize(n, f32::INFINITY);
    c.normal.resize(n, Vec3A::Y);
    c.nearest.resize(n, NO_WALL);
    // Each chunk lists its slots' walls within h and their counts; the lists are then joined in
    // chunk order, so the layout does not depend on the threads.
    let chunks: Vec<(Vec<WallContact>, Vec<u32>)> = c
        .distance_m
        .par_chunks_mut(CHUNK)
        .zip(c.normal.par_chunks_mut(CHUNK))
        .zip(c.nearest.par_chunks_mut(CHUNK))
        .zip(arrays.position.par_chunks(CHUNK))
        .map(|(((d, nrm), near_w), pos)| {
            let mut near = Vec::new();
            let mut counts = Vec::with_capacity(pos.len());
            for k in 0..pos.len() {
                let before = near.len();
                let (w, dist, normal) = slot_contacts(&sdfs, Vec3::from(pos[k]), h, &mut near);
                d[k] = dist;
                nrm[k] = normal.into();
                near_w[k] = if dist < h { w } else { NO_WALL };
                counts.push((near.len() - before) as u32);
            }
            (near, counts)
        })
        .collect();
    c.near.clear();
    c.near_start.clear();
    c.near_start.reserve(n + 1);
    c.near_start.push(0);
    for (near, counts) in chunks {
        c.near.extend_from_slice(&near);
        for k in counts {
            let last = *c.near_start.last().expect("starts with 0");
            c.near_start.push(last + k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rainstain_mesh::Plane;
    use rainstain_sph::testing::{run_system, world_with_particles};

    /// The skipping in `for_each_candidate_wall` changes no answer: the nearest wall and the
    /// walls within h, against every wall looked up, around a wall standing on a slab (the
    /// default scene's layout), a plane (no bound) and a wall far away.
    #[test]
    fn skipped_walls_change_no_nearest_wall_and_no_contact() {
        use rainstain_mesh::{SdfGrid, SdfSettings, SparseSdf, box_mesh};
        let sparse = |lo: Vec3, hi: Vec3| -> SharedSdf {
            let s = SdfSettings {
                cell_m: Some(0.02),
                margin_m: 0.08,
                ..Default::default()
            };
            let grid = SdfGrid::build(&box_mesh(lo, hi), &s).unwrap();
            Arc::new(SparseSdf::from_grid(&grid, 0.08))
        };
        let sdfs: Vec<SharedSdf> = vec![
            sparse(Vec3::new(-1.0, -0.1, -1.0), Vec3::new(1.0, 0.0, 1.0)),
            sparse(Vec3::new(-0.5, 0.0, -0.2), Vec3::new(0.5, 1.5, 0.0)),
            Arc::new(Plane::through(Vec3::new(0.0, 0.0, 1.2), -Vec3::Z)),
            sparse(Vec3::new(5.0, 0.0, 5.0), Vec3::new(5.5, 0.5, 5.5)),
        ];
        let h = 0.04;
        let mut seed = 1u64;
        let mut r = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut skipped = 0;
        for _ in 0..20_000 {
            let p = Vec3::new(3.0 * r() - 1.5, 2.0 * r() - 0.2, 3.0 * r() - 1.5);
            let all: Vec<(f32, Vec3)> = sdfs.iter().map(|s| s.distance_and_normal(p)).collect();
            let mut want = (NO_WALL, f32::INFINITY, Vec3::Y);
            for (w, &(d, n)) in all.iter().enumerate() {
                if d < want.1 {
                    want = (w as u32, d, n);
                }
            }
            let got = nearest_wall(&sdfs, p);
            assert_eq!(
                (got.0, got.1.to_bits(), got.2),
                (want.0, want.1.to_bits(), want.2),
                "{p}"
            );
            let mut near = Vec::new();
            let best = slot_contacts(&sdfs, p, h, &mut near);
            assert_eq!((best.0, best.1.to_bits()), (want.0, want.1.to_bits()));
            let mut want_near: Vec<(u32, f32)> = all
                .iter()
                .enumerate()
                .filter(|(_, a)| a.0 < h)
                .map(|(w, a)| (w as u32, a.0))
                .collect();
            want_near.sort_by(|a, b| a.1.total_cmp(&b.1));
            let got_near: Vec<(u32, f32)> = near.iter().map(|c| (c.wall, c.distance_m)).collect();
            assert_eq!(got_near, want_near, "{p}");
            let mut visited = 0;
            for_each_candidate_wall(&sdfs, p, h, |_, _, _| visited += 1);
            skipped += sdfs.len() - visited;
        }
        // The far wall is always skipped, the slab or the standing wall often.
        assert!(skipped > 25_000, "{skipped} lookups skipped");
    }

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

    #[test]
    fn every_wall_within_h_nearest_first() {
        let params = SphParams {
            spacing_m: 0.01,
            support_radius_m: 0.02,
            ..Default::default()
        };
        // In the corner of a floor and a side wall, one near the floor only, one far from both.
        let pts = [
            Vec3::new(0.015, 0.005, 0.5),
            Vec3::new(0.5, 0.005, 0.5),
            Vec3::new(0.5, 0.5, 0.5),
        ];
        let mut world = world_with_particles(params, &pts, Vec3::ZERO);
        world.init_resource::<WallContacts>();
        world.spawn(Wall::analytic("side", Plane::through(Vec3::ZERO, Vec3::X)));
        world.spawn(Wall::analytic("floor", Plane::through(Vec3::ZERO, Vec3::Y)));
        run_system(&mut world, rainstain_sph::arrays::gather_and_sort);
        run_system(&mut world, compute_wall_contacts);
        let arrays = world.resource::<FluidArrays>().clone();
        let c = world.resource::<WallContacts>();
        assert_eq!(c.near_start.len(), 4);
        for i in 0..3 {
            let p = arrays.position[i];
            let near = c.near(i);
            let want: Vec<f32> = if p.y > 0.1 {
                vec![]
            } else if p.x < 0.1 {
                vec![p.y, p.x]
            } else {
                vec![p.y]
            };
            let got: Vec<f32> = near.iter().map(|w| w.distance_m).collect();
            assert_eq!(got.len(), want.len(), "slot {i}: {near:?}");
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < 1e-6, "slot {i}: {got:?} vs {want:?}");
            }
            if let Some(first) = near.first() {
                assert_eq!(first.normal, Vec3A::Y, "slot {i}: the floor is nearest");
                assert_eq!(c.distance_m[i], first.distance_m);
            }
        }
        // The iteration visits the two slots in contact only.
        let mut seen = vec![0usize; 3];
        assert!(c.for_each_slot(&mut seen, |_, s, near| *s = near.len()));
        let mut sorted = seen.clone();
        sorted.sort();
        assert_eq!(sorted, vec![0, 1, 2]);
        assert!(!c.for_each_slot(&mut [0u8; 2], |_, _, _| {}));
    }
}
