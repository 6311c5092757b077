//! Benchmark (ignored; run it by name): build time and memory of the walls' SDFs for the
//! default facade at the default node spacing (5 mm, half the particle spacing) and the bunny
//! at 5 mm particles (2.5 mm nodes), the direct sparse build (`SparseSdf::build`, what
//! `wall_sdf` does) against the dense grid packed into bricks (`SdfGrid::build` +
//! `SparseSdf::from_grid`, what it did before), alternating, medians.
//!
//! ```text
//! cargo test --release -p rainstain --test wall_sdf_cost -- --ignored --nocapture
//! ```
//!
//! `WALL_SDF_COST=sparse` (or `dense`, or `load`: only the meshes) builds one kind only, and
//! `WALL_SDF_COST_CASE=facade` (or `bunny`) one case, and `WALL_SDF_COST_RUNS=1` one run, e.g.
//! to read the process's peak memory with `/usr/bin/time -v` on the test binary.

use std::path::PathBuf;
use std::time::Instant;

use rainstain::mesh::{SdfGrid, SdfSettings, SparseSdf, TriMesh};
use rainstain::scene_build::object_meshes;
use rainstain_scene::Scene;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Builds `runs` times each way, alternating; prints medians and sizes.
fn report(what: &str, mesh: &TriMesh, cell_m: f32, h: f32, runs: usize) {
    let only = std::env::var("WALL_SDF_COST").unwrap_or_default();
    if only == "load" {
        return;
    }
    let settings = SdfSettings {
        cell_m: Some(cell_m),
        margin_m: 2.0 * h,
        ..Default::default()
    };
    let (mut dense_s, mut sparse_s) = (Vec::new(), Vec::new());
    let (mut dense, mut sparse) = (None, None);
    for _ in 0..runs {
        if only != "sparse" {
            let t = Instant::now();
            let grid = SdfGrid::build(mesh, &settings).unwrap();
            let packed = SparseSdf::from_grid(&grid, h + 2.0 * grid.cell_m);
            drop(grid);
            dense_s.push(t.elapsed().as_secs_f64());
            dense = Some(packed);
        }
        if only != "dense" {
            let t = Instant::now();
            let built = SparseSdf::build(mesh, &settings, h, 2.0).unwrap();
            sparse_s.push(t.elapsed().as_secs_f64());
            sparse = Some(built);
        }
    }
    for (how, times, sdf) in [
        ("dense + packing", dense_s, dense),
        ("direct sparse", sparse_s, sparse),
    ] {
        let Some(sdf) = sdf else { continue };
        let (kept, all) = sdf.brick_counts();
        eprintln!(
            "{what}, {how}: {:.2} mm nodes, dims {}; built in {:.2} s (median of {runs}: \
             {times:.2?}); {:.1} MB stored ({kept} of {all} bricks), the dense grid {:.1} MB",
            1e3 * sdf.cell_m,
            sdf.dims,
            median(times.clone()),
            sdf.memory_bytes() as f64 / 1e6,
            sdf.dense_bytes() as f64 / 1e6,
        );
    }
}

#[test]
#[ignore = "benchmark: run by name"]
fn wall_sdf_build_time_and_memory() {
    let case = std::env::var("WALL_SDF_COST_CASE").unwrap_or_default();
    let runs = std::env::var("WALL_SDF_COST_RUNS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(3);
    if case.is_empty() || case == "facade" {
        let scene = Scene::default_scene();
        let h = scene.sph.support_radius_m;
        let facade = object_meshes(&scene).unwrap().remove(0);
        report("facade", &facade, 0.5 * scene.sph.spacing_m, h, runs);
    }
    if !(case.is_empty() || case == "bunny") {
        return;
    }
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/models/stanford-bunny-closed.obj");
    if !path.is_file() {
        eprintln!("skipping the bunny: ../shared/models not found");
        return;
    }
    let mut bunny =
        Scene::from_path(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/bunny.ron"))
            .unwrap();
    bunny
        .apply_override(&format!("objects.0.shape.path={}", path.display()))
        .unwrap();
    let mesh = object_meshes(&bunny).unwrap().remove(0);
    // 5 mm particles, h = 2 spacings as the shipped scenes have it; nodes half the spacing.
    report("bunny, 5 mm particles", &mesh, 0.0025, 0.01, runs);
}
