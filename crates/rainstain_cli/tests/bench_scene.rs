//! `rainstain bench --scene`: a scene's steps timed stage by stage, as JSON lines.

use std::process::Command;

const STAGES: [&str; 7] = [
    "emit",
    "grid",
    "density",
    "forces",
    "integrate",
    "dirt",
    "outputs",
];

/// The shipped dam break, with a small water block so that the test stays fast.
fn bench_tiny_dam_break(extra: &[&str]) -> std::process::Output {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/dam_break.ron");
    let mut args = vec![
        "bench",
        "--scene",
        scene,
        "--set",
        "emitters.0=Block(min: [0.0, 0.0, 0.0], max: [0.06, 0.06, 0.06], at_s: 0.0)",
        "--set",
        "resolution.sdf_nodes=24",
        "--warmup",
        "1",
    ];
    args.extend_from_slice(extra);
    Command::new(env!("CARGO_BIN_EXE_rainstain"))
        .args(&args)
        .output()
        .expect("the binary runs")
}

#[test]
fn bench_scene_prints_one_json_line_with_the_stage_breakdown() {
    let o = bench_tiny_dam_break(&["--steps", "4", "--repeat", "1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 1, "{stdout}");
    let r: serde_json::Value = serde_json::from_str(lines[0]).unwrap();
    assert_eq!(r["bench"], "scene");
    assert_eq!(r["scene"], "dam_break");
    assert_eq!(r["steps"].as_u64(), Some(4));
    assert!(r["particles"].as_u64().unwrap() > 100, "{r}");
    for key in [
        "sim_time_s",
        "step_wall_s",
        "particle_steps_per_s",
        "wall_s_per_sim_s",
        "threads",
    ] {
        assert!(r[key].as_f64().unwrap() > 0.0, "{key}: {r}");
    }
    let step_wall_s = r["step_wall_s"].as_f64().unwrap();
    let mut sum = 0.0;
    for stage in STAGES {
        let s = r["stage_wall_s"][stage].as_f64().unwrap();
        let share = r["stage_share"][stage].as_f64().unwrap();
        assert!(s >= 0.0 && (0.0..=1.0).contains(&share), "{stage}: {r}");
        sum += s;
    }
    assert!(sum <= step_wall_s, "stages {sum} s > steps {step_wall_s} s");
    // The dirt stage's sets, within the dirt stage.
    let dirt = r["stage_wall_s"]["dirt"].as_f64().unwrap();
    let sets: f64 = ["prepare", "contact", "transfer", "evaporate", "account"]
        .iter()
        .map(|s| r["dirt_set_wall_s"][s].as_f64().unwrap())
        .sum();
    assert!(
        sets > 0.0 && sets <= dirt,
        "dirt sets {sets} s, dirt stage {dirt} s: {r}"
    );
    // The bench writes no outputs; the fluid stages do work every step.
    assert_eq!(r["stage_wall_s"]["outputs"].as_f64(), Some(0.0));
    for stage in ["grid", "density", "forces", "integrate"] {
        assert!(
            r["stage_wall_s"][stage].as_f64().unwrap() > 0.0,
            "{stage}: {r}"
        );
    }
}

#[test]
fn bench_scene_by_simulated_time_adds_a_median_line() {
    let o = bench_tiny_dam_break(&["--sim-time", "0.002", "--repeat", "2"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3, "{stdout}");
    for r in &lines[..2] {
        assert!(r["sim_time_s"].as_f64().unwrap() >= 0.002, "{r}");
    }
    assert_eq!(lines[2]["summary"], "median");
    for stage in STAGES {
        assert!(lines[2]["stage_wall_s"][stage].is_number(), "{stage}");
    }
}

#[test]
fn bench_scene_refuses_a_missing_scene_and_a_bad_sim_time() {
    let o = Command::new(env!("CARGO_BIN_EXE_rainstain"))
        .args(["bench", "--scene", "/nonexistent/scene.ron"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/scene.ron"));
    let o = bench_tiny_dam_break(&["--sim-time", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--sim-time"));
}

#[test]
fn the_core_bench_keeps_its_fields_and_gains_the_breakdown() {
    let o = Command::new(env!("CARGO_BIN_EXE_rainstain"))
        .args(["bench", "--side", "6", "--steps", "3", "--repeat", "1"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    let run: serde_json::Value = serde_json::from_str(stdout.lines().next().unwrap()).unwrap();
    for key in [
        "particles",
        "steps",
        "sim_time_s",
        "wall_s",
        "particle_steps_per_s",
        "wall_s_per_sim_s",
        "mean_dt_s",
        "mean_neighbours",
        "max_density_error",
        "mean_density_error",
        "threads",
        "bytes_per_particle",
        "arrays_and_grid_bytes_per_particle",
    ] {
        assert!(run.get(key).is_some(), "bench lacks {key}: {run}");
    }
    assert_eq!(run["particles"].as_u64(), Some(216));
    let sum: f64 = STAGES
        .iter()
        .map(|s| run["stage_wall_s"][s].as_f64().unwrap())
        .sum();
    assert!(sum > 0.0 && sum <= run["wall_s"].as_f64().unwrap(), "{run}");
}
