//! SIGTERM (as `kill` sends it) stops `rainstain run` cleanly with a checkpoint, and
//! `rainstain run --resume` picks it up; a missing checkpoint is exit code 2, not a panic.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

/// A small rain-on-a-box scene that runs far longer than the test waits.
const SCENE: &str = r#"(
    name: "box-rain",
    duration_s: 30.0,
    domain: (min: [-0.3, -0.05, -0.3], max: [0.3, 0.7, 0.3]),
    resolution: (sdf_nodes: 24),
    sph: (spacing_m: 0.02, support_radius_m: 0.04, time_step: Adaptive(cfl: 0.4, max_dt_s: 0.002)),
    objects: [(name: "box", shape: Box(min: [-0.1, 0.0, -0.1], max: [0.1, 0.2, 0.1]))],
    ground: (height_m: 0.0),
    emitters: [Rain(area_min: [-0.15, -0.15], area_max: [0.15, 0.15], height_m: 0.5,
                    intensity: DropsPerSecondPerM2(3000.0))],
    dirt: [Insoluble(), Soluble()],
    evaporation: LifetimeS(0.3),
    outputs: (png: false, ply: false, glb: false, uv_texture: false),
)"#;

/// Starts `rainstain` with `args`, waits for its first progress line, sends SIGTERM and
/// returns its exit status and everything it printed.
fn run_and_terminate(args: &[&str]) -> (std::process::ExitStatus, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rainstain"))
        .args(args)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .expect("the binary starts");
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    let mut printed = String::new();
    for line in lines.by_ref() {
        let line = line.unwrap();
        printed.push_str(&line);
        printed.push('\n');
        if line.starts_with("progress:") {
            break;
        }
    }
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    for line in lines {
        printed.push_str(&line.unwrap());
        printed.push('\n');
    }
    (child.wait().unwrap(), printed)
}

fn stats(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("stats.json")).unwrap()).unwrap()
}

#[test]
fn sigterm_writes_a_checkpoint_and_resume_continues() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("box.ron");
    std::fs::write(&scene, SCENE).unwrap();
    let out = dir.path().join("out");
    let (status, printed) = run_and_terminate(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(status.success(), "{status}: {printed}");
    assert!(printed.contains("--resume"), "{printed}");
    assert!(out.join("checkpoint/current.ron").is_file(), "{printed}");
    let first = stats(&out);
    assert_eq!(first["interrupted"], true);
    let steps = first["steps"].as_u64().unwrap();

    let (status, printed) = run_and_terminate(&["run", "--resume", out.to_str().unwrap()]);
    assert!(status.success(), "{status}: {printed}");
    let second = stats(&out);
    assert_eq!(second["interrupted"], true);
    assert_eq!(second["resumed_from_step"], steps);
    assert!(second["steps"].as_u64().unwrap() > steps);
    assert!(second["particles_emitted"].as_u64() >= first["particles_emitted"].as_u64());
}

#[test]
fn resuming_without_a_checkpoint_is_exit_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_rainstain"))
        .args(["run", "--resume", dir.path().to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("no checkpoint") && !err.contains("panicked"),
        "{err}"
    );
    let o = Command::new(env!("CARGO_BIN_EXE_rainstain"))
        .args([
            "run",
            "--checkpoint-every",
            "0",
            "--out",
            dir.path().to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--checkpoint-every"), "{err}");
}
