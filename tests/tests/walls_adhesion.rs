//! The paper's adhesion (k_w = 100 versus k_w = 10000, everything else the same) with Harada's
//! wall weights: a droplet under a ceiling, water down a 60° incline, water over a sphere.
//!
//! Everything but k_w is the shipped default scene's (`scenes/default.ron`: its SPH section with
//! the adaptive step and the surface tension, its wall drag, impact friction and film contact),
//! so the contrasts tested are those of the pictures.
//!
//! Run with `--nocapture` to see the numbers.

mod water_common;

use bevy_app::App;
use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain_mesh::Plane;
use rainstain_scene::{Shape, SphereShape};
use rainstain_sph::prelude::*;
use rainstain_wall::{Wall, WallStats, particles_inside};
use water_common::{box_object, shipped_scene};

const S: f32 = 0.01;
const H: f32 = 0.02;

/// The shipped scene with adhesion `k_w` in the domain `min..max`, with `objects`.
fn app(k_w: f32, min: [f32; 3], max: [f32; 3], objects: Vec<rainstain_scene::Object>) -> App {
    let mut scene = shipped_scene(min, max);
    assert_eq!((scene.sph.spacing_m, scene.sph.support_radius_m), (S, H));
    scene.wall.adhesion_k_w = k_w;
    scene.objects = objects;
    water_common::app(&scene)
}

/// Spawns a block of `n` lattice points in the frame (`u`, `v`, `w`) at `origin`, the first
/// layer at half a spacing along `v`.
fn spawn_block(world: &mut World, origin: Vec3, axes: [Vec3; 3], n: [u32; 3], vel: Vec3) -> usize {
    let mut count = 0;
    for i in 0..n[0] {
        for j in 0..n[1] {
            for k in 0..n[2] {
                let p = origin
                    + axes[0] * (i as f32 - (n[0] - 1) as f32 * 0.5) * S
                    + axes[1] * (j as f32 + 0.5) * S
                    + axes[2] * (k as f32 - (n[2] - 1) as f32 * 0.5) * S;
                world.spawn((FluidParticle, Position(p), Velocity(vel)));
                count += 1;
            }
        }
    }
    count
}

use water_common::{particles as positions_velocities, time};

/// The droplet under a ceiling: the time (s) until no particle is within h of it any more,
/// capped at `t_max`.
fn ceiling_attach_time(k_w: f32, t_max: f64) -> (f64, usize) {
    let mut app = app(k_w, [-0.2, -0.6, -0.2], [0.2, 0.05, 0.2], vec![]);
    let world = app.world_mut();
    // The ceiling y = 0, fluid below.
    world.spawn(Wall::analytic(
        "ceiling",
        Plane::through(Vec3::ZERO, -Vec3::Y),
    ));
    let n = spawn_block(
        world,
        Vec3::ZERO,
        [Vec3::X, -Vec3::Y, Vec3::Z],
        [6, 2, 6],
        Vec3::ZERO,
    );
    assert_eq!(n, 72);
    let mut in_contact = n;
    while time(world) < t_max {
        rainstain::step(world).expect("stable");
        in_contact = positions_velocities(world)
            .iter()
            .filter(|(p, _)| -p.y < H)
            .count();
        if in_contact == 0 {
            break;
        }
    }
    assert_eq!(particles_inside(world), 0);
    (time(world), in_contact)
}

#[test]
fn droplet_hangs_under_a_ceiling_only_with_strong_adhesion() {
    let (t_strong, touching) = ceiling_attach_time(10000.0, 1.0);
    let (t_weak, _) = ceiling_attach_time(100.0, 1.0);
    eprintln!(
        "ceiling: k_w = 10000 attached for {t_strong:.3} s ({touching} of 72 particles within h \
         at the end); k_w = 100 detached after {t_weak:.3} s"
    );
    assert!(
        t_strong >= 1.0 && touching > 0,
        "k_w = 10000 let go at {t_strong} s"
    );
    assert!(t_weak < 0.3, "k_w = 100 still attached at {t_weak} s");
}

/// Water released on a 60° incline: its mean speed along the slope (m/s) after `t` seconds.
fn incline_speed(k_w: f32, t: f64) -> (f32, f32) {
    let theta = 60f32.to_radians();
    let n = Vec3::new(-theta.sin(), theta.cos(), 0.0);
    let down = Vec3::new(-theta.cos(), -theta.sin(), 0.0);
    let mut app = app(k_w, [-1.0, -1.5, -0.2], [0.2, 0.1, 0.2], vec![]);
    let world = app.world_mut();
    world.spawn(Wall::analytic("incline", Plane::through(Vec3::ZERO, n)));
    spawn_block(world, Vec3::ZERO, [down, n, Vec3::Z], [6, 3, 6], Vec3::ZERO);
    while time(world) < t {
        rainstain::step(world).expect("stable");
    }
    assert_eq!(particles_inside(world), 0);
    let pv = positions_velocities(world);
    let speed = pv.iter().map(|(_, v)| v.dot(down)).sum::<f32>() / pv.len() as f32;
    let on_wall = pv.iter().filter(|(p, _)| p.dot(n) < H).count() as f32 / pv.len() as f32;
    (speed, on_wall)
}

#[test]
fn water_runs_slower_down_an_incline_with_strong_adhesion() {
    let t = 0.3;
    let (fast, wet_weak) = incline_speed(100.0, t);
    let (slow, wet_strong) = incline_speed(10000.0, t);
    let free = 9.81 * 60f32.to_radians().sin() * t as f32;
    eprintln!(
        "incline 60°, after {t} s: mean speed along the slope k_w = 100: {fast:.3} m/s \
         ({:.0}% within h), k_w = 10000: {slow:.3} m/s ({:.0}% within h); frictionless {free:.3}",
        wet_weak * 100.0,
        wet_strong * 100.0
    );
    assert!(fast > 0.0 && slow >= 0.0);
    assert!(
        slow < 0.95 * fast,
        "strong adhesion should slow the water: {slow} vs {fast}"
    );
}

/// Water dropped on the top of a sphere: per particle, the largest polar angle (degrees from
/// the top, about the centre) it reached while within h of the surface. Returns the median and
/// the 90th percentile over the particles that touched.
fn sphere_leave_angles(k_w: f32, t: f64) -> (f32, f32) {
    let r = 0.08;
    let mut sphere = box_object("sphere", [0.0; 3], [0.0; 3]);
    sphere.shape = Shape::Sphere(SphereShape {
        center: [0.0; 3],
        radius_m: r,
    });
    let mut app = app(k_w, [-0.3, -0.4, -0.3], [0.3, 0.3, 0.3], vec![sphere]);
    let world = app.world_mut();
    // A block sitting on the top, a little off the pole, pushed gently along +x.
    spawn_block(
        world,
        Vec3::new(0.02, r, 0.0),
        [Vec3::X, Vec3::Y, Vec3::Z],
        [5, 3, 5],
        Vec3::new(0.3, 0.0, 0.0),
    );
    let mut max_angle: std::collections::HashMap<Entity, f32> = Default::default();
    let mut q = world.query_filtered::<(Entity, &Position), With<FluidParticle>>();
    while time(world) < t {
        rainstain::step(world).expect("stable");
        for (e, p) in q.iter(world) {
            let dist = p.0.length() - r;
            if dist < H {
                let angle = (p.0.y / p.0.length()).clamp(-1.0, 1.0).acos().to_degrees();
                let m = max_angle.entry(e).or_insert(0.0);
                *m = m.max(angle);
            }
        }
    }
    assert_eq!(particles_inside(world), 0);
    assert_eq!(world.resource::<WallStats>().unresolved, 0);
    let mut a: Vec<f32> = max_angle.into_values().collect();
    assert!(!a.is_empty());
    a.sort_by(f32::total_cmp);
    (a[a.len() / 2], a[a.len() * 9 / 10])
}

#[test]
fn water_follows_a_sphere_further_round_with_strong_adhesion() {
    // 1 s: the wall drag (0.33 m/s down a wall) lets the water get round in about that time.
    let t = 1.0;
    let (weak_med, weak_p90) = sphere_leave_angles(100.0, t);
    let (strong_med, strong_p90) = sphere_leave_angles(10000.0, t);
    eprintln!(
        "sphere: angle from the top where the water leaves (median / 90th percentile): \
         k_w = 100: {weak_med:.1}° / {weak_p90:.1}°, k_w = 10000: {strong_med:.1}° / {strong_p90:.1}°"
    );
    assert!(
        strong_med > weak_med + 10.0,
        "strong adhesion should hold the water further round: {strong_med} vs {weak_med}"
    );
}
