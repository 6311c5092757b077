//! Dirt of removed particles: what they carry is booked before the despawn.
//!
//! Particles leave through `PendingRemovals` only: the core despawns them at the end of the
//! integrate stage (`IntegrateSet::Remove`), before the dirt stage runs, so this runs in
//! `IntegrateSet::BookRemovals`; the dirt stage runs it again after evaporation. Reading the
//! lists rather than observing despawns keeps the reason: left the domain, or removed by some
//! other system.

use bevy_ecs::prelude::*;
use rainstain_sph::PendingRemovals;

use crate::carried::CarriedDirt;
use crate::kinds::{DirtKind, MAX_DIRT_KINDS};
use crate::ledger::DirtLedger;

/// Books the dirt of particles about to be removed: `left_domain_kg` for those that left the
/// domain, `removed_other_kg` for the others. Their `CarriedDirt` is emptied.
pub fn book_removed_particles(
    pending: Res<PendingRemovals>,
    mut carried: Query<&mut CarriedDirt>,
    mut ledger: ResMut<DirtLedger>,
) {
    for (list, left) in [(&pending.left_domain, true), (&pending.other, false)] {
        for &e in list {
            let Ok(mut dirt) = carried.get_mut(e) else {
                continue;
            };
            for k in 0..MAX_DIRT_KINDS {
                let kind = DirtKind(k as u8);
                let kg = dirt.take_all(kind);
                if kg != 0.0 {
                    let entry = ledger.entry(kind);
                    if left {
                        entry.left_domain_kg += kg;
                    } else {
                        entry.removed_other_kg += kg;
                    }
                }
            }
        }
    }
}
