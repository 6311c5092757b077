//! `stats.json`: what a run reports, collected from the world at its end.

use std::collections::BTreeMap;
use std::path::Path;

use bevy_ecs::prelude::*;
use rainstain_dirt::DirtLedger;
use rainstain_sph::{
    ParticleCounters, ParticleLimit, SimClock, SimHealth, StageSeconds, StageTimings,
};
use rainstain_wall::{WallStats, particles_inside};
use serde::Serialize;

pub use crate::object_dirt::{
    ObjectDirt, ObjectKindDirt, ObjectVolume, object_dirt, object_volumes,
};

/// Dirt accounting of one kind, kilograms.
#[derive(Clone, Debug, Serialize)]
pub struct KindStats {
    /// At the start (insoluble) or brought in by the rain (soluble).
    pub initial: f64,
    /// In the volumes at the end.
    pub on_surface: f64,
    /// Carried by live particles at the end.
    pub carried: f64,
    /// Carried out of the domain.
    pub left_domain: f64,
    /// |initial − accounted| / initial.
    pub conservation_error: f64,
}

/// The `stats.json` of a run.
#[derive(Clone, Debug, Serialize)]
pub struct RunStats {
    /// The scene's name.
    pub scene: String,
    /// Its seed.
    pub seed: u64,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time, seconds.
    pub sim_time_s: f64,
    /// Wall-clock time of the simulation loop, seconds.
    pub wall_s: f64,
    /// Σ particles over steps / wall_s.
    pub particle_steps_per_s: f64,
    /// Wall-clock seconds spent in the steps and in the outputs written between them (no
    /// scene build, no end outputs); for a resumed run, the part since the resume.
    pub step_wall_s: f64,
    /// Of `step_wall_s`, per stage (emit, grid, density, forces, integrate, dirt, outputs),
    /// seconds; the rest is the clock stage and bookkeeping between stages.
    pub stage_wall_s: StageSeconds,
    /// Particles spawned.
    pub particles_emitted: u64,
    /// Most particles alive at once.
    pub particles_max: u64,
    /// Particles removed (left the domain or evaporated).
    pub particles_removed: u64,
    /// Of which left the domain.
    pub particles_left_domain: u64,
    /// Particles found inside an object after a step's motion and put back.
    pub penetrations_corrected: u64,
    /// Particles inside any object at the end (should be 0).
    pub particles_inside_at_end: usize,
    /// Particles whose step went through a wall, caught and put back (should be 0).
    pub particles_through_walls: u64,
    /// A NaN, infinity or blow-up stopped the run.
    pub nan_detected: bool,
    /// The run was interrupted before the scene's duration.
    pub interrupted: bool,
    /// The particle ceiling (`sph.max_particles`) was reached and limited emission.
    pub particle_ceiling_reached: bool,
    /// The step the run was resumed from (`--resume`), if it was.
    pub resumed_from_step: Option<u64>,
    /// The last checkpoint written, relative to the output folder (`None`: none written).
    pub checkpoint: Option<String>,
    /// Kind name → accounting.
    pub dirt: BTreeMap<String, KindStats>,
    /// Per object: where dirt moved.
    pub objects: Vec<ObjectDirt>,
    /// Per rain event (`weather.events`), in order, the last one (or the one an interrupt cut)
    /// up to the end of the run: when, how much rain, what was washed, deposited, carried out,
    /// left by the drying water and settled in the dry spell before it.
    pub events: Vec<crate::weather::EventStats>,
    /// Files written.
    pub files: Vec<String>,
}

/// What the loop knows that the world does not: how the run went.
pub struct RunOutcome<'a> {
    /// Wall-clock seconds of simulation, resumed parts included.
    pub wall_s: f64,
    /// Σ particles over the steps.
    pub particle_steps: f64,
    /// Wall-clock seconds in steps and the outputs between them.
    pub step_wall_s: f64,
    /// Stopped by a NaN or blow-up.
    pub sim_failed: bool,
    /// Stopped by an interrupt.
    pub interrupted: bool,
    /// Resumed from this step.
    pub resumed_from_step: Option<u64>,
    /// The last checkpoint, relative to the output folder.
    pub checkpoint: Option<&'a Path>,
    /// The volumes after the first step.
    pub start: &'a [ObjectVolume],
    /// The volumes at the end.
    pub end: &'a [ObjectVolume],
}

/// The statistics of the run in `world` (without the list of files, which the outputs add).
pub fn collect_stats(
    world: &mut World,
    scene: &rainstain_scene::Scene,
    run: &RunOutcome,
) -> RunStats {
    let clock = *world.resource::<SimClock>();
    let counters = *world.resource::<ParticleCounters>();
    let wall_stats = world
        .get_resource::<WallStats>()
        .copied()
        .unwrap_or_default();
    let inside = particles_inside(world);
    RunStats {
        scene: scene.name.clone(),
        seed: scene.seed,
        steps: clock.step,
        sim_time_s: clock.time_s,
        wall_s: run.wall_s,
        particle_steps_per_s: if run.wall_s > 0.0 {
            run.particle_steps / run.wall_s
        } else {
            0.0
        },
        step_wall_s: run.step_wall_s,
        stage_wall_s: world
            .get_resource::<StageTimings>()
            .map(|t| t.seconds)
            .unwrap_or_default(),
        particles_emitted: counters.emitted,
        particles_max: counters.alive_max,
        particles_removed: counters.left_domain + counters.removed_other,
        particles_left_domain: counters.left_domain,
        penetrations_corrected: wall_stats.penetrations_corrected,
        particles_inside_at_end: inside,
        particles_through_walls: wall_stats.particles_through_walls,
        nan_detected: run.sim_failed || world.resource::<SimHealth>().error.is_some(),
        interrupted: run.interrupted,
        particle_ceiling_reached: world.resource::<ParticleLimit>().reached,
        resumed_from_step: run.resumed_from_step,
        checkpoint: run.checkpoint.map(|d| d.display().to_string()),
        dirt: kind_stats(world.resource::<DirtLedger>()),
        objects: object_dirt(run.start, run.end),
        events: crate::weather::events_so_far(world, run.start, run.end),
        files: Vec::new(),
    }
}

fn kind_stats(ledger: &DirtLedger) -> BTreeMap<String, KindStats> {
    ledger
        .kinds
        .iter()
        .map(|k| {
            (
                k.name.clone(),
                KindStats {
                    initial: k.initial_kg,
                    on_surface: k.on_surface_kg,
                    carried: k.carried_kg,
                    left_domain: k.left_domain_kg,
                    conservation_error: k.relative_error(),
                },
            )
        })
        .collect()
}

/// Writes `stats.json` into `dir` atomically.
pub fn write_stats(dir: &Path, stats: &RunStats) -> Result<(), rainstain_output::OutputError> {
    let text = serde_json::to_string_pretty(stats).expect("stats serialise");
    rainstain_output::write_atomically(&dir.join("stats.json"), text.as_bytes())
}
