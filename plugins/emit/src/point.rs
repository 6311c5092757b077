//! A point source (a tap, a spout): drops from one point, optionally jittered within a ball.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain_sph::prelude::*;
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::rate::{EmissionState, EmitWindow, validate_finite, validate_rate, validate_times};
use crate::spawn::{ParticleSpawner, QueuedThisStep};

/// Drops at `rate_drops_per_s` from `position`, each with velocity `velocity_m_s`.
///
/// A drop starts at `position + jitter − velocity · lead`: the jitter is uniform in a ball of
/// `jitter_radius_m`, and the lead (in [0, dt)) is the moment within the step at which the drop
/// leaves the nozzle, so that several drops of one step form a short stream instead of sitting
/// on top of each other. With zero jitter and zero velocity, drops of one step coincide.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointEmitter {
    /// Where the drops leave the source, metres.
    pub position: Vec3,
    /// Drops per second, > 0.
    pub rate_drops_per_s: f32,
    /// Initial velocity of each drop, m/s.
    pub velocity_m_s: Vec3,
    /// Radius of the ball the start point is jittered in, metres (0: none).
    pub jitter_radius_m: f32,
    /// When the source starts, seconds of simulated time.
    pub start_s: f64,
    /// When it stops, seconds; `None` = never.
    pub stop_s: Option<f64>,
    /// Seed of this emitter's random numbers.
    pub seed: u64,
    /// Run-time state (accumulator, generator); leave at its default.
    #[serde(default)]
    pub state: EmissionState,
}

impl PointEmitter {
    /// A source at `position` (metres) emitting `rate_drops_per_s` drops with `velocity_m_s`
    /// (m/s), without jitter, from time 0.
    pub fn new(position: Vec3, rate_drops_per_s: f32, velocity_m_s: Vec3, seed: u64) -> Self {
        Self {
            position,
            rate_drops_per_s,
            velocity_m_s,
            jitter_radius_m: 0.0,
            start_s: 0.0,
            stop_s: None,
            seed,
            state: EmissionState::default(),
        }
    }

    /// With start points jittered within a ball of `radius_m`, metres.
    pub fn with_jitter(mut self, radius_m: f32) -> Self {
        self.jitter_radius_m = radius_m;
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
        validate_finite("position", self.position)?;
        validate_rate("rate_drops_per_s", self.rate_drops_per_s)?;
        validate_finite("velocity_m_s", self.velocity_m_s)?;
        if !(self.jitter_radius_m.is_finite() && self.jitter_radius_m >= 0.0) {
            return Err(format!(
                "`jitter_radius_m` = {}: expected a finite radius ≥ 0, metres",
                self.jitter_radius_m
            ));
        }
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

    /// Draws `n` drops of `window`, appending `(position m, velocity m/s)` to `out`.
    pub fn sample_drops(&mut self, window: &EmitWindow, n: usize, out: &mut Vec<(Vec3, Vec3)>) {
        let (p, v, r) = (self.position, self.velocity_m_s, self.jitter_radius_m);
        let rng = self.state.rng(self.seed);
        out.reserve(n);
        for _ in 0..n {
            let jitter = if r > 0.0 {
                unit_ball_point(rng) * r
            } else {
                Vec3::ZERO
            };
            let lead = window.lead_s(rng.random()) as f32;
            out.push((p + jitter - v * lead, v));
        }
    }
}

/// A uniform point of the unit ball, by rejection from the cube (≈ 1.9 tries on average; the
/// centre after 64 failures, which does not happen in practice).
fn unit_ball_point(rng: &mut impl Rng) -> Vec3 {
    for _ in 0..64 {
        let q = Vec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if q.length_squared() <= 1.0 {
            return q;
        }
    }
    Vec3::ZERO
}

/// Emit stage: spawns the drops due from every valid [`PointEmitter`].
pub fn emit_points(mut emitters: Query<&mut PointEmitter>, mut spawner: ParticleSpawner) {
    let (now, dt) = (spawner.now_s(), spawner.expected_dt_s());
    for mut source in &mut emitters {
        let source = &mut *source;
        let valid = source.validate();
        if !source.state.check("PointEmitter", valid) {
            continue;
        }
        let window = source.advance(now, dt);
        let n = spawner.allow(window.count);
        if n == 0 {
            continue;
        }
        let mut drops = Vec::with_capacity(n);
        source.sample_drops(&window, n, &mut drops);
        spawner.spawn(drops);
    }
}

/// Adds [`emit_points`] to the emit stage.
#[derive(Default)]
pub struct PointEmitterPlugin;

impl Plugin for PointEmitterPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<QueuedThisStep>()
            .add_systems(SimStep, emit_points.in_set(SimSet::Emit));
    }
}
