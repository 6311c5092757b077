//! A water column at rest, with the shipped SPH parameters (`scenes/default.ron`), held by the
//! domain box's walls and by SDF walls (box objects on the ground plane, as scenes build them).
//!
//! What the physics gives: Müller's symmetric pressure force (METHOD.md),
//! `−Σ m (p_i + p_j)/(2 ρ_j) ∇W`, is half the SPH gradient of a smooth pressure field in the
//! bulk (`Σ m/ρ_j p_j ∇W ≈ ∇p` while `Σ m/ρ_j p_i ∇W ≈ 0`), so a column at rest needs
//! `dp/dy = −2 ρ0 g`, and the equation of state p = k (ρ − ρ0) then gives a density excess of
//! `2 g depth / k` at the bottom: the effective speed of sound is √(k/2), not √k. The test asserts
//! that profile (within 12 %) below the free surface and away from the side walls, where the
//! kernel is whole; next to an SDF wall the shipped adhesion (k_w 40000) packs the water more.
//!
//! Run with `--nocapture` to see the profile.

mod water_common;

use bevy_app::App;
use glam::Vec3;
use rainstain::prelude::*;
use water_common::*;

/// The column: `N_SIDE` × `N_SIDE` × `N_HIGH` particles at the shipped spacing.
const N_SIDE: u32 = 12;
const N_HIGH: u32 = 24;

/// Pressure (Pa), height above the floor (m), density error and distance to the nearest side
/// wall (m) of every particle, after settling.
struct Column {
    samples: Vec<(f32, f32, f32, f32)>,
    max_density_error: f32,
    spacing: f32,
    support: f32,
    k: f32,
    rho0: f32,
    g: f32,
    /// dp/dy over the interior, Pa/m, averaged over the reads.
    mean_slope: f64,
    /// [`gradient_consistency`], averaged over the reads.
    consistency: f64,
}

/// Settles for `seconds`, then reads the column every step for `average_s` more and averages
/// the pressure gradient over those reads (the column rings with small pressure waves).
fn settle(mut app: App, floor_y: f32, side_m: f32, seconds: f64, average_s: f64) -> Column {
    let world = app.world_mut();
    run_until(world, seconds);
    let params = world.resource::<SphParams>().clone();
    let (mut slope_sum, mut reads) = (0.0f64, 0usize);
    let (mut consistency_sum, mut consistency_reads) = (0.0f64, 0usize);
    let mut column = None;
    while time(world) < seconds + average_s {
        rainstain::step(world).expect("stable");
        let c = read(world.resource::<FluidArrays>(), &params, floor_y, side_m);
        let inner = interior(&c);
        slope_sum += pressure_slope(&inner);
        // O(N²): every 25th read is plenty, the lattice barely moves.
        if reads % 25 == 0 {
            consistency_sum += gradient_consistency(world.resource::<FluidArrays>(), &c, &params);
            consistency_reads += 1;
        }
        reads += 1;
        column = Some(c);
    }
    assert_eq!(
        world.resource::<ParticleCounters>().left_domain,
        0,
        "no particle escapes"
    );
    let mut c = column.expect("at least one read");
    c.mean_slope = slope_sum / reads as f64;
    c.consistency = consistency_sum / consistency_reads as f64;
    c
}

/// The column as it is now.
fn read(arrays: &FluidArrays, params: &SphParams, floor_y: f32, side_m: f32) -> Column {
    let rho0 = params.rest_density_kg_m3;
    let samples = arrays
        .position
        .iter()
        .zip(&arrays.pressure)
        .zip(&arrays.density)
        .map(|((x, &p), &rho)| {
            let to_side = x.x.min(side_m - x.x).min(x.z).min(side_m - x.z);
            (p, x.y - floor_y, (rho - rho0) / rho0, to_side)
        })
        .collect();
    Column {
        samples,
        max_density_error: rainstain_sph::stats::density_error(arrays, params).max,
        spacing: params.spacing_m,
        support: params.support_radius_m,
        k: params.stiffness_k,
        rho0,
        g: -params.gravity_m_s2.y,
        mean_slope: 0.0,
        consistency: 0.0,
    }
}

/// The discrete gradient operator applied to f(x) = y, `Σ_j m/ρ_j (y_j − y_i) ∇_y W_spiky`, over
/// the interior particles: 1 for a perfect kernel, a few per cent less at h = 2 spacings.
fn gradient_consistency(arrays: &FluidArrays, c: &Column, params: &SphParams) -> f64 {
    let kernels = params.kernels();
    let mass = params.particle_mass_kg();
    let h2 = c.support * c.support;
    let top = c.samples.iter().map(|s| s.1).fold(f32::MIN, f32::max);
    let (mut sum, mut n) = (0.0f64, 0usize);
    for (i, s) in c.samples.iter().enumerate() {
        if !(s.1 > c.support && s.1 < top - c.support && s.3 > c.support) {
            continue;
        }
        let xi = arrays.position[i];
        let mut ci = 0.0f64;
        for (j, xj) in arrays.position.iter().enumerate() {
            let d = xi - *xj;
            let r2 = d.length_squared();
            if j == i || r2 >= h2 {
                continue;
            }
            let r = r2.sqrt();
            ci += (mass / arrays.density[j] * kernels.spiky_grad(r) * d.y * d.y / r) as f64;
        }
        sum += ci;
        n += 1;
    }
    sum / n.max(1) as f64
}

/// The particles more than h from the floor, the side walls and the free surface: where the
/// kernel is whole.
fn interior(c: &Column) -> Vec<(f32, f32, f32, f32)> {
    let top = c.samples.iter().map(|s| s.1).fold(f32::MIN, f32::max);
    c.samples
        .iter()
        .filter(|s| s.1 > c.support && s.1 < top - c.support && s.3 > c.support)
        .copied()
        .collect()
}

/// Least-squares slope dp/dy over the interior.
fn pressure_slope(inner: &[(f32, f32, f32, f32)]) -> f64 {
    let n = inner.len() as f64;
    let my = inner.iter().map(|s| s.1 as f64).sum::<f64>() / n;
    let mp = inner.iter().map(|s| s.0 as f64).sum::<f64>() / n;
    let sxy: f64 = inner
        .iter()
        .map(|s| (s.1 as f64 - my) * (s.0 as f64 - mp))
        .sum();
    let sxx: f64 = inner.iter().map(|s| (s.1 as f64 - my).powi(2)).sum();
    sxy / sxx
}

fn check(what: &str, c: &Column) {
    let inner = interior(c);
    let slope = c.mean_slope;
    // Müller's form: twice the hydrostatic gradient (module docs), divided by how far the
    // discrete gradient falls short of the true one.
    let expected = -2.0 * (c.rho0 * c.g) as f64 / c.consistency;
    let height = N_HIGH as f32 * c.spacing;
    let physics_error = 2.0 * c.g * height / (c.k * c.consistency as f32);
    let inner_error = inner.iter().map(|s| s.2).fold(f32::MIN, f32::max);
    println!(
        "{what}: dp/dy {slope:.0} Pa/m over {} interior particles (2 ρ0 g / C = {:.0}, gradient \
         consistency C = {:.3}); max density error {:.2} % in the interior, {:.2} % anywhere \
         (2 g H / (k C) = {:.2} %)",
        inner.len(),
        -expected,
        c.consistency,
        inner_error * 100.0,
        c.max_density_error * 100.0,
        physics_error * 100.0
    );
    for band in 0..N_HIGH / 4 {
        let (lo, hi) = (
            band as f32 * 4.0 * c.spacing,
            (band + 1) as f32 * 4.0 * c.spacing,
        );
        let in_band: Vec<f32> = c
            .samples
            .iter()
            .filter(|s| s.1 >= lo && s.1 < hi)
            .map(|s| s.0)
            .collect();
        let mean = in_band.iter().sum::<f32>() / in_band.len().max(1) as f32;
        println!(
            "  {what}: y {:.3}-{:.3} m: mean p {mean:7.1} Pa, 2 ρ0 g (H - y) {:7.1} Pa",
            lo,
            hi,
            2.0 * c.rho0 * c.g * (height - 0.5 * (lo + hi))
        );
    }
    assert!(
        (slope / expected - 1.0).abs() < 0.12,
        "{what}: pressure gradient {slope} Pa/m against 2 ρ0 g / C = {}",
        -expected
    );
    // The deepest interior particles sit h above the floor; single particles ring a little
    // above the mean.
    let deep = 2.0 * c.g * (height - c.support) / (c.k * c.consistency as f32);
    assert!(
        inner_error > 0.75 * deep && inner_error < 1.4 * physics_error,
        "{what}: interior max density error {inner_error} against 2 g (H − h) / (k C) = {deep} .. \
         2 g H / (k C) = {physics_error}"
    );
}

#[test]
fn column_in_the_domain_box_has_the_hydrostatic_profile() {
    let scene = shipped_scene([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]);
    let params = rainstain::scene_build::sph_params(&scene);
    let s = params.spacing_m;
    let side = N_SIDE as f32 * s;
    let high = N_HIGH as f32 * s;
    let mut app = App::new();
    app.insert_resource(params);
    app.insert_resource(DomainBox::tank(
        Vec3::ZERO,
        Vec3::new(side, 2.0 * high, side),
    ));
    app.add_plugins(RainstainPlugins);
    app.finish();
    app.cleanup();
    app.world_mut()
        .spawn(BlockEmitter::new(Vec3::ZERO, Vec3::new(side, high, side)));
    let c = settle(app, 0.0, side, 1.0, 0.5);
    check("domain box", &c);
    // At the floor and the side faces too, the wall weights hold the column with no more than
    // the truncated kernel's extra packing.
    assert!(
        c.max_density_error < 1.5 * 2.0 * c.g * high / (c.k * c.consistency as f32),
        "domain box: max density error {}",
        c.max_density_error
    );
}

/// The column in a tank of four box objects on the ground plane, with wall adhesion `k_w`.
fn sdf_column(adhesion_k_w: Option<f32>) -> Column {
    let mut scene = shipped_scene([-0.1, -0.05, -0.1], [0.2, 0.6, 0.2]);
    if let Some(k_w) = adhesion_k_w {
        scene.wall.adhesion_k_w = k_w;
    }
    let s = scene.sph.spacing_m;
    let side = N_SIDE as f32 * s;
    let high = N_HIGH as f32 * s;
    let top = 2.0 * high;
    scene.ground = Some(rainstain_scene::Ground { height_m: 0.0 });
    let t = 0.05;
    scene.objects = vec![
        box_object("x_lo", [-t, 0.0, -t], [0.0, top, side + t]),
        box_object("x_hi", [side, 0.0, -t], [side + t, top, side + t]),
        box_object("z_lo", [0.0, 0.0, -t], [side, top, 0.0]),
        box_object("z_hi", [0.0, 0.0, side], [side, top, side + t]),
    ];
    let mut app = app(&scene);
    let half = 0.5 * s;
    let points = block(
        Vec3::new(0.5 * side, 0.5 * high, 0.5 * side),
        [N_SIDE, N_HIGH, N_SIDE],
        s,
    );
    assert!(points.iter().all(|p| p.min_element() >= half - 1e-6));
    spawn_points(app.world_mut(), &points);
    settle(app, 0.0, side, 1.0, 0.5)
}

/// Pressure and the SDF walls' density and pressure weights alone: adhesion is a force of its
/// own (tested in walls_adhesion.rs), and pulls the water next to a wall together.
#[test]
fn column_between_sdf_walls_has_the_hydrostatic_profile() {
    check("SDF walls, no adhesion", &sdf_column(Some(0.0)));
}

/// With the shipped adhesion (k_w 40000, a pull of tens of g within h of a wall) the interior
/// still has the hydrostatic gradient; the water next to the walls is packed tighter, and up
/// the walls above the free surface, which is the price of that adhesion. On the default
/// scene's SDF from the particle spacing (5 mm nodes, which resolve the wall's pull better than
/// the 64-node grid of before) the packing is 16.9 % (it was under 15 % at 64 nodes); the bound
/// is 20 %.
#[test]
fn shipped_adhesion_keeps_the_interior_gradient_and_bounds_the_packing() {
    let c = sdf_column(None);
    let slope = c.mean_slope;
    let expected = -2.0 * (c.rho0 * c.g) as f64 / c.consistency;
    println!(
        "SDF walls, shipped adhesion: dp/dy {slope:.0} Pa/m (2 ρ0 g / C = {:.0}); max density \
         error {:.2} %",
        -expected,
        c.max_density_error * 100.0
    );
    assert!(
        (slope / expected - 1.0).abs() < 0.12,
        "pressure gradient {slope} Pa/m against {expected}"
    );
    assert!(
        c.max_density_error < 0.20,
        "adhesion packs the wall layer by {} (more than 20 %)",
        c.max_density_error
    );
}
