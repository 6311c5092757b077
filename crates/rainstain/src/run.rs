//! Running a scene to the end and writing its outputs and `stats.json`.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use bevy_ecs::prelude::*;
use rainstain_dirt::{DirtLedger, DirtVolume};
use rainstain_output::DirtPalette;
use rainstain_scene::Scene;
use rainstain_sph::{FluidArrays, ParticleCounters, ParticleLimit, SimClock, SimHealth};
use rainstain_wall::{Wall, WallStats, particles_inside};
use serde::Serialize;

use crate::checkpoint::{Checkpoint, CheckpointError, RunBook};
use crate::export::{
    DirtySurface, dirty_surface, file_stem, palette_for, render_views, write_outputs,
};
use crate::scene_build::{BuildError, build_app};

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

/// Where dirt moved on one object, kilograms (against the state after the first step).
#[derive(Clone, Debug, Serialize)]
pub struct ObjectDirt {
    /// The object.
    pub object: String,
    /// Kind name → amounts.
    pub kinds: std::collections::BTreeMap<String, ObjectKindDirt>,
}

/// One kind on one object.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectKindDirt {
    /// On the surface after the first step (the seeded amount, for insoluble dirt).
    pub start: f64,
    /// On the surface at the end.
    pub end: f64,
    /// Sum over voxels of what was taken away (washed off).
    pub removed: f64,
    /// Sum over voxels of what was added (deposited or stained).
    pub added: f64,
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
    pub dirt: std::collections::BTreeMap<String, KindStats>,
    /// Per object: where dirt moved.
    pub objects: Vec<ObjectDirt>,
    /// Files written.
    pub files: Vec<String>,
}

fn volumes(world: &mut World) -> ObjectVolumes {
    let mut q = world.query::<(&Wall, &DirtVolume)>();
    q.iter(world)
        .map(|(w, v)| (w.name.clone(), w.mesh.clone(), v.clone()))
        .collect()
}

fn object_dirt(
    start: &[(String, Option<Arc<rainstain_mesh::TriMesh>>, DirtVolume)],
    end: &[(String, Option<Arc<rainstain_mesh::TriMesh>>, DirtVolume)],
) -> Vec<ObjectDirt> {
    let mut out = Vec::new();
    for ((name, _, v0), (_, _, v1)) in start.iter().zip(end) {
        let mut kinds = std::collections::BTreeMap::new();
        for c1 in &v1.channels {
            let zero = vec![0.0; c1.amount_kg.len()];
            let a0 = v0
                .channel(&c1.name)
                .map(|c| &c.amount_kg)
                .filter(|a| a.len() == c1.amount_kg.len())
                .unwrap_or(&zero);
            let (mut removed, mut added) = (0.0, 0.0);
            for (x0, x1) in a0.iter().zip(&c1.amount_kg) {
                let d = x1 - x0;
                if d > 0.0 {
                    added += d;
                } else {
                    removed -= d;
                }
            }
            kinds.insert(
                c1.name.clone(),
                ObjectKindDirt {
                    start: a0.iter().sum(),
                    end: c1.amount_kg.iter().sum(),
                    removed,
                    added,
                },
            );
        }
        out.push(ObjectDirt {
            object: name.clone(),
            kinds,
        });
    }
    out
}

/// Runs `scene` to its duration (or an interrupt) and writes its outputs into
/// `options.out_dir`. On a NaN or blow-up nothing but `stats.json` is written. An interrupt
/// also writes a checkpoint (`OUT/checkpoint/`), as does every `checkpoint_every_s` of
/// simulated time.
pub fn run_scene(scene: &Scene, options: &RunOptions) -> Result<RunStats, RunError> {
    // Build first: a scene that cannot be built leaves no output folder behind.
    let app = build_app(scene)?;
    make_dir(&options.out_dir)?;
    drive(app, scene, options, Resume::default())
}

/// Continues the run checkpointed in `from` (a run's output folder, or its `checkpoint/`
/// folder) to the end of its scene, writing outputs (and further checkpoints) into
/// `options.out_dir`. The result is bit-identical to a run that was never interrupted.
pub fn resume_run(from: &Path, options: &RunOptions) -> Result<RunStats, RunError> {
    let checkpoint = Checkpoint::read(from)?;
    make_dir(&options.out_dir)?;
    let app = checkpoint.restore()?;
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

/// The first multiple of `every` after `t`, seconds.
fn next_multiple(t: f64, every: f64) -> f64 {
    ((t / every).floor() + 1.0) * every
}

/// An object's name, mesh and dirt volume.
type ObjectVolume = (String, Option<Arc<rainstain_mesh::TriMesh>>, DirtVolume);
type ObjectVolumes = Vec<ObjectVolume>;

/// The start volumes of a resumed run, with the names and meshes of the rebuilt app.
fn saved_start(world: &mut World, resume: &Resume) -> Result<Option<ObjectVolumes>, RunError> {
    if resume.start_volumes.is_empty() {
        return Ok(None);
    }
    let now = volumes(world);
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

fn drive(
    mut app: bevy_app::App,
    scene: &Scene,
    options: &RunOptions,
    resume: Resume,
) -> Result<RunStats, RunError> {
    let dir = &options.out_dir;
    // The cadence given for this run is part of the scene saved in its checkpoints, so a
    // resumed run keeps it.
    let mut scene = scene.clone();
    if let Some(e) = options.checkpoint_every_s {
        scene.outputs.checkpoint_every_s = Some(e);
    }
    let scene = &scene;
    let world = app.world_mut();
    let start = Instant::now();
    let mut last_report = start;
    let mut particle_steps = resume.book.particle_steps;
    let mut interrupted = false;
    let mut after_first = saved_start(world, &resume)?;
    let duration = scene.duration_s as f64;
    let mut sim_error = None;
    let every = scene.outputs.particles_every_steps.filter(|&n| n > 0);
    let checkpoint_every = scene
        .outputs
        .checkpoint_every_s
        .map(f64::from)
        .filter(|&e| e.is_finite() && e > 0.0);
    let mut next_checkpoint =
        checkpoint_every.map(|e| next_multiple(world.resource::<SimClock>().time_s, e));
    let mut checkpoint_dir: Option<PathBuf> = None;
    let timelapse_every = scene
        .outputs
        .timelapse_every_s
        .map(f64::from)
        .filter(|&e| e.is_finite() && e > 0.0);
    let mut next_frame =
        timelapse_every.map(|e| next_multiple(world.resource::<SimClock>().time_s, e));
    let palette = palette_for(scene);
    let book = |particle_steps: f64| RunBook {
        wall_s: resume.book.wall_s + start.elapsed().as_secs_f64(),
        particle_steps,
    };
    while world.resource::<SimClock>().time_s < duration {
        if let Some(flag) = &options.interrupt
            && flag.load(Ordering::Relaxed)
        {
            interrupted = true;
            break;
        }
        if let Err(e) = rainstain_sph::step(world) {
            sim_error = Some(e);
            break;
        }
        particle_steps += world.resource::<FluidArrays>().len() as f64;
        if after_first.is_none() {
            after_first = Some(volumes(world));
        }
        let step = world.resource::<SimClock>().step;
        if let Some(n) = every
            && step.is_multiple_of(n as u64)
        {
            write_particles(world, dir, step)?;
        }
        let now = world.resource::<SimClock>().time_s;
        if let (Some(e), Some(next)) = (timelapse_every, next_frame)
            && now >= next
        {
            write_timelapse_frame(world, scene, dir, now, &palette)?;
            next_frame = Some(next_multiple(now, e));
        }
        if let (Some(e), Some(next)) = (checkpoint_every, next_checkpoint)
            && now >= next
            && now < duration
        {
            let start_volumes = start_volume_list(after_first.as_deref());
            let mut cp = Checkpoint::capture(world, scene, book(particle_steps), &start_volumes)?;
            checkpoint_dir = Some(cp.write(dir)?);
            next_checkpoint = Some(next_multiple(now, e));
        }
        if let Some(report) = options.progress
            && last_report.elapsed().as_secs_f64() > 0.5
        {
            last_report = Instant::now();
            report(&Progress {
                sim_time_s: world.resource::<SimClock>().time_s,
                duration_s: duration,
                particles: world.resource::<FluidArrays>().len(),
                wall_s: resume.book.wall_s + start.elapsed().as_secs_f64(),
            });
        }
    }
    if interrupted {
        let start_volumes = start_volume_list(after_first.as_deref());
        let mut cp = Checkpoint::capture(world, scene, book(particle_steps), &start_volumes)?;
        checkpoint_dir = Some(cp.write(dir)?);
    }
    let wall_s = resume.book.wall_s + start.elapsed().as_secs_f64();
    let end = volumes(world);
    let clock = *world.resource::<SimClock>();
    let counters = *world.resource::<ParticleCounters>();
    let ceiling_reached = world.resource::<ParticleLimit>().reached;
    let wall_stats = world
        .get_resource::<WallStats>()
        .copied()
        .unwrap_or_default();
    let inside = particles_inside(world);
    let ledger = world.resource::<DirtLedger>().clone();
    let mut dirt = std::collections::BTreeMap::new();
    for k in &ledger.kinds {
        dirt.insert(
            k.name.clone(),
            KindStats {
                initial: k.initial_kg,
                on_surface: k.on_surface_kg,
                carried: k.carried_kg,
                left_domain: k.left_domain_kg,
                conservation_error: k.relative_error(),
            },
        );
    }
    let mut stats = RunStats {
        scene: scene.name.clone(),
        seed: scene.seed,
        steps: clock.step,
        sim_time_s: clock.time_s,
        wall_s,
        particle_steps_per_s: if wall_s > 0.0 {
            particle_steps / wall_s
        } else {
            0.0
        },
        particles_emitted: counters.emitted,
        particles_max: counters.alive_max,
        particles_removed: counters.left_domain + counters.removed_other,
        particles_left_domain: counters.left_domain,
        penetrations_corrected: wall_stats.penetrations_corrected,
        particles_inside_at_end: inside,
        nan_detected: sim_error.is_some() || world.resource::<SimHealth>().error.is_some(),
        interrupted,
        particle_ceiling_reached: ceiling_reached,
        resumed_from_step: resume.from_step,
        checkpoint: checkpoint_dir
            .as_deref()
            .map(|d| d.strip_prefix(dir).unwrap_or(d).display().to_string()),
        dirt,
        objects: object_dirt(after_first.as_deref().unwrap_or(&end), &end),
        files: Vec::new(),
    };
    if let Some(e) = sim_error {
        if scene.outputs.stats {
            write_stats(dir, &stats)?;
        }
        return Err(RunError::Sim(e));
    }
    let surfaces = dirty_surfaces(end, scene.outputs.dense_mesh)?;
    let files = write_outputs(scene, dir, &surfaces, &palette)?;
    // The scene as run, so `rainstain render` can rebuild the meshes.
    let scene_path = dir.join("scene.ron");
    rainstain_output::write_atomically(
        &scene_path,
        scene_as_run(scene).to_ron_string().as_bytes(),
    )?;
    stats.files = files
        .iter()
        .chain(std::iter::once(&scene_path))
        .map(|p| {
            p.file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default()
        })
        .collect();
    stats.files.push("stats.json".into());
    if scene.outputs.stats {
        write_stats(dir, &stats)?;
    }
    Ok(stats)
}

fn start_volume_list(after_first: Option<&[ObjectVolume]>) -> Vec<DirtVolume> {
    after_first
        .map(|v| v.iter().map(|(_, _, v)| v.clone()).collect())
        .unwrap_or_default()
}

/// The scene as it was run, self-contained: no base folder, mesh paths absolute.
pub fn scene_as_run(scene: &Scene) -> Scene {
    let mut saved = scene.clone();
    saved.base_dir = None;
    for object in &mut saved.objects {
        if let rainstain_scene::Shape::Mesh(m) = &mut object.shape {
            let abs = scene.resolve_path(&m.path);
            m.path = std::fs::canonicalize(&abs)
                .unwrap_or(abs)
                .display()
                .to_string();
        }
    }
    saved
}

fn write_stats(dir: &Path, stats: &RunStats) -> Result<(), rainstain_output::OutputError> {
    let text = serde_json::to_string_pretty(stats).expect("stats serialise");
    rainstain_output::write_atomically(&dir.join("stats.json"), text.as_bytes())
}

/// The mesh objects' dirty surfaces, for rendering and export (walls without a mesh have none).
fn dirty_surfaces(volumes: ObjectVolumes, dense: bool) -> Result<Vec<DirtySurface>, RunError> {
    let mut surfaces = Vec::new();
    for (name, mesh, volume) in volumes {
        if let Some(mesh) = mesh {
            let mut m = (*mesh).clone();
            m.name = name;
            surfaces.push(dirty_surface(&m, volume, dense)?);
        }
    }
    Ok(surfaces)
}

/// A time-lapse frame: the first camera's view of the dirt now, as
/// `timelapse/<camera>_<milliseconds>.png`.
fn write_timelapse_frame(
    world: &mut World,
    scene: &Scene,
    dir: &Path,
    time_s: f64,
    palette: &DirtPalette,
) -> Result<(), RunError> {
    let surfaces = dirty_surfaces(volumes(world), false)?;
    if surfaces.is_empty() {
        return Ok(());
    }
    let sub = dir.join("timelapse");
    make_dir(&sub)?;
    if let Some((camera, img)) = render_views(scene, &surfaces, palette)?.into_iter().next() {
        let ms = (time_s * 1000.0).round() as u64;
        let path = sub.join(format!("{}_{ms:07}.png", file_stem(&camera)));
        rainstain_output::write_png(&path, &img)?;
    }
    Ok(())
}

fn write_particles(world: &mut World, dir: &Path, step: u64) -> Result<(), RunError> {
    let a = world.resource::<FluidArrays>();
    let points: Vec<glam::Vec3> = a.position.iter().map(|p| glam::Vec3::from(*p)).collect();
    let sub = dir.join("particles");
    std::fs::create_dir_all(&sub).map_err(|source| RunError::OutDir {
        path: sub.clone(),
        source,
    })?;
    rainstain_output::write_points_ply(&sub.join(format!("step_{step:07}.ply")), &points, None)?;
    Ok(())
}
