//! A drip line (a gutter, a leaking ledge): drops released at uniformly random points of a
//! segment.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain_sph::prelude::*;
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::rate::{EmissionState, EmitWindow, validate_finite, validate_rate, validate_times};
use crate::spawn::{ParticleSpawner, QueuedThisStep};

/// Drops released at `rate_drops_per_s` (along the whole segment) at uniformly random points of
/// the segment `from`–`to`, each with velocity `velocity_m_s`. Drops start exactly on the segment.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DripLineEmitter {
    /// One end of the segment, metres.
    pub from: Vec3,
    /// The other end, metres.
    pub to: Vec3,
    /// Drops per second along the whole segment, > 0.
    pub rate_drops_per_s: f32,
    /// Initial velocity of each drop, m/s.
    pub velocity_m_s: Vec3,
    /// When the line starts dripping, seconds of simulated time.
    pub start_s: f64,
    /// When it stops, seconds; `None` = never.
    pub stop_s: Option<f64>,
    /// Seed of this emitter's random numbers.
    pub seed: u64,
    /// Run-time state (accumulator, generator); leave at its default.
    #[serde(default)]
    pub state: EmissionState,
}

impl DripLineEmitter {
    /// A line from `from` to `to` (metres) dripping `rate_drops_per_s` drops at rest, from time 0.
    pub fn new(from: Vec3, to: Vec3, rate_drops_per_s: f32, seed: u64) -> Self {
        Self {
            from,
            to,
            rate_drops_per_s,
            velocity_m_s: Vec3::ZERO,
            start_s: 0.0,
            stop_s: None,
            seed,
            state: EmissionState::default(),
        }
    }

    /// With this initial velocity, m/s.
    pub fn with_velocity(mut self, velocity_m_s: Vec3) -> Self {
        self.velocity_m_s = velocity_m_s;
        self
    }

    /// Active from `start_s` until `stop_s` (seconds; `None` = never stops).
    pub fn with_times(mut self, start_s: f64, stop_s: Option<f64>) -> Self {
        self.start_s = start_s;
        self.stop_s = stop_s;
        self
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        validate_finite("from", self.from)?;
        validate_finite("to", self.to)?;
        if self.from == self.to {
            return Err(format!(
                "`to` = {}: equals `from` (a segment of zero length; use a PointEmitter)",
                self.to
            ));
        }
        validate_rate("rate_drops_per_s", self.rate_drops_per_s)?;
        validate_finite("velocity_m_s", self.velocity_m_s)?;
        validate_times(self.start_s, self.stop_s)
    }

    /// Advances over the step that starts at `now_s` and is expected to last `dt_s`.
    pub fn advance(&mut self, now_s: f64, dt_s: f64) -> EmitWindow {
        self.state.accumulator.advance(
            self.rate_drops_per_s as f64,
            self.start_s,
            self.stop_s,
            now_s,
            dt_s,
        )
    }

    /// Draws `n` drops, appending `(position m, velocity m/s)` to `out`.
    pub fn sample_drops(&mut self, n: usize, out: &mut Vec<(Vec3, Vec3)>) {
        let (from, to, v) = (self.from, self.to, self.velocity_m_s);
        let rng = self.state.rng(self.seed);
        out.reserve(n);
        for _ in 0..n {
            let u: f32 = rng.random();
            out.push((from.lerp(to, u), v));
        }
    }
}

/// Emit stage: spawns the drops due from every valid [`DripLineEmitter`].
pub fn emit_drip_lines(mut emitters: Query<&mut DripLineEmitter>, mut spawner: ParticleSpawner) {
    let (now, dt) = (spawner.now_s(), spawner.expected_dt_s());
    for mut line in &mut emitters {
        let line = &mut *line;
        let valid = line.validate();
        if !line.state.check("DripLineEmitter", valid) {
            continue;
        }
        let window = line.advance(now, dt);
        let n = spawner.allow(window.count);
        if n == 0 {
            continue;
        }
        let mut drops = Vec::with_capacity(n);
        line.sample_drops(n, &mut drops);
        spawner.spawn(drops);
    }
}

/// Adds [`emit_drip_lines`] to the emit stage.
#[derive(Default)]
pub struct DripLineEmitterPlugin;

impl Plugin for DripLineEmitterPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<QueuedThisStep>()
            .add_systems(SimStep, emit_drip_lines.in_set(SimSet::Emit));
    }
}
