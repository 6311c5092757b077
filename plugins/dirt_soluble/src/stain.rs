//! Birth concentration and staining on contact.

use bevy_ecs::prelude::*;
use rainstain_dirt::{
    CarriedDirt, ContactEvent, DirtContacts, DirtKinds, DirtLedger, DirtVolume, Footprint, SOLUBLE,
};
use rainstain_sph::{FluidParticle, SphParams};

use crate::params::SolubleParams;

/// Dirt stage, prepare: every particle new since the last step gets its dissolved dirt, booked
/// as initial (so the initial soluble amount is everything ever emitted).
pub fn give_newborn_particles(
    params: Res<SolubleParams>,
    sph: Res<SphParams>,
    kinds: Res<DirtKinds>,
    mut newborn: Query<&mut CarriedDirt, Added<FluidParticle>>,
    mut ledger: ResMut<DirtLedger>,
) {
    let Some(kind) = kinds.get(SOLUBLE) else {
        return;
    };
    let each = params.concentration_kg_per_kg * f64::from(sph.particle_mass_kg());
    if !(each.is_finite() && each > 0.0) {
        return;
    }
    let mut total = 0.0;
    for mut dirt in &mut newborn {
        dirt.add(kind, each);
        total += each;
    }
    ledger.add_initial(kind, total);
}

/// Dirt stage, transfer: touching particles hand part of their dissolved dirt to the strip they
/// swept this step ([`Footprint::swept`]), in contact (slot) order. Deposited stain is never
/// taken again by anything here.
pub fn stain_on_contact(
    params: Res<SolubleParams>,
    kinds: Res<DirtKinds>,
    contacts: Res<DirtContacts>,
    mut carried: Query<&mut CarriedDirt>,
    mut volumes: Query<&mut DirtVolume>,
    mut footprint: Local<Footprint>,
) {
    let Some(kind) = kinds.get(SOLUBLE) else {
        return;
    };
    let fraction = 1.0 - (-params.transfer_rate_per_s.max(0.0) * contacts.dt_s).exp();
    if fraction.is_nan() || fraction <= 0.0 {
        return;
    }
    for c in &contacts.contacts {
        if c.event != ContactEvent::Touching {
            continue;
        }
        let (Ok(mut dirt), Ok(mut volume)) = (carried.get_mut(c.particle), volumes.get_mut(c.wall))
        else {
            continue;
        };
        let Some(channel) = volume.channel_index(SOLUBLE) else {
            continue;
        };
        let held = dirt.get(kind);
        let give = dirt.take(kind, held * fraction);
        footprint.fill(
            c.from_point,
            c.surface_point,
            c.normal,
            contacts.footprint_width_m,
            volume.voxel_size_m,
        );
        let put = volume.deposit_over(channel, &footprint, give);
        // A deposit only falls short by rounding: keep the books honest.
        dirt.add(kind, give - put);
    }
}
