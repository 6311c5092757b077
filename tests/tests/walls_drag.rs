//! Water sliding down a vertical wall with the shipped parameters reaches a terminal speed set
//! by the wall drag, and that speed does not depend on the time step: halving the Courant
//! number changes it by at most 5 %.
//!
//! Run with `--nocapture` to see the numbers.

mod water_common;

use glam::Vec3;
use water_common::*;

/// Mean downward speed (m/s) of `points` released on the face x = 0 of a vertical wall,
/// averaged over the particles still within 2 cm of the wall and over t ∈ [0.3, 0.6] s; and
/// the fraction of those particles at the end.
fn terminal_speed(points: &[Vec3], halve: bool) -> (f32, f32) {
    let mut scene = shipped_scene([-0.15, -0.05, -0.2], [0.2, 0.95, 0.2]);
    scene
        .objects
        .push(box_object("wall", [-0.1, 0.0, -0.15], [0.0, 0.9, 0.15]));
    if halve {
        halve_courant(&mut scene);
    }
    let mut app = app(&scene);
    let world = app.world_mut();
    spawn_points(world, points);
    run_until(world, 0.3);
    let (mut sum, mut samples) = (0.0f64, 0usize);
    let mut on_wall = 0;
    while time(world) < 0.6 {
        rainstain::step(world).unwrap();
        let dt = world.resource::<rainstain_sph::SimClock>().dt_s as f64;
        let pv = particles(world);
        let near: Vec<_> = pv.iter().filter(|(p, _)| p.x < 0.02).collect();
        on_wall = near.len();
        if !near.is_empty() {
            let v = near.iter().map(|(_, v)| -v.y as f64).sum::<f64>() / near.len() as f64;
            sum += v * dt;
            samples += 1;
        }
    }
    assert!(samples > 0);
    assert_eq!(rainstain_wall::particles_inside(world), 0);
    ((sum / 0.3) as f32, on_wall as f32 / points.len() as f32)
}

fn check(what: &str, points: &[Vec3]) {
    let (v, on) = terminal_speed(points, false);
    let (v_half, on_half) = terminal_speed(points, true);
    let change = (v_half / v - 1.0).abs();
    eprintln!(
        "{what}: terminal speed {v:.4} m/s (Courant 0.4), {v_half:.4} m/s (0.2): {:.1} % apart; \
         on the wall {:.0} % / {:.0} %",
        change * 100.0,
        on * 100.0,
        on_half * 100.0
    );
    assert!(on > 0.9 && on_half > 0.9, "the water left the wall");
    // It slides (not stuck) but far below free fall (3 m/s after 0.3 s).
    assert!(v > 0.02 && v < 1.0, "terminal speed {v} m/s");
    assert!(
        change <= 0.05,
        "terminal speed changes by {:.1} %",
        change * 100.0
    );
}

#[test]
fn a_particle_on_a_vertical_wall_slides_at_a_terminal_speed_independent_of_dt() {
    check("one particle", &[Vec3::new(0.004, 0.8, 0.0)]);
}

#[test]
fn a_small_drop_on_a_vertical_wall_slides_at_a_terminal_speed_independent_of_dt() {
    let drop = block(Vec3::new(0.01, 0.8, 0.0), [2, 3, 3], 0.01);
    check("18-particle drop (two layers)", &drop);
}
