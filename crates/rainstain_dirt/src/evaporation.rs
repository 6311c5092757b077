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

/// When resting water evaporates. A particle resting on a dirty wall (slower than
/// [`ContactParams::resting_speed_m_s`](crate::ContactParams)) for `lifetime_s` without a break
/// deposits everything it carries over its footprint (a patch one spacing wide around its
/// surface point) and is removed (counted in `ParticleCounters::removed_other`).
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
        let footprint = Footprint::at(c.surface_point, c.normal, contacts.footprint_width_m);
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
}
