//! A point source (a tap, a spout): drops from one point, optionally jittered within a ball.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use glam::Vec3;
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::emitter::{EmitStep, Emitter, add_emitter};
use crate::rate::{EmissionState, EmitWindow, validate_finite, validate_rate, validate_times};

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

impl Emitter for PointEmitter {
    type Plan = EmitWindow;

    fn plan(&mut self, step: &EmitStep) -> Option<(usize, EmitWindow)> {
        let valid = self.validate();
        if !self.state.check("PointEmitter", valid) {
            return None;
        }
        let window = self.advance(step.now_s, step.dt_s);
        Some((window.count, window))
    }

    fn sample(&mut self, window: EmitWindow, n: usize, _: &EmitStep, out: &mut Vec<(Vec3, Vec3)>) {
        self.sample_drops(&window, n, out);
    }
}

/// Adds the [`PointEmitter`] to the emit stage ([`add_emitter`]).
#[derive(Default)]
pub struct PointEmitterPlugin;

impl Plugin for PointEmitterPlugin {
    fn build(&self, app: &mut App) {
        add_emitter::<PointEmitter>(app);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::*;
    #[allow(unused_imports)]
    use rainstain_sph::prelude::*;

    fn tap(rate: f32) -> PointEmitter {
        PointEmitter::new(
            Vec3::new(0.1, 1.0, -0.2),
            rate,
            Vec3::new(0.0, -1.0, 0.0),
            5,
        )
    }

    #[test]
    fn rate_over_one_second() {
        let mut app = app(fixed_params(), PointEmitterPlugin);
        let w = app.world_mut();
        w.spawn(tap(300.0).with_jitter(0.005));
        run_until(w, 1.0);
        assert_close(emitted(w) as f64, 300.0, 0.02);
    }

    #[test]
    fn drops_start_at_the_point_within_jitter_and_one_step_of_travel() {
        let mut app = app(fixed_params(), PointEmitterPlugin);
        let w = app.world_mut();
        let t = tap(400_000.0).with_jitter(0.01);
        let p0 = t.position;
        w.spawn(t);
        let drops = spawn_once(w, crate::emit::<PointEmitter>);
        assert_eq!(drops.len(), 200);
        let reach = 0.01 + 1.0 * DT_S + 1e-6;
        let mut far = 0;
        for (p, v) in &drops {
            assert!((*p - p0).length() <= reach, "{p}");
            assert_eq!(*v, Vec3::new(0.0, -1.0, 0.0));
            far += ((*p - p0).length() > 0.005) as usize;
        }
        assert!(
            far > 100,
            "jitter fills the ball ({far} of 200 beyond half the radius)"
        );
    }

    #[test]
    fn without_jitter_drops_of_one_step_do_not_coincide() {
        let mut t = tap(100_000.0);
        let wdw = t.advance(0.0, 1e-3);
        let mut out = Vec::new();
        t.sample_drops(&wdw, wdw.count, &mut out);
        assert_eq!(out.len(), 100);
        for (p, _) in &out {
            let d = *p - t.position;
            assert!(d.x == 0.0 && d.z == 0.0 && d.y >= 0.0 && d.y <= 1e-3 + 1e-6);
        }
        let mut ys: Vec<f32> = out.iter().map(|(p, _)| p.y).collect();
        ys.sort_by(f32::total_cmp);
        ys.dedup();
        assert!(ys.len() > 90);
    }

    #[test]
    fn same_seed_same_drops() {
        let run = |seed| {
            let mut t = tap(1000.0).with_jitter(0.01);
            t.seed = seed;
            let mut out = Vec::new();
            for i in 0..20 {
                let wdw = t.advance(i as f64 * 1e-3, 1e-3);
                t.sample_drops(&wdw, wdw.count, &mut out);
            }
            out
        };
        assert_eq!(run(1).len(), 20);
        assert_eq!(run(1), run(1));
        assert_ne!(run(1), run(2));
    }

    #[test]
    fn validation_names_the_field() {
        let cases = [
            (tap(-1.0), "rate_drops_per_s"),
            (tap(1.0).with_jitter(-0.1), "jitter_radius_m"),
            (tap(1.0).with_jitter(f32::NAN), "jitter_radius_m"),
            (
                PointEmitter {
                    position: Vec3::new(0.0, f32::NAN, 0.0),
                    ..tap(1.0)
                },
                "position",
            ),
            (
                PointEmitter {
                    velocity_m_s: Vec3::NAN,
                    ..tap(1.0)
                },
                "velocity_m_s",
            ),
            (tap(1.0).with_times(0.0, Some(f64::INFINITY)), "stop_s"),
        ];
        for (e, field) in cases {
            let err = e.validate().unwrap_err();
            assert!(err.contains(&format!("`{field}`")), "{field}: {err}");
        }
        tap(1.0).validate().unwrap();
    }
}
