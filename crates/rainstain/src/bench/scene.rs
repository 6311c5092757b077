//! `rainstain bench --scene`: any scene's steps, timed per stage.
//!
//! The scene is built as `rainstain run` builds it (walls, contacts, dirt and all), a few
//! untimed warm-up steps run, then the timed steps. No outputs are written, so the `outputs`
//! stage stays 0.

use std::time::Instant;

use rainstain_dirt::{DirtSetSeconds, DirtSetTimings};
use rainstain_scene::Scene;
use rainstain_sph::{FluidArrays, SimClock, SimError, StageSeconds, StageTimings};
use serde::Serialize;

use crate::scene_build::{BuildError, build_app};

/// How long to time.
#[derive(Clone, Copy, Debug)]
pub enum SceneBenchLength {
    /// This many steps.
    Steps(u32),
    /// Steps until this much simulated time is covered, seconds.
    SimTime(f64),
}

/// What to run.
#[derive(Clone, Copy, Debug)]
pub struct SceneBenchConfig {
    /// The timed part.
    pub length: SceneBenchLength,
    /// Untimed steps before timing starts (at least 1, so that a block emitted at t = 0 exists).
    pub warmup_steps: u32,
}

/// One run's figures (printed as one JSON line).
#[derive(Clone, Debug, Serialize)]
pub struct SceneBenchReport {
    /// Always `"scene"`.
    pub bench: &'static str,
    /// The scene's name.
    pub scene: String,
    /// Live particles after the last timed step.
    pub particles: usize,
    /// Mean live particles over the timed steps.
    pub mean_particles: f64,
    /// Timed steps.
    pub steps: u64,
    /// Simulated time covered by the timed steps, seconds.
    pub sim_time_s: f64,
    /// Wall-clock time of the timed steps, seconds.
    pub step_wall_s: f64,
    /// Σ live particles over the timed steps / step_wall_s.
    pub particle_steps_per_s: f64,
    /// Wall-clock seconds per simulated second.
    pub wall_s_per_sim_s: f64,
    /// Of `step_wall_s`, per stage, seconds.
    pub stage_wall_s: StageSeconds,
    /// `stage_wall_s` / `step_wall_s`, per stage.
    pub stage_share: StageSeconds,
    /// Of `stage_wall_s.dirt`, per dirt set, seconds (absent without the dirt plugin).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dirt_set_wall_s: Option<DirtSetSeconds>,
    /// Rayon threads.
    pub threads: usize,
}

/// Why a scene benchmark stopped.
#[derive(Debug, thiserror::Error)]
pub enum SceneBenchError {
    /// The scene could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The simulation failed (NaN, infinity, blow-up).
    #[error("{0}")]
    Sim(#[from] SimError),
}

/// Builds `scene` and times its steps once on the current rayon pool.
pub fn run_scene_bench(
    scene: &Scene,
    config: &SceneBenchConfig,
) -> Result<SceneBenchReport, SceneBenchError> {
    let mut app = build_app(scene)?;
    let world = app.world_mut();
    for _ in 0..config.warmup_steps.max(1) {
        rainstain_sph::step(world)?;
    }
    let t0 = world.resource::<SimClock>().time_s;
    let before = world.resource::<StageTimings>().seconds;
    let dirt_before = world.get_resource::<DirtSetTimings>().map(|t| t.seconds);
    let (mut steps, mut particle_steps, mut step_wall_s) = (0u64, 0.0f64, 0.0f64);
    while !done(
        config.length,
        steps,
        world.resource::<SimClock>().time_s - t0,
    ) {
        let start = Instant::now();
        rainstain_sph::step(world)?;
        step_wall_s += start.elapsed().as_secs_f64();
        particle_steps += world.resource::<FluidArrays>().len() as f64;
        steps += 1;
    }
    let stage_wall_s = world.resource::<StageTimings>().seconds.since(&before);
    let dirt_set_wall_s = world
        .get_resource::<DirtSetTimings>()
        .zip(dirt_before)
        .map(|(t, b)| t.seconds.since(&b));
    let sim_time_s = world.resource::<SimClock>().time_s - t0;
    let per = |x: f64, by: f64| if by > 0.0 { x / by } else { 0.0 };
    Ok(SceneBenchReport {
        bench: "scene",
        scene: scene.name.clone(),
        particles: world.resource::<FluidArrays>().len(),
        mean_particles: per(particle_steps, steps as f64),
        steps,
        sim_time_s,
        step_wall_s,
        particle_steps_per_s: per(particle_steps, step_wall_s),
        wall_s_per_sim_s: per(step_wall_s, sim_time_s),
        stage_share: stage_wall_s.scaled(per(1.0, step_wall_s)),
        stage_wall_s,
        dirt_set_wall_s,
        threads: rayon::current_num_threads(),
    })
}

fn done(length: SceneBenchLength, steps: u64, sim_s: f64) -> bool {
    match length {
        SceneBenchLength::Steps(n) => steps >= u64::from(n.max(1)),
        SceneBenchLength::SimTime(s) => steps > 0 && sim_s >= s,
    }
}
