//! A drop resting on a flat plate, with the shipped SPH and wall parameters: its contact angle
//! falls as the adhesion k_w rises (the README's table k_w → angle comes from this test).
//!
//! The angle is read from the drop as a spherical cap: its height H above the plate and the
//! radius a of its footprint (the first layer), tan(θ/2) = H/a, each padded by half a spacing
//! (a particle's own size) and averaged over the last 0.2 s. At 1 cm particles a 216-particle
//! drop released as a 6-particle cube spreads under gravity to about one layer at every k_w with
//! the shipped cohesion, so the angles are those of a puddle (10-16°) and coarse; their trend is
//! what is asserted.
//!
//! Run with `--nocapture` to see the numbers.

mod water_common;

use glam::Vec3;
use rainstain_mesh::Plane;
use rainstain_wall::Wall;
use water_common::*;

/// The contact angle (degrees), height (m) and footprint radius (m) of a 6 × 6 × 6 block
/// released on the plate y = 0 with adhesion `k_w`, after 0.8 s.
fn contact_angle(k_w: f32) -> (f32, f32, f32) {
    let mut scene = shipped_scene([-0.3, -0.05, -0.3], [0.3, 0.3, 0.3]);
    scene.wall.adhesion_k_w = k_w;
    let s = scene.sph.spacing_m;
    let mut app = app(&scene);
    let world = app.world_mut();
    world.spawn(Wall::analytic("plate", Plane::through(Vec3::ZERO, Vec3::Y)));
    spawn_points(world, &block(Vec3::new(0.0, 3.0 * s, 0.0), [6, 6, 6], s));
    run_until(world, 0.6);
    let (mut sum_h, mut sum_a, mut samples) = (0.0f64, 0.0f64, 0u32);
    while time(world) < 0.8 {
        rainstain::step(world).unwrap();
        let pts: Vec<Vec3> = particles(world).iter().map(|(p, _)| *p).collect();
        let centre = pts.iter().copied().sum::<Vec3>() / pts.len() as f32;
        let height = pts.iter().map(|p| p.y).fold(0.0f32, f32::max) + 0.5 * s;
        let foot = pts
            .iter()
            .filter(|p| p.y < 0.8 * s)
            .map(|p| Vec3::new(p.x - centre.x, 0.0, p.z - centre.z).length())
            .fold(0.0f32, f32::max)
            + 0.5 * s;
        sum_h += height as f64;
        sum_a += foot as f64;
        samples += 1;
    }
    assert_eq!(rainstain_wall::particles_inside(world), 0);
    let (h, a) = (
        (sum_h / samples as f64) as f32,
        (sum_a / samples as f64) as f32,
    );
    (2.0 * (h / a).atan().to_degrees(), h, a)
}

#[test]
fn the_contact_angle_falls_as_adhesion_rises() {
    let mut table = Vec::new();
    for k_w in [100.0, 1000.0, 10000.0, 40000.0] {
        let (theta, h, a) = contact_angle(k_w);
        eprintln!(
            "k_w = {k_w:>7}: contact angle {theta:5.1}° (height {:.1} mm, footprint radius {:.1} mm)",
            h * 1e3,
            a * 1e3
        );
        table.push((k_w, theta));
    }
    for w in table.windows(2) {
        assert!(
            w[1].1 < w[0].1,
            "the angle should fall as k_w rises: {table:?}"
        );
    }
    // With the shipped cohesion the drop spreads to about one layer at every k_w (measured:
    // 15.5° / 14.2° / 13.3° / 10.3°, a footprint of 78-108 mm radius): the angle falls, but from
    // a puddle, not from a bead. Strong adhesion spreads it clearly wider.
    assert!(table[3].1 < 0.85 * table[0].1, "{table:?}");
}
