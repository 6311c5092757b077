//! `emitters`: where water comes from. One SPH particle is one "drop" of
//! `sph.particle_volume_m3()` (1 cm³ with the defaults).

use serde::{Deserialize, Serialize};

use crate::schema::EmitterSection;
use crate::serde_util::{vec2, vec3};

impl EmitterSection {
    /// When the emitter starts, seconds of simulated time (0 for a kind that says nothing of
    /// its times).
    pub fn start_s(&self) -> f32 {
        self.rules().start_s()
    }

    /// When the emitter stops, seconds; `None` = at the end of the run (a block emits once).
    pub fn stop_s(&self) -> Option<f32> {
        self.rules().stop_s()
    }
}

/// `Rain(area_min: [x, z], area_max: [x, z], height_m: .., intensity: MmPerHour(50), ...)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RainSection {
    /// Corner of the rain rectangle, `[x, z]` metres. Default `[-0.5, -0.5]`.
    #[serde(with = "vec2")]
    pub area_min: [f32; 2],
    /// Opposite corner, `[x, z]` metres (> `area_min`). Default `[0.5, 0.5]`.
    #[serde(with = "vec2")]
    pub area_max: [f32; 2],
    /// Height y of the rectangle, metres (inside the domain). Default `1.5`.
    pub height_m: f32,
    /// How much rain falls. Default `DropsPerSecondPerM2(2000.0)`.
    pub intensity: Intensity,
    /// Initial falling speed, m/s, along -y (then gravity accelerates the drops). >= 0.
    /// Default `4.0`.
    pub drop_speed_m_s: f32,
    /// A velocity added to every new drop, m/s (wind-driven rain); zero = vertical rain.
    /// Default `[0.0, 0.0, 0.0]`.
    #[serde(with = "vec3")]
    pub wind_m_s: [f32; 3],
    /// When the rain starts, seconds (>= 0, < `duration_s`). Default `0.0`.
    pub start_s: f32,
    /// When it stops, seconds (> `start_s`); `None` (default) = at the end of the run.
    pub stop_s: Option<f32>,
}

impl Default for RainSection {
    fn default() -> Self {
        Self {
            area_min: [-0.5, -0.5],
            area_max: [0.5, 0.5],
            height_m: 1.5,
            intensity: Intensity::default(),
            drop_speed_m_s: 4.0,
            wind_m_s: [0.0; 3],
            start_s: 0.0,
            stop_s: None,
        }
    }
}

impl RainSection {
    /// The rectangle's area, m² (0 when inverted).
    pub fn area_m2(&self) -> f32 {
        let dx = (self.area_max[0] - self.area_min[0]).max(0.0);
        let dz = (self.area_max[1] - self.area_min[1]).max(0.0);
        dx * dz
    }
}

/// Rain intensity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Intensity {
    /// Millimetres of water per hour, as weather reports give it (heavy rain: 10–50). With 1 cm
    /// particles, 50 mm/h is only 13.9 drops/s/m²: simulations usually exaggerate it.
    MmPerHour(f32),
    /// SPH particles per second per m² of the rain rectangle.
    DropsPerSecondPerM2(f32),
}

impl Default for Intensity {
    fn default() -> Self {
        Intensity::DropsPerSecondPerM2(2000.0)
    }
}

impl Intensity {
    /// Particles per second per m², for particles of `particle_volume_m3` (m³).
    pub fn drops_per_s_per_m2(&self, particle_volume_m3: f32) -> f32 {
        match *self {
            Intensity::MmPerHour(mm_h) => mm_h * 1e-3 / 3600.0 / particle_volume_m3,
            Intensity::DropsPerSecondPerM2(n) => n,
        }
    }

    /// The number as written, whatever its unit.
    pub fn value(&self) -> f32 {
        match *self {
            Intensity::MmPerHour(v) | Intensity::DropsPerSecondPerM2(v) => v,
        }
    }
}

/// `DripLine(from: [..], to: [..], rate_drops_per_s: .., velocity_m_s: [..])`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DripLineSection {
    /// One end of the segment, metres. Default `[-0.5, 1.0, 0.0]`.
    #[serde(with = "vec3")]
    pub from: [f32; 3],
    /// The other end, metres. Default `[0.5, 1.0, 0.0]`.
    #[serde(with = "vec3")]
    pub to: [f32; 3],
    /// Drops per second along the whole segment, > 0. Default `50.0`.
    pub rate_drops_per_s: f32,
    /// Initial velocity of each drop, m/s. Default `[0.0, -0.5, 0.0]`.
    #[serde(with = "vec3")]
    pub velocity_m_s: [f32; 3],
    /// Start, seconds. Default `0.0`.
    pub start_s: f32,
    /// Stop, seconds; `None` (default) = end of the run.
    pub stop_s: Option<f32>,
}

impl Default for DripLineSection {
    fn default() -> Self {
        Self {
            from: [-0.5, 1.0, 0.0],
            to: [0.5, 1.0, 0.0],
            rate_drops_per_s: 50.0,
            velocity_m_s: [0.0, -0.5, 0.0],
            start_s: 0.0,
            stop_s: None,
        }
    }
}

/// `Point(position: [..], rate_drops_per_s: .., velocity_m_s: [..])`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PointSection {
    /// Where drops appear, metres (inside the domain). Default `[0.0, 1.0, 0.0]`.
    #[serde(with = "vec3")]
    pub position: [f32; 3],
    /// Drops per second, > 0. Default `20.0`.
    pub rate_drops_per_s: f32,
    /// Initial velocity, m/s. Default `[0.0, -1.0, 0.0]`.
    #[serde(with = "vec3")]
    pub velocity_m_s: [f32; 3],
    /// Start, seconds. Default `0.0`.
    pub start_s: f32,
    /// Stop, seconds; `None` (default) = end of the run.
    pub stop_s: Option<f32>,
}

impl Default for PointSection {
    fn default() -> Self {
        Self {
            position: [0.0, 1.0, 0.0],
            rate_drops_per_s: 20.0,
            velocity_m_s: [0.0, -1.0, 0.0],
            start_s: 0.0,
            stop_s: None,
        }
    }
}

/// `Block(min: [..], max: [..])`: fills the box once, at `at_s`, with particles on a cubic
/// lattice of edge `sph.spacing_m`, cell-centred: `floor((max - min) / spacing)` per axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BlockSection {
    /// Lower corner, metres. Default `[0.0, 0.0, 0.0]`.
    #[serde(with = "vec3")]
    pub min: [f32; 3],
    /// Upper corner, metres. Default `[0.2, 0.4, 0.2]`.
    #[serde(with = "vec3")]
    pub max: [f32; 3],
    /// Initial velocity of the block, m/s. Default `[0.0, 0.0, 0.0]`.
    #[serde(with = "vec3")]
    pub velocity_m_s: [f32; 3],
    /// When the block appears, seconds. Default `0.0`.
    pub at_s: f32,
}

impl Default for BlockSection {
    fn default() -> Self {
        Self {
            min: [0.0, 0.0, 0.0],
            max: [0.2, 0.4, 0.2],
            velocity_m_s: [0.0; 3],
            at_s: 0.0,
        }
    }
}

impl BlockSection {
    /// Lattice points per axis for particles of `spacing_m`.
    pub fn lattice_counts(&self, spacing_m: f32) -> [u64; 3] {
        [0, 1, 2].map(|i| {
            let n = ((self.max[i] - self.min[i]) / spacing_m).floor();
            if n.is_finite() && n > 0.0 {
                n as u64
            } else {
                0
            }
        })
    }

    /// How many particles the block emits with particles of `spacing_m`.
    pub fn particle_count(&self, spacing_m: f32) -> u64 {
        self.lattice_counts(spacing_m)
            .iter()
            .fold(1u64, |a, &n| a.saturating_mul(n))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mm_per_hour_to_drops() {
        // 36 mm/h = 1e-5 m/s; with 1 cm³ particles that is 10 drops per second per m².
        let n = Intensity::MmPerHour(36.0).drops_per_s_per_m2(1e-6);
        assert!((n - 10.0).abs() < 1e-3, "{n}");
        assert_eq!(
            Intensity::DropsPerSecondPerM2(7.0).drops_per_s_per_m2(1e-6),
            7.0
        );
    }

    #[test]
    fn block_lattice() {
        let b = BlockSection {
            min: [0.0; 3],
            max: [0.1, 0.205, 0.0099],
            ..Default::default()
        };
        assert_eq!(b.lattice_counts(0.01), [10, 20, 0]);
        assert_eq!(b.particle_count(0.01), 0);
    }
}
