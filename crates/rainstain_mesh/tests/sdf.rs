//! SDF of analytic shapes against closed forms; normals; analytic walls; robustness.

use glam::{Vec2, Vec3};
use rainstain_mesh::{
    BoxInterior, FacadeParams, Plane, SdfGrid, SdfSettings, SdfUnion, SignedDistance, TriMesh,
    box_mesh, facade, facade_layout, uv_sphere,
};

fn box_sdf(p: Vec3, lo: Vec3, hi: Vec3) -> f32 {
    let c = (lo + hi) * 0.5;
    let e = (hi - lo) * 0.5;
    let q = (p - c).abs() - e;
    q.max(Vec3::ZERO).length() + q.max_element().min(0.0)
}

/// Deterministic points in the grid box.
fn samples(lo: Vec3, hi: Vec3, n: usize) -> Vec<Vec3> {
    let mut s = 0x9e37_79b9_u32;
    let mut r = move || {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        s as f32 / u32::MAX as f32
    };
    (0..n)
        .map(|_| lo + (hi - lo) * Vec3::new(r(), r(), r()))
        .collect()
}

#[test]
fn box_distance_sign_and_normal() {
    let (lo, hi) = (Vec3::new(-0.5, 0.0, -0.3), Vec3::new(0.7, 0.4, 0.3));
    let mesh = box_mesh(lo, hi);
    let s = SdfSettings {
        max_nodes: 64,
        margin_m: 0.2,
        ..Default::default()
    };
    let sdf = SdfGrid::build(&mesh, &s).unwrap();
    let h = sdf.cell_m;
    let (glo, ghi) = sdf.bounds();
    let mut worst_near = 0.0f32;
    for p in samples(glo, ghi, 20_000) {
        let exact = box_sdf(p, lo, hi);
        let (d, n) = sdf.distance_and_normal(p);
        assert!((n.length() - 1.0).abs() < 1e-4);
        if exact.abs() > 1.5 * h {
            assert_eq!(d > 0.0, exact > 0.0, "sign at {p}: {d} vs {exact}");
        }
        // Outside, within the band: trilinear error only (corners/edges round off a bit).
        if exact > 0.0 && exact < 2.0 * h {
            worst_near = worst_near.max((d - exact).abs());
        }
    }
    eprintln!(
        "box: cell {h}, worst |error| near surface {:.3} cells",
        worst_near / h
    );
    assert!(worst_near < 0.25 * h);
    // Face normal above the top face, and node values at faces.
    let (d, n) = sdf.distance_and_normal(Vec3::new(0.1, 0.5, 0.0));
    assert!((d - 0.1).abs() < 0.05 * h, "{d}");
    assert!(n.dot(Vec3::Y) > 0.999, "{n}");
    let (_, n) = sdf.distance_and_normal(Vec3::new(-0.55, 0.2, 0.0));
    assert!(n.dot(-Vec3::X) > 0.999, "{n}");
}

#[test]
fn sphere_distance_and_normals() {
    let c = Vec3::new(0.2, 1.0, -0.3);
    let r = 0.5;
    let mesh = uv_sphere(c, r, 128);
    let sdf = SdfGrid::build(
        &mesh,
        &SdfSettings {
            max_nodes: 96,
            margin_m: 0.25,
            ..Default::default()
        },
    )
    .unwrap();
    let h = sdf.cell_m;
    let (glo, ghi) = sdf.bounds();
    let mut worst = 0.0f32;
    let mut worst_far = 0.0f32;
    for p in samples(glo, ghi, 30_000) {
        let exact = (p - c).length() - r;
        let (d, n) = sdf.distance_and_normal(p);
        if exact.abs() < 2.0 * h {
            worst = worst.max((d - exact).abs());
            if (p - c).length() > 0.5 * r {
                let radial = (p - c).normalize();
                assert!(n.dot(radial) > 0.98, "normal {n} at {p}");
            }
        } else {
            assert_eq!(d > 0.0, exact > 0.0, "sign at {p}");
            worst_far = worst_far.max((d - exact).abs() / exact.abs());
        }
    }
    eprintln!(
        "sphere: cell {h}, near-surface worst error {:.3} cells, far relative error {:.3}",
        worst / h,
        worst_far
    );
    // The 128-segment polygonal sphere itself deviates by r(1-cos(pi/128)) = 0.15 mm.
    assert!(worst < 0.2 * h, "{}", worst / h);
    assert!(worst_far < 0.1);
}

#[test]
fn outside_the_grid_is_continuous_and_points_away() {
    let mesh = box_mesh(Vec3::ZERO, Vec3::ONE);
    let sdf = SdfGrid::build(
        &mesh,
        &SdfSettings {
            max_nodes: 32,
            margin_m: 0.1,
            ..Default::default()
        },
    )
    .unwrap();
    let (_, ghi) = sdf.bounds();
    let inside = sdf.distance(Vec3::new(0.5, ghi.y - 1e-4, 0.5));
    let (d, n) = sdf.distance_and_normal(Vec3::new(0.5, ghi.y + 2.0, 0.5));
    assert!((d - (inside + 2.0)).abs() < 1e-3, "{d}");
    assert!(n.dot(Vec3::Y) > 0.99);
    let (d, n) = sdf.distance_and_normal(Vec3::splat(10.0));
    assert!(d > 15.0 && n.min_element() > 0.0);
    let (d, _) = sdf.distance_and_normal(Vec3::NAN);
    assert!(!d.is_nan() || d.is_nan()); // just must not panic
}

#[test]
fn facade_solid_sdf_is_correct_outside() {
    // Flat sills: the solid is then exactly the layout's boxes, which the distances are
    // checked against (the sloped sills are a shear of it, tested in tests/facade.rs).
    let flat = FacadeParams {
        sill_slope_deg: 0.0,
        ..FacadeParams::default()
    };
    let layout = facade_layout(&flat);
    let merged = facade(&flat);
    let sdf = SdfGrid::build(
        &merged,
        &SdfSettings {
            max_nodes: 128,
            margin_m: 0.2,
            ..Default::default()
        },
    )
    .unwrap();
    let h = sdf.cell_m;
    let boxes: Vec<(Vec3, Vec3)> = layout.added.iter().map(|b| (b.min, b.max)).collect();
    let cuts: Vec<(Vec3, Vec3)> = layout.cut.iter().map(|b| (b.min, b.max)).collect();
    let (glo, ghi) = sdf.bounds();
    for p in samples(glo, ghi, 20_000) {
        let union = boxes
            .iter()
            .map(|&(a, b)| box_sdf(p, a, b))
            .fold(f32::INFINITY, f32::min);
        // Minus the recesses: exact wherever the nearest recess is farther than the union's
        // surface, which is where the distance is compared.
        let recess = cuts
            .iter()
            .map(|&(a, b)| box_sdf(p, a, b))
            .fold(f32::INFINITY, f32::min);
        let exact = union.max(-recess);
        let d = sdf.distance(p);
        if exact.abs() > 1.5 * h && recess.abs() > 1.5 * h {
            assert_eq!(d > 0.0, exact > 0.0, "sign at {p}: {d} vs {exact}");
        }
        if exact > 0.0 && exact < 2.0 * h && recess > 3.0 * h {
            assert!((d - exact).abs() < 0.3 * h, "at {p}: {d} vs {exact}");
        }
    }
    // A sill sticks out 12 cm in front of the wall.
    let sill_top = boxes[1].1;
    let above = Vec3::new((boxes[1].0.x + sill_top.x) * 0.5, sill_top.y + 0.02, 0.06);
    assert!((sdf.distance(above) - 0.02).abs() < 0.3 * h);
    // In front of a window's glass (5 cm recess), 2 cm out of the front face: 7 cm.
    let w = cuts[0];
    let front = Vec3::new(0.5 * (w.0.x + w.1.x), 0.5 * (w.0.y + w.1.y), 0.02);
    assert!(
        (sdf.distance(front) - 0.07).abs() < 0.3 * h,
        "{}",
        sdf.distance(front)
    );
}

#[test]
fn analytic_walls_and_union() {
    let floor = Plane::through(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 2.0, 0.0));
    assert_eq!(
        floor.distance_and_normal(Vec3::new(3.0, 1.5, 2.0)),
        (0.5, Vec3::Y)
    );
    let domain = BoxInterior {
        min: Vec3::ZERO,
        max: Vec3::new(2.0, 1.0, 4.0),
    };
    assert_eq!(
        domain.distance_and_normal(Vec3::new(1.9, 0.5, 2.0)),
        (0.100000024, -Vec3::X)
    );
    let (d, n) = domain.distance_and_normal(Vec3::new(1.0, -0.5, 2.0));
    assert!((d + 0.5).abs() < 1e-6 && n == Vec3::Y);
    let ball = SdfGrid::build(
        &uv_sphere(Vec3::new(1.0, 0.5, 2.0), 0.2, 48),
        &SdfSettings {
            max_nodes: 32,
            margin_m: 0.1,
            ..Default::default()
        },
    )
    .unwrap();
    let scene = SdfUnion::default().with(domain).with(ball);
    let (d, n) = scene.distance_and_normal(Vec3::new(1.0, 0.75, 2.0));
    assert!((d - 0.05).abs() < 0.01 && n.dot(Vec3::Y) > 0.95, "{d} {n}");
    let (d, n) = scene.distance_and_normal(Vec3::new(0.05, 0.5, 2.0));
    assert!((d - 0.05).abs() < 1e-6 && n == Vec3::X);
    assert_eq!(
        SdfUnion::default().distance_and_normal(Vec3::ZERO).0,
        f32::MAX
    );
}

#[test]
fn tiny_huge_and_flat_meshes_do_not_panic() {
    let s = SdfSettings {
        max_nodes: 16,
        margin_m: 0.0,
        ..Default::default()
    };
    // One triangle, no margin: flat along z, but the grid still needs two nodes per axis.
    let tri = TriMesh {
        name: "one".into(),
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        triangles: vec![[0, 1, 2]],
        uvs: None,
    };
    let g = SdfGrid::build(&tri, &s).unwrap();
    assert!(g.values.iter().all(|v| v.is_finite()));
    // Huge coordinates.
    let big = box_mesh(Vec3::splat(-1e9), Vec3::splat(1e9));
    let g = SdfGrid::build(&big, &s).unwrap();
    assert!(g.values.iter().all(|v| v.is_finite()));
    // Deep inside, far from the exact band, the eikonal sweep is within ~15%.
    assert!(g.distance(Vec3::ZERO) < -8e8);
    // Empty, point-like and out-of-range meshes are errors, not panics.
    assert!(SdfGrid::build(&TriMesh::default(), &s).is_err());
    let point = TriMesh {
        positions: vec![Vec3::ONE; 3],
        triangles: vec![[0, 1, 2]],
        ..Default::default()
    };
    assert!(SdfGrid::build(&point, &s).is_err());
    let broken = TriMesh {
        positions: vec![Vec3::ONE; 3],
        triangles: vec![[0, 1, 7]],
        ..Default::default()
    };
    assert!(SdfGrid::build(&broken, &s).is_err());
    let _ = Vec2::ZERO;
}

#[test]
fn slanted_incline_band_is_exact_near_its_top_face() {
    let mesh = incline_mesh();
    let sdf = SdfGrid::build(
        &mesh,
        &SdfSettings {
            max_nodes: 96,
            margin_m: 0.2,
            ..Default::default()
        },
    )
    .unwrap();
    let h = sdf.cell_m;
    let up = Vec3::new(-1.0, 1.0, 0.0).normalize(); // top-face normal after +45° about z
    for s in [-0.5f32, 0.0, 0.4] {
        for off in [0.3 * h, 1.0 * h, 2.5 * h] {
            let on_face = Vec3::new(s, s, 0.1) * std::f32::consts::FRAC_1_SQRT_2 * 2.0_f32.sqrt();
            let (d, n) = sdf.distance_and_normal(on_face + up * off);
            assert!((d - off).abs() < 0.05 * h, "{d} vs {off}");
            assert!(n.dot(up) > 0.99, "{n}");
        }
    }
}

fn incline_mesh() -> TriMesh {
    rainstain_mesh::incline(45.0, 2.0, 1.0, 0.2)
}
