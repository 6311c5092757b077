//! A drip line (a gutter, a leaking ledge): drops released at uniformly random points of a
//! segment.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use glam::Vec3;
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::emitter::{EmitStep, Emitter, add_emitter};
use crate::rate::{EmissionState, EmitWindow, validate_finite, validate_rate, validate_times};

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

impl Emitter for DripLineEmitter {
    type Plan = ();

    fn plan(&mut self, step: &EmitStep) -> Option<(usize, ())> {
        let valid = self.validate();
        if !self.state.check("DripLineEmitter", valid) {
            return None;
        }
        Some((self.advance(step.now_s, step.dt_s).count, ()))
    }

    fn sample(&mut self, _: (), n: usize, _: &EmitStep, out: &mut Vec<(Vec3, Vec3)>) {
        self.sample_drops(n, out);
    }
}

/// Adds the [`DripLineEmitter`] to the emit stage ([`add_emitter`]).
#[derive(Default)]
pub struct DripLineEmitterPlugin;

impl Plugin for DripLineEmitterPlugin {
    fn build(&self, app: &mut App) {
        add_emitter::<DripLineEmitter>(app);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::*;
    #[allow(unused_imports)]
    use rainstain_sph::prelude::*;

    fn gutter(rate: f32) -> DripLineEmitter {
        DripLineEmitter::new(
            Vec3::new(-0.4, 1.0, 0.1),
            Vec3::new(0.4, 1.2, -0.1),
            rate,
            3,
        )
        .with_velocity(Vec3::new(0.0, -0.5, 0.2))
    }

    #[test]
    fn drops_lie_on_the_segment_with_the_velocity() {
        let mut app = app(fixed_params(), DripLineEmitterPlugin);
        let w = app.world_mut();
        let g = gutter(400_000.0);
        let (a, b) = (g.from, g.to);
        w.spawn(g);
        let drops = spawn_once(w, crate::emit::<DripLineEmitter>);
        assert_eq!(drops.len(), 200);
        let d = b - a;
        let mut ts = Vec::new();
        for (p, v) in &drops {
            let t = (*p - a).dot(d) / d.length_squared();
            assert!((-1e-6..=1.0 + 1e-6).contains(&t), "{t}");
            assert!((a + d * t - *p).length() < 1e-5, "{p} is off the segment");
            assert_eq!(*v, Vec3::new(0.0, -0.5, 0.2));
            ts.push(t);
        }
        let mean = ts.iter().sum::<f32>() / ts.len() as f32;
        assert!(
            (mean - 0.5).abs() < 0.1,
            "uniform along the segment: mean {mean}"
        );
    }

    #[test]
    fn rate_over_one_second() {
        let mut app = app(fixed_params(), DripLineEmitterPlugin);
        let w = app.world_mut();
        w.spawn(gutter(250.0));
        run_until(w, 1.0);
        assert_close(emitted(w) as f64, 250.0, 0.02);
    }

    #[test]
    fn starts_and_stops_on_time() {
        let mut app = app(fixed_params(), DripLineEmitterPlugin);
        let w = app.world_mut();
        w.spawn(gutter(1000.0).with_times(0.02, Some(0.07)));
        run_until(w, 0.02 - 2.0 * DT_S as f64);
        assert_eq!(emitted(w), 0);
        run_until(w, 0.2);
        assert!((emitted(w) as i64 - 50).abs() <= 1, "{}", emitted(w));
    }

    #[test]
    fn same_seed_same_drops() {
        let run = |seed| {
            let mut g = gutter(1000.0);
            g.seed = seed;
            let mut out = Vec::new();
            for i in 0..20 {
                let wdw = g.advance(i as f64 * 1e-3, 1e-3);
                g.sample_drops(wdw.count, &mut out);
            }
            out
        };
        assert_eq!(run(1).len(), 20);
        assert_eq!(run(1), run(1));
        assert_ne!(run(1), run(2));
    }

    #[test]
    fn validation_names_the_field() {
        let g = gutter(10.0);
        let cases = [
            (
                DripLineEmitter {
                    to: g.from,
                    ..g.clone()
                },
                "to",
            ),
            (
                DripLineEmitter {
                    from: Vec3::NAN,
                    ..g.clone()
                },
                "from",
            ),
            (gutter(0.0), "rate_drops_per_s"),
            (gutter(f32::NAN), "rate_drops_per_s"),
            (g.clone().with_velocity(Vec3::INFINITY), "velocity_m_s"),
            (g.clone().with_times(2.0, Some(1.0)), "stop_s"),
        ];
        for (e, field) in cases {
            let err = e.validate().unwrap_err();
            assert!(err.contains(&format!("`{field}`")), "{field}: {err}");
        }
        g.validate().unwrap();
    }
}
