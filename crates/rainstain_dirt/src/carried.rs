//! Dirt carried by one fluid particle.

use bevy_ecs::component::Component;
use serde::{Deserialize, Serialize};

use crate::kinds::{DirtKind, MAX_DIRT_KINDS};

/// The dirt a fluid particle carries, kilograms per kind (indexed by [`DirtKind`]).
///
/// [`DirtPlugin`](crate::DirtPlugin) makes it a required component of `FluidParticle`, so every
/// particle has one (starting empty; a model such as the soluble one fills it at birth).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CarriedDirt {
    /// Kilograms of each kind.
    pub kg: [f64; MAX_DIRT_KINDS],
}

impl CarriedDirt {
    /// Kilograms of `kind` (0 for an out-of-range kind).
    pub fn get(&self, kind: DirtKind) -> f64 {
        self.kg.get(kind.index()).copied().unwrap_or(0.0)
    }

    /// Adds `kg` of `kind` (ignored when not finite or out of range).
    pub fn add(&mut self, kind: DirtKind, kg: f64) {
        if let Some(slot) = self.kg.get_mut(kind.index())
            && kg.is_finite()
        {
            *slot += kg;
        }
    }

    /// Removes and returns everything of `kind`.
    pub fn take_all(&mut self, kind: DirtKind) -> f64 {
        self.kg.get_mut(kind.index()).map_or(0.0, std::mem::take)
    }

    /// Removes and returns up to `kg` of `kind` (never more than carried, never negative).
    pub fn take(&mut self, kind: DirtKind, kg: f64) -> f64 {
        let Some(slot) = self.kg.get_mut(kind.index()) else {
            return 0.0;
        };
        if !(kg.is_finite() && kg > 0.0) {
            return 0.0;
        }
        let out = kg.min(*slot).max(0.0);
        *slot -= out;
        out
    }

    /// Total carried over all kinds, kilograms.
    pub fn total_kg(&self) -> f64 {
        self.kg.iter().sum()
    }
}
