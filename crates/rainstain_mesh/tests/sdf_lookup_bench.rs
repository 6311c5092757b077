//! Benchmark (ignored; run it by name): lookups in the dense [`SdfGrid`] against its
//! [`SparseSdf`] on the default facade at the default 5 mm nodes, medians of alternating
//! runs, so that the ratio means something on a loaded machine.
//!
//! ```text
//! cargo test --release -p rainstain_mesh --test sdf_lookup_bench -- --ignored --nocapture
//! ```

use std::hint::black_box;
use std::time::Instant;

use glam::Vec3;
use rainstain_mesh::{SdfGrid, SdfSettings, SignedDistance, SparseSdf, facade};

mod shipped;
use shipped::shipped_sloped;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Nanoseconds per lookup over `points`.
fn time(sdf: &dyn SignedDistance, points: &[Vec3]) -> f64 {
    let t = Instant::now();
    let mut acc = 0.0f32;
    for &p in points {
        let (d, n) = sdf.distance_and_normal(black_box(p));
        acc += d + n.x;
    }
    black_box(acc);
    t.elapsed().as_secs_f64() * 1e9 / points.len() as f64
}

#[test]
#[ignore = "benchmark: run by name"]
fn sdf_lookup_dense_vs_sparse() {
    let mesh = facade(&shipped_sloped());
    let (h, cell) = (0.02, 0.005);
    let settings = SdfSettings {
        cell_m: Some(cell),
        margin_m: 2.0 * h,
        ..Default::default()
    };
    let t = Instant::now();
    let dense = SdfGrid::build(&mesh, &settings).unwrap();
    let build_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let sparse = SparseSdf::from_grid(&dense, h + 2.0 * cell);
    let pack_s = t.elapsed().as_secs_f64();
    eprintln!(
        "facade at {cell} m: dims {}, dense build {build_s:.2} s, packing {pack_s:.3} s, \
         {:.1} MB dense, {:.1} MB sparse",
        dense.dims,
        sparse.dense_bytes() as f64 / 1e6,
        sparse.memory_bytes() as f64 / 1e6
    );
    // Particle-like points: half of them within 2h of the surface, sorted by their cell of
    // edge h as a step's particles are (neighbouring queries are close in memory).
    let (lo, hi) = dense.bounds();
    let mut s: u64 = 1;
    let mut r = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    let mut points = Vec::with_capacity(2_000_000);
    while points.len() < 2_000_000 {
        let p = lo + (hi - lo) * Vec3::new(r(), r(), r());
        if points.len() % 2 == 0 || dense.distance(p).abs() < 2.0 * h {
            points.push(p);
        }
    }
    let key = |p: &Vec3| {
        let c = ((*p - lo) / h).as_uvec3();
        (c.z, c.y, c.x)
    };
    points.sort_by_key(key);
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for _ in 0..9 {
        a.push(time(&dense, &points));
        b.push(time(&sparse, &points));
    }
    let (a, b) = (median(a), median(b));
    eprintln!(
        "lookup medians of 9: dense {a:.1} ns, sparse {b:.1} ns, sparse / dense {:.2}",
        b / a
    );
}
