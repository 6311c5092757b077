//! The dam-break benchmark: a block of particles released in a tank.
//!
//! The scene matches the salva3d and SPlisHSPlasH peer runs: spacing 0.02 m, h = 0.04 m, a
//! cubic column in the (x, z)-min corner of a tank four columns long and one column deep.
//! [`scene`] times any scene's steps instead, stage by stage.

pub mod scene;

use std::time::Instant;

use bevy_app::App;
use glam::Vec3;
use rainstain_emit::BlockEmitter;
use rainstain_pressure_dfsph::DfsphStats;
use rainstain_sph::prelude::*;
use rainstain_sph::stats::density_error;
use rainstain_sph::{SimError, StageSeconds, StageTimings};
use serde::Serialize;

/// What to run.
#[derive(Clone, Debug)]
pub struct DamBreakConfig {
    /// Particles along each side of the cubic column (40 → 64,000 particles).
    pub side: u32,
    /// Timed steps.
    pub steps: u32,
    /// Untimed steps before timing starts.
    pub warmup_steps: u32,
    /// The fluid parameters (the time step among them).
    pub params: SphParams,
    /// `Some`: the DFSPH pressure solver with these settings instead of the core's WCSPH.
    pub dfsph: Option<rainstain_pressure_dfsph::DfsphParams>,
}

impl Default for DamBreakConfig {
    fn default() -> Self {
        Self {
            side: 40,
            steps: 100,
            warmup_steps: 5,
            params: SphParams {
                spacing_m: 0.02,
                support_radius_m: 0.04,
                stiffness_k: 1000.0,
                viscosity_mu: 0.1,
                time_step: TimeStepMode::Adaptive {
                    cfl: 0.4,
                    max_dt_s: 0.002,
                },
                ..Default::default()
            },
            dfsph: None,
        }
    }
}

/// One benchmark run's figures (printed as one JSON line).
#[derive(Clone, Debug, Serialize)]
pub struct DamBreakReport {
    /// Particles simulated.
    pub particles: usize,
    /// Timed steps.
    pub steps: u32,
    /// Simulated time covered by the timed steps, seconds.
    pub sim_time_s: f64,
    /// Wall-clock time of the timed steps, seconds.
    pub wall_s: f64,
    /// particles × steps / wall_s.
    pub particle_steps_per_s: f64,
    /// Wall-clock seconds per simulated second.
    pub wall_s_per_sim_s: f64,
    /// Mean time step, seconds.
    pub mean_dt_s: f64,
    /// Mean neighbours per particle at the end (itself excluded).
    pub mean_neighbours: f64,
    /// Largest (ρ − ρ0)/ρ0 over all timed steps.
    pub max_density_error: f32,
    /// Mean compression of the compressed particles at the end.
    pub mean_density_error: f32,
    /// Rayon threads.
    pub threads: usize,
    /// Resident memory growth from before the particles existed, divided by particles.
    pub bytes_per_particle: Option<f64>,
    /// Of which the hot arrays (FluidArrays) and the grid with its neighbour lists.
    pub arrays_and_grid_bytes_per_particle: f64,
    /// Of `wall_s`, per stage, seconds (the same breakdown as `bench --scene`).
    pub stage_wall_s: StageSeconds,
    /// With DFSPH: its figures over the timed steps (absent for WCSPH).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dfsph: Option<DfsphFigures>,
}

/// The DFSPH solver's figures over a run's timed steps.
#[derive(Clone, Debug, Serialize)]
pub struct DfsphFigures {
    /// Mean constant-density iterations per step.
    pub mean_density_iterations: f64,
    /// Mean divergence iterations per step.
    pub mean_divergence_iterations: f64,
    /// Steps whose density solve stopped at its iteration limit above a tolerance.
    pub unconverged_steps: u64,
}

/// Builds the dam-break app: the column, the tank (floor and side walls, open top).
///
/// Only the SPH core and the emitters: no object walls and no dirt, so the figures are the
/// fluid's own (the dirt plugins add two components, about 100 bytes, per particle).
pub fn dam_break_app(config: &DamBreakConfig) -> App {
    let s = config.params.spacing_m;
    let side = config.side as f32 * s;
    let mut app = App::new();
    app.insert_resource(config.params.clone());
    app.insert_resource(ParticleLimit {
        max_particles: usize::MAX,
        reached: false,
    });
    app.insert_resource(DomainBox::tank(
        Vec3::ZERO,
        Vec3::new(4.0 * side, 3.0 * side, side),
    ));
    app.add_plugins((rainstain_sph::SphPlugin, rainstain_emit::EmitterPlugins));
    if let Some(d) = &config.dfsph {
        app.insert_resource(d.clone());
        app.add_plugins(rainstain_pressure_dfsph::DfsphPlugin);
    }
    app.finish();
    app.cleanup();
    app.world_mut()
        .spawn(BlockEmitter::new(Vec3::ZERO, Vec3::splat(side)));
    app
}

/// Runs the benchmark once on the current rayon pool.
pub fn run_dam_break(config: &DamBreakConfig) -> Result<DamBreakReport, SimError> {
    let rss_before = crate::memory::resident_bytes();
    let mut app = dam_break_app(config);
    let world = app.world_mut();
    for _ in 0..config.warmup_steps.max(1) {
        rainstain_sph::step(world)?;
    }
    let t0 = world.resource::<SimClock>().time_s;
    let mut max_err = 0.0f32;
    let timings_before = world.resource::<StageTimings>().seconds;
    let dfsph_before = world.get_resource::<DfsphStats>().copied();
    let start = Instant::now();
    for _ in 0..config.steps {
        rainstain_sph::step(world)?;
        // Cheap: one pass over the densities already in memory.
        let e = density_error(world.resource::<FluidArrays>(), &config.params);
        max_err = max_err.max(e.max);
    }
    let wall_s = start.elapsed().as_secs_f64();
    let stage_wall_s = world
        .resource::<StageTimings>()
        .seconds
        .since(&timings_before);
    let dfsph = dfsph_before.map(|before| {
        let after = *world.resource::<DfsphStats>();
        DfsphFigures {
            mean_density_iterations: after.mean_density_iterations_since(&before),
            mean_divergence_iterations: after.mean_divergence_iterations_since(&before),
            unconverged_steps: after.unconverged_steps - before.unconverged_steps,
        }
    });
    let rss_after = crate::memory::resident_bytes();
    let sim_time_s = world.resource::<SimClock>().time_s - t0;
    let particles = world.resource::<FluidArrays>().len();
    let err = density_error(world.resource::<FluidArrays>(), &config.params);
    let grid = world.resource::<NeighbourGrid>();
    let own_bytes = grid.heap_bytes() + world.resource::<FluidArrays>().heap_bytes();
    Ok(DamBreakReport {
        arrays_and_grid_bytes_per_particle: own_bytes as f64 / particles.max(1) as f64,
        stage_wall_s,
        dfsph,
        particles,
        steps: config.steps,
        sim_time_s,
        wall_s,
        particle_steps_per_s: particles as f64 * config.steps as f64 / wall_s,
        wall_s_per_sim_s: wall_s / sim_time_s,
        mean_dt_s: sim_time_s / config.steps as f64,
        mean_neighbours: grid.mean_neighbours(),
        max_density_error: max_err,
        mean_density_error: err.mean_compressed,
        threads: rayon::current_num_threads(),
        bytes_per_particle: match (rss_before, rss_after) {
            (Some(a), Some(b)) if particles > 0 => {
                Some(b.saturating_sub(a) as f64 / particles as f64)
            }
            _ => None,
        },
    })
}
