//! Wash, carry, deposit: what touching water does to the dust, every step along its path.

use bevy_ecs::prelude::*;
use rainstain_dirt::{DirtExchange, DirtKinds, INSOLUBLE};

use crate::params::InsolubleParams;

/// What one touching particle exchanges with the surface in one step, kg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exchange {
    /// Dust to pick up (before the footprint's content caps it).
    pub pickup_kg: f64,
    /// Dust to deposit.
    pub deposit_kg: f64,
}

impl InsolubleParams {
    /// The exchange of a particle carrying `held_kg`, sliding at `tangential_speed_m_s` for
    /// `dt_s` over a surface with `density_kg_m2` under its contact patch of `width_m`:
    /// * pickup `k · v_t · σ · w² · dt` (k = `pickup_per_m`), at most the room left below
    ///   `capacity_kg`;
    /// * deposit `held · (1 − exp(−r · dt / (1 + (v_t / v_d)²)))` (r = `deposit_per_s`,
    ///   v_d = `deposit_speed_m_s`): the carried load settles, quickly where the water is slow.
    pub fn exchange(
        &self,
        held_kg: f64,
        tangential_speed_m_s: f32,
        density_kg_m2: f64,
        width_m: f32,
        dt_s: f64,
    ) -> Exchange {
        let v = f64::from(tangential_speed_m_s.max(0.0));
        let w = f64::from(width_m.max(0.0));
        let room = (self.capacity_kg.max(0.0) - held_kg).max(0.0);
        let pickup =
            (self.pickup_per_m.max(0.0) * v * density_kg_m2.max(0.0) * w * w * dt_s).min(room);
        let vd = f64::from(self.deposit_speed_m_s).max(1e-9);
        let rate = self.deposit_per_s.max(0.0) / (1.0 + (v / vd).powi(2));
        let deposit = held_kg.max(0.0) * (1.0 - (-rate * dt_s).exp());
        Exchange {
            pickup_kg: if pickup.is_finite() { pickup } else { 0.0 },
            deposit_kg: if deposit.is_finite() { deposit } else { 0.0 },
        }
    }
}

/// Dirt stage, transfer: every touching particle picks up and deposits dust
/// ([`InsolubleParams::exchange`]) over the strip it swept this step ([`ContactFootprints`],
/// one spacing wide), contacts in tiles that run in parallel ([`DirtExchange::run`]). A
/// particle leaving the surface keeps its load: it settles wherever the particle touches next
/// (a lower surface, the ground), dries with it or leaves the domain with it. Only the
/// insoluble channel is touched.
pub fn wash_and_deposit(
    params: Res<InsolubleParams>,
    kinds: Res<DirtKinds>,
    mut exchange: DirtExchange,
) {
    let Some(kind) = kinds.get(INSOLUBLE) else {
        return;
    };
    let (dt, width) = (
        exchange.contacts().dt_s,
        exchange.contacts().footprint_width_m,
    );
    let params = &*params;
    exchange.run(kind, INSOLUBLE, |c, cells, dirt| {
        let density = cells.density_kg_m2();
        let x = params.exchange(dirt.get(kind), c.tangential_speed_m_s, density, width, dt);
        let settling = dirt.take(kind, x.deposit_kg);
        if x.pickup_kg > 0.0 {
            let got = cells.take(x.pickup_kg);
            dirt.add(kind, got);
        }
        // What the footprint cannot hold is deposited after the tiles.
        settling - cells.deposit(settling)
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy_ecs::system::RunSystemOnce;
    use glam::Vec3;
    use rainstain_dirt::{
        AREA_CHANNEL, CarriedDirt, Contact, ContactEvent, DirtContacts, DirtKind, DirtVolume,
    };

    /// A flat floor y = 0 in a volume of 2.5 mm voxels, evenly dusted (0.05 kg/m²), its area
    /// splatted; one particle sliding along it at 0.5 m/s.
    fn world(held_kg: f64, speed: f32, event: ContactEvent) -> (World, Entity, Entity) {
        let mut w = World::new();
        let mut kinds = DirtKinds::default();
        kinds.register(INSOLUBLE);
        w.insert_resource(kinds);
        w.insert_resource(InsolubleParams::default());
        let mut v =
            DirtVolume::around_box(Vec3::splat(-0.05), Vec3::splat(0.05), 0.0, 0.0025).unwrap();
        let ch = v.ensure_channel(INSOLUBLE);
        let mut area = Vec::new();
        for i in 0..80 {
            for k in 0..80 {
                let p = Vec3::new(
                    -0.05 + (i as f32 + 0.5) * 0.00125,
                    0.0,
                    -0.05 + (k as f32 + 0.5) * 0.00125,
                );
                area.push((p, 0.00125f64 * 0.00125));
                v.deposit_at(ch, p, 0.05 * 0.00125 * 0.00125);
            }
        }
        v.splat_surface_area(area);
        assert!(v.channel_index(AREA_CHANNEL).is_some());
        let wall = w.spawn(v).id();
        let mut dirt = CarriedDirt::default();
        dirt.add(DirtKind(0), held_kg);
        let particle = w.spawn(dirt).id();
        let dt = 1e-3;
        let to = Vec3::new(speed * dt as f32, 0.0, 0.0);
        w.insert_resource(rainstain_dirt::ContactFootprints::default());
        w.insert_resource(DirtContacts {
            contacts: vec![Contact {
                particle,
                wall,
                event,
                distance_m: 0.004,
                normal: Vec3::Y,
                surface_point: to,
                from_point: Vec3::ZERO,
                velocity: Vec3::X * speed,
                tangential_speed_m_s: speed,
                contact_time_s: 0.1,
                resting_time_s: 0.0,
            }],
            dt_s: dt,
            time_s: 0.0,
            footprint_width_m: 0.01,
        });
        (w, particle, wall)
    }

    fn totals(w: &World, p: Entity, wall: Entity) -> (f64, f64) {
        let v = w.get::<DirtVolume>(wall).unwrap();
        (
            w.get::<CarriedDirt>(p).unwrap().get(DirtKind(0)),
            v.channel_total_kg(INSOLUBLE),
        )
    }

    #[test]
    fn sliding_water_picks_up_what_the_law_says_and_conserves() {
        let (mut w, p, wall) = world(0.0, 0.5, ContactEvent::Touching);
        let (_, before) = totals(&w, p, wall);
        w.run_system_once(wash_and_deposit).unwrap();
        let (held, after) = totals(&w, p, wall);
        let want = InsolubleParams::default()
            .exchange(0.0, 0.5, 0.05, 0.01, 1e-3)
            .pickup_kg;
        assert!(
            (held - want).abs() < 0.05 * want,
            "picked {held:e}, law {want:e}"
        );
        assert!((before - after - held).abs() < 1e-15);
    }

    #[test]
    fn a_loaded_particle_settles_more_when_slow() {
        let settle = |speed: f32| {
            let (mut w, p, wall) = world(1e-6, speed, ContactEvent::Touching);
            let (_, before) = totals(&w, p, wall);
            // No pickup, so only settling changes the surface.
            w.resource_mut::<InsolubleParams>().pickup_per_m = 0.0;
            w.run_system_once(wash_and_deposit).unwrap();
            let (held, after) = totals(&w, p, wall);
            assert!((after - before - (1e-6 - held)).abs() < 1e-18);
            1e-6 - held
        };
        let (slow, fast) = (settle(0.01), settle(1.0));
        // The law's ratio of the two settling rates (dt r ≪ 1, so amounts go as rates).
        let vd = f64::from(InsolubleParams::default().deposit_speed_m_s);
        let want = (1.0 + (1.0 / vd).powi(2)) / (1.0 + (0.01 / vd).powi(2));
        assert!(
            fast > 0.0 && (slow / fast - want).abs() < 0.02 * want && want > 2.0,
            "slow {slow:e} fast {fast:e}, ratio {} against the law's {want}",
            slow / fast
        );
    }

    #[test]
    fn a_particle_leaving_the_surface_keeps_its_load() {
        let (mut w, p, wall) = world(1e-6, 0.5, ContactEvent::Left);
        let (_, before) = totals(&w, p, wall);
        w.run_system_once(wash_and_deposit).unwrap();
        assert_eq!(totals(&w, p, wall), (1e-6, before));
    }
}
