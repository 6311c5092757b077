//! The Stanford bunny from the shared test models: SDF build time and the sign of the open
//! scan (5 holes in its base) against the capped copy. Skips when the models are absent.

use std::path::PathBuf;
use std::time::Instant;

use glam::{UVec3, Vec3};
use rainstain_mesh::{LoadSettings, SdfGrid, SdfSettings, TriMesh, load_obj, point_segment_dist2};

fn models() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/models");
    if dir.join("stanford-bunny.obj").is_file() && dir.join("stanford-bunny-closed.obj").is_file() {
        Some(dir)
    } else {
        eprintln!("skipping: ../shared/models not found");
        None
    }
}

fn load(path: PathBuf) -> TriMesh {
    let (mut meshes, report) = load_obj(
        &path,
        &LoadSettings {
            merge: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(report.degenerate_dropped, 0);
    meshes.remove(0)
}

fn settings(n: u32) -> SdfSettings {
    SdfSettings {
        max_nodes: n,
        margin_m: 0.01,
        ..Default::default()
    }
}

#[test]
fn bunny_sdf_build_time() {
    let Some(dir) = models() else { return };
    let bunny = load(dir.join("stanford-bunny.obj"));
    for n in [64, 128] {
        let t = Instant::now();
        let sdf = SdfGrid::build(&bunny, &settings(n)).unwrap();
        let secs = t.elapsed().as_secs_f64();
        eprintln!(
            "bunny ({} triangles) SDF at {n} max nodes, dims {}: {secs:.3} s",
            bunny.triangles.len(),
            sdf.dims
        );
    }
}

/// Nodes within `radius` of any hole-boundary edge (edges used by one triangle).
fn near_holes(mesh: &TriMesh, sdf: &SdfGrid, radius: f32) -> Vec<bool> {
    let d = sdf.dims;
    let mut mark = vec![false; (d.x * d.y * d.z) as usize];
    let edges = mesh.boundary_edges();
    assert!(!edges.is_empty());
    for [a, b] in edges {
        let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
        let to_grid = |p: Vec3| (p - sdf.origin) / sdf.cell_m;
        let r = radius / sdf.cell_m;
        let lo = (to_grid(pa.min(pb)) - r).floor().max(Vec3::ZERO).as_uvec3();
        let hi = (to_grid(pa.max(pb)) + r)
            .ceil()
            .as_uvec3()
            .min(d - UVec3::ONE);
        for k in lo.z..=hi.z {
            for j in lo.y..=hi.y {
                for i in lo.x..=hi.x {
                    let p = sdf.node_position(i, j, k);
                    if point_segment_dist2(p, pa, pb) <= radius * radius {
                        mark[(i + d.x * (j + d.y * k)) as usize] = true;
                    }
                }
            }
        }
    }
    mark
}

#[test]
fn open_bunny_sign_matches_closed_bunny() {
    let Some(dir) = models() else { return };
    let open = load(dir.join("stanford-bunny.obj"));
    let closed = load(dir.join("stanford-bunny-closed.obj"));
    assert!(closed.is_watertight() && !open.is_watertight());
    for n in [64, 128] {
        // Same bounds (the caps add no vertices), so both grids coincide node for node.
        let a = SdfGrid::build(&open, &settings(n)).unwrap();
        let b = SdfGrid::build(&closed, &settings(n)).unwrap();
        assert_eq!((a.origin, a.dims, a.cell_m), (b.origin, b.dims, b.cell_m));
        let h = 2.0 * a.cell_m;
        let near = near_holes(&open, &a, 2.0 * h);
        let (mut total, mut agree, mut inside) = (0usize, 0usize, 0usize);
        for (idx, (&da, &db)) in a.values.iter().zip(&b.values).enumerate() {
            if near[idx] {
                continue;
            }
            total += 1;
            agree += usize::from((da < 0.0) == (db < 0.0));
            inside += usize::from(db < 0.0);
        }
        let pct = 100.0 * agree as f64 / total as f64;
        eprintln!(
            "bunny sign agreement at {n}: {pct:.4}% of {total} nodes farther than 2h from holes \
             ({} disagree, {inside} inside)",
            total - agree
        );
        assert!(pct > 99.9, "{pct}");
        assert!(inside > total / 50);
    }
}
