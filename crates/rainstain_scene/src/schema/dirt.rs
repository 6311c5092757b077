//! `dirt` and `evaporation`: what the water changes on the surfaces.

use serde::{Deserialize, Serialize};

use crate::serde_util::vec3;

/// `Insoluble(...)`. Initial surface density at a point with unit normal n:
/// `floor_kg_m2 + base_kg_m2 · max(0, n · up)^exponent_p` (more dust on faces looking up).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InsolubleDirt {
    /// Extra dust on a face looking straight `up`, kg/m², >= 0. Default `0.05`.
    pub base_kg_m2: f32,
    /// Exponent p of the orientation term, >= 0 (0 = uniform). Default `2.0`.
    pub exponent_p: f32,
    /// Dust on every face whatever its orientation (downward faces too), kg/m², >= 0.
    /// Default `0.005`.
    pub floor_kg_m2: f32,
    /// The direction dust settles from (normalised when used; non-zero). Default `[0, 1, 0]`.
    #[serde(with = "vec3")]
    pub up: [f32; 3],
    /// Pickup coefficient k, 1/m, >= 0: a particle touching the surface (within one spacing)
    /// and sliding at v_t over dust of σ kg/m² picks up `k · v_t · σ · spacing²` kg/s, so one
    /// pass takes about the fraction `k · spacing` of the dust it slides over (30 % at the
    /// default and 1 cm spacing: a trail needs several passes to wash clean, so the dust the
    /// water leaves on a wall is not scraped off at once by the next drop). Default `30.0`.
    pub pickup_per_m: f32,
    /// Most dust one particle can carry, kg, > 0. Default `1e-5` (1 % of a 1 g particle).
    pub capacity_kg: f32,
    /// Speed along the surface at which the settling rate has halved, m/s, > 0: the carried
    /// load settles at `deposit_per_s / (1 + (v_t / deposit_speed_m_s)²)`. Default `0.5`: water
    /// running down a wall at film speed (about 0.3 m/s) leaves what it carries over some
    /// 15 cm, which draws the streaks below sills.
    pub deposit_speed_m_s: f32,
    /// Settling rate of the carried load where the water is still, 1/s, >= 0. Default `3.0`.
    pub deposit_per_s: f32,
}

impl Default for InsolubleDirt {
    fn default() -> Self {
        Self {
            base_kg_m2: 0.05,
            exponent_p: 2.0,
            floor_kg_m2: 0.005,
            up: [0.0, 1.0, 0.0],
            pickup_per_m: 30.0,
            capacity_kg: 1e-5,
            deposit_speed_m_s: 0.5,
            deposit_per_s: 3.0,
        }
    }
}

/// `Soluble(...)`: every new rain particle carries `concentration_kg_m3 × its volume` kg of
/// stain and transfers part of it to the surface while in contact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolubleDirt {
    /// Stain dissolved in the rain, kg per m³ of water, > 0. Default `0.1` (100 mg/L).
    pub concentration_kg_m3: f32,
    /// Fraction of its stain a particle in contact transfers per second, 1/s, > 0.
    /// Default `1.0`.
    pub transfer_per_s: f32,
}

impl Default for SolubleDirt {
    fn default() -> Self {
        Self {
            concentration_kg_m3: 0.1,
            transfer_per_s: 1.0,
        }
    }
}

/// Removal of water that has landed: what keeps stalled water from piling up for ever. An
/// evaporating particle deposits everything it carries where it is.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub enum Evaporation {
    /// Water never evaporates (it only leaves through the domain boundary).
    #[default]
    Off,
    /// A particle that rests on an object or the ground (touching it, slower than 0.05 m/s)
    /// this many seconds without a break is removed, seconds, > 0. Water that lands on
    /// standing water touches no surface, so a puddle dries from the bottom layer up.
    LifetimeS(f32),
    /// The same with a rest of 1 / this many seconds, 1/s, > 0 (not a random draw: every
    /// particle resting that long evaporates).
    RatePerS(f32),
}
