//! The direct sparse build ([`SparseSdf::build`]) against the dense grid on the default facade
//! and the open Stanford bunny (skipped without the shared models): the same values where both
//! are exact, the same signs, left-out bricks never above the true distance; the same bricks
//! on 1 and 2 threads; and a 12 m wall the dense build refuses, with memory that follows its
//! area.

use std::time::Instant;

use glam::{UVec3, Vec3};
use rayon::prelude::*;
mod shipped;
use shipped::shipped_sloped;

use rainstain_mesh::{
    SdfGrid, SdfSettings, SparseSdf, TriMesh, box_mesh, facade, point_triangle_dist2,
};

/// The true unsigned distance from `p` to the mesh, by brute force (metres).
fn true_distance(mesh: &TriMesh, p: Vec3) -> f32 {
    (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.triangle(t);
            point_triangle_dist2(p, a, b, c)
        })
        .fold(f32::INFINITY, f32::min)
        .sqrt()
}

/// Whether every corner of the dense cell holding `p` is nearer than `band_m`.
fn cell_in_band(dense: &SdfGrid, p: Vec3, band_m: f32) -> bool {
    let g = ((p - dense.origin) / dense.cell_m).floor();
    if g.cmplt(Vec3::ZERO).any() {
        return false;
    }
    let c = g.as_uvec3();
    if c.cmpge(dense.dims - UVec3::ONE).any() {
        return false;
    }
    (0..8u32).all(|m| {
        let n = c + UVec3::new(m & 1, m >> 1 & 1, m >> 2 & 1);
        dense.node(n.x, n.y, n.z).abs() < band_m
    })
}

/// Compares the direct build with the dense one (exact over the whole band) at `n` points in
/// and a little around the box: returns `(in_band, sign_differences)`, asserting everything
/// else. `sign_ok(p)` says where a sign difference is allowed (an open mesh's hole).
fn compare(
    mesh: &TriMesh,
    dense: &SdfGrid,
    sparse: &SparseSdf,
    n: usize,
    sign_ok: impl Fn(Vec3) -> bool + Sync,
    what: &str,
) -> (usize, usize) {
    assert_eq!(
        (dense.origin, dense.cell_m, dense.dims),
        (sparse.origin, sparse.cell_m, sparse.dims),
        "{what}: same lattice"
    );
    let (lo, hi) = dense.bounds();
    let pad = Vec3::splat(4.0 * dense.cell_m);
    let pts = shipped::points(lo - pad, hi + pad, n, 1);
    let band = sparse.band_m;
    let results: Vec<(bool, bool)> = pts
        .par_iter()
        .map(|&p| {
            let (d, nd) = dense.distance_and_normal(p);
            let (s, ns) = sparse.distance_and_normal(p);
            let bound = sparse.distance_lower_bound(p);
            assert!(bound <= s, "{what} at {p}: lower bound {bound} above {s}");
            let in_band = cell_in_band(dense, p, band);
            if in_band {
                assert_eq!(
                    (d.to_bits(), nd.to_array().map(f32::to_bits)),
                    (s.to_bits(), ns.to_array().map(f32::to_bits)),
                    "{what} at {p}: dense {d} {nd}, sparse {s} {ns}"
                );
            }
            let sign_differs = (d < 0.0) != (s < 0.0);
            if sign_differs {
                assert!(sign_ok(p), "{what} at {p}: sign, dense {d}, sparse {s}");
            }
            let (blo, bhi) = sparse.bounds();
            if !sparse.brick_stored_at(p) && p.cmpge(blo).all() && p.cmple(bhi).all() {
                // A left-out brick: at least the band, never above the true distance.
                let t = true_distance(mesh, p);
                assert!(
                    s.abs() >= band && s.abs() <= t + 1e-6,
                    "{what} at {p}: left-out brick answers {s}, true distance {t}, band {band}"
                );
            }
            (in_band, sign_differs)
        })
        .collect();
    let in_band = results.iter().filter(|r| r.0).count();
    let differ = results.iter().filter(|r| r.1).count();
    let (kept, all) = sparse.brick_counts();
    eprintln!(
        "{what}: dims {}, {kept} of {all} bricks stored, {:.2} MB sparse vs {:.2} MB dense; \
         {in_band} of {n} points in band cells, {differ} signs differ",
        dense.dims,
        sparse.memory_bytes() as f64 / 1e6,
        sparse.dense_bytes() as f64 / 1e6
    );
    assert!(in_band > n / 50, "{what}: too few points near the surface");
    (in_band, differ)
}

/// The dense grid exact over the whole band (its own band reaching past it).
fn dense_exact(mesh: &TriMesh, settings: &SdfSettings, band_m: f32) -> SdfGrid {
    let cell = settings.cell_m.unwrap();
    SdfGrid::build(
        mesh,
        &SdfSettings {
            band_cells: (band_m / cell).ceil() + 2.0,
            ..settings.clone()
        },
    )
    .unwrap()
}

fn on_threads<T: Send>(n: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn the_direct_build_matches_the_dense_grid_on_the_facade() {
    let mesh = facade(&shipped_sloped());
    // The default scene's walls: h = 2 cm, margin 2h, band h + 2 nodes; 8 mm nodes keep the
    // test quick (the default is 5 mm).
    let settings = SdfSettings {
        cell_m: Some(0.008),
        margin_m: 0.04,
        ..Default::default()
    };
    let band = 0.02 + 2.0 * 0.008;
    let dense = dense_exact(&mesh, &settings, band);
    let sparse = SparseSdf::build(&mesh, &settings, band, 0.0).unwrap();
    // A closed mesh: no sign may differ.
    compare(&mesh, &dense, &sparse, 20_000, |_| false, "facade");
    // The same bricks whatever the thread count.
    let one = on_threads(1, || SparseSdf::build(&mesh, &settings, band, 0.0).unwrap());
    let two = on_threads(2, || SparseSdf::build(&mesh, &settings, band, 0.0).unwrap());
    assert!(
        one == sparse && two == sparse,
        "thread count changed the field"
    );
    // Packed from the dense grid, the field keeps fewer bricks (no half-diagonal margin).
    let packed = SparseSdf::from_grid(&dense, band);
    assert!(packed.brick_counts().0 <= sparse.brick_counts().0);
}

#[test]
fn the_direct_build_matches_the_dense_grid_on_the_open_bunny() {
    let Some(mesh) = shipped::bunny("stanford-bunny.obj") else {
        return;
    };
    let settings = SdfSettings {
        cell_m: Some(0.005),
        margin_m: 0.04,
        ..Default::default()
    };
    let band = 0.02 + 2.0 * 0.005;
    let dense = dense_exact(&mesh, &settings, band);
    let sparse = SparseSdf::build(&mesh, &settings, band, 0.0).unwrap();
    // Signs may differ only where the winding number is near ½ (across the holes: the octree
    // blocks of the two builds differ), never in the solid or out in the open.
    let tree = rainstain_mesh::WindingTree::new(
        (0..mesh.triangles.len())
            .map(|t| mesh.triangle(t))
            .collect(),
        2.0,
    );
    let (_, differ) = compare(
        &mesh,
        &dense,
        &sparse,
        20_000,
        |p| (tree.winding(p) - 0.5).abs() < 0.25,
        "open bunny",
    );
    assert!(differ < 20, "{differ} signs differ");
    assert!(sparse.memory_bytes() * 3 < sparse.dense_bytes() * 2);
}

/// An L of walls 0.3 m thick and 1 m high: 12 m along x and a 6 m return along z, with a sill
/// 3 cm thick standing 10 cm out of the long one.
fn walls_in_an_l() -> TriMesh {
    let long = box_mesh(Vec3::ZERO, Vec3::new(12.0, 1.0, 0.3));
    let back = box_mesh(Vec3::new(0.0, 0.0, 0.3), Vec3::new(0.3, 1.0, 6.0));
    let sill = box_mesh(Vec3::new(0.5, 0.5, 0.25), Vec3::new(11.5, 0.53, 0.4));
    TriMesh::merged("walls", &[long, back, sill])
}

#[test]
fn walls_too_large_for_the_dense_build_build_in_memory_that_follows_their_area() {
    let mesh = walls_in_an_l();
    let (h, cell) = (0.02, 0.005);
    let settings = SdfSettings {
        cell_m: Some(cell),
        margin_m: 2.0 * h,
        ..Default::default()
    };
    // The dense build refuses it: 2417 nodes along its length (and 6.3e8 in all).
    let e = SdfGrid::build(&mesh, &settings).unwrap_err().to_string();
    assert!(e.contains("more than 2048"), "{e}");
    let band = h + 2.0 * cell;
    let t = Instant::now();
    let sdf = SparseSdf::build(&mesh, &settings, band, 0.0).unwrap();
    let took = t.elapsed().as_secs_f64();
    let (kept, all) = sdf.brick_counts();
    // Memory from the area: a stored brick has a node within the band plus half a cell
    // diagonal of the surface, so it lies in the shell of that half-width plus a brick around
    // it: area × twice that (20 % more for the edges' and corners' share), 9³ nodes each, plus
    // 8 bytes per brick of the box for the table.
    let area: f32 = (0..mesh.triangles.len())
        .map(|t| 0.5 * mesh.double_area(t) as f32)
        .sum();
    let brick_m = 8.0 * cell;
    let shell_m = band + 0.87 * cell + brick_m;
    let bound_bricks = 1.2 * area * 2.0 * shell_m / brick_m.powi(3);
    let bound = (bound_bricks * 729.0 * 4.0) as usize + 8 * all;
    eprintln!(
        "L of walls: {:.1} m² at {} mm nodes, dims {}: built in {took:.2} s, {kept} of {all} \
         bricks stored, {:.1} MB (bound from the area {:.1} MB; dense {:.1} MB)",
        area,
        1e3 * cell,
        sdf.dims,
        sdf.memory_bytes() as f64 / 1e6,
        bound as f64 / 1e6,
        sdf.dense_bytes() as f64 / 1e6
    );
    assert!(
        sdf.memory_bytes() <= bound,
        "{} > {bound}",
        sdf.memory_bytes()
    );
    assert!(sdf.memory_bytes() * 10 < sdf.dense_bytes());
    // It is the walls: inside, in the sill, outside, and far out in the L's open corner.
    let d = |p: Vec3| sdf.distance_and_normal(p).0;
    // (Past the band the field answers a bound of at least the band, with the sign.)
    assert!(d(Vec3::new(6.0, 0.2, 0.15)) <= -band);
    assert!((d(Vec3::new(6.0, 0.515, 0.38)) + 0.015).abs() < 1e-4);
    assert!((d(Vec3::new(6.0, 0.2, 0.31)) - 0.01).abs() < 1e-4);
    assert!(d(Vec3::new(6.0, 0.7, 0.35)) >= band);
    assert!(d(Vec3::new(3.0, 0.5, 3.0)) >= band);
    assert!(d(Vec3::new(0.15, 0.5, 3.0)) < 0.0);
}

#[test]
fn a_field_too_large_is_refused_naming_the_mesh() {
    // 0.1 mm nodes over a 1 m sheet: gigabytes of bricks near its faces.
    let foil = TriMesh {
        name: "foil".into(),
        ..box_mesh(Vec3::ZERO, Vec3::new(1.0, 0.0002, 0.5))
    };
    let settings = SdfSettings {
        cell_m: Some(0.0001),
        margin_m: 0.04,
        ..Default::default()
    };
    let e = SparseSdf::build(&foil, &settings, 0.02, 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("mesh `foil`: SDF too large"), "{e}");
    assert!(e.contains("MB"), "{e}");
}
