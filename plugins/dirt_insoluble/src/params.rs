//! Parameters of the insoluble (dust) model.

use bevy_ecs::resource::Resource;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// The dust model's parameters (a resource; edit before the first step).
#[derive(Resource, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct InsolubleParams {
    /// Dust on a face looking straight up, kg/m² (on top of `floor_kg_m2`).
    pub base_kg_m2: f64,
    /// Dust on every face, whatever its orientation, kg/m².
    pub floor_kg_m2: f64,
    /// Exponent p of the orientation factor `max(0, n·up)^p`.
    pub exponent: f64,
    /// The direction dust settles from (normalised when used; `+Y` if zero).
    pub up: Vec3,
    /// Pickup coefficient k, 1/m: a touching particle sliding at `v_t` over dust of σ kg/m²
    /// picks up `k · v_t · σ · w²` kg/s (w its contact width, the spacing); each pass takes
    /// about the fraction `k · w` of the dust it slides over.
    pub pickup_per_m: f64,
    /// Most dust one particle carries, kg.
    pub capacity_kg: f64,
    /// Speed along the surface at which the settling rate has halved, m/s.
    pub deposit_speed_m_s: f32,
    /// Settling rate of the carried load on a still surface, 1/s: a touching particle drops
    /// `1 − exp(−r dt / (1 + (v_t/v_d)²))` of its load per step.
    pub deposit_per_s: f64,
}

impl Default for InsolubleParams {
    fn default() -> Self {
        Self {
            // The scene defaults (`rainstain_scene::InsolubleDirt`), so that what ships is
            // what the tests run.
            base_kg_m2: 0.05,
            floor_kg_m2: 0.005,
            exponent: 2.0,
            up: Vec3::Y,
            pickup_per_m: 30.0,
            capacity_kg: 1e-5,
            deposit_speed_m_s: 0.5,
            deposit_per_s: 3.0,
        }
    }
}

impl InsolubleParams {
    /// Dust per area on a face with unit outward normal `n`, kg/m² (0 for bad parameters).
    pub fn density_kg_m2(&self, n: Vec3) -> f64 {
        let up = self.up.try_normalize().unwrap_or(Vec3::Y);
        let c = f64::from(n.dot(up)).max(0.0);
        let p = if self.exponent.is_finite() {
            self.exponent.max(0.0)
        } else {
            1.0
        };
        let v = self.base_kg_m2 * c.powf(p) + self.floor_kg_m2;
        if v.is_finite() { v.max(0.0) } else { 0.0 }
    }
}
