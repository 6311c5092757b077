//! Akinci surface tension with the shipped rain-scene coefficient: a cube of water in zero
//! gravity turns round, in a time that fits its capillary time √(ρR³/σ) for the σ measured
//! from the Laplace pressure of the rounded drop (Δp = 2σ/R).
//!
//! Run with `--nocapture` to see the numbers.

mod water_common;

use glam::Vec3;
use rainstain_scene::SurfaceTension;
use water_common::*;

/// The ratio of the smallest to the largest extent of the particle cloud from its centre, over
/// 300 directions (the hull's support function), each extent padded by half a spacing (the
/// particle's own size): 1 for a ball, 0.62 for the 6×6×6 cube at the start.
fn sphericity(points: &[Vec3], spacing: f32) -> f32 {
    let c = points.iter().copied().sum::<Vec3>() / points.len() as f32;
    let (mut lo, mut hi) = (f32::INFINITY, 0.0f32);
    let n = 300;
    for k in 0..n {
        // Fibonacci sphere directions.
        let z = 1.0 - 2.0 * (k as f32 + 0.5) / n as f32;
        let phi = k as f32 * 2.399_963;
        let r = (1.0 - z * z).sqrt();
        let u = Vec3::new(r * phi.cos(), r * phi.sin(), z);
        let extent = points
            .iter()
            .map(|p| (*p - c).dot(u))
            .fold(f32::MIN, f32::max);
        lo = lo.min(extent + 0.5 * spacing);
        hi = hi.max(extent + 0.5 * spacing);
    }
    lo / hi
}

#[test]
fn a_cube_of_water_in_zero_gravity_turns_round_in_its_capillary_time() {
    let mut scene = shipped_scene([-0.3, -0.3, -0.3], [0.3, 0.3, 0.3]);
    scene.sph.gravity_m_s2 = [0.0; 3];
    let SurfaceTension::Akinci { gamma } = scene.sph.surface_tension else {
        panic!("the shipped scene has Akinci surface tension");
    };
    let s = scene.sph.spacing_m;
    let rho0 = scene.sph.rest_density_kg_m3;
    let mut app = app(&scene);
    let world = app.world_mut();
    let cube = block(Vec3::ZERO, [6, 6, 6], s);
    let n = cube.len();
    spawn_points(world, &cube);
    let start = sphericity(&cube, s);
    let mut round_at = None;
    let mut trace = Vec::new();
    while time(world) < 1.5 {
        rainstain::step(world).unwrap();
        let pts: Vec<Vec3> = particles(world).iter().map(|(p, _)| *p).collect();
        let psi = sphericity(&pts, s);
        if round_at.is_none() && psi >= 0.9 {
            round_at = Some(time(world));
        }
        if world.resource::<rainstain_sph::SimClock>().step % 200 == 0 {
            trace.push((time(world), psi));
        }
    }
    let pts: Vec<Vec3> = particles(world).iter().map(|(p, _)| *p).collect();
    let end = sphericity(&pts, s);
    // The drop's radius from its volume (n particles of s³), and the Laplace pressure: the mean
    // pressure of the particles in its inner half.
    let radius = (3.0 * n as f32 * s * s * s / (4.0 * std::f32::consts::PI)).cbrt();
    let c = pts.iter().copied().sum::<Vec3>() / n as f32;
    let a = world.resource::<rainstain_sph::FluidArrays>();
    let inner: Vec<f32> = a
        .position
        .iter()
        .zip(&a.pressure)
        .filter(|(p, _)| (Vec3::from(**p) - c).length() < 0.5 * radius)
        .map(|(_, p)| *p)
        .collect();
    let p_in = inner.iter().sum::<f32>() / inner.len().max(1) as f32;
    let sigma = p_in * radius / 2.0;
    let t_cap = (rho0 * radius.powi(3) / sigma).sqrt();
    eprintln!(
        "gamma {gamma}: sphericity {start:.3} -> {end:.3}, >= 0.9 at {round_at:?} s; R = {radius:.4} m, \
         inner pressure {p_in:.2} Pa over {} particles -> sigma = {sigma:.3} N/m, capillary time \
         {t_cap:.3} s; trace {trace:.3?}",
        inner.len()
    );
    assert_eq!(particles(world).len(), n, "no particle lost");
    assert!(start < 0.7, "the start is a cube: {start}");
    assert!(end >= 0.9, "the drop is round at the end: {end}");
    let t = round_at.expect("it turned round") as f32;
    assert!(sigma > 0.0, "a Laplace pressure: {p_in} Pa");
    assert!(
        t > 0.1 * t_cap && t < 3.0 * t_cap,
        "rounding time {t} s against the capillary time {t_cap} s"
    );
}
