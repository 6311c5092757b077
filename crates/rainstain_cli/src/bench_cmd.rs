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
}

/// Runs the benchmark and prints JSON lines.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    let mut config = DamBreakConfig::default();
    config.side = match args.particles {
        Some(n) => (n as f64).cbrt().round().max(1.0) as u32,
        None => args.side.max(1),
    };
    config.steps = args.steps.max(1);
    config.warmup_steps = args.warmup;
    if let Some(dt_s) = args.fixed_dt {
        config.params.time_step = TimeStepMode::Fixed { dt_s };
    }
    config
        .params
        .validate()
        .map_err(|e| format!("bench: {e}"))?;
    let mut reports: Vec<DamBreakReport> = Vec::new();
    for _ in 0..args.repeat.max(1) {
        let r = run_dam_break(&config).map_err(|e| format!("bench: {e}"))?;
        println!("{}", serde_json::to_string(&r).expect("report serialises"));
        reports.push(r);
    }
    let median = |f: &dyn Fn(&DamBreakReport) -> f64| {
        let mut v: Vec<f64> = reports.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let summary = serde_json::json!({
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
    println!("{summary}");
    Ok(())
}
