//! Benchmark (ignored; run it by name): build time and memory of the walls' SDFs for the
//! default facade, `bunny.ron` as shipped (1 cm particles) and the bunny at 5 mm particles, at
//! 64 nodes and at the default node spacing (half the particle spacing), sparse against the
//! dense grid it is packed from.
//!
//! ```text
//! cargo test --release -p rainstain --test wall_sdf_cost -- --ignored --nocapture
//! ```

use std::path::PathBuf;
use std::time::Instant;

use rainstain::mesh::{SdfGrid, SdfSettings, SparseSdf, TriMesh, thinnest_part};
use rainstain::scene_build::object_meshes;
use rainstain_scene::Scene;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Builds the dense grid and packs it `runs` times; prints medians and sizes.
fn report(what: &str, mesh: &TriMesh, settings: &SdfSettings, h: f32, runs: usize) {
    let (mut build, mut pack, mut thin) = (Vec::new(), Vec::new(), Vec::new());
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let grid = SdfGrid::build(mesh, settings).unwrap();
        build.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let sparse = SparseSdf::from_grid(&grid, h + 2.0 * grid.cell_m);
        pack.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let found = thinnest_part(mesh, 2.0 * grid.cell_m);
        thin.push(t.elapsed().as_secs_f64());
        last = Some((grid.cell_m, grid.dims, sparse, found));
    }
    let (cell, dims, sparse, found) = last.unwrap();
    let (kept, all) = sparse.brick_counts();
    eprintln!(
        "{what}: {:.2} mm nodes, dims {dims}; dense build {:.2} s, packing {:.3} s, thin-part \
         probe {:.3} s (medians of {runs}); dense {:.1} MB, sparse {:.1} MB ({kept} of {all} \
         bricks); thinnest part under two nodes: {found:?}",
        1e3 * cell,
        median(build),
        median(pack),
        median(thin),
        sparse.dense_bytes() as f64 / 1e6,
        sparse.memory_bytes() as f64 / 1e6,
    );
}

#[test]
#[ignore = "benchmark: run by name"]
fn wall_sdf_build_time_and_memory() {
    let scene = Scene::default_scene();
    let h = scene.sph.support_radius_m;
    let facade = object_meshes(&scene).unwrap().remove(0);
    let at = |cell_m: Option<f32>, max_nodes: u32| SdfSettings {
        cell_m,
        max_nodes,
        margin_m: 2.0 * h,
        ..Default::default()
    };
    report("facade, sdf_nodes 64", &facade, &at(None, 64), h, 3);
    report(
        "facade, default",
        &facade,
        &at(Some(0.5 * scene.sph.spacing_m), 0),
        h,
        3,
    );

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
    let (spacing, h) = (bunny.sph.spacing_m, bunny.sph.support_radius_m);
    report("bunny.ron, sdf_nodes 64", &mesh, &at(None, 64), h, 3);
    report(
        "bunny.ron, default",
        &mesh,
        &at(Some(0.5 * spacing), 0),
        h,
        3,
    );
    // 5 mm particles, h = 2 spacings as the shipped scenes have it.
    let (spacing, h) = (0.005, 0.01);
    report(
        "bunny, 5 mm particles, sdf_nodes 64",
        &mesh,
        &at(None, 64),
        h,
        3,
    );
    report(
        "bunny, 5 mm particles, default",
        &mesh,
        &at(Some(0.5 * spacing), 0),
        h,
        1,
    );
}
