//! The paper's rain: drops at uniformly random points of a horizontal rectangle, falling
//! straight down or slanted by wind.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use glam::{Vec2, Vec3};
use rainstain_sph::prelude::*;
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::rate::{
    EmissionState, EmitWindow, mm_per_hour_to_particles_per_s, validate_finite, validate_times,
};
use crate::spawn::{ParticleSpawner, QueuedThisStep};

/// How much rain falls.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum RainIntensity {
    /// Millimetres of water per hour, as weather reports give it (heavy rain: 10–50 mm/h).
    /// Converted with the particle volume (mass / ρ0): with the default 2 cm spacing a particle
    /// holds about 8 cm³, so 50 mm/h is under 2 drops/s/m² — simulations usually exaggerate it.
    MmPerHour(f32),
    /// SPH particles per second per m² of the rectangle.
    DropsPerSecondPerM2(f32),
}

impl RainIntensity {
    /// The number as given, whatever its unit.
    pub fn value(&self) -> f32 {
        match *self {
            RainIntensity::MmPerHour(v) | RainIntensity::DropsPerSecondPerM2(v) => v,
        }
    }

    /// Particles per second per m², for particles of `particle_volume_m3`.
    pub fn drops_per_s_per_m2(&self, particle_volume_m3: f64) -> f64 {
        match *self {
            RainIntensity::MmPerHour(mm_h) => {
                mm_per_hour_to_particles_per_s(mm_h as f64, 1.0, particle_volume_m3)
            }
            RainIntensity::DropsPerSecondPerM2(n) => n as f64,
        }
    }
}

/// Uniform random rain over a horizontal rectangle (x–z), at height `height_m`.
///
/// Each drop starts at a uniformly random x–z point of the rectangle with velocity
/// `(0, −drop_speed, 0) + wind`. Its height is randomised within one step's fall above the
/// rectangle (`y + u · fall speed · dt`, u uniform in [0, 1)), standing for the moment within
/// the step at which it crosses the rectangle, so that the drops of a step do not fall as a sheet.
///
/// Wind-driven rain: the rectangle stays the one given (drops *start* inside it and then drift
/// with the wind), so for slanted rain to cover an object the rectangle should be placed upwind,
/// shifted by about `wind / fall speed × height above the object`.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RainEmitter {
    /// Corner of the rectangle, `(x, z)` metres.
    pub area_min: Vec2,
    /// Opposite corner, `(x, z)` metres, greater than `area_min` on both axes.
    pub area_max: Vec2,
    /// Height y of the rectangle, metres.
    pub height_m: f32,
    /// How much rain falls.
    pub intensity: RainIntensity,
    /// Initial falling speed of a drop along −y, m/s (≥ 0); gravity then accelerates it.
    pub drop_speed_m_s: f32,
    /// Wind velocity added to every new drop, m/s (zero: vertical rain).
    pub wind_m_s: Vec3,
    /// When the rain starts, seconds of simulated time.
    pub start_s: f64,
    /// When it stops, seconds; `None` = never.
    pub stop_s: Option<f64>,
    /// Seed of this emitter's random numbers.
    pub seed: u64,
    /// Run-time state (accumulator, generator); leave at its default.
    #[serde(default)]
    pub state: EmissionState,
}

impl RainEmitter {
    /// Vertical rain over `[area_min, area_max]` (x–z, metres) at `height_m`, falling at 4 m/s,
    /// from time 0 on.
    pub fn new(
        area_min: Vec2,
        area_max: Vec2,
        height_m: f32,
        intensity: RainIntensity,
        seed: u64,
    ) -> Self {
        Self {
            area_min,
            area_max,
            height_m,
            intensity,
            drop_speed_m_s: 4.0,
            wind_m_s: Vec3::ZERO,
            start_s: 0.0,
            stop_s: None,
            seed,
            state: EmissionState::default(),
        }
    }

    /// With this initial falling speed, m/s.
    pub fn with_drop_speed(mut self, drop_speed_m_s: f32) -> Self {
        self.drop_speed_m_s = drop_speed_m_s;
        self
    }

    /// With this wind velocity, m/s.
    pub fn with_wind(mut self, wind_m_s: Vec3) -> Self {
        self.wind_m_s = wind_m_s;
        self
    }

    /// Slanted rain: a horizontal wind along `direction_xz` (x, z; need not be normalised) such
    /// that new drops fall at `angle_rad` from the vertical: |wind| = drop speed · tan(angle).
    /// A zero direction leaves the rain vertical.
    pub fn with_slant(mut self, direction_xz: Vec2, angle_rad: f32) -> Self {
        let d = direction_xz.normalize_or_zero() * self.drop_speed_m_s * angle_rad.tan();
        self.wind_m_s = Vec3::new(d.x, 0.0, d.y);
        self
    }

    /// Active from `start_s` until `stop_s` (seconds; `None` = never stops).
    pub fn with_times(mut self, start_s: f64, stop_s: Option<f64>) -> Self {
        self.start_s = start_s;
        self.stop_s = stop_s;
        self
    }

    /// The rectangle's area, m² (0 when inverted).
    pub fn area_m2(&self) -> f64 {
        let d = (self.area_max - self.area_min).max(Vec2::ZERO);
        d.x as f64 * d.y as f64
    }

    /// The velocity of a new drop, m/s: the fall plus the wind.
    pub fn drop_velocity(&self) -> Vec3 {
        Vec3::new(0.0, -self.drop_speed_m_s, 0.0) + self.wind_m_s
    }

    /// Particles per second over the whole rectangle, for particles of `particle_volume_m3`.
    pub fn particles_per_s(&self, particle_volume_m3: f64) -> f64 {
        self.intensity.drops_per_s_per_m2(particle_volume_m3) * self.area_m2()
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.area_min.is_finite() && self.area_max.is_finite()) {
            return Err(format!(
                "`area_min` = {}, `area_max` = {}: expected finite corners, metres",
                self.area_min, self.area_max
            ));
        }
        for (axis, lo, hi) in [
            ("x", self.area_min.x, self.area_max.x),
            ("z", self.area_min.y, self.area_max.y),
        ] {
            if hi <= lo {
                return Err(format!(
                    "`area_max.{axis}` = {hi}: expected more than area_min.{axis} = {lo} \
                     (the rectangle has no area)"
                ));
            }
        }
        if !self.height_m.is_finite() {
            return Err(format!(
                "`height_m` = {}: expected a finite height, metres",
                self.height_m
            ));
        }
        let v = self.intensity.value();
        if !(v.is_finite() && v > 0.0) {
            return Err(format!(
                "`intensity` = {:?}: expected a finite number > 0",
                self.intensity
            ));
        }
        if !(self.drop_speed_m_s.is_finite() && self.drop_speed_m_s >= 0.0) {
            return Err(format!(
                "`drop_speed_m_s` = {}: expected a finite speed ≥ 0, m/s (downward)",
                self.drop_speed_m_s
            ));
        }
        validate_finite("wind_m_s", self.wind_m_s)?;
        validate_times(self.start_s, self.stop_s)
    }

    /// Advances the emitter over the step that starts at `now_s` and is expected to last `dt_s`:
    /// how many drops are due.
    pub fn advance(&mut self, now_s: f64, dt_s: f64, particle_volume_m3: f64) -> EmitWindow {
        let rate = self.particles_per_s(particle_volume_m3);
        self.state
            .accumulator
            .advance(rate, self.start_s, self.stop_s, now_s, dt_s)
    }

    /// Draws `n` drops of `window`, appending `(position m, velocity m/s)` to `out`.
    pub fn sample_drops(&mut self, window: &EmitWindow, n: usize, out: &mut Vec<(Vec3, Vec3)>) {
        let v = self.drop_velocity();
        let fall = (-v.y).max(0.0) as f64;
        let (lo, size) = (self.area_min, self.area_max - self.area_min);
        let y = self.height_m as f64;
        let rng = self.state.rng(self.seed);
        out.reserve(n);
        for _ in 0..n {
            let (ux, uz, ut): (f32, f32, f64) = (rng.random(), rng.random(), rng.random());
            let xz = lo + Vec2::new(ux, uz) * size;
            let h = (y + fall * window.lead_s(ut)) as f32;
            out.push((Vec3::new(xz.x, h, xz.y), v));
        }
    }
}

/// Emit stage: spawns the drops due from every valid [`RainEmitter`].
pub fn emit_rain(mut emitters: Query<&mut RainEmitter>, mut spawner: ParticleSpawner) {
    let (now, dt, volume) = (
        spawner.now_s(),
        spawner.expected_dt_s(),
        spawner.particle_volume_m3(),
    );
    for mut rain in &mut emitters {
        let rain = &mut *rain;
        let valid = rain.validate();
        if !rain.state.check("RainEmitter", valid) {
            continue;
        }
        let window = rain.advance(now, dt, volume);
        let n = spawner.allow(window.count);
        if n == 0 {
            continue;
        }
        let mut drops = Vec::with_capacity(n);
        rain.sample_drops(&window, n, &mut drops);
        spawner.spawn(drops);
    }
}

/// Adds [`emit_rain`] to the emit stage.
#[derive(Default)]
pub struct RainEmitterPlugin;

impl Plugin for RainEmitterPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<QueuedThisStep>()
            .add_systems(SimStep, emit_rain.in_set(SimSet::Emit));
    }
}
