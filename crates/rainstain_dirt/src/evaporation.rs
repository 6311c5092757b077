//! Evaporation: water resting on a surface dries up and leaves its dirt there.

use bevy_ecs::prelude::*;
use rainstain_sph::PendingRemovals;
use serde::{Deserialize, Serialize};

use crate::carried::CarriedDirt;
use crate::contact::{ContactEvent, DirtContacts};
use crate::kinds::DirtKinds;
use crate::ledger::DirtLedger;
use crate::volume::DirtVolume;

/// When resting water evaporates. A particle resting on a dirty wall (slower than
/// [`ContactParams::resting_speed_m_s`](crate::ContactParams)) for `lifetime_s` without a break
/// deposits everything it carries at its surface point and is removed (counted in
/// `ParticleCounters::removed_other`).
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
        for (kind, name) in kinds.iter() {
            let kg = dirt.take_all(kind);
            if kg == 0.0 {
                continue;
            }
            let channel = volume.ensure_channel(name);
            let put = volume.deposit_at(channel, c.surface_point, kg);
            ledger.entry(kind).evaporated_deposit_kg += put;
            // A deposit can only fail for a non-finite amount: keep the books honest.
            if put != kg {
                dirt.add(kind, kg - put);
            }
        }
        pending.other.push(c.particle);
    }
}
