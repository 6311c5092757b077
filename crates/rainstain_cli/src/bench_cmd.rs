//! `rainstain bench`: the dam-break benchmark, one JSON line per run plus a median line.

use clap::Args;
use rainstain::bench::{DamBreakConfig, DamBreakReport, run_dam_break};
use rainstain_sph::TimeStepMode;

/// Options of `rainstain bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Particles along each side of the cubic column (40 gives 64,000 particles).
    #[arg(long, default_value_t = 40)]
    pub side: u32,
    /// Total particles instead of --side (rounded to the nearest cube).
    #[arg(long)]
    pub particles: Option<u64>,
    /// Timed steps per run.
    #[arg(long, default_value_t = 100)]
    pub steps: u32,
    /// Untimed steps before each run's timing starts.
    #[arg(long, default_value_t = 5)]
    pub warmup: u32,
    /// Runs; the last line is the median of their figures.
    #[arg(long, default_value_t = 3)]
    pub repeat: u32,
    /// A fixed time step in seconds instead of the adaptive CFL step.
    #[arg(long)]
    pub fixed_dt: Option<f32>,
    /// Stiffness k of the equation of state, m²/s² (speed of sound √k): lower k, larger steps,
    /// larger density error.
    #[arg(long, default_value_t = 1000.0)]
    pub stiffness: f32,
    /// The dam break's pressure solver: the core's WCSPH (default) or DFSPH
    /// (`rainstain_pressure_dfsph`, its velocity CFL step instead of --fixed-dt/--stiffness).
    #[arg(long, value_enum, default_value_t = Solver::Wcsph)]
    pub solver: Solver,
    /// With --solver dfsph: the mean density error the solve stops at (a fraction of rho_0).
    #[arg(long, default_value_t = 0.001)]
    pub density_tolerance: f32,
    /// With --solver dfsph: the largest predicted density error the solve stops at.
    #[arg(long, default_value_t = 0.005)]
    pub max_density_tolerance: f32,
    /// With --solver dfsph: the largest step, seconds.
    #[arg(long, default_value_t = 0.004)]
    pub max_dt: f32,
    /// Which benchmark: the dam break, the SDF build of a mesh, the two boundary methods, or all.
    #[arg(long, value_enum, default_value_t = Which::DamBreak)]
    pub which: Which,
    /// The mesh for `--which sdf` (default: ../shared/models/stanford-bunny.obj when present).
    #[arg(long)]
    pub mesh: Option<std::path::PathBuf>,
    /// SDF nodes along the longest side for `--which sdf`.
    #[arg(long, default_value_t = 128)]
    pub sdf_nodes: u32,
    /// Times this scene's steps (walls, dirt and all) instead of `--which`: one JSON line per
    /// run with the per-stage breakdown, plus a median line when --repeat > 1.
    #[arg(long, value_name = "SCENE.ron")]
    pub scene: Option<std::path::PathBuf>,
    /// With --scene: overrides a scene field, as `rainstain run --set` (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE", requires = "scene")]
    pub sets: Vec<String>,
    /// With --scene: time the steps covering this much simulated time (seconds) instead of
    /// --steps.
    #[arg(long, value_name = "SECONDS", requires = "scene")]
    pub sim_time: Option<f64>,
}

/// The dam break's pressure solver.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solver {
    /// Weakly compressible SPH: the core's equation of state.
    Wcsph,
    /// Divergence-free SPH (Bender & Koschier), the implicit plugin.
    Dfsph,
}

/// The benchmarks of `rainstain bench`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// Dam break: particle-steps per second, density error, memory.
    DamBreak,
    /// Signed distance field of a mesh: build seconds.
    Sdf,
    /// Wall weights against boundary particles on the same scene: time, memory, penetrations.
    Boundary,
    /// All of the above.
    All,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench_sdf(args: &BenchArgs) -> Result<(), String> {
    let default = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/models/stanford-bunny.obj");
    let path = args.mesh.clone().unwrap_or(default);
    if !path.exists() {
        return Err(format!(
            "bench sdf: {}: missing; give a mesh with --mesh PATH",
            path.display()
        ));
    }
    let settings = rainstain_mesh::LoadSettings {
        merge: true,
        ..Default::default()
    };
    let (meshes, _) = rainstain_mesh::load_obj(&path, &settings).map_err(|e| e.to_string())?;
    let mesh = &meshes[0];
    let sdf_settings = rainstain_mesh::SdfSettings {
        max_nodes: args.sdf_nodes,
        ..Default::default()
    };
    let mut times = Vec::new();
    let mut dims = [0u32; 3];
    for _ in 0..args.repeat.max(1) {
        let t = std::time::Instant::now();
        let sdf = rainstain_mesh::SdfGrid::build(mesh, &sdf_settings).map_err(|e| e.to_string())?;
        times.push(t.elapsed().as_secs_f64());
        dims = sdf.dims.to_array();
    }
    print_line(&format!(
        "{}",
        serde_json::json!({
            "bench": "sdf",
            "mesh": path.display().to_string(),
            "triangles": mesh.triangles.len(),
            "dims": dims,
            "runs": times.len(),
            "build_s_median": median(times.clone()),
            "build_s": times,
            "threads": rayon::current_num_threads(),
        })
    ))?;
    Ok(())
}

fn bench_boundary() -> Result<(), String> {
    let settings = rainstain_boundary_particles::CompareSettings::default();
    for r in rainstain_boundary_particles::compare_boundary_methods(&settings) {
        print_line(&format!(
            "{}",
            serde_json::json!({
                "bench": "boundary",
                "method": r.method,
                "steps": r.steps,
                "wall_s_per_step": r.wall_s_per_step,
                "memory_bytes": r.memory_bytes,
                "penetrations_corrected": r.penetrations_corrected,
                "particles_inside_at_end": r.particles_inside_at_end,
                "boundary_particles": r.boundary_particles,
                "fluid_particles_at_end": r.fluid_particles_at_end,
                "threads": rayon::current_num_threads(),
            })
        ))?;
    }
    Ok(())
}

/// Prints one line to stdout; a closed pipe (`rainstain bench | head -1`) ends the output
/// quietly instead of panicking.
pub fn print_line(line: &str) -> Result<(), String> {
    use std::io::Write;
    match writeln!(std::io::stdout(), "{line}") {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(format!("bench: cannot write the results: {e}")),
    }
}

/// Runs the chosen benchmarks and prints JSON lines.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    if let Some(path) = &args.scene {
        return crate::bench_scene_cmd::run(path, args);
    }
    if matches!(args.which, Which::Sdf | Which::All) {
        bench_sdf(args)?;
    }
    if matches!(args.which, Which::Boundary | Which::All) {
        bench_boundary()?;
    }
    if matches!(args.which, Which::DamBreak | Which::All) {
        bench_dam_break(args)?;
    }
    Ok(())
}

fn bench_dam_break(args: &BenchArgs) -> Result<(), String> {
    let mut config = DamBreakConfig {
        side: match args.particles {
            Some(n) => (n as f64).cbrt().round().max(1.0) as u32,
            None => args.side.max(1),
        },
        steps: args.steps.max(1),
        warmup_steps: args.warmup,
        ..Default::default()
    };
    config.params.stiffness_k = args.stiffness;
    if let Some(dt_s) = args.fixed_dt {
        config.params.time_step = TimeStepMode::Fixed { dt_s };
    }
    config
        .params
        .validate()
        .map_err(|e| format!("bench: {e}"))?;
    if args.solver == Solver::Dfsph {
        let d = rainstain_pressure_dfsph::DfsphParams {
            density_tolerance: args.density_tolerance,
            max_density_tolerance: args.max_density_tolerance,
            max_dt_s: args.max_dt,
            ..Default::default()
        };
        d.validate()
            .map_err(|e| format!("bench: --solver dfsph: {e}"))?;
        config.dfsph = Some(d);
    }
    let mut reports: Vec<DamBreakReport> = Vec::new();
    for _ in 0..args.repeat.max(1) {
        let r = run_dam_break(&config).map_err(|e| format!("bench: {e}"))?;
        print_line(&serde_json::to_string(&r).expect("report serialises"))?;
        reports.push(r);
    }
    let median = |f: &dyn Fn(&DamBreakReport) -> f64| {
        let mut v: Vec<f64> = reports.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let summary = serde_json::json!({
        "bench": "dam_break",
        "summary": "median",
        "runs": reports.len(),
        "particles": reports[0].particles,
        "steps": config.steps,
        "threads": reports[0].threads,
        "wall_s": median(&|r| r.wall_s),
        "particle_steps_per_s": median(&|r| r.particle_steps_per_s),
        "wall_s_per_sim_s": median(&|r| r.wall_s_per_sim_s),
        "mean_dt_s": median(&|r| r.mean_dt_s),
        "mean_neighbours": median(&|r| r.mean_neighbours),
        "max_density_error": median(&|r| r.max_density_error as f64),
        "bytes_per_particle": median(&|r| r.bytes_per_particle.unwrap_or(f64::NAN)),
    });
    let mut summary = summary;
    if reports[0].dfsph.is_some() {
        let fig = |r: &DamBreakReport| r.dfsph.clone().expect("every run has the solver");
        summary["solver"] = "dfsph".into();
        summary["mean_density_iterations"] = median(&|r| fig(r).mean_density_iterations).into();
        summary["mean_divergence_iterations"] =
            median(&|r| fig(r).mean_divergence_iterations).into();
        summary["unconverged_steps"] = median(&|r| fig(r).unconverged_steps as f64).into();
    }
    print_line(&format!("{summary}"))?;
    Ok(())
}
