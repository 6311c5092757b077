//! `run_scene` with checkpoints: an interrupt writes one, `resume_run` finishes the run with
//! the same outputs as an uninterrupted run, periodic checkpoints replace each other, and a
//! missing or corrupt checkpoint is a clear error naming the file.

mod checkpoint_common;

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use checkpoint_common::box_rain;
use rainstain::checkpoint::CHECKPOINT_DIR;
use rainstain::run::{RunError, RunOptions, RunStats, resume_run, run_scene};

fn options(dir: &Path) -> RunOptions {
    RunOptions {
        out_dir: dir.to_path_buf(),
        quiet: true,
        ..Default::default()
    }
}

/// The stats that must not depend on an interruption (everything but timings and resume info).
fn physics(s: &RunStats) -> String {
    format!(
        "{} {} {} {} {} {} {} {} {:?} {:?}",
        s.steps,
        s.sim_time_s,
        s.particles_emitted,
        s.particles_max,
        s.particles_removed,
        s.particles_left_domain,
        s.penetrations_corrected,
        s.particles_inside_at_end,
        serde_json::to_string(&s.dirt).unwrap(),
        serde_json::to_string(&s.objects).unwrap(),
    )
}

#[test]
fn an_interrupted_run_resumes_to_the_same_outputs() {
    let scene = box_rain(&["outputs.checkpoint_every_s=0.3"]);
    let dir = tempfile::tempdir().unwrap();
    let straight_dir = dir.path().join("straight");
    let straight = run_scene(&scene, &options(&straight_dir)).unwrap();
    assert!(!straight.interrupted);

    // Interrupt (as Ctrl-C would) as soon as the first periodic checkpoint is on disk.
    let cut_dir = dir.path().join("cut");
    let flag = Arc::new(AtomicBool::new(false));
    let watcher = {
        let flag = flag.clone();
        let manifest = cut_dir.join(CHECKPOINT_DIR).join("current.ron");
        std::thread::spawn(move || {
            while !manifest.exists() {
                std::thread::sleep(Duration::from_millis(1));
            }
            flag.store(true, Ordering::Relaxed);
        })
    };
    let cut = run_scene(
        &scene,
        &RunOptions {
            interrupt: Some(flag),
            ..options(&cut_dir)
        },
    )
    .unwrap();
    watcher.join().unwrap();
    assert!(cut.interrupted, "the run ended before the interrupt");
    assert!(cut.sim_time_s < scene.duration_s as f64);
    let cp = cut
        .checkpoint
        .clone()
        .expect("an interrupt writes a checkpoint");
    assert!(cut_dir.join(&cp).join("state.ron").is_file(), "{cp}");

    let resumed = resume_run(&cut_dir, &options(&cut_dir)).unwrap();
    assert_eq!(resumed.resumed_from_step, Some(cut.steps));
    assert!(!resumed.interrupted);
    assert_eq!(physics(&resumed), physics(&straight));
    for f in ["volume_box.raw", "volume_box.ron"] {
        assert_eq!(
            std::fs::read(straight_dir.join(f)).unwrap(),
            std::fs::read(cut_dir.join(f)).unwrap(),
            "{f} differs"
        );
    }
    let json = std::fs::read_to_string(cut_dir.join("stats.json")).unwrap();
    assert!(json.contains("\"resumed_from_step\""), "{json}");
}

#[test]
fn periodic_checkpoints_replace_each_other() {
    let scene = box_rain(&["duration_s=0.5"]);
    let dir = tempfile::tempdir().unwrap();
    let stats = run_scene(
        &scene,
        &RunOptions {
            checkpoint_every_s: Some(0.1),
            ..options(dir.path())
        },
    )
    .unwrap();
    let root = dir.path().join(CHECKPOINT_DIR);
    let entries: Vec<String> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        entries.len(),
        2,
        "one checkpoint and the manifest: {entries:?}"
    );
    let cp = stats.checkpoint.expect("checkpoints were written");
    let state = std::fs::read_to_string(dir.path().join(&cp).join("state.ron")).unwrap();
    // The last one before the end (0.5 s): past 0.4 s.
    let t: f64 = state
        .lines()
        .find_map(|l| l.trim().strip_prefix("time_s: "))
        .and_then(|v| v.trim_end_matches(',').parse().ok())
        .unwrap();
    assert!((0.4..0.5).contains(&t), "last checkpoint at {t} s");
}

fn resume_err(dir: &Path) -> String {
    match resume_run(dir, &options(&dir.join("resumed"))) {
        Err(e @ RunError::Checkpoint(_)) => e.to_string(),
        Err(e) => panic!("expected a checkpoint error, got {e}"),
        Ok(_) => panic!("resumed from a broken checkpoint"),
    }
}

#[test]
fn missing_and_corrupt_checkpoints_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let e = resume_err(dir.path());
    assert!(
        e.contains("no checkpoint") && e.contains(&dir.path().display().to_string()),
        "{e}"
    );

    let scene = box_rain(&["duration_s=0.2", "outputs.checkpoint_every_s=0.05"]);
    let out = dir.path().join("run");
    run_scene(&scene, &options(&out)).unwrap();
    let root = out.join(CHECKPOINT_DIR);
    let cp = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.is_dir())
        .unwrap();
    // Intact, it resumes.
    resume_run(&out, &options(&dir.path().join("ok"))).unwrap();

    let damage = |file: &str, bytes: &[u8]| {
        let path = cp.join(file);
        let old = std::fs::read(&path).unwrap();
        std::fs::write(&path, bytes).unwrap();
        let e = resume_err(&out);
        std::fs::write(&path, old).unwrap();
        assert!(e.contains(file), "{file}: {e}");
        e
    };
    damage(
        "state.ron",
        b"(format: \"rainstain-checkpoint\", format_version: 1, clock: oops)",
    );
    damage("state.ron", b"");
    damage("particles.bin", b"RSTNPRT1\x05\0\0\0\0\0\0\0");
    damage("scene.ron", b"(duration_s: \"long\")");
    let e = damage("wall_1.raw", b"short");
    assert!(e.contains("bytes"), "{e}");
    let manifest = root.join("current.ron");
    std::fs::write(
        &manifest,
        format!(
            "(format: \"rainstain-checkpoint\", format_version: {}, folder: \"step_9999999\")",
            rainstain::checkpoint::FORMAT_VERSION
        ),
    )
    .unwrap();
    let e = resume_err(&out);
    assert!(e.contains("step_9999999") && e.contains("missing"), "{e}");
    std::fs::write(
        &manifest,
        "(format: \"rainstain-checkpoint\", format_version: 7, folder: \"x\")",
    )
    .unwrap();
    let e = resume_err(&out);
    assert!(e.contains("format_version 7"), "{e}");
}
