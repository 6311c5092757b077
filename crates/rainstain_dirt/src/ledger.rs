//! Conservation accounting: where every kilogram of each dirt kind is.

use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

use crate::carried::CarriedDirt;
use crate::kinds::{DirtKind, DirtKinds};
use crate::volume::DirtVolume;

/// The books of one dirt kind, kilograms.
///
/// Balance: `initial = on_surface + carried + left_domain + removed_other`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct KindLedger {
    /// The kind's name.
    pub name: String,
    /// Everything that ever entered the run: seeded on surfaces, given to particles at birth,
    /// grown by a model, kg.
    pub initial_kg: f64,
    /// In the dirt volumes now, kg.
    pub on_surface_kg: f64,
    /// Carried by live particles now, kg.
    pub carried_kg: f64,
    /// Taken out of the domain by particles that left it, kg.
    pub left_domain_kg: f64,
    /// Lost with particles removed for other reasons (user systems, other plugins), kg.
    pub removed_other_kg: f64,
    /// Deposited by evaporating particles so far (already part of `on_surface_kg`), kg.
    pub evaporated_deposit_kg: f64,
    /// `|initial − (on_surface + carried + left_domain + removed_other)| / initial` at the
    /// last update (0 when there is no dirt at all).
    pub conservation_error: f64,
}

impl KindLedger {
    /// The relative imbalance of the books now.
    pub fn relative_error(&self) -> f64 {
        let accounted =
            self.on_surface_kg + self.carried_kg + self.left_domain_kg + self.removed_other_kg;
        let scale = self.initial_kg.abs().max(accounted.abs());
        if scale == 0.0 {
            return 0.0;
        }
        let err = (self.initial_kg - accounted).abs() / scale;
        if err.is_finite() { err } else { f64::INFINITY }
    }
}

/// A kind whose books do not balance.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "dirt `{name}` is not conserved: relative error {error:.3e} > {tolerance:.1e} (initial {initial_kg:.6e} kg, accounted {accounted_kg:.6e} kg)"
)]
pub struct ConservationError {
    /// The kind's name.
    pub name: String,
    /// The relative error.
    pub error: f64,
    /// The tolerance it broke.
    pub tolerance: f64,
    /// What entered, kg.
    pub initial_kg: f64,
    /// What is accounted for, kg.
    pub accounted_kg: f64,
}

/// The books of every dirt kind, updated at the end of every step's dirt stage by
/// [`update_ledger`]. Models add what enters the run with [`DirtLedger::add_initial`].
#[derive(Resource, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DirtLedger {
    /// One entry per registered kind, indexed by [`DirtKind`].
    pub kinds: Vec<KindLedger>,
}

impl DirtLedger {
    /// The entry of `kind`, created (with an empty name) if missing.
    pub fn entry(&mut self, kind: DirtKind) -> &mut KindLedger {
        let i = kind.index();
        if self.kinds.len() <= i {
            self.kinds.resize_with(i + 1, KindLedger::default);
        }
        &mut self.kinds[i]
    }

    /// The entry of `kind`, if any.
    pub fn get(&self, kind: DirtKind) -> Option<&KindLedger> {
        self.kinds.get(kind.index())
    }

    /// The entry of the kind called `name`, if any.
    pub fn by_name(&self, name: &str) -> Option<&KindLedger> {
        self.kinds.iter().find(|k| k.name == name)
    }

    /// Books `kg` of `kind` entering the run (seeded, emitted or grown).
    pub fn add_initial(&mut self, kind: DirtKind, kg: f64) {
        if kg.is_finite() {
            self.entry(kind).initial_kg += kg;
        }
    }

    /// The largest relative error over all kinds at the last update.
    pub fn max_error(&self) -> f64 {
        self.kinds
            .iter()
            .map(|k| k.conservation_error)
            .fold(0.0, f64::max)
    }

    /// `Ok` when every kind balances within `tolerance` (relative), else the worst kind.
    pub fn check(&self, tolerance: f64) -> Result<(), ConservationError> {
        let worst = self
            .kinds
            .iter()
            .max_by(|a, b| a.conservation_error.total_cmp(&b.conservation_error));
        match worst {
            Some(k) if k.conservation_error.is_nan() || k.conservation_error > tolerance => {
                Err(ConservationError {
                    name: k.name.clone(),
                    error: k.conservation_error,
                    tolerance,
                    initial_kg: k.initial_kg,
                    accounted_kg: k.on_surface_kg
                        + k.carried_kg
                        + k.left_domain_kg
                        + k.removed_other_kg,
                })
            }
            _ => Ok(()),
        }
    }
}

/// End of the dirt stage: recounts what is on the surfaces and carried, per kind, and the
/// conservation error.
pub fn update_ledger(
    kinds: Res<DirtKinds>,
    mut volumes: Query<(Entity, &mut DirtVolume)>,
    carried: Query<&CarriedDirt>,
    mut ledger: ResMut<DirtLedger>,
) {
    for (_, mut v) in &mut volumes {
        v.refresh_sums();
    }
    let mut volumes: Vec<(Entity, &DirtVolume)> = volumes.iter().collect();
    volumes.sort_by_key(|(e, _)| *e);
    let mut carried_kg = [0.0f64; crate::kinds::MAX_DIRT_KINDS];
    for c in &carried {
        for (sum, kg) in carried_kg.iter_mut().zip(c.kg.iter()) {
            *sum += kg;
        }
    }
    for (kind, name) in kinds.iter() {
        let on_surface: f64 = volumes.iter().map(|(_, v)| v.channel_total_kg(name)).sum();
        let e = ledger.entry(kind);
        if e.name.is_empty() {
            e.name = name.to_string();
        }
        e.on_surface_kg = on_surface;
        e.carried_kg = carried_kg[kind.index()];
        e.conservation_error = e.relative_error();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy_ecs::system::RunSystemOnce;
    use glam::Vec3;

    /// 1 mg on a surface, 0.2 mg carried by one particle, 1.3 mg booked as initial.
    #[test]
    fn recounts_surface_and_carried_and_finds_what_is_missing() {
        let mut w = World::new();
        let mut kinds = DirtKinds::default();
        let dust = kinds.register(crate::INSOLUBLE).unwrap();
        w.insert_resource(kinds);
        let mut ledger = DirtLedger::default();
        ledger.add_initial(dust, 1.3e-6);
        w.insert_resource(ledger);
        let mut v = DirtVolume::covering(Vec3::ZERO, Vec3::ONE, 0.25);
        let c = v.ensure_channel(crate::INSOLUBLE);
        v.deposit_at(c, Vec3::splat(0.5), 1e-6);
        w.spawn(v);
        let mut carried = CarriedDirt::default();
        carried.add(dust, 2e-7);
        w.spawn(carried);
        w.run_system_once(update_ledger).unwrap();
        let l = w.resource::<DirtLedger>();
        let k = l.get(dust).unwrap();
        assert_eq!(k.name, crate::INSOLUBLE);
        assert!((k.on_surface_kg - 1e-6).abs() < 1e-18);
        assert!((k.carried_kg - 2e-7).abs() < 1e-18);
        // 0.1 mg is nowhere: the check fails and names the kind.
        assert!((k.conservation_error - 1e-7 / 1.3e-6).abs() < 1e-9);
        let err = l.check(1e-6).unwrap_err();
        assert_eq!(err.name, crate::INSOLUBLE);
        // Booked as having left the domain, it balances.
        w.resource_mut::<DirtLedger>().entry(dust).left_domain_kg = 1e-7;
        w.run_system_once(update_ledger).unwrap();
        assert!(w.resource::<DirtLedger>().check(1e-9).is_ok());
    }
}
