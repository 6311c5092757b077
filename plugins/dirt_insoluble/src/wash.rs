//! Wash, carry, deposit: what touching water does to the dust.

use bevy_ecs::prelude::*;
use rainstain_dirt::{CarriedDirt, ContactEvent, DirtContacts, DirtKinds, DirtVolume, INSOLUBLE};

use crate::params::InsolubleParams;

/// Dirt stage, transfer, in contact (slot) order:
/// * a touching particle faster than `deposit_speed_m_s` picks up the fraction
///   `1 − exp(−wash_per_m · v_t · dt)` of the dust sampled at its surface point (`v_t` its
///   speed along the surface), up to its capacity;
/// * a touching particle slower than that drops `1 − exp(−deposit_rate_per_s · dt)` of its dust;
/// * a particle that left the surface drops all its dust at its last contact point.
///
/// Only the insoluble channel is touched.
pub fn wash_and_deposit(
    params: Res<InsolubleParams>,
    kinds: Res<DirtKinds>,
    contacts: Res<DirtContacts>,
    mut carried: Query<&mut CarriedDirt>,
    mut volumes: Query<&mut DirtVolume>,
) {
    let Some(kind) = kinds.get(INSOLUBLE) else {
        return;
    };
    let dt = contacts.dt_s;
    let drop_fraction = 1.0 - (-params.deposit_rate_per_s.max(0.0) * dt).exp();
    let capacity = params.capacity_kg.max(0.0);
    for c in &contacts.contacts {
        let (Ok(mut dirt), Ok(mut volume)) = (carried.get_mut(c.particle), volumes.get_mut(c.wall))
        else {
            continue;
        };
        let Some(channel) = volume.channel_index(INSOLUBLE) else {
            continue;
        };
        let held = dirt.get(kind);
        let slow = c.velocity.length() < params.deposit_speed_m_s;
        let drop = match c.event {
            ContactEvent::Left => held,
            ContactEvent::Touching if slow => held * drop_fraction,
            ContactEvent::Touching => {
                let room = capacity - held;
                if room > 0.0 {
                    let slid_m = f64::from(c.tangential_speed_m_s) * dt;
                    let fraction = 1.0 - (-params.wash_per_m.max(0.0) * slid_m).exp();
                    let want = (volume.sample(channel, c.surface_point) * fraction).min(room);
                    let got = volume.take_at(channel, c.surface_point, want);
                    dirt.add(kind, got);
                }
                0.0
            }
        };
        if drop > 0.0 {
            let out = dirt.take(kind, drop);
            volume.deposit_at(channel, c.surface_point, out);
        }
    }
}
