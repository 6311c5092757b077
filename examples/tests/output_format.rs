//! An output format a plugin registers (`DirtCsv`, `src/dirt_csv.rs`), reached from a scene
//! file's `outputs.formats`: written at the end of the run with the built-in outputs, listed
//! in `stats.json`, the same file after a resume, its values those of the surface, and bad
//! input refused naming the field.

use std::path::Path;

use bevy_ecs::world::World;
use glam::Vec3;
use rainstain::Registry;
use rainstain::export::{dirty_surface, palette_for};
use rainstain::output_format::OutputContext;
use rainstain::run::{RunError, RunOptions, resume_run_with, run_scene_with};
use rainstain::scene::{Scene, SceneKinds};
use rainstain_examples::dirt_csv::DirtCsv;
use rainstain_examples::registry::example_registry;

const SCENE_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/moss_sprinkler.ron");

fn scene() -> Scene {
    example_registry()
        .read_scene(SCENE_PATH)
        .expect("the example scene parses")
}

fn options(dir: &Path) -> RunOptions {
    RunOptions {
        out_dir: dir.to_path_buf(),
        quiet: true,
        ..Default::default()
    }
}

/// The vertex count a PLY's header declares.
fn ply_vertices(path: &Path) -> usize {
    let bytes = std::fs::read(path).unwrap();
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(4096)]).into_owned();
    let line = text
        .lines()
        .find(|l| l.starts_with("element vertex "))
        .expect("a vertex element");
    line["element vertex ".len()..].trim().parse().unwrap()
}

#[test]
fn the_scene_writes_its_format_and_a_resumed_run_writes_the_same_file() {
    let registry = example_registry();
    let scene = scene();
    let whole = tempfile::tempdir().unwrap();
    let stats = run_scene_with(&scene, &options(whole.path()), &registry).expect("the run");
    assert!(
        stats.files.iter().any(|f| f == "slab_dirt.csv"),
        "stats.json lists the file: {:?}",
        stats.files
    );
    let csv = std::fs::read_to_string(whole.path().join("slab_dirt.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("x_m,y_m,z_m,moss_kg_m2"));
    // One row per vertex of the mesh the PLY holds, each with 9 decimals (the scene's).
    let rows: Vec<&str> = lines.collect();
    assert_eq!(
        rows.len(),
        ply_vertices(&whole.path().join("slab_dirt.ply"))
    );
    for row in &rows {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells.len(), 4, "{row}");
        assert!(
            cells
                .iter()
                .all(|c| c.split_once('.').unwrap().1.len() == 9),
            "{row}"
        );
    }

    // Checkpointed half way, resumed: the same file, byte for byte.
    let first = tempfile::tempdir().unwrap();
    let mut opts = options(first.path());
    opts.checkpoint_every_s = Some(0.5 * scene.duration_s);
    run_scene_with(&scene, &opts, &registry).unwrap();
    let resumed = tempfile::tempdir().unwrap();
    let stats = resume_run_with(
        &first.path().join("checkpoint"),
        &options(resumed.path()),
        &registry,
    )
    .expect("the resume");
    assert!(stats.files.iter().any(|f| f == "slab_dirt.csv"));
    let again = std::fs::read_to_string(resumed.path().join("slab_dirt.csv")).unwrap();
    assert!(again == csv, "the resumed run's CSV differs");
}

#[test]
fn the_rows_are_the_surface_dirt_at_each_vertex() {
    // A 10 cm cube with 0.05 kg/m² of dust on its top face only, as the export tests lay it.
    let cube = rainstain::mesh::box_mesh(Vec3::ZERO, Vec3::splat(0.1));
    let mut v = rainstain::dirt::DirtVolume::around_mesh(&cube, 0.02, 0.01).unwrap();
    let dust = v.ensure_channel(rainstain::dirt::INSOLUBLE);
    let samples = rainstain::dirt::surface_samples(&cube, 0.01);
    v.splat_surface_area(samples.iter().map(|s| (s.point, s.area_m2)));
    for s in samples.iter().filter(|s| s.normal.y > 0.9) {
        v.deposit_at(dust, s.point, 0.05 * s.area_m2);
    }
    let mut named = cube.clone();
    named.name = "cube".into();
    let surface = dirty_surface(&named, v, false).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::default();
    let world = World::new();
    let ctx = OutputContext {
        scene: &scene,
        dir: dir.path(),
        surfaces: std::slice::from_ref(&surface),
        palette: &palette_for(&scene),
        world: &world,
    };
    let written = DirtCsv::default().write(&ctx).unwrap();
    assert_eq!(written, vec![dir.path().join("cube_dirt.csv")]);
    let text = std::fs::read_to_string(&written[0]).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), surface.mesh.positions.len());
    let dust = &surface.channels[0].kg_m2;
    for (i, row) in rows.iter().enumerate() {
        let p = surface.mesh.positions[i];
        assert!((row[0] - p.x as f64).abs() < 1e-6 && (row[1] - p.y as f64).abs() < 1e-6);
        assert!(
            (row[3] - dust[i]).abs() < 1e-6,
            "row {i}: {row:?} vs {}",
            dust[i]
        );
    }
    // The top face's vertices read dusty, the bottom's clean.
    assert!(
        rows.iter().filter(|r| r[1] > 0.099).all(|r| r[3] > 0.01),
        "{text}"
    );
    assert!(
        rows.iter().filter(|r| r[1] < 0.001).all(|r| r[3] < 1e-6),
        "{text}"
    );
    // A channel the object does not have: an error naming the ones it has, no file.
    let csv = DirtCsv {
        channels: vec!["rust".into()],
        ..Default::default()
    };
    std::fs::remove_file(&written[0]).unwrap();
    let err = csv.write(&ctx).unwrap_err();
    assert!(err.contains("`rust`") && err.contains("insoluble"), "{err}");
    assert!(!written[0].exists());
}

#[test]
fn bad_format_sections_are_refused_naming_the_field() {
    // Its own rules, at the field `--set` names.
    let mut bad = scene();
    bad.apply_override("outputs.formats.0.decimals=13").unwrap();
    let errors = bad.validate().unwrap_err();
    assert_eq!(
        errors[0].field(),
        Some("outputs.formats.0.decimals"),
        "{errors:?}"
    );
    // Listed twice.
    let mut twice = scene();
    twice
        .apply_override("outputs.formats=[DirtCsv(), DirtCsv(decimals: 3)]")
        .unwrap();
    let errors = twice.validate().unwrap_err();
    assert_eq!(errors[0].field(), Some("outputs.formats.1"), "{errors:?}");
    // A misspelt field, at its line.
    let err = example_registry()
        .parse_scene(
            "(outputs: (formats: [\n  DirtCsv(decimal: 3)]))",
            "typo.ron",
        )
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("typo.ron:2:") && err.contains("decimal"),
        "{err}"
    );
    // The standard registry has no output format: the scene names where.
    let err = Scene::from_path(SCENE_PATH).unwrap_err().to_string();
    assert!(err.contains("moss_sprinkler.ron:"), "{err}");
    let err = Scene::from_str("(outputs: (formats: [DirtCsv()]))", "plain.ron")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("unknown output format kind `DirtCsv`") && err.starts_with("plain.ron:1:"),
        "{err}"
    );
    // A scene read with a table that knows the section, run with a registry that has no
    // writer for it: refused before the run, naming the field.
    let kinds = SceneKinds::built_in().output_format::<DirtCsv>("DirtCsv");
    let scene = Scene::from_str_with("(outputs: (formats: [DirtCsv()]))", "k.ron", &kinds).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let err = run_scene_with(&scene, &options(&out), &Registry::standard()).unwrap_err();
    assert!(
        err.to_string().contains("outputs.formats.0") && err.to_string().contains("DirtCsv"),
        "{err}"
    );
    assert!(
        !out.exists(),
        "no output folder for a scene that cannot be built"
    );
}

#[test]
fn a_failing_writer_stops_the_run_naming_its_section() {
    let mut scene = scene();
    scene
        .apply_override("outputs.formats.0.channels=[\"rust\"]")
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let err = run_scene_with(&scene, &options(dir.path()), &example_registry()).unwrap_err();
    assert!(matches!(err, RunError::Format { .. }), "{err:?}");
    let text = err.to_string();
    assert!(
        text.starts_with("outputs.formats.0 (`DirtCsv`): ") && text.contains("`rust`"),
        "{text}"
    );
    assert!(!dir.path().join("slab_dirt.csv").exists());
}
