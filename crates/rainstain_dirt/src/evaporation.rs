//! Evaporation: water resting on a surface dries up and leaves its dirt there.

use bevy_ecs::prelude::*;
use rainstain_sph::PendingRemovals;
use serde::{Deserialize, Serialize};

use crate::carried::CarriedDirt;
use crate::contact::{ContactEvent, DirtContacts};
use crate::footprint::Footprint;
use crate::kinds::DirtKinds;
use crate::ledger::DirtLedger;
use crate::volume::DirtVolume;

/// Width of what drying water leaves, in contact widths (particle spacings): a particle is
/// the water within about a spacing of it, part of a film or a drop; its load is spread over
/// the kernel's reach, twice the contact strip, so that a film of particles dries into an
/// even layer (at one spacing each particle left a dot, and a drying film a lattice of dots).
pub const DRYING_FOOTPRINT_SPACINGS: f32 = 2.0;

/// When resting water evaporates. A particle resting on a dirty wall (slower than
/// [`ContactParams::resting_speed_m_s`](crate::ContactParams)) for `lifetime_s` without a break
/// deposits everything it carries over its footprint (a patch [`DRYING_FOOTPRINT_SPACINGS`]
/// spacings wide around its surface point) and is removed (counted in `ParticleCounters::removed_other`).
#[derive(Resource, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaporation {
    /// Off: particles never evaporate (they still rest and count resting time).
    pub enabled: bool,
    /// Unbroken resting time after which it evaporates, seconds.
    pub lifetime_s: f64,
}

impl Default for Evaporation {
    fn default() -> Self {
        Self {
            enabled: true,
            lifetime_s: 1.0,
        }
    }
}

/// Dirt stage, evaporate: deposits what the particles that rested long enough carry, in slot
/// order, and queues them on [`PendingRemovals`] (the plugin then books and despawns them the
/// way the core removes particles).
pub fn evaporate_resting(
    params: Res<Evaporation>,
    kinds: Res<DirtKinds>,
    contacts: Res<DirtContacts>,
    mut carried: Query<&mut CarriedDirt>,
    mut volumes: Query<&mut DirtVolume>,
    mut ledger: ResMut<DirtLedger>,
    mut pending: ResMut<PendingRemovals>,
) {
    if !params.enabled || !params.lifetime_s.is_finite() {
        return;
    }
    for c in &contacts.contacts {
        if c.event != ContactEvent::Touching || c.resting_time_s < params.lifetime_s {
            continue;
        }
        let Ok(mut dirt) = carried.get_mut(c.particle) else {
            continue;
        };
        let Ok(mut volume) = volumes.get_mut(c.wall) else {
            continue;
        };
        let footprint = Footprint::at(
            c.surface_point,
            c.normal,
            DRYING_FOOTPRINT_SPACINGS * contacts.footprint_width_m,
        );
        for (kind, name) in kinds.iter() {
            let kg = dirt.take_all(kind);
            if kg == 0.0 {
                continue;
            }
            let channel = volume.ensure_channel(name);
            let put = volume.deposit_over(channel, &footprint, kg);
            ledger.entry(kind).evaporated_deposit_kg += put;
            // A deposit can only fail for a non-finite amount: keep the books honest.
            if put != kg {
                dirt.add(kind, kg - put);
            }
        }
        pending.other.push(c.particle);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Contact;
    use bevy_ecs::system::RunSystemOnce;
    use glam::Vec3;

    #[test]
    fn resting_water_dries_over_its_footprint_and_is_booked() {
        let mut w = World::new();
        let mut kinds = DirtKinds::default();
        let dust = kinds.register(crate::INSOLUBLE).unwrap();
        w.insert_resource(kinds);
        w.insert_resource(Evaporation::default());
        w.insert_resource(DirtLedger::default());
        w.insert_resource(PendingRemovals::default());
        let mut v =
            DirtVolume::around_box(Vec3::splat(-0.05), Vec3::splat(0.05), 0.0, 0.0025).unwrap();
        v.ensure_channel(crate::INSOLUBLE);
        let wall = w.spawn(v).id();
        let mut dirt = CarriedDirt::default();
        dirt.add(dust, 1e-6);
        let particle = w.spawn(dirt).id();
        w.insert_resource(DirtContacts {
            contacts: vec![Contact {
                particle,
                wall,
                event: ContactEvent::Touching,
                distance_m: 0.004,
                normal: Vec3::Y,
                surface_point: Vec3::ZERO,
                from_point: Vec3::ZERO,
                velocity: Vec3::ZERO,
                tangential_speed_m_s: 0.0,
                contact_time_s: 2.0,
                resting_time_s: 2.0,
            }],
            dt_s: 1e-3,
            time_s: 0.0,
            footprint_width_m: 0.01,
        });
        w.run_system_once(evaporate_resting).unwrap();
        assert_eq!(
            w.resource::<PendingRemovals>().other,
            vec![particle],
            "queued for removal"
        );
        assert_eq!(w.get::<CarriedDirt>(particle).unwrap().total_kg(), 0.0);
        let v = w.get::<DirtVolume>(wall).unwrap();
        let c = v.channel_index(crate::INSOLUBLE).unwrap();
        assert!((v.total_kg(c) - 1e-6).abs() < 1e-18);
        assert!((w.resource::<DirtLedger>().kinds[0].evaporated_deposit_kg - 1e-6).abs() < 1e-18);
        // Spread over a patch about one spacing wide, not dumped in one voxel.
        let touched = v.channels()[c]
            .stored_kg()
            .iter()
            .filter(|&&m| m > 0.0)
            .count();
        let biggest = v.channels()[c]
            .stored_kg()
            .iter()
            .copied()
            .fold(0.0, f64::max);
        assert!(
            touched >= 16 && biggest < 0.2e-6,
            "{touched} voxels, largest {biggest:e}"
        );
    }

    /// The relative spread (max − min) / mean of the surface density over the middle of a
    /// 1 cm lattice of equal deposits on the floor y = 0, each `width_m` wide.
    fn lattice_spread(width_m: f32) -> f64 {
        let mut v =
            DirtVolume::around_box(Vec3::splat(-0.05), Vec3::splat(0.05), 0.0, 0.0025).unwrap();
        let c = v.ensure_channel(crate::INSOLUBLE);
        for i in -4..=4 {
            for k in -4..=4 {
                let p = Vec3::new(i as f32 * 0.01, 0.0, k as f32 * 0.01);
                v.deposit_over(c, &Footprint::at(p, Vec3::Y, width_m), 1e-6);
            }
        }
        let face = 0.0025f64 * 0.0025;
        let mut read = Vec::new();
        for a in 0..=8 {
            for b in 0..=8 {
                let p = Vec3::new(-0.01 + a as f32 * 0.0025, 0.0, -0.01 + b as f32 * 0.0025);
                read.push(v.sample(c, p) / face);
            }
        }
        let mean = read.iter().sum::<f64>() / read.len() as f64;
        let (lo, hi) = read
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        (hi - lo) / mean
    }

    #[test]
    fn a_drying_film_leaves_an_even_layer_not_a_lattice_of_dots() {
        let (one, shipped) = (
            lattice_spread(0.01),
            lattice_spread(DRYING_FOOTPRINT_SPACINGS * 0.01),
        );
        println!("spread {shipped:.3} at {DRYING_FOOTPRINT_SPACINGS} spacings, {one:.3} at one");
        assert!(
            shipped < 0.2 && one > 2.0 * shipped,
            "spread {shipped:.3} at {DRYING_FOOTPRINT_SPACINGS} spacings, {one:.3} at one"
        );
    }
}
