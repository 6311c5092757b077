//! A custom emitter: a spiral lawn sprinkler.
//!
//! The emitter is an ordinary component ([`SpiralSprinkler`]) that implements
//! [`Emitter`]: it says how many drops are due in a step and where they start. Its plugin
//! ([`SprinklerPlugin`]) adds the generic emit system for it, which spawns the drops through
//! `ParticleSpawner` and so keeps the shared particle ceiling and the [`ParticleCounters`] right
//! for every emitter. [`SprinklerSection`] is its scene section: registered in a
//! `rainstain::Registry` (`crate::registry`), a scene names it as
//! `Sprinkler(...)` and checkpoints save it. Nothing in it is random: the nozzle turns at a
//! fixed angular speed and each arm throws drops at a fixed elevation, so a run is reproducible
//! without a seed.
//!
//! [`run_sprinkler`] is the whole example: the `custom_emitter` example prints what it returns
//! and `tests/sprinkler.rs` checks it.

use std::f32::consts::TAU;

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain::registry::EmitterContext;
use rainstain_emit::{EmitStep, Emitter, add_emitter};
use rainstain_scene::{Checker, EmitterRules, Scene};
use rainstain_sph::prelude::*;
use serde::{Deserialize, Serialize};

/// A rotating sprinkler with `arms` nozzles, spraying drops in a spiral.
///
/// Drop `i` leaves the nozzle at time `t_i` (the drops of a step are spread evenly over the
/// step) in the horizontal direction `phase + spin · t_i + 2π · arm / arms`, tilted up by
/// `elevation_rad`, at `speed_m_s`.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpiralSprinkler {
    /// Where the drops leave the nozzle, metres.
    pub position: Vec3,
    /// Number of nozzles, evenly spaced around the axis (≥ 1).
    pub arms: u32,
    /// Angular speed of the nozzle, radians per second.
    pub spin_rad_per_s: f32,
    /// Drops per second, all arms together.
    pub rate_drops_per_s: f64,
    /// Speed of a new drop, m/s.
    pub speed_m_s: f32,
    /// Angle of the spray above the horizontal, radians.
    pub elevation_rad: f32,
    /// Fraction of a drop carried over to the next step (the rate accumulator).
    pub carry: f64,
    /// Drops spawned so far by this sprinkler.
    pub emitted: u64,
}

impl SpiralSprinkler {
    /// A two-arm sprinkler at `position` spraying `rate_drops_per_s` drops at 1.5 m/s, 30° up,
    /// turning once per second.
    pub fn new(position: Vec3, rate_drops_per_s: f64) -> Self {
        Self {
            position,
            arms: 2,
            spin_rad_per_s: TAU,
            rate_drops_per_s,
            speed_m_s: 1.5,
            elevation_rad: 30f32.to_radians(),
            carry: 0.0,
            emitted: 0,
        }
    }

    /// The velocity of a drop of `arm` leaving at time `t_s`, m/s.
    pub fn drop_velocity(&self, arm: u32, t_s: f64) -> Vec3 {
        let arms = self.arms.max(1);
        let turn = (self.spin_rad_per_s as f64 * t_s).rem_euclid(TAU as f64) as f32;
        let a = turn + TAU * (arm % arms) as f32 / arms as f32;
        let (s, c) = self.elevation_rad.sin_cos();
        self.speed_m_s * Vec3::new(c * a.cos(), s, c * a.sin())
    }

    /// The drops due in the step `[now_s, now_s + dt_s)`: `(position, velocity)` pairs. Advances
    /// the accumulator; `emitted` is advanced by the caller with what was actually spawned.
    pub fn drops_for_step(&mut self, now_s: f64, dt_s: f64) -> Vec<(Vec3, Vec3)> {
        if !(self.rate_drops_per_s.is_finite() && self.rate_drops_per_s > 0.0 && dt_s > 0.0) {
            return Vec::new();
        }
        self.carry += self.rate_drops_per_s * dt_s;
        let n = self.carry.floor() as usize;
        self.carry -= n as f64;
        let arms = self.arms.max(1);
        (0..n)
            .map(|i| {
                let k = self.emitted + i as u64;
                let lead = dt_s * (i as f64 + 0.5) / n as f64;
                let v = self.drop_velocity((k % arms as u64) as u32, now_s + lead);
                // A drop that left earlier in the step has already travelled a little.
                let p = self.position + v * (dt_s - lead) as f32;
                (p, v)
            })
            .collect()
    }
}

/// The drops of a step are computed whole (the accumulator decides how many), so the plan is
/// the drops themselves; the ceiling may cut them.
impl Emitter for SpiralSprinkler {
    type Plan = Vec<(Vec3, Vec3)>;

    fn plan(&mut self, step: &EmitStep) -> Option<(usize, Self::Plan)> {
        let drops = self.drops_for_step(step.now_s, step.dt_s);
        (!drops.is_empty()).then_some((drops.len(), drops))
    }

    fn sample(&mut self, drops: Self::Plan, n: usize, _: &EmitStep, out: &mut Vec<(Vec3, Vec3)>) {
        out.extend(drops.into_iter().take(n));
    }

    fn spawned(&mut self, n: usize) {
        self.emitted += n as u64;
    }
}

/// Adds the generic emit system for [`SpiralSprinkler`]. Needs `SphPlugin`.
#[derive(Default)]
pub struct SprinklerPlugin;

impl Plugin for SprinklerPlugin {
    fn build(&self, app: &mut App) {
        add_emitter::<SpiralSprinkler>(app);
    }
}

/// The sprinkler's scene section, `Sprinkler(...)`; every field has
/// the default of [`SpiralSprinkler::new`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SprinklerSection {
    /// Where the drops leave the nozzle, `[x, y, z]` metres. Default `[0.0, 0.5, 0.0]`.
    #[serde(with = "rainstain_scene::fields::vec3")]
    pub position: [f32; 3],
    /// Nozzles, >= 1. Default `2`.
    pub arms: u32,
    /// Turns of the nozzle per second. Default `1.0`.
    pub turns_per_s: f32,
    /// Drops per second, all arms together, > 0. Default `400.0`.
    pub rate_drops_per_s: f64,
    /// Speed of a new drop, m/s, >= 0. Default `1.5`.
    pub speed_m_s: f32,
    /// Angle of the spray above the horizontal, degrees. Default `30.0`.
    pub elevation_deg: f32,
}

impl Default for SprinklerSection {
    fn default() -> Self {
        Self {
            position: [0.0, 0.5, 0.0],
            arms: 2,
            turns_per_s: 1.0,
            rate_drops_per_s: 400.0,
            speed_m_s: 1.5,
            elevation_deg: 30.0,
        }
    }
}

/// The checks `Scene::validate` runs on the section, each naming its field.
impl EmitterRules for SprinklerSection {
    fn check(&self, scene: &Scene, at: &str, c: &mut Checker) {
        if self.arms == 0 {
            c.fail(
                format!("{at}.arms"),
                "must be >= 1 (a nozzle at least), got 0",
            );
        }
        c.positive(
            &format!("{at}.rate_drops_per_s"),
            self.rate_drops_per_s as f32,
        );
        c.non_negative(&format!("{at}.speed_m_s"), self.speed_m_s);
        if self.position.iter().all(|v| v.is_finite()) && !scene.domain.contains(self.position) {
            c.fail(
                format!("{at}.position"),
                format!(
                    "{:?} is outside the domain: the sprinkler sprays nothing",
                    self.position
                ),
            );
        }
    }
}

impl SprinklerSection {
    /// The sprinkler component (it draws no random numbers, so the seed is unused, and its
    /// times are the run's); the error names the first bad field.
    pub fn build(self, _: &EmitterContext) -> Result<SpiralSprinkler, String> {
        if !self.position.iter().all(|v| v.is_finite()) {
            return Err(format!(
                "`position` = {:?}: expected finite metres",
                self.position
            ));
        }
        if self.arms == 0 {
            return Err("`arms` = 0: expected at least one nozzle".into());
        }
        if !(self.rate_drops_per_s.is_finite() && self.rate_drops_per_s > 0.0) {
            return Err(format!(
                "`rate_drops_per_s` = {}: expected drops per second > 0",
                self.rate_drops_per_s
            ));
        }
        if !(self.speed_m_s.is_finite() && self.speed_m_s >= 0.0) {
            return Err(format!(
                "`speed_m_s` = {}: expected m/s >= 0",
                self.speed_m_s
            ));
        }
        if !(self.turns_per_s.is_finite() && self.elevation_deg.is_finite()) {
            return Err("`turns_per_s` and `elevation_deg` must be finite".into());
        }
        let mut s = SpiralSprinkler::new(Vec3::from(self.position), self.rate_drops_per_s);
        s.arms = self.arms;
        s.spin_rad_per_s = TAU * self.turns_per_s;
        s.speed_m_s = self.speed_m_s;
        s.elevation_rad = self.elevation_deg.to_radians();
        Ok(s)
    }
}

/// What a sprinkler run produced.
#[derive(Clone, Debug, PartialEq)]
pub struct SprinklerSummary {
    /// Steps run.
    pub steps: u64,
    /// Simulated time, seconds.
    pub time_s: f64,
    /// Drops the sprinkler says it spawned.
    pub sprinkler_emitted: u64,
    /// Drops the core counted ([`ParticleCounters::emitted`]).
    pub counted_emitted: u64,
    /// Particles that left the domain.
    pub left_domain: u64,
    /// Live particle positions, sorted, metres.
    pub positions: Vec<Vec3>,
}

/// Runs a sprinkler 0.5 m above the floor of an open 2 m box, with the SPH core alone, for
/// `steps` steps at a fixed 1 ms, with at most `max_particles` particles.
pub fn run_sprinkler(steps: u64, rate_drops_per_s: f64, max_particles: usize) -> SprinklerSummary {
    let mut app = App::new();
    app.insert_resource(SphParams {
        time_step: TimeStepMode::Fixed { dt_s: 1e-3 },
        ..Default::default()
    });
    app.insert_resource(DomainBox::open(
        Vec3::new(-1.0, 0.0, -1.0),
        Vec3::new(1.0, 2.0, 1.0),
    ));
    app.add_plugins((SphPlugin, SprinklerPlugin));
    app.finish();
    app.cleanup();
    let world = app.world_mut();
    world.resource_mut::<ParticleLimit>().max_particles = max_particles;
    world.spawn(SpiralSprinkler::new(
        Vec3::new(0.0, 0.5, 0.0),
        rate_drops_per_s,
    ));
    for _ in 0..steps {
        rainstain_sph::step(world).expect("the sprinkler run stays finite");
    }
    let sprinkler_emitted = world
        .query::<&SpiralSprinkler>()
        .iter(world)
        .map(|s| s.emitted)
        .sum();
    let mut positions: Vec<Vec3> = world
        .query_filtered::<&Position, With<FluidParticle>>()
        .iter(world)
        .map(|p| p.0)
        .collect();
    positions.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
    let clock = *world.resource::<SimClock>();
    let counters = *world.resource::<ParticleCounters>();
    SprinklerSummary {
        steps: clock.step,
        time_s: clock.time_s,
        sprinkler_emitted,
        counted_emitted: counters.emitted,
        left_domain: counters.left_domain,
        positions,
    }
}
