//! The facade is one solid: closed, no face buried inside another part, no coplanar
//! overlapping faces, windows recessed by the given depth, volume of the union minus recesses.

use glam::Vec3;
use rainstain_mesh::{BoxSolid, FacadeParams, NamedBox, TriMesh, facade, facade_layout};

mod shipped;
use shipped::shipped_sloped;

/// The shipped facade with flat sills: the box solid itself, which the layout checks below
/// compare against (the slope is a shear of it, tested on its own).
fn shipped() -> FacadeParams {
    FacadeParams {
        sill_slope_deg: 0.0,
        ..shipped_sloped()
    }
}

fn normal(m: &TriMesh, t: usize) -> Vec3 {
    let [a, b, c] = m.triangle(t);
    (b - a).cross(c - a).normalize()
}

/// Points inside triangle `t` (centroid and near each corner).
fn interior_points(m: &TriMesh, t: usize) -> [Vec3; 4] {
    let [a, b, c] = m.triangle(t);
    let w = |x: f32, y: f32, z: f32| a * x + b * y + c * z;
    [
        w(1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0),
        w(0.8, 0.1, 0.1),
        w(0.1, 0.8, 0.1),
        w(0.1, 0.1, 0.8),
    ]
}

/// True if `p` lies in the plane of triangle `t` and strictly inside it.
fn strictly_inside(m: &TriMesh, t: usize, p: Vec3) -> bool {
    let [a, b, c] = m.triangle(t);
    let n = (b - a).cross(c - a);
    if (p - a).dot(n.normalize()).abs() > 1e-6 {
        return false;
    }
    let side = |u: Vec3, v: Vec3| (v - u).cross(p - u).dot(n);
    let eps = 1e-9 * n.length_squared();
    side(a, b) > eps && side(b, c) > eps && side(c, a) > eps
}

fn check_one_solid(layout: &BoxSolid, m: &TriMesh) {
    assert!(m.is_watertight(), "not closed and manifold");
    assert_eq!(m.boundary_edges().len(), 0, "open edges");
    // Every face separates solid (just behind it) from empty (just in front): no face is buried
    // inside another part, none faces into the solid.
    let eps = 1e-4;
    for t in 0..m.triangles.len() {
        let n = normal(m, t);
        for p in interior_points(m, t) {
            assert!(
                layout.contains(p - n * eps),
                "face {t} at {p}: nothing behind it"
            );
            assert!(!layout.contains(p + n * eps), "face {t} at {p} is buried");
        }
    }
    // No two faces overlap in one plane (same or opposite orientation).
    for t in 0..m.triangles.len() {
        for u in 0..m.triangles.len() {
            if t != u && normal(m, t).cross(normal(m, u)).length() < 1e-6 {
                for p in interior_points(m, u) {
                    assert!(
                        !strictly_inside(m, t, p),
                        "faces {t} and {u} overlap at {p}"
                    );
                }
            }
        }
    }
}

/// Volume of the union minus the recesses, counted independently of the mesher: the wall, the
/// parts of sills / ledges / cornice outside the wall, minus the recesses (which the layout
/// keeps inside the wall and clear of the other parts).
fn expected_volume(layout: &BoxSolid) -> f64 {
    let wall = &layout.added[0];
    assert_eq!(wall.name, "wall");
    let outside = |b: &NamedBox| -> f64 {
        let inter_min = b.min.max(wall.min);
        let inter_max = b.max.min(wall.max);
        let d = (inter_max - inter_min).max(Vec3::ZERO).as_dvec3();
        b.volume() - d.x * d.y * d.z
    };
    wall.volume() + layout.added[1..].iter().map(outside).sum::<f64>()
        - layout.cut.iter().map(NamedBox::volume).sum::<f64>()
}

#[test]
fn shipped_and_default_facades_are_one_solid() {
    for p in [
        shipped(),
        FacadeParams {
            sill_slope_deg: 0.0,
            ..FacadeParams::default()
        },
    ] {
        let layout = facade_layout(&p);
        let m = facade(&p);
        check_one_solid(&layout, &m);
        let v = m.signed_volume();
        let want = expected_volume(&layout);
        assert!((v - want).abs() < 1e-6 * want, "volume {v} vs {want}");
        // Vertices are shared: a closed mesh of quads has V - E + F = 2 (one genus-0 solid).
        let euler = m.positions.len() as i64 - (3 * m.triangles.len() / 2) as i64
            + m.triangles.len() as i64;
        assert_eq!(euler, 2, "one solid without handles");
    }
}

#[test]
fn windows_are_recessed_by_the_given_depth() {
    let p = shipped();
    let layout = facade_layout(&p);
    let m = facade(&p);
    let windows: Vec<&NamedBox> = layout
        .cut
        .iter()
        .filter(|b| b.name.starts_with("window_"))
        .collect();
    assert_eq!(windows.len(), 4);
    for w in windows {
        // The faces looking out (+z) over the window's opening all lie at z = -recess and
        // cover the opening exactly.
        let mut area = 0.0;
        for t in 0..m.triangles.len() {
            let c = interior_points(&m, t)[0];
            let inside = c.x > w.min.x && c.x < w.max.x && c.y > w.min.y && c.y < w.max.y;
            if inside && normal(&m, t).z > 0.99 {
                assert!(
                    (c.z + p.window_recess).abs() < 1e-6,
                    "{}: glass at z = {}",
                    w.name,
                    c.z
                );
                area += 0.5 * m.double_area(t);
            }
        }
        let want = (p.window.x * p.window.y) as f64;
        assert!(
            (area - want).abs() < 1e-6,
            "{}: {area} m² vs {want}",
            w.name
        );
    }
    // Without a recess the front face is flat over the windows.
    let flat = facade(&FacadeParams {
        window_recess: 0.0,
        ..shipped()
    });
    check_one_solid(
        &facade_layout(&FacadeParams {
            window_recess: 0.0,
            ..shipped()
        }),
        &flat,
    );
    assert!(flat.signed_volume() > m.signed_volume());
}

#[test]
fn old_overlapping_boxes_would_fail_the_checks() {
    // The check is not vacuous: a wall and a ledge as two boxes that share the side planes.
    let layout = BoxSolid {
        added: vec![
            NamedBox::new("wall", Vec3::new(-1.0, 0.0, -0.2), Vec3::new(1.0, 2.0, 0.0)),
            NamedBox::new(
                "ledge",
                Vec3::new(-1.0, 0.9, -0.1),
                Vec3::new(1.0, 1.0, 0.1),
            ),
        ],
        cut: vec![],
    };
    let boxes = TriMesh::merged(
        "boxes",
        &layout
            .added
            .iter()
            .map(|b| rainstain_mesh::box_mesh(b.min, b.max))
            .collect::<Vec<_>>(),
    );
    let r = std::panic::catch_unwind(|| check_one_solid(&layout, &boxes));
    assert!(r.is_err());
    check_one_solid(&layout, &layout.mesh("solid"));
}

#[test]
fn sloped_sills_fall_towards_their_front_edge_and_stay_one_solid() {
    let p = shipped_sloped();
    let flat = facade(&shipped());
    let m = facade(&p);
    assert!(m.is_watertight(), "not closed and manifold");
    assert_eq!(m.boundary_edges().len(), 0, "open edges");
    assert_eq!(m.triangles, flat.triangles, "a shear: same topology");
    // The volume lost is the wedge above each tilted top: over the window from the glass to the
    // front edge, over the overhangs from the wall face on.
    let fall = f64::from(p.sill_slope_deg.to_radians().tan());
    let (r, d) = (f64::from(p.window_recess), f64::from(p.sill_depth));
    let (w, oh) = (f64::from(p.window.x), f64::from(p.sill_overhang));
    let per_sill = fall * (0.5 * (d + r) * (d + r) * w + (0.5 * d * d + r * d) * 2.0 * oh);
    let sills = f64::from(p.rows * p.columns);
    let lost = flat.signed_volume() - m.signed_volume();
    assert!(
        (lost - sills * per_sill).abs() < 1e-3 * sills * per_sill,
        "lost {lost} m³, wedges {} m³",
        sills * per_sill
    );
    // Every face that was a sill top now looks up and out, 10° off vertical.
    let mut tops = 0;
    for t in 0..m.triangles.len() {
        let (a, b) = (normal(&flat, t), normal(&m, t));
        if a.y > 0.99 && b.y < 0.999 {
            tops += 1;
            assert!(b.z > 0.0, "falls towards the front");
            assert!(
                (b.y.acos().to_degrees() - p.sill_slope_deg).abs() < 0.01,
                "{b}"
            );
        }
    }
    assert!(tops >= 4 * 2, "{tops} tilted faces");
}
