//! Birth concentration and staining on contact.

use bevy_ecs::prelude::*;
use rainstain_dirt::{CarriedDirt, DirtExchange, DirtKinds, DirtLedger, SOLUBLE};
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
/// swept this step ([`ContactFootprints`]), contacts in tiles that run in parallel
/// ([`DirtExchange::run`]). Deposited stain is never taken again by anything here.
pub fn stain_on_contact(
    params: Res<SolubleParams>,
    kinds: Res<DirtKinds>,
    mut exchange: DirtExchange,
) {
    let Some(kind) = kinds.get(SOLUBLE) else {
        return;
    };
    let fraction = 1.0 - (-params.transfer_per_s.max(0.0) * exchange.contacts().dt_s).exp();
    if fraction.is_nan() || fraction <= 0.0 {
        return;
    }
    exchange.run(kind, SOLUBLE, |_, cells, dirt| {
        let give = dirt.take(kind, dirt.get(kind) * fraction);
        // What the footprint cannot hold is deposited after the tiles.
        give - cells.deposit(give)
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy_ecs::system::RunSystemOnce;
    use glam::Vec3;
    use rainstain_dirt::{Contact, ContactEvent, DirtContacts, DirtKind, DirtVolume};

    /// One particle carrying 1 µg of stain touching (or just leaving) a floor y = 0.
    fn world(event: ContactEvent) -> (World, Entity, Entity) {
        let mut w = World::new();
        let mut kinds = DirtKinds::default();
        kinds.register(SOLUBLE);
        w.insert_resource(kinds);
        w.insert_resource(SolubleParams {
            concentration_kg_per_kg: 1e-4,
            transfer_per_s: 2.0,
        });
        let mut v =
            DirtVolume::around_box(Vec3::splat(-0.05), Vec3::splat(0.05), 0.0, 0.0025).unwrap();
        v.ensure_channel(SOLUBLE);
        let wall = w.spawn(v).id();
        let mut dirt = CarriedDirt::default();
        dirt.add(DirtKind(0), 1e-6);
        let particle = w.spawn(dirt).id();
        w.insert_resource(rainstain_dirt::ContactFootprints::default());
        w.insert_resource(DirtContacts {
            contacts: vec![Contact {
                particle,
                wall,
                event,
                distance_m: 0.004,
                normal: Vec3::Y,
                surface_point: Vec3::new(0.01, 0.0, 0.0),
                from_point: Vec3::ZERO,
                velocity: Vec3::X * 10.0,
                tangential_speed_m_s: 10.0,
                contact_time_s: 0.1,
                resting_time_s: 0.0,
            }],
            dt_s: 1e-3,
            time_s: 0.0,
            footprint_width_m: 0.01,
        });
        (w, particle, wall)
    }

    #[test]
    fn touching_water_hands_its_rate_over_the_strip_it_swept() {
        let (mut w, p, wall) = world(ContactEvent::Touching);
        w.run_system_once(stain_on_contact).unwrap();
        let given = 1e-6 * (1.0 - (-2.0f64 * 1e-3).exp());
        let held = w.get::<CarriedDirt>(p).unwrap().get(DirtKind(0));
        assert!((held - (1e-6 - given)).abs() < 1e-20, "{held:e}");
        let v = w.get::<DirtVolume>(wall).unwrap();
        assert!((v.channel_total_kg(SOLUBLE) - given).abs() < 1e-20);
        // Spread along the 1 cm it slid, not dropped in one voxel: stain on both ends.
        let c = v.channel_index(SOLUBLE).unwrap();
        assert!(v.sample(c, Vec3::ZERO) > 0.0 && v.sample(c, Vec3::new(0.01, 0.0, 0.0)) > 0.0);
    }

    #[test]
    fn water_leaving_the_surface_stains_nothing() {
        let (mut w, p, wall) = world(ContactEvent::Left);
        w.run_system_once(stain_on_contact).unwrap();
        assert_eq!(w.get::<CarriedDirt>(p).unwrap().get(DirtKind(0)), 1e-6);
        assert_eq!(
            w.get::<DirtVolume>(wall).unwrap().channel_total_kg(SOLUBLE),
            0.0
        );
    }
}
