//! `rainstain bench --scene SCENE`: a scene's steps, one JSON line per run plus a median line.

use std::path::Path;

use rainstain::bench::scene::{
    SceneBenchConfig, SceneBenchLength, SceneBenchReport, run_scene_bench,
};
use rainstain::dirt::DirtSetSeconds;
use rainstain_scene::Scene;
use rainstain_sph::StageSeconds;

use crate::bench_cmd::{BenchArgs, print_line};

/// Loads the scene (with `--set`), times it `--repeat` times and prints the lines.
pub fn run(path: &Path, args: &BenchArgs) -> Result<(), String> {
    let mut scene = Scene::from_path(path).map_err(|e| e.to_string())?;
    scene
        .apply_overrides(args.sets.iter())
        .map_err(|e| e.to_string())?;
    // The scene's thread count, unless --threads already set up the pool (it wins).
    if let Some(n) = scene.threads {
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
    }
    let length = match args.sim_time {
        Some(s) if !(s.is_finite() && s > 0.0) => {
            return Err(format!(
                "--sim-time {s}: expected a number of simulated seconds > 0"
            ));
        }
        Some(s) => SceneBenchLength::SimTime(s),
        None => SceneBenchLength::Steps(args.steps.max(1)),
    };
    let config = SceneBenchConfig {
        length,
        warmup_steps: args.warmup,
    };
    let mut reports = Vec::new();
    for _ in 0..args.repeat.max(1) {
        let r = run_scene_bench(&scene, &config).map_err(|e| format!("bench: {e}"))?;
        print_line(&serde_json::to_string(&r).expect("report serialises"))?;
        reports.push(r);
    }
    if reports.len() > 1 {
        print_line(&median_line(&reports).to_string())?;
    }
    Ok(())
}

fn median(reports: &[SceneBenchReport], f: impl Fn(&SceneBenchReport) -> f64) -> f64 {
    let mut v: Vec<f64> = reports.iter().map(f).collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Per-stage medians (each stage on its own, so they need not add up to the median total).
fn median_stages(
    reports: &[SceneBenchReport],
    f: impl Fn(&SceneBenchReport) -> StageSeconds,
) -> StageSeconds {
    let m = |g: fn(&StageSeconds) -> f64| median(reports, |r| g(&f(r)));
    StageSeconds {
        emit: m(|s| s.emit),
        grid: m(|s| s.grid),
        density: m(|s| s.density),
        forces: m(|s| s.forces),
        integrate: m(|s| s.integrate),
        dirt: m(|s| s.dirt),
        outputs: m(|s| s.outputs),
    }
}

/// Per-dirt-set medians, when every run has them.
fn median_dirt_sets(reports: &[SceneBenchReport]) -> Option<DirtSetSeconds> {
    let sets: Vec<DirtSetSeconds> = reports.iter().filter_map(|r| r.dirt_set_wall_s).collect();
    if sets.len() != reports.len() {
        return None;
    }
    let m = |g: fn(&DirtSetSeconds) -> f64| {
        let mut v: Vec<f64> = sets.iter().map(g).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    Some(DirtSetSeconds {
        prepare: m(|s| s.prepare),
        contact: m(|s| s.contact),
        transfer: m(|s| s.transfer),
        evaporate: m(|s| s.evaporate),
        account: m(|s| s.account),
    })
}

fn median_line(reports: &[SceneBenchReport]) -> serde_json::Value {
    let mut line = serde_json::json!({
        "bench": "scene",
        "summary": "median",
        "runs": reports.len(),
        "scene": reports[0].scene,
        "particles": reports[0].particles,
        "threads": reports[0].threads,
        "steps": median(reports, |r| r.steps as f64),
        "sim_time_s": median(reports, |r| r.sim_time_s),
        "step_wall_s": median(reports, |r| r.step_wall_s),
        "particle_steps_per_s": median(reports, |r| r.particle_steps_per_s),
        "wall_s_per_sim_s": median(reports, |r| r.wall_s_per_sim_s),
        "stage_wall_s": median_stages(reports, |r| r.stage_wall_s),
        "stage_share": median_stages(reports, |r| r.stage_share),
    });
    if let Some(sets) = median_dirt_sets(reports) {
        line["dirt_set_wall_s"] = serde_json::json!(sets);
    }
    line
}
