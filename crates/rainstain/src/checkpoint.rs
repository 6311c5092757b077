//! Checkpoints: the whole state of a run on disk, so that a long run can stop (Ctrl-C, SIGTERM,
//! a crash after the last checkpoint) and `rainstain run --resume OUT` continue it, ending
//! bit-identical to a run that was never interrupted.
//!
//! On disk, `OUT/checkpoint/`:
//!
//! * `current.ron`: `(format: "rainstain-checkpoint", format_version: 2, folder: "step_0001234")`,
//!   replaced atomically as the last act of every checkpoint, so it always names a complete one;
//! * `step_NNNNNNN/`: one checkpoint (written as `.step_NNNNNNN.tmp/` and renamed when complete;
//!   older ones are removed after `current.ron` moved on):
//!   * `scene.ron`: the scene as run (mesh paths absolute);
//!   * `state.ron`: clock, particle counters, particle ceiling, dirt ledger, wall statistics,
//!     the rain event and the records of those over (`crate::weather::WeatherBook`),
//!     the emitters with their generators and rate accumulators, the walls, run bookkeeping;
//!   * `particles.bin`: every particle, in query iteration order ([`particles`]);
//!   * `wall_<i>.ron` + `.raw`: the dirt volume of wall `i` (the volume format of
//!     `rainstain_output`, raw f64, so it is bit-exact);
//!   * `start_<k>.ron` + `.raw`: the volumes after the first step, for `stats.json`'s
//!     per-object figures;
//!   * `event_start_<k>.ron` + `.raw`: the volumes at the start of the current rain event
//!     (after its dry spell; none in the first event), for its record in `stats.json`.
//!
//! Not saved, because every step rebuilds it before use: the hot arrays, the neighbour grid,
//! wall contacts, dirt contacts, the wall-weight tables, system scratch (`Local`s).

mod capture;
pub mod particles;
mod restore;

use std::path::{Path, PathBuf};

use bevy_app::App;
use bevy_ecs::prelude::*;
use rainstain_dirt::{DirtLedger, DirtVolume};
use rainstain_scene::Scene;
use rainstain_sph::{ParticleCounters, ParticleLimit, SimClock};
use rainstain_wall::WallStats;
use serde::{Deserialize, Serialize};

use crate::registry::Registry;
use crate::scene_build::{BuildError, build_app_with};
use crate::weather::WeatherBook;
use particles::ParticleRecord;

/// The folder under a run's output folder that holds its checkpoint.
pub const CHECKPOINT_DIR: &str = "checkpoint";
/// The manifest naming the current checkpoint.
pub const MANIFEST_FILE: &str = "current.ron";
/// The `format` of the manifest and of `state.ron`.
pub const FORMAT: &str = "rainstain-checkpoint";
/// The format version this build writes and reads.
pub const FORMAT_VERSION: u32 = 2;
const STATE_FILE: &str = "state.ron";
const SCENE_FILE: &str = "scene.ron";
const PARTICLES_FILE: &str = "particles.bin";

/// Why a checkpoint could not be written or read. Every variant names the file or folder.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// Reading, writing or renaming failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// There is no checkpoint where one was expected.
    #[error(
        "{}: no checkpoint found (expected {MANIFEST_FILE}; `rainstain run` writes one with \
         --checkpoint-every SECONDS or when interrupted)",
        path.display()
    )]
    Missing {
        /// The folder searched.
        path: PathBuf,
    },
    /// A file is there but unusable.
    #[error("{}: corrupt checkpoint: {reason}", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// An output writer failed (it names its file).
    #[error(transparent)]
    Output(#[from] rainstain_output::OutputError),
    /// The saved scene does not build any more (a mesh file moved, say).
    #[error("{}: the saved scene does not build: {source}", path.display())]
    Build {
        /// The saved scene.
        path: PathBuf,
        /// Why.
        source: BuildError,
    },
    /// The world holds state a checkpoint cannot save.
    #[error("cannot checkpoint: {0}")]
    Unsupported(String),
}

fn io_at(path: &Path) -> impl Fn(std::io::Error) -> CheckpointError + '_ {
    move |source| CheckpointError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// One wall of the scene, in wall order (the walls sorted by entity: `build_app` spawns them
/// first, so a rebuilt app gives them the same entities).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SavedWall {
    /// The object's name (checked against the rebuilt app).
    pub name: String,
    /// Whether it has a dirt volume (`wall_<i>.ron`).
    pub volume: bool,
    /// Whether its dust was seeded (it must not be seeded again).
    pub insoluble_seeded: bool,
}

/// The components of one registered kind ([`Registry::saved`](crate::Registry::saved)), in
/// query iteration order, each as its RON (the emitters with their generators and rate
/// accumulators).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SavedComponents {
    /// The registered kind's name.
    pub kind: String,
    /// Each entity's component.
    pub components: Vec<String>,
}

/// The run loop's own bookkeeping, so that `stats.json` of a resumed run covers the whole run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunBook {
    /// Wall-clock seconds of simulation before this checkpoint.
    pub wall_s: f64,
    /// Σ particles over the steps so far.
    pub particle_steps: f64,
}

/// `state.ron`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SavedState {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`FORMAT_VERSION`].
    pub format_version: u32,
    /// The clock, with the last step's dt (the emitters' expected dt).
    pub clock: SimClock,
    /// Particles emitted and removed.
    pub counters: ParticleCounters,
    /// The particle ceiling and whether it was reached.
    pub limit: ParticleLimit,
    /// The dirt books.
    pub ledger: DirtLedger,
    /// Collision counts.
    pub wall_stats: WallStats,
    /// The walls, in wall order.
    pub walls: Vec<SavedWall>,
    /// The emitters (every kind the registry saves), in the registry's order.
    pub emitters: Vec<SavedComponents>,
    /// Particles in `particles.bin`.
    pub particles: u64,
    /// Volumes after the first step in `start_<k>.ron` (0 when checkpointed before it).
    pub start_volumes: usize,
    /// The run loop's bookkeeping.
    pub run: RunBook,
    /// The rain events: which one is raining, the records of those over; its
    /// `start_volumes` are in `event_start_<k>.ron` (absent in checkpoints of runs before
    /// events existed: the first event).
    #[serde(default)]
    pub weather: WeatherBook,
    /// Volumes in `event_start_<k>` (the current event's start; 0 in the first event).
    #[serde(default)]
    pub event_start_volumes: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Manifest {
    format: String,
    format_version: u32,
    folder: String,
}

/// A whole checkpoint in memory.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    /// The folder it was read from or last written to.
    pub dir: PathBuf,
    /// The scene as run.
    pub scene: Scene,
    /// Resources, emitters, walls, bookkeeping.
    pub state: SavedState,
    /// Every particle, in query iteration order.
    pub particles: Vec<ParticleRecord>,
    /// Per wall (wall order): its dirt volume.
    pub volumes: Vec<Option<DirtVolume>>,
    /// The volumes after the first step (query order of walls with volumes), for statistics.
    pub start_volumes: Vec<DirtVolume>,
}

impl Checkpoint {
    /// Reads the state of `world` (an app built by `build_app` from `scene`, between steps).
    /// `start_volumes`: the volumes after the first step, if it was taken.
    pub fn capture(
        world: &mut World,
        scene: &Scene,
        run: RunBook,
        start_volumes: &[DirtVolume],
    ) -> Result<Self, CheckpointError> {
        let walls_e = capture::walls_in_order(world);
        let (walls, volumes) = capture::capture_walls(world);
        let particles = capture::capture_particles(world, &walls_e)?;
        let emitters = capture::capture_emitters(world)?;
        let (clock, counters, limit, ledger, wall_stats) = capture::capture_resources(world);
        let weather = world
            .get_resource::<WeatherBook>()
            .cloned()
            .unwrap_or_default();
        Ok(Self {
            dir: PathBuf::new(),
            scene: crate::saved_scene::scene_as_run(scene),
            state: SavedState {
                format: FORMAT.into(),
                format_version: FORMAT_VERSION,
                clock,
                counters,
                limit,
                ledger,
                wall_stats,
                walls,
                emitters,
                particles: particles.len() as u64,
                start_volumes: start_volumes.len(),
                run,
                event_start_volumes: weather.start_volumes.len(),
                weather,
            },
            particles,
            volumes,
            start_volumes: start_volumes.to_vec(),
        })
    }

    /// Writes the checkpoint into `out_dir/checkpoint/` atomically (see the module docs) and
    /// returns the folder of this checkpoint.
    pub fn write(&mut self, out_dir: &Path) -> Result<PathBuf, CheckpointError> {
        let root = out_dir.join(CHECKPOINT_DIR);
        std::fs::create_dir_all(&root).map_err(io_at(&root))?;
        // A fresh name each time, so the folder the manifest names is never touched.
        let mut folder = format!("step_{:07}", self.state.clock.step);
        let mut n = 1;
        while root.join(&folder).exists() {
            folder = format!("step_{:07}-{n}", self.state.clock.step);
            n += 1;
        }
        let tmp = root.join(format!(".{folder}.{}.tmp", std::process::id()));
        if tmp.exists() {
            std::fs::remove_dir_all(&tmp).map_err(io_at(&tmp))?;
        }
        std::fs::create_dir_all(&tmp).map_err(io_at(&tmp))?;
        if let Err(e) = self.write_files(&tmp) {
            let _ = std::fs::remove_dir_all(&tmp);
            return Err(e);
        }
        let dest = root.join(&folder);
        std::fs::rename(&tmp, &dest).map_err(io_at(&dest))?;
        let manifest = Manifest {
            format: FORMAT.into(),
            format_version: FORMAT_VERSION,
            folder: folder.clone(),
        };
        let text = ron::ser::to_string_pretty(&manifest, Default::default())
            .expect("the manifest serialises");
        rainstain_output::write_atomically(
            &root.join(MANIFEST_FILE),
            format!("{text}\n").as_bytes(),
        )?;
        // Older checkpoints and leftovers of crashed writes.
        if let Ok(entries) = std::fs::read_dir(&root) {
            for entry in entries.flatten() {
                let name = entry.file_name().to_string_lossy().into_owned();
                let stale = (name.starts_with("step_") && name != folder)
                    || (name.starts_with(".step_") && name.ends_with(".tmp"));
                if stale && entry.path().is_dir() {
                    let _ = std::fs::remove_dir_all(entry.path());
                }
            }
        }
        self.dir = dest.clone();
        Ok(dest)
    }

    fn write_files(&self, dir: &Path) -> Result<(), CheckpointError> {
        rainstain_output::write_atomically(
            &dir.join(SCENE_FILE),
            self.scene.to_ron_string().as_bytes(),
        )?;
        for (i, v) in self.volumes.iter().enumerate() {
            if let Some(v) = v {
                rainstain_output::write_volume(dir, &format!("wall_{i}"), v)?;
            }
        }
        for (k, v) in self.start_volumes.iter().enumerate() {
            rainstain_output::write_volume(dir, &format!("start_{k}"), v)?;
        }
        for (k, v) in self.state.weather.start_volumes.iter().enumerate() {
            rainstain_output::write_volume(dir, &format!("event_start_{k}"), v)?;
        }
        particles::write(&dir.join(PARTICLES_FILE), &self.particles)?;
        let text = ron::ser::to_string_pretty(&self.state, ron::ser::PrettyConfig::default())
            .map_err(|e| CheckpointError::Unsupported(format!("state does not serialise: {e}")))?;
        // Last: a folder with a state file is complete.
        rainstain_output::write_atomically(&dir.join(STATE_FILE), format!("{text}\n").as_bytes())?;
        Ok(())
    }

    /// Reads the checkpoint of a run of the built-in kinds: `dir` is the run's output folder
    /// (holding `checkpoint/`) or the `checkpoint/` folder itself.
    pub fn read(dir: &Path) -> Result<Self, CheckpointError> {
        Self::read_with(dir, &Registry::standard())
    }

    /// [`read`](Self::read) for a run built with `registry`: its scene names the registry's
    /// kinds.
    pub fn read_with(dir: &Path, registry: &Registry) -> Result<Self, CheckpointError> {
        let root = if dir.join(MANIFEST_FILE).is_file() {
            dir.to_path_buf()
        } else {
            dir.join(CHECKPOINT_DIR)
        };
        let manifest_path = root.join(MANIFEST_FILE);
        if !manifest_path.is_file() {
            return Err(CheckpointError::Missing {
                path: dir.to_path_buf(),
            });
        }
        let manifest: Manifest = read_ron(&manifest_path)?;
        check_format(&manifest_path, &manifest.format, manifest.format_version)?;
        if manifest.folder.is_empty() || manifest.folder.contains(['/', '\\', '.']) {
            return Err(CheckpointError::Corrupt {
                path: manifest_path,
                reason: format!("folder `{}` is not a plain name", manifest.folder),
            });
        }
        let cp_dir = root.join(&manifest.folder);
        let state_path = cp_dir.join(STATE_FILE);
        let mut state: SavedState = read_ron(&state_path)?;
        check_format(&state_path, &state.format, state.format_version)?;
        let scene_path = cp_dir.join(SCENE_FILE);
        let scene_text = std::fs::read_to_string(&scene_path).map_err(io_at(&scene_path))?;
        let scene = registry
            .parse_scene(&scene_text, &scene_path.display().to_string())
            .map_err(|e| CheckpointError::Corrupt {
                path: scene_path.clone(),
                reason: e.to_string(),
            })?;
        let volume = |stem: String| {
            let path = cp_dir.join(format!("{stem}.ron"));
            rainstain_output::read_volume(&path).map_err(|e| CheckpointError::Corrupt {
                path: path.clone(),
                reason: e.to_string(),
            })
        };
        let mut volumes = Vec::new();
        for (i, w) in state.walls.iter().enumerate() {
            volumes.push(if w.volume {
                Some(volume(format!("wall_{i}"))?)
            } else {
                None
            });
        }
        let start_volumes = (0..state.start_volumes)
            .map(|k| volume(format!("start_{k}")))
            .collect::<Result<Vec<_>, _>>()?;
        state.weather.start_volumes = (0..state.event_start_volumes)
            .map(|k| volume(format!("event_start_{k}")))
            .collect::<Result<Vec<_>, _>>()?;
        let particles_path = cp_dir.join(PARTICLES_FILE);
        let bytes = std::fs::read(&particles_path).map_err(io_at(&particles_path))?;
        let particles = particles::decode(&particles_path, &bytes, state.walls.len())?;
        if particles.len() as u64 != state.particles {
            return Err(CheckpointError::Corrupt {
                path: particles_path,
                reason: format!(
                    "{} particles, but {STATE_FILE} says {}",
                    particles.len(),
                    state.particles
                ),
            });
        }
        Ok(Self {
            dir: cp_dir,
            scene,
            state,
            particles,
            volumes,
            start_volumes,
        })
    }

    /// A fresh app built from the saved scene with the saved state put back, ready to step
    /// (the built-in kinds only: see [`restore_with`](Self::restore_with)).
    pub fn restore(&self) -> Result<App, CheckpointError> {
        self.restore_with(&Registry::standard())
    }

    /// [`restore`](Self::restore) with the kinds of `registry` (the one the run was built with).
    pub fn restore_with(&self, registry: &Registry) -> Result<App, CheckpointError> {
        let mut app =
            build_app_with(&self.scene, registry).map_err(|source| CheckpointError::Build {
                path: self.dir.join(SCENE_FILE),
                source,
            })?;
        self.apply(app.world_mut())?;
        Ok(app)
    }

    /// Puts the saved state into `world`, an app just built by `build_app` from
    /// [`scene`](Self::scene) and not stepped.
    pub fn apply(&self, world: &mut World) -> Result<(), CheckpointError> {
        restore::apply(world, self)
    }
}

fn read_ron<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, CheckpointError> {
    let text = std::fs::read_to_string(path).map_err(|source| {
        if source.kind() == std::io::ErrorKind::NotFound {
            CheckpointError::Corrupt {
                path: path.to_path_buf(),
                reason: "the file is missing".into(),
            }
        } else {
            CheckpointError::Io {
                path: path.to_path_buf(),
                source,
            }
        }
    })?;
    ron::from_str(&text).map_err(|e| CheckpointError::Corrupt {
        path: path.to_path_buf(),
        reason: format!(
            "line {}, column {}: {}",
            e.span.start.line, e.span.start.col, e.code
        ),
    })
}

fn check_format(path: &Path, format: &str, version: u32) -> Result<(), CheckpointError> {
    if format != FORMAT {
        return Err(CheckpointError::Corrupt {
            path: path.to_path_buf(),
            reason: format!("format is `{format}`, expected `{FORMAT}`"),
        });
    }
    if version != FORMAT_VERSION {
        return Err(CheckpointError::Corrupt {
            path: path.to_path_buf(),
            reason: format!(
                "format_version {version} is not supported (this build reads {FORMAT_VERSION})"
            ),
        });
    }
    Ok(())
}
