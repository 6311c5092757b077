//! The `rainstain` command as a user meets it: outputs, re-rendering, bad input, exit codes.

use std::path::Path;
use std::process::{Command, Output};

fn rainstain(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rainstain"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A short run of the default scene (small images), so the tests stay fast.
const QUICK: &[&str] = &[
    "--set",
    "duration_s=0.15",
    "--set",
    "outputs.image_px=64",
    "--set",
    "outputs.texture_px=512",
    "--quiet",
];

/// [`QUICK`] with the shipped texture size (2048 px masks), for the one test that covers it.
const QUICK_SHIPPED_TEXTURES: &[&str] = &[
    "--set",
    "duration_s=0.15",
    "--set",
    "outputs.image_px=64",
    "--quiet",
];

fn no_temp_files(dir: &Path) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            !name.ends_with(".tmp"),
            "temporary file left behind: {name}"
        );
    }
}

#[test]
fn default_scene_writes_every_output_and_can_be_rerendered() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut args = vec!["run", "--out", out.to_str().unwrap()];
    args.extend_from_slice(QUICK_SHIPPED_TEXTURES);
    args.extend_from_slice(&["--set", "outputs.timelapse_every_s=0.05"]);
    let o = rainstain(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let frames = std::fs::read_dir(out.join("timelapse")).unwrap().count();
    assert!(frames >= 2, "{frames} time-lapse frames");
    for f in [
        "stats.json",
        "render_front.png",
        "render_three_quarter.png",
        "facade_dirt.ply",
        "dirt.glb",
        "volume_facade.ron",
        "volume_facade.raw",
        "scene.ron",
    ] {
        assert!(out.join(f).exists(), "missing {f}");
    }
    no_temp_files(&out);
    // The shipped texture size: 2048 px masks (PNG width at bytes 16..20 of the IHDR chunk).
    let sidecar: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("facade_masks.json")).unwrap())
            .unwrap();
    assert_eq!(sidecar["texture_px"].as_u64(), Some(2048));
    let mask = std::fs::read(out.join("facade_mask_insoluble.png")).unwrap();
    assert_eq!(u32::from_be_bytes(mask[16..20].try_into().unwrap()), 2048);
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stats.json")).unwrap()).unwrap();
    for key in [
        "scene",
        "seed",
        "steps",
        "sim_time_s",
        "wall_s",
        "particle_steps_per_s",
        "particles_emitted",
        "particles_max",
        "particles_removed",
        "penetrations_corrected",
        "particles_inside_at_end",
        "particles_through_walls",
        "nan_detected",
    ] {
        assert!(stats.get(key).is_some(), "stats.json lacks {key}");
    }
    assert!(stats["particles_emitted"].as_u64().unwrap() > 0);
    // Where the step time went: every stage present and spent (the time-lapse frames are
    // outputs), their sum within the steps' time, which is within the run's.
    let step_wall_s = stats["step_wall_s"].as_f64().unwrap();
    let mut stage_sum = 0.0;
    for stage in [
        "emit",
        "grid",
        "density",
        "forces",
        "integrate",
        "dirt",
        "outputs",
    ] {
        let s = stats["stage_wall_s"][stage].as_f64();
        assert!(s.is_some_and(|s| s > 0.0), "stage {stage}: {s:?}");
        stage_sum += s.unwrap();
    }
    assert!(
        stage_sum <= step_wall_s,
        "stages {stage_sum} s > steps {step_wall_s} s"
    );
    assert!(step_wall_s <= stats["wall_s"].as_f64().unwrap());
    assert_eq!(stats["particles_inside_at_end"].as_u64(), Some(0));
    assert_eq!(stats["particles_through_walls"].as_u64(), Some(0));
    assert_eq!(stats["nan_detected"].as_bool(), Some(false));
    for kind in ["insoluble", "soluble"] {
        let k = &stats["dirt"][kind];
        for key in [
            "initial",
            "on_surface",
            "carried",
            "left_domain",
            "conservation_error",
        ] {
            assert!(k.get(key).is_some(), "{kind} lacks {key}");
        }
        assert!(k["conservation_error"].as_f64().unwrap() < 1e-6);
    }

    // Re-render with another camera.
    let again = dir.path().join("again");
    let o = rainstain(&[
        "render",
        out.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
        "--set",
        "cameras=[(name: \"top\", eye: [0.0, 3.0, 0.5], target: [0.0, 0.8, 0.0])]",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(again.join("render_top.png").exists());
}

#[test]
fn the_thread_count_does_not_change_the_result() {
    let dir = tempfile::tempdir().unwrap();
    let mut volumes = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(threads);
        let mut args = vec!["--threads", threads, "run", "--out", out.to_str().unwrap()];
        args.extend_from_slice(QUICK);
        let o = rainstain(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        volumes.push(std::fs::read(out.join("volume_facade.raw")).unwrap());
    }
    assert!(
        volumes[0] == volumes[1],
        "dirt differs between 1 and 2 threads"
    );
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn fails_with(args: &[&str], needles: &[&str]) {
    let o = rainstain(args);
    assert_eq!(
        o.status.code(),
        Some(2),
        "exit code; stderr: {}",
        stderr(&o)
    );
    let e = stderr(&o);
    for n in needles {
        assert!(e.contains(n), "stderr lacks {n:?}: {e}");
    }
}

#[test]
fn bad_input_gives_a_clear_message_and_exit_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("out");
    let out = out.to_str().unwrap();

    fails_with(
        &["run", "no/such/scene.ron", "--out", out],
        &["no/such/scene.ron"],
    );

    let broken = write(d, "broken.ron", "(\n  name: \"x\",\n  adhesion: 3,\n)\n");
    fails_with(
        &["run", &broken, "--out", out],
        &["broken.ron:3:", "adhesion"],
    );

    let wrong_type = write(d, "wrong.ron", "(\n  duration_s: \"long\",\n)\n");
    fails_with(&["run", &wrong_type, "--out", out], &["wrong.ron:2:"]);

    let missing_mesh = write(
        d,
        "mesh.ron",
        "(objects: [(name: \"m\", shape: Mesh(path: \"nowhere.obj\"))])",
    );
    fails_with(&["run", &missing_mesh, "--out", out], &["nowhere.obj"]);

    let outside = write(
        d,
        "outside.ron",
        "(objects: [(name: \"far\", shape: Box(min: [50.0, 0.0, 0.0], max: [51.0, 1.0, 1.0]))])",
    );
    fails_with(&["run", &outside, "--out", out], &["objects.0"]);

    fails_with(
        &[
            "run",
            "--out",
            out,
            "--set",
            "emitters.0.intensity=DropsPerSecondPerM2(0.0)",
        ],
        &["emitters.0"],
    );
    fails_with(
        &["run", "--out", out, "--set", "sph.spacing_m=0.05"],
        &["spacing_m"],
    );
    fails_with(&["run", "--out", out, "--set", "no.such.field=1"], &["no"]);
    // The pressure solver: a bad setting names its field, a misspelt one its line.
    fails_with(
        &[
            "run",
            "--out",
            out,
            "--set",
            "sph.pressure_solver=Dfsph(relaxation: 1.5)",
        ],
        &["sph.pressure_solver.relaxation", "(0, 1]"],
    );
    let solver = write(
        d,
        "solver.ron",
        "(\n  sph: (\n    pressure_solver: Dfsph(\n      tolerance: 0.001,\n    ),\n  ),\n)\n",
    );
    fails_with(
        &["run", &solver, "--out", out],
        &["solver.ron:4:", "tolerance"],
    );
    fails_with(
        &["bench", "--side", "4", "--solver", "dfsph", "--max-dt", "0"],
        &["max_dt_s"],
    );

    // An out dir that cannot be made (a file is in the way): nothing is written.
    let file = write(d, "a_file", "x");
    let blocked = format!("{file}/out");
    fails_with(&["run", "--out", &blocked], &[&blocked]);
    // Nothing half-written anywhere for the failed runs.
    assert!(!Path::new(out).join("stats.json").exists());
}

#[test]
fn meshes_with_uvs_get_a_baked_dirt_texture() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ref");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/reference.ron");
    let o = rainstain(&[
        "run",
        scene,
        "--out",
        out.to_str().unwrap(),
        "--set",
        "duration_s=0.1",
        "--set",
        "outputs.image_px=64",
        "--set",
        "outputs.texture_px=512",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The sphere has UVs, the incline gets automatic ones: both get their textures.
    let tex = std::fs::read(out.join("ball_dirt_texture.png")).unwrap();
    assert_eq!(&tex[1..4], b"PNG");
    for f in [
        "slope_dirt_texture.png",
        "slope_mask_insoluble.png",
        "slope_mask_insoluble.exr",
        "slope_uv.obj",
        "slope_dirt.ply",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
}
