//! The narrow-band [`SparseSdf`] against the dense [`SdfGrid`] it is made from, on the default
//! facade and the Stanford bunny (skipped without the shared models), and the thin-part probe.

use glam::Vec3;
mod shipped;
use shipped::shipped_sloped;

use rainstain_mesh::{SdfGrid, SdfSettings, SparseSdf, TriMesh, box_mesh, facade, thinnest_part};

/// Inside the band the two agree bit for bit; outside, the sign agrees and |d| ≥ band.
/// Returns how many points fell in the band.
fn agree(dense: &SdfGrid, sparse: &SparseSdf, what: &str) -> usize {
    let (lo, hi) = dense.bounds();
    // A little outside the node box too, where both extend the field the same way.
    let pad = Vec3::splat(4.0 * dense.cell_m);
    let mut in_band = 0;
    for p in shipped::points(lo - pad, hi + pad, 200_000, 0) {
        let (d, n) = dense.distance_and_normal(p);
        let (s, m) = sparse.distance_and_normal(p);
        let bound = sparse.distance_lower_bound(p);
        assert!(
            bound <= s,
            "{what} at {p}: lower bound {bound} above the distance {s}"
        );
        if d.abs() < sparse.band_m {
            in_band += 1;
            assert_eq!(
                (d.to_bits(), n.to_array().map(f32::to_bits)),
                (s.to_bits(), m.to_array().map(f32::to_bits)),
                "{what} at {p}: dense {d} {n}, sparse {s} {m}"
            );
        } else {
            assert_eq!(
                d < 0.0,
                s < 0.0,
                "{what} at {p}: sign, dense {d}, sparse {s}"
            );
            assert!(
                s.abs() >= sparse.band_m,
                "{what} at {p}: |{s}| < band {}",
                sparse.band_m
            );
            assert!((m.length() - 1.0).abs() < 1e-3, "{what} at {p}: normal {m}");
        }
    }
    let (kept, all) = sparse.brick_counts();
    eprintln!(
        "{what}: dims {}, {kept} of {all} bricks kept, {:.2} MB sparse vs {:.2} MB dense, \
         {in_band} of 200000 points in the band",
        dense.dims,
        sparse.memory_bytes() as f64 / 1e6,
        sparse.dense_bytes() as f64 / 1e6
    );
    assert!(
        in_band > 1000,
        "{what}: too few points near the surface to test"
    );
    in_band
}

/// The facade of `scenes/default.ron`.
fn default_facade() -> TriMesh {
    facade(&shipped_sloped())
}

#[test]
fn sparse_matches_dense_on_the_facade() {
    let mesh = default_facade();
    // The default scene's walls: 1 cm particles, h = 2 cm, margin 2h, band h + 2 nodes; 8 mm
    // nodes keep the test quick (the default is 5 mm).
    let settings = SdfSettings {
        cell_m: Some(0.008),
        margin_m: 0.04,
        ..Default::default()
    };
    let dense = SdfGrid::build(&mesh, &settings).unwrap();
    let sparse = SparseSdf::from_grid(&dense, 0.02 + 2.0 * 0.008);
    agree(&dense, &sparse, "facade");
    // No memory bound here: at 8 mm nodes nearly every brick of the facade's box is near its
    // surface (at the default 5 mm: 22.5 MB sparse, 25.9 MB dense, `sdf_lookup_bench`).
}

/// The bound that lets a query skip a wall: never above the distance, anywhere around the
/// facade (near its SDF box, where the bound is −∞ or barely positive, and a metre out, where
/// it must be nearly the distance to be of use).
#[test]
fn the_lower_bound_is_below_the_distance_and_close_to_it_far_out() {
    let mesh = default_facade();
    let settings = SdfSettings {
        cell_m: Some(0.008),
        margin_m: 0.04,
        ..Default::default()
    };
    let sparse = SparseSdf::from_grid(&SdfGrid::build(&mesh, &settings).unwrap(), 0.036);
    let (lo, hi) = sparse.bounds();
    let far = Vec3::splat(1.0);
    let mut outside = 0;
    for p in shipped::points(lo - far, hi + far, 100_000, 0) {
        let (d, _) = sparse.distance_and_normal(p);
        let bound = sparse.distance_lower_bound(p);
        assert!(
            bound <= d,
            "at {p}: lower bound {bound} above the distance {d}"
        );
        let out = (p - p.clamp(lo, hi)).length();
        if out > 0.5 {
            outside += 1;
            // Outside, every answer is a face's value plus the distance to the box, and every
            // face is at least the margin (4 cm) from the closed mesh: the bound is at least
            // the distance to the box, which is what lets a far wall be skipped.
            assert!(
                bound >= out,
                "at {p}: bound {bound}, {out} m outside the box"
            );
        } else if out == 0.0 {
            assert_eq!(bound, f32::NEG_INFINITY);
        }
    }
    assert!(outside > 10_000, "{outside} points far out");
}

#[test]
fn sparse_matches_dense_on_the_bunny() {
    let Some(mesh) = shipped::bunny("stanford-bunny-closed.obj") else {
        return;
    };
    let settings = SdfSettings {
        cell_m: Some(0.005),
        margin_m: 0.04,
        ..Default::default()
    };
    let dense = SdfGrid::build(&mesh, &settings).unwrap();
    let sparse = SparseSdf::from_grid(&dense, 0.02 + 2.0 * 0.005);
    agree(&dense, &sparse, "bunny");
    // Memory follows the surface: the bunny's box is mostly far from it.
    assert!(sparse.memory_bytes() * 3 < sparse.dense_bytes() * 2);
}

#[test]
fn a_slab_of_one_and_a_half_nodes_is_found_and_thick_parts_are_not() {
    let node = 0.005;
    let slab = box_mesh(Vec3::ZERO, Vec3::new(0.5, 1.5 * node, 0.4));
    let thin = thinnest_part(&slab, 2.0 * node).expect("the slab is thinner than two nodes");
    assert!(
        (thin.thickness_m - 1.5 * node).abs() < 1e-5,
        "{}",
        thin.thickness_m
    );
    // A 3-node slab passes.
    let slab = box_mesh(Vec3::ZERO, Vec3::new(0.5, 3.0 * node, 0.4));
    assert_eq!(thinnest_part(&slab, 2.0 * node), None);
    // The default facade is a union of overlapping boxes: its overlaps are not thin parts, and
    // its thinnest part (a sill, 2.3 cm over a 10 cm patch, measured) passes at the default
    // 5 mm nodes.
    let f = default_facade();
    assert_eq!(thinnest_part(&f, 2.0 * node), None);
    let sill = thinnest_part(&f, 0.1).expect("parts thinner than 10 cm");
    eprintln!("facade's thinnest part: {sill:?}");
    assert!(
        sill.thickness_m > 0.015 && sill.thickness_m < 0.05,
        "{sill:?}"
    );
}
