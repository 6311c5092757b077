//! Running a scene to the end and writing its outputs and `stats.json`.

mod cadence;
mod outputs;
mod stats;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use bevy_ecs::prelude::*;
use rainstain_dirt::DirtVolume;
use rainstain_scene::Scene;
use rainstain_sph::{FluidArrays, SimClock, StageTimings};

pub use cadence::{Cadence, Cadences};
pub use outputs::OutputPlan;
pub use stats::{
    KindStats, ObjectDirt, ObjectKindDirt, ObjectVolume, RunStats, object_dirt, object_volumes,
};

use crate::checkpoint::{Checkpoint, CheckpointError, RunBook};
use crate::registry::Registry;
use crate::scene_build::{BuildError, build_app_with};
use crate::weather;
use stats::{RunOutcome, collect_stats, write_stats};

/// Moved to [`crate::saved_scene`]; kept here for callers of `rainstain::run::scene_as_run`.
pub use crate::saved_scene::scene_as_run;

/// How to run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Where the outputs go (created if missing).
    pub out_dir: PathBuf,
    /// Print nothing but errors.
    pub quiet: bool,
    /// Set from outside (Ctrl-C) to stop early and still write what was simulated so far.
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Called with progress about every half second of wall time (simulated s, particles, wall s).
    pub progress: Option<fn(&Progress)>,
    /// Write a checkpoint every this many simulated seconds; overrides the scene's
    /// `outputs.checkpoint_every_s`. An interrupt always writes one.
    pub checkpoint_every_s: Option<f32>,
}

/// Where a run is.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Simulated time so far, seconds.
    pub sim_time_s: f64,
    /// The scene's duration, seconds.
    pub duration_s: f64,
    /// Live particles.
    pub particles: usize,
    /// Wall-clock seconds so far.
    pub wall_s: f64,
}

/// What went wrong in a run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scene could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The simulation produced NaN, infinity or a blow-up (outputs were not written).
    #[error("{0}")]
    Sim(rainstain_sph::SimError),
    /// An output could not be written.
    #[error("{0}")]
    Output(#[from] rainstain_output::OutputError),
    /// A registered output format's writer failed.
    #[error("{field} (`{kind}`): {message}")]
    Format {
        /// The section, as a `--set` path (`outputs.formats.0`).
        field: String,
        /// The format's kind name.
        kind: String,
        /// What went wrong, as the writer says it.
        message: String,
    },
    /// A checkpoint could not be written or read (it names the file).
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
    /// The output folder could not be made.
    #[error("cannot create the output folder {}: {source}", path.display())]
    OutDir {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// Runs `scene` to its duration (or an interrupt) and writes its outputs into
/// `options.out_dir`. On a NaN or blow-up nothing but `stats.json` is written. An interrupt
/// also writes a checkpoint (`OUT/checkpoint/`), as does every `checkpoint_every_s` of
/// simulated time.
pub fn run_scene(scene: &Scene, options: &RunOptions) -> Result<RunStats, RunError> {
    run_scene_with(scene, options, &Registry::standard())
}

/// [`run_scene`] with the kinds of `registry` (plugin emitters and dirt models).
pub fn run_scene_with(
    scene: &Scene,
    options: &RunOptions,
    registry: &Registry,
) -> Result<RunStats, RunError> {
    // Build first: a scene that cannot be built leaves no output folder behind.
    let app = build_app_with(scene, registry)?;
    make_dir(&options.out_dir)?;
    drive(app, scene, options, Resume::default())
}

/// Continues the run checkpointed in `from` (a run's output folder, or its `checkpoint/`
/// folder) to the end of its scene, writing outputs (and further checkpoints) into
/// `options.out_dir`. The result is bit-identical to a run that was never interrupted.
pub fn resume_run(from: &Path, options: &RunOptions) -> Result<RunStats, RunError> {
    resume_run_with(from, options, &Registry::standard())
}

/// [`resume_run`] with the kinds of `registry` (the ones the run was built with).
pub fn resume_run_with(
    from: &Path,
    options: &RunOptions,
    registry: &Registry,
) -> Result<RunStats, RunError> {
    let checkpoint = Checkpoint::read_with(from, registry)?;
    make_dir(&options.out_dir)?;
    let app = checkpoint.restore_with(registry)?;
    let resume = Resume {
        book: checkpoint.state.run,
        from_step: Some(checkpoint.state.clock.step),
        start_volumes: checkpoint.start_volumes,
        dir: checkpoint.dir,
    };
    drive(app, &checkpoint.scene, options, resume)
}

/// Where a run starts from: nothing, or a checkpoint.
#[derive(Default)]
struct Resume {
    book: RunBook,
    from_step: Option<u64>,
    start_volumes: Vec<DirtVolume>,
    dir: PathBuf,
}

fn make_dir(dir: &Path) -> Result<(), RunError> {
    std::fs::create_dir_all(dir).map_err(|source| RunError::OutDir {
        path: dir.to_path_buf(),
        source,
    })
}

/// The run's own books: wall time, Σ particles over steps, the volumes after the first step.
struct Bookkeeping {
    start: Instant,
    before: RunBook,
    particle_steps: f64,
    /// Wall seconds in steps and the outputs between them (this process's part of the run).
    step_wall_s: f64,
    after_first: Option<Vec<ObjectVolume>>,
}

impl Bookkeeping {
    fn new(world: &mut World, resume: &Resume) -> Result<Self, RunError> {
        Ok(Self {
            start: Instant::now(),
            before: resume.book,
            particle_steps: resume.book.particle_steps,
            step_wall_s: 0.0,
            after_first: saved_start(world, resume)?,
        })
    }

    /// Counts the step just taken.
    fn after_step(&mut self, world: &mut World) {
        self.particle_steps += world.resource::<FluidArrays>().len() as f64;
        if self.after_first.is_none() {
            self.after_first = Some(object_volumes(world));
        }
    }

    /// Books the wall time of a step that started at `step_start` and whose outputs started
    /// at `outputs_start` (the outputs' part goes to the `outputs` stage).
    fn time_step(&mut self, world: &mut World, step_start: Instant, outputs_start: Instant) {
        self.step_wall_s += step_start.elapsed().as_secs_f64();
        if let Some(mut timings) = world.get_resource_mut::<StageTimings>() {
            timings.seconds.outputs += outputs_start.elapsed().as_secs_f64();
        }
    }

    /// Wall-clock seconds of simulation, earlier parts of a resumed run included.
    fn wall_s(&self) -> f64 {
        self.before.wall_s + self.start.elapsed().as_secs_f64()
    }

    fn run_book(&self) -> RunBook {
        RunBook {
            wall_s: self.wall_s(),
            particle_steps: self.particle_steps,
        }
    }

    /// Writes a checkpoint of `world` into the plan's folder and returns its folder.
    fn checkpoint(&self, world: &mut World, plan: &OutputPlan) -> Result<PathBuf, RunError> {
        let start_volumes: Vec<DirtVolume> = self
            .after_first
            .iter()
            .flatten()
            .map(|(_, _, v)| v.clone())
            .collect();
        let mut cp = Checkpoint::capture(world, &plan.scene, self.run_book(), &start_volumes)?;
        Ok(cp.write(&plan.dir)?)
    }
}

/// Why the loop stopped.
enum Stop {
    Done,
    Interrupted,
    Failed(rainstain_sph::SimError),
}

/// Calls `options.progress` about every half second of wall time.
struct ProgressReport<'a> {
    options: &'a RunOptions,
    last: Instant,
}

impl ProgressReport<'_> {
    fn maybe(&mut self, world: &World, duration_s: f64, book: &Bookkeeping) {
        let Some(report) = self.options.progress else {
            return;
        };
        if self.last.elapsed().as_secs_f64() <= 0.5 {
            return;
        }
        self.last = Instant::now();
        report(&Progress {
            sim_time_s: world.resource::<SimClock>().time_s,
            duration_s,
            particles: world.resource::<FluidArrays>().len(),
            wall_s: book.wall_s(),
        });
    }
}

/// The outputs due after a step; returns the checkpoint folder if one was written.
fn write_due(
    world: &mut World,
    plan: &OutputPlan,
    cadences: &mut Cadences,
    book: &Bookkeeping,
    duration_s: f64,
) -> Result<Option<PathBuf>, RunError> {
    let step = world.resource::<SimClock>().step;
    if cadences.particles_due(step) {
        plan.write_particles(world, step)?;
    }
    let now = world.resource::<SimClock>().time_s;
    if cadence::due(&mut cadences.timelapse, now) {
        plan.write_timelapse_frame(world, now)?;
    }
    // No checkpoint at the very end: the run is complete.
    if now < duration_s && cadence::due(&mut cadences.checkpoint, now) {
        return Ok(Some(book.checkpoint(world, plan)?));
    }
    Ok(None)
}

fn drive(
    mut app: bevy_app::App,
    scene: &Scene,
    options: &RunOptions,
    resume: Resume,
) -> Result<RunStats, RunError> {
    let plan = OutputPlan::new(scene, &options.out_dir, options.checkpoint_every_s);
    let world = app.world_mut();
    let mut book = Bookkeeping::new(world, &resume)?;
    let mut cadences = Cadences::new(&plan.scene.outputs, world.resource::<SimClock>().time_s);
    let mut progress = ProgressReport {
        options,
        last: book.start,
    };
    // Every rain event, one after the other (see `crate::weather`).
    let duration = plan.scene.total_duration_s();
    let mut checkpoint_dir = None;
    let stop = loop {
        if world.resource::<SimClock>().time_s >= duration {
            break Stop::Done;
        }
        if options
            .interrupt
            .as_ref()
            .is_some_and(|flag| flag.load(Ordering::Relaxed))
        {
            break Stop::Interrupted;
        }
        if weather::event_over(world, &plan.scene) {
            // The event's last frame, before its water dries.
            if plan.scene.outputs.timelapse_every_s.is_some() {
                let now = world.resource::<SimClock>().time_s;
                plan.write_timelapse_frame(world, now)?;
            }
            let first = book.after_first.as_deref().unwrap_or(&[]);
            weather::advance(world, &plan.scene, first)?;
        }
        let step_start = Instant::now();
        if let Err(e) = rainstain_sph::step(world) {
            break Stop::Failed(e);
        }
        book.after_step(world);
        let outputs_start = Instant::now();
        if let Some(d) = write_due(world, &plan, &mut cadences, &book, duration)? {
            checkpoint_dir = Some(d);
        }
        book.time_step(world, step_start, outputs_start);
        progress.maybe(world, duration, &book);
    };
    if matches!(stop, Stop::Interrupted) {
        checkpoint_dir = Some(book.checkpoint(world, &plan)?);
    }
    finish(world, &plan, book, stop, checkpoint_dir, resume.from_step)
}

/// After the loop: `stats.json` and (unless the simulation failed) the end outputs.
fn finish(
    world: &mut World,
    plan: &OutputPlan,
    mut book: Bookkeeping,
    stop: Stop,
    checkpoint_dir: Option<PathBuf>,
    resumed_from_step: Option<u64>,
) -> Result<RunStats, RunError> {
    let wall_s = book.wall_s();
    let end = object_volumes(world);
    let checkpoint = checkpoint_dir
        .as_deref()
        .map(|d| d.strip_prefix(&plan.dir).unwrap_or(d).to_path_buf());
    let mut stats = collect_stats(
        world,
        &plan.scene,
        &RunOutcome {
            wall_s,
            particle_steps: book.particle_steps,
            step_wall_s: book.step_wall_s,
            sim_failed: matches!(stop, Stop::Failed(_)),
            interrupted: matches!(stop, Stop::Interrupted),
            resumed_from_step,
            checkpoint: checkpoint.as_deref(),
            start: book.after_first.as_deref().unwrap_or(&end),
            end: &end,
        },
    );
    // The start copy of every store has served the stats: free it before the end outputs
    // bake and render (the default scene's stores are 275 MB a copy).
    drop(book.after_first.take());
    let write = plan.scene.outputs.stats;
    if let Stop::Failed(e) = stop {
        if write {
            write_stats(&plan.dir, &stats)?;
        }
        return Err(RunError::Sim(e));
    }
    if plan.scene.outputs.timelapse_every_s.is_some() && !matches!(stop, Stop::Interrupted) {
        // The last event's end: every event ends with a frame.
        let now = world.resource::<SimClock>().time_s;
        plan.write_timelapse_frame(world, now)?;
    }
    stats.files = plan.write_end(world, end)?;
    stats.files.push("stats.json".into());
    if write {
        write_stats(&plan.dir, &stats)?;
    }
    Ok(stats)
}

/// The start volumes of a resumed run, with the names and meshes of the rebuilt app.
fn saved_start(world: &mut World, resume: &Resume) -> Result<Option<Vec<ObjectVolume>>, RunError> {
    if resume.start_volumes.is_empty() {
        return Ok(None);
    }
    let now = object_volumes(world);
    if now.len() != resume.start_volumes.len() {
        return Err(CheckpointError::Corrupt {
            path: resume.dir.clone(),
            reason: format!(
                "{} start volume(s) saved, but the run has {} dirt volume(s)",
                resume.start_volumes.len(),
                now.len()
            ),
        }
        .into());
    }
    Ok(Some(
        now.into_iter()
            .zip(&resume.start_volumes)
            .map(|((name, mesh, _), v)| (name, mesh, v.clone()))
            .collect(),
    ))
}
