//! The transfer in parallel: touching contacts grouped into tiles of the store whose
//! footprints cannot share a voxel, so that tiles of one colour run at the same time.
//!
//! The exchange of one contact with its wall is a handful of scattered reads and writes of the
//! store (the footprint's 50 or so voxels), latency-bound; run one contact after another it
//! was most of the default scene's dirt stage. Each wall's store is cut into cubes of
//! [`TILE_VOXELS`]; a contact goes in the tile holding the low corner of its footprint's voxel
//! box when that box is at most a tile wide, and the tiles are coloured by the parity of their
//! coordinates (8 colours). Two tiles of one colour are at least a tile apart on some axis, so
//! their contacts' footprints are disjoint: the tiles of a colour run in parallel, each in
//! contact (slot) order, the colours one after another, then the contacts that fit no tile
//! (a long path, no stored voxel) one by one. The result depends on the contacts and the store
//! only, never on the threads.

use std::ops::Range;

use bevy_ecs::prelude::*;
use bevy_ecs::system::SystemParam;
use rayon::prelude::*;

use crate::carried::CarriedDirt;
use crate::cells::ContactCells;
use crate::contact::{Contact, ContactEvent, DirtContacts};
use crate::contact_footprints::ContactFootprints;
use crate::footprint::VoxelFootprint;
use crate::kinds::DirtKind;
use crate::volume::DirtVolume;

/// A tile's edge, in voxels (16 voxels are 4 cm at the default 2.5 mm store: a contact's
/// footprint is about 6 voxels across, and a few more along its path).
pub const TILE_VOXELS: u32 = 16;

/// The colour after the tiles' eight (the parities of their coordinates): the contacts
/// exchanged one by one.
const SERIAL: u8 = 8;

/// This exchange's touching contacts per wall, in tiles (rebuilt in
/// [`DirtSet::Contact`](crate::DirtSet::Contact) after the footprints).
#[derive(Resource, Clone, Debug, Default)]
pub struct ContactTiles {
    walls: Vec<WallTiles>,
    /// The contacts these tiles were made for: their count and time (the tiles of another
    /// step, or none, send [`DirtExchange::run`] the slow way: one by one, in slot order).
    made_for: Option<(usize, u64)>,
}

#[derive(Clone, Debug, Default)]
struct WallTiles {
    wall: Option<Entity>,
    /// Contact indices, by colour, then tile, then index (the serial ones last, by index).
    order: Vec<u32>,
    /// The tiles: colour and range in `order`, in `order`'s order.
    tiles: Vec<(u8, Range<usize>)>,
}

impl ContactTiles {
    fn matches(&self, contacts: &DirtContacts) -> bool {
        self.made_for == Some((contacts.contacts.len(), contacts.time_s.to_bits()))
    }

    /// Touching contacts of this exchange placed in a tile (the rest go one by one).
    pub fn tiled_contacts(&self) -> usize {
        self.walls
            .iter()
            .flat_map(|w| &w.tiles)
            .filter(|t| t.0 != SERIAL)
            .map(|t| t.1.len())
            .sum()
    }

    /// Tiles of this exchange (of all colours).
    pub fn tile_count(&self) -> usize {
        self.walls
            .iter()
            .flat_map(|w| &w.tiles)
            .filter(|t| t.0 != SERIAL)
            .count()
    }
}

/// The tile of a footprint: its colour and tile coordinates, `None` when it is wider than a
/// tile or lists no voxel.
fn tile_of(fp: &VoxelFootprint) -> Option<(u8, [u32; 3])> {
    let (lo, hi) = fp.range?;
    if fp.is_empty() || (hi - lo).cmpge(glam::UVec3::splat(TILE_VOXELS)).any() {
        return None;
    }
    let t = lo / TILE_VOXELS;
    let colour = (t.x & 1) | ((t.y & 1) << 1) | ((t.z & 1) << 2);
    Some((colour as u8, [t.z, t.y, t.x]))
}

/// Dirt stage, contact (after [`resolve_contact_footprints`](crate::resolve_contact_footprints)):
/// groups the touching contacts into [`ContactTiles`].
pub fn group_contact_tiles(
    contacts: Res<DirtContacts>,
    footprints: Res<ContactFootprints>,
    mut tiles: ResMut<ContactTiles>,
) {
    let tiles = &mut *tiles;
    tiles.made_for = None;
    tiles.walls.iter_mut().for_each(|w| {
        w.wall = None;
        w.order.clear();
        w.tiles.clear();
    });
    if footprints.footprints.len() != contacts.contacts.len() {
        return;
    }
    // (wall's place, colour, tile, contact), walls in order of first appearance.
    let mut walls: Vec<Entity> = Vec::new();
    let mut keys: Vec<(u32, u8, [u32; 3], u32)> = Vec::new();
    for (i, (c, fp)) in contacts
        .contacts
        .iter()
        .zip(&footprints.footprints)
        .enumerate()
    {
        if c.event != ContactEvent::Touching {
            continue;
        }
        let w = match walls.iter().position(|&e| e == c.wall) {
            Some(w) => w,
            None => {
                walls.push(c.wall);
                walls.len() - 1
            }
        };
        let (colour, tile) = tile_of(fp).unwrap_or((SERIAL, [0; 3]));
        keys.push((w as u32, colour, tile, i as u32));
    }
    keys.sort_unstable();
    if tiles.walls.len() < walls.len() {
        tiles.walls.resize_with(walls.len(), Default::default);
    }
    for (w, &wall) in walls.iter().enumerate() {
        tiles.walls[w].wall = Some(wall);
    }
    let mut k = 0;
    while k < keys.len() {
        let (w, colour, tile, _) = keys[k];
        let mut end = k + 1;
        while end < keys.len() && (keys[end].0, keys[end].1, keys[end].2) == (w, colour, tile) {
            end += 1;
        }
        let wt = &mut tiles.walls[w as usize];
        let start = wt.order.len();
        wt.order.extend(keys[k..end].iter().map(|k| k.3));
        wt.tiles.push((colour, start..wt.order.len()));
        k = end;
    }
    tiles.walls.truncate(walls.len());
    tiles.made_for = Some((contacts.contacts.len(), contacts.time_s.to_bits()));
}

/// One tile's work: its contacts, and per contact the particle's carried dirt (`None`: the
/// particle has none) and what was left to deposit.
type TileJob<'a> = (u8, &'a [u32], &'a mut [Option<CarriedDirt>], &'a mut [f64]);

/// What a dirt model's transfer system needs to exchange dirt over this step's contacts: take
/// it as a system parameter and call [`DirtExchange::run`].
///
/// ```no_run
/// use bevy_ecs::prelude::*;
/// use rainstain_dirt::{DirtExchange, DirtKinds};
///
/// /// A model that leaves a tenth of its dust wherever its water touches.
/// fn leave_a_tenth(kinds: Res<DirtKinds>, mut exchange: DirtExchange) {
///     let Some(kind) = kinds.get("my_dust") else { return };
///     exchange.run(kind, "my_dust", |_contact, cells, carried| {
///         let give = carried.take(kind, 0.1 * carried.get(kind));
///         give - cells.deposit(give)
///     });
/// }
/// ```
#[derive(SystemParam)]
pub struct DirtExchange<'w, 's> {
    contacts: Res<'w, DirtContacts>,
    footprints: Res<'w, ContactFootprints>,
    tiles: Option<Res<'w, ContactTiles>>,
    carried: Query<'w, 's, &'static mut CarriedDirt>,
    volumes: Query<'w, 's, &'static mut DirtVolume>,
}

impl DirtExchange<'_, '_> {
    /// This step's contacts.
    pub fn contacts(&self) -> &DirtContacts {
        &self.contacts
    }

    /// Runs a dirt model's exchange for every touching contact, on each wall's channel
    /// `channel_name`, tiles of one colour in parallel ([`ContactTiles`]).
    ///
    /// `exchange(contact, cells, carried)` changes the channel's cells under the contact's
    /// footprint ([`ContactCells`]: they reach no other voxel) and the particle's carried dirt
    /// (a copy, written back after), and
    /// returns the kilograms of `kind` it took from the particle but could not deposit on the
    /// footprint (it lists no voxel that sees surface): those are deposited after the tiles
    /// with [`DirtVolume::deposit_over`] (which allocates where needed), in contact order, and
    /// what even that cannot place goes back to the particle.
    ///
    /// Without tiles for these contacts (none, or tiles of another exchange: a model's system
    /// run on its own) every contact is exchanged one by one in slot order, the same way.
    pub fn run<F>(&mut self, kind: DirtKind, channel_name: &str, exchange: F)
    where
        F: Fn(&Contact, &mut ContactCells<'_, '_>, &mut CarriedDirt) -> f64 + Sync,
    {
        if self
            .tiles
            .as_deref()
            .is_some_and(|t| t.matches(&self.contacts))
        {
            self.in_tiles(kind, channel_name, &exchange)
        } else {
            self.one_by_one(kind, channel_name, &exchange)
        }
    }

    /// With this exchange's tiles (checked by [`DirtExchange::run`]).
    fn in_tiles<F>(&mut self, kind: DirtKind, channel_name: &str, exchange: &F)
    where
        F: Fn(&Contact, &mut ContactCells<'_, '_>, &mut CarriedDirt) -> f64 + Sync,
    {
        let Some(tiles) = self.tiles.as_deref() else {
            return;
        };
        let (contacts, footprints) = (&*self.contacts, &*self.footprints);
        let (volumes, carried) = (&mut self.volumes, &mut self.carried);
        let width = contacts.footprint_width_m;
        for wt in &tiles.walls {
            let Some(Ok(mut volume)) = wt.wall.map(|w| volumes.get_mut(w)) else {
                continue;
            };
            let Some(channel) = volume.channel_index(channel_name) else {
                continue;
            };
            let contact = |i: u32| &contacts.contacts[i as usize];
            let fp = |i: u32| &footprints.footprints[i as usize];
            let mut held: Vec<Option<CarriedDirt>> = wt
                .order
                .iter()
                .map(|&i| carried.get(contact(i).particle).ok().copied())
                .collect();
            let mut left = vec![0.0f64; wt.order.len()];
            {
                let Some(cells) = volume.cells(channel) else {
                    continue;
                };
                let mut jobs: Vec<TileJob<'_>> = Vec::with_capacity(wt.tiles.len());
                let (mut h, mut l, mut o) = (&mut held[..], &mut left[..], &wt.order[..]);
                for (colour, range) in &wt.tiles {
                    let n = range.len();
                    let (h0, h1) = std::mem::take(&mut h).split_at_mut(n);
                    let (l0, l1) = std::mem::take(&mut l).split_at_mut(n);
                    let (o0, o1) = o.split_at(n);
                    jobs.push((*colour, o0, h0, l0));
                    (h, l, o) = (h1, l1, o1);
                }
                let run = |job: &mut TileJob<'_>| {
                    // SAFETY: the jobs run at the same time are tiles of one colour, whose
                    // footprints list disjoint voxels (see the module docs); the serial job
                    // runs alone.
                    let mut cells = unsafe { cells.share() };
                    for (k, &i) in job.1.iter().enumerate() {
                        if let Some(dirt) = job.2[k].as_mut() {
                            job.3[k] = exchange(
                                contact(i),
                                &mut ContactCells::new(&mut cells, fp(i)),
                                dirt,
                            );
                        }
                    }
                };
                for colour in jobs.chunk_by_mut(|a, b| a.0 == b.0) {
                    if colour[0].0 == SERIAL || colour.len() == 1 {
                        colour.iter_mut().for_each(&run);
                    } else {
                        colour.par_iter_mut().for_each(run);
                    }
                }
            }
            for &i in &wt.order {
                volume.mark_written(channel, fp(i));
            }
            // What could not be placed on the footprints, in contact order.
            let mut rest: Vec<(u32, usize)> = (0..wt.order.len())
                .filter(|&k| left[k] != 0.0 && held[k].is_some())
                .map(|k| (wt.order[k], k))
                .collect();
            rest.sort_unstable();
            for (i, k) in rest {
                let kg = left[k];
                let put = volume.deposit_over(channel, &contact(i).footprint(width), kg);
                if let Some(d) = held[k].as_mut() {
                    // A deposit only falls short outside the grid: keep the books honest.
                    d.add(kind, kg - put);
                }
            }
            for (k, &i) in wt.order.iter().enumerate() {
                if let (Some(d), Ok(mut to)) = (held[k], carried.get_mut(contact(i).particle)) {
                    *to = d;
                }
            }
        }
    }

    /// Without tiles: every touching contact in slot order.
    fn one_by_one<F>(&mut self, kind: DirtKind, channel_name: &str, exchange: &F)
    where
        F: Fn(&Contact, &mut ContactCells<'_, '_>, &mut CarriedDirt) -> f64,
    {
        let (contacts, footprints) = (&*self.contacts, &*self.footprints);
        let width = contacts.footprint_width_m;
        let mut scratch = VoxelFootprint::default();
        for (i, c) in contacts.contacts.iter().enumerate() {
            if c.event != ContactEvent::Touching {
                continue;
            }
            let (Ok(mut dirt), Ok(mut volume)) = (
                self.carried.get_mut(c.particle),
                self.volumes.get_mut(c.wall),
            ) else {
                continue;
            };
            let Some(channel) = volume.channel_index(channel_name) else {
                continue;
            };
            let fp = footprints.get_or_resolve(i, c, width, &volume, &mut scratch);
            let Some(mut cells) = volume.cells(channel) else {
                continue;
            };
            let kg = exchange(c, &mut ContactCells::new(&mut cells, fp), &mut dirt);
            volume.mark_written(channel, fp);
            if kg != 0.0 {
                let put = volume.deposit_over(channel, &c.footprint(width), kg);
                dirt.add(kind, kg - put);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Contact;
    use crate::contact_footprints::resolve_contact_footprints;
    use crate::footprint::Footprint;
    use crate::kinds::DirtKind;
    use bevy_ecs::system::RunSystemOnce;
    use glam::Vec3;

    /// A 24 cm square floor y = 0 in 2.5 mm voxels (6 tiles a side), its area splatted and
    /// evenly dusted.
    fn floor() -> DirtVolume {
        let mut v = DirtVolume::around_box(
            Vec3::new(-0.12, -0.01, -0.12),
            Vec3::new(0.12, 0.01, 0.12),
            0.0,
            0.0025,
        )
        .unwrap();
        let n = 192;
        let a = (0.24 / n as f64).powi(2);
        let pts: Vec<(Vec3, f64)> = (0..n * n)
            .map(|k| {
                let (i, j) = (k % n, k / n);
                let p = Vec3::new(
                    -0.12 + (i as f32 + 0.5) * 0.24 / n as f32,
                    0.0,
                    -0.12 + (j as f32 + 0.5) * 0.24 / n as f32,
                );
                (p, a)
            })
            .collect();
        v.splat_surface_area(pts.iter().copied());
        let dust = v.ensure_channel("dust");
        for &(p, a) in &pts {
            v.deposit_at(dust, p, 0.05 * a);
        }
        v
    }

    /// A little generator for repeatable scatter (no dependency for a test).
    struct Lcg(u64);
    impl Lcg {
        fn unit(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
    }

    /// `n` particles touching the floor at scattered points, sliding a few mm (every tenth a
    /// long way, too wide for a tile), each carrying 1e-7 kg.
    fn world(n: usize) -> (World, Entity) {
        let mut w = World::new();
        let wall = w.spawn(floor()).id();
        let mut rng = Lcg(7);
        let mut contacts = Vec::new();
        for k in 0..n {
            let mut dirt = CarriedDirt::default();
            dirt.add(DirtKind(0), 1e-7);
            let particle = w.spawn(dirt).id();
            let to = Vec3::new(rng.unit() * 0.22 - 0.11, 0.0, rng.unit() * 0.22 - 0.11);
            let reach = if k % 10 == 0 { 0.06 } else { 0.004 };
            let from = to + Vec3::new(rng.unit() - 0.5, 0.0, rng.unit() - 0.5) * reach;
            contacts.push(Contact {
                particle,
                wall,
                event: ContactEvent::Touching,
                distance_m: 0.004,
                normal: Vec3::Y,
                surface_point: to,
                from_point: from,
                velocity: Vec3::X,
                tangential_speed_m_s: 0.3,
                contact_time_s: 0.1,
                resting_time_s: 0.0,
            });
        }
        w.insert_resource(DirtContacts {
            contacts,
            dt_s: 1e-3,
            time_s: 0.5,
            footprint_width_m: 0.01,
        });
        w.insert_resource(ContactFootprints::default());
        w.insert_resource(ContactTiles::default());
        w.run_system_once(resolve_contact_footprints).unwrap();
        w.run_system_once(group_contact_tiles).unwrap();
        (w, wall)
    }

    /// A model that takes a tenth of the density's worth and deposits half of what it carries.
    fn exchange_system(mut exchange: DirtExchange) {
        let kind = DirtKind(0);
        exchange.run(kind, "dust", |_, cells, dirt| {
            let want = 1e-5 * cells.density_kg_m2();
            let got = cells.take(want);
            let give = dirt.take(kind, 0.5 * dirt.get(kind));
            dirt.add(kind, got);
            give - cells.deposit(give)
        });
    }

    fn state(w: &mut World, wall: Entity) -> (Vec<f64>, Vec<f64>) {
        let v = w.get::<DirtVolume>(wall).unwrap();
        let dust = v.channel_index("dust").unwrap();
        let store = v.channels()[dust].stored_kg().to_vec();
        let mut q = w.query::<&CarriedDirt>();
        let carried = q.iter(w).map(|c| c.get(DirtKind(0))).collect();
        (store, carried)
    }

    #[test]
    fn tiles_of_one_colour_never_share_a_voxel() {
        let (w, _) = world(600);
        let tiles = w.resource::<ContactTiles>();
        let fps = &w.resource::<ContactFootprints>().footprints;
        assert!(tiles.tiled_contacts() > 500 && tiles.tile_count() > 20);
        for wt in &tiles.walls {
            for (a, (ca, ra)) in wt.tiles.iter().enumerate() {
                for (cb, rb) in &wt.tiles[a + 1..] {
                    if ca != cb || *ca == SERIAL {
                        continue;
                    }
                    let slots = |r: &Range<usize>| {
                        let mut s: Vec<usize> = wt.order[r.clone()]
                            .iter()
                            .flat_map(|&i| fps[i as usize].voxels.iter().map(|v| v.0))
                            .collect();
                        s.sort_unstable();
                        s
                    };
                    let (sa, sb) = (slots(ra), slots(rb));
                    assert!(sa.iter().all(|s| sb.binary_search(s).is_err()));
                }
            }
        }
    }

    #[test]
    fn the_tiled_exchange_conserves_and_does_not_depend_on_the_threads() {
        let run = |threads: usize, tiled: bool| {
            let (mut w, wall) = world(600);
            if !tiled {
                w.remove_resource::<ContactTiles>();
            }
            let before = {
                let (store, carried) = state(&mut w, wall);
                store.iter().sum::<f64>() + carried.iter().sum::<f64>()
            };
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| w.run_system_once(exchange_system).unwrap());
            let (store, carried) = state(&mut w, wall);
            let after = store.iter().sum::<f64>() + carried.iter().sum::<f64>();
            assert!(
                (after - before).abs() < 1e-12 * before,
                "{before} -> {after}"
            );
            assert!(store.iter().all(|&m| m >= 0.0));
            (store, carried)
        };
        let one = run(1, true);
        assert_eq!(one, run(4, true), "1 thread against 4");
        // Every particle gave half its load and picked some up.
        assert!(one.1.iter().all(|&c| c != 1e-7 && c > 0.0));
        // One by one, the same exchange moves about the same dust: the tiles change only
        // the order in which overlapping footprints of different tiles are exchanged.
        let serial = run(1, false);
        let moved = |s: &(Vec<f64>, Vec<f64>)| s.1.iter().sum::<f64>();
        assert!((moved(&one) - moved(&serial)).abs() < 1e-3 * moved(&serial));
    }

    #[test]
    fn a_footprint_wider_than_a_tile_or_empty_has_no_tile() {
        let v = floor();
        let mut fp = VoxelFootprint::default();
        v.resolve_footprint(&Footprint::at(Vec3::ZERO, Vec3::Y, 0.01), &mut fp);
        assert!(tile_of(&fp).is_some());
        let long = Footprint::swept(Vec3::new(-0.05, 0.0, 0.0), Vec3::ZERO, Vec3::Y, 0.01);
        v.resolve_footprint(&long, &mut fp);
        assert!(!fp.is_empty() && tile_of(&fp).is_none());
        v.resolve_footprint(&Footprint::at(Vec3::splat(5.0), Vec3::Y, 0.01), &mut fp);
        assert!(tile_of(&fp).is_none());
    }
}
