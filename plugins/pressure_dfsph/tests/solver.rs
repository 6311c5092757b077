//! The solver on small scenes: what it reaches and what it does not (yet).

mod common;

use bevy_app::App;
use common::*;
use glam::Vec3;
use rainstain_pressure_dfsph::{DfsphParams, DfsphPlugin, DfsphStats};
use rainstain_sph::prelude::*;

/// 1000 particles in a closed box exactly their size, no gravity, shaken with random velocities
/// of up to 0.05 m/s: returns the kinetic energy (J/kg summed) at the start and after 0.4 s.
fn shaken_box_energy() -> (f32, f32) {
    let params = SphParams {
        viscosity_mu: 0.1,
        gravity_m_s2: Vec3::ZERO,
        ..Default::default()
    };
    let s = params.spacing_m;
    let mut app = App::new();
    app.insert_resource(params);
    app.insert_resource(DomainBox {
        min: Vec3::ZERO,
        max: Vec3::splat(10.0 * s),
        walls: DomainWalls {
            floor: true,
            ceiling: true,
            sides: true,
        },
    });
    app.insert_resource(DfsphParams {
        max_dt_s: 0.001,
        ..Default::default()
    });
    app.add_plugins((SphPlugin, DfsphPlugin));
    app.finish();
    app.cleanup();
    let w = app.world_mut();
    let n = 10;
    let mut e0 = 0.0;
    for idx in 0..n * n * n {
        let c = Vec3::new(
            (idx % n) as f32,
            ((idx / n) % n) as f32,
            (idx / (n * n)) as f32,
        );
        let h = (idx as u32).wrapping_mul(2_654_435_761);
        let v = Vec3::new(
            (h % 101) as f32 / 100.0 - 0.5,
            ((h / 101) % 101) as f32 / 100.0 - 0.5,
            ((h / 10_201) % 101) as f32 / 100.0 - 0.5,
        ) * 0.1;
        e0 += 0.5 * v.length_squared();
        w.spawn((FluidParticle, Position((c + 0.5) * s), Velocity(v)));
    }
    for _ in 0..400 {
        rainstain_sph::step(w).unwrap();
    }
    let a = w.resource::<FluidArrays>();
    let e1 = a
        .velocity
        .iter()
        .map(|v| 0.5 * v.length_squared())
        .sum::<f32>();
    (e0, e1)
}

/// The walls take no energy from the solves: a shaken closed box calms down (measured 1.3 →
/// 0.78 in 0.4 s; with the walls mirroring κ twice, the symmetric form's factor, it more than
/// doubled, which is why [`WALL_MIRROR`](rainstain_pressure_dfsph::passes::WALL_MIRROR) is 1).
#[test]
fn a_shaken_closed_box_loses_energy() {
    let (e0, e1) = shaken_box_energy();
    eprintln!("kinetic energy {e0} -> {e1}");
    assert!(e1 < 0.8 * e0, "{e0} -> {e1}");
}

/// The dam break of `rainstain bench` at 8³ = 512 particles: every step's density solve reaches
/// its tolerances within the iteration limit, and the steps are the velocity CFL's, far above
/// the sound-speed step the core would take (0.49 ms).
#[test]
fn the_dam_break_solves_converge_at_the_cfl_step() {
    let mut app = dam_break(8);
    run_for(&mut app, 0.4);
    let w = app.world();
    let stats = *w.resource::<DfsphStats>();
    let clock = w.resource::<SimClock>();
    let mean_dt = clock.time_s / clock.step as f64;
    eprintln!("{stats:?}, mean dt {mean_dt}");
    assert_eq!(stats.unconverged_steps, 0);
    assert!(mean_dt > 0.002, "mean dt {mean_dt}");
    assert_eq!(w.resource::<ParticleCounters>().left_domain, 0);
}

/// The target for a water column at rest: max density error ≤ 1 % and p ≈ ρ0 g depth.
/// NOT MET: run with `--ignored --nocapture`. Measured on this 8 × 20 × 8 column (defaults,
/// dt 4 ms): the lattice breaks up in the first steps and the column never comes to rest
/// (1.0-1.5 s: max density error 5.9 %, mean speed 0.22 m/s; bulk pressure 0.32 × ρ0 g depth).
#[test]
#[ignore = "not met yet: the column does not come to rest (see the doc comment)"]
fn a_column_at_rest_stays_at_rest() {
    let params = SphParams {
        viscosity_mu: 0.1,
        ..Default::default()
    };
    let s = params.spacing_m;
    let (nx, ny, nz) = (8, 20, 8);
    let mut app = tank_app(
        params.clone(),
        Some(DfsphParams::default()),
        Vec3::new(nx as f32 * s, 2.0, nz as f32 * s),
        (nx, ny, nz),
    );
    run_for(&mut app, 1.0);
    let max_err = run_for(&mut app, 0.5);
    let a = app.world().resource::<FluidArrays>();
    let mean_speed = a.velocity.iter().map(|v| v.length()).sum::<f32>() / a.len() as f32;
    let top = ny as f32 * s;
    // Bulk particles (away from the floor, the top and the side walls): p against ρ0 g depth.
    let (mut num, mut den) = (0.0f64, 0.0f64);
    for i in 0..a.len() {
        let x = a.position[i];
        let depth = top - x.y;
        if x.y > 2.0 * s && depth > 3.0 * s {
            num += f64::from(a.pressure[i]);
            den += f64::from(params.rest_density_kg_m3 * 9.81 * depth);
        }
    }
    eprintln!(
        "max density error {max_err}, mean speed {mean_speed}, p / (ρ0 g depth) {}",
        num / den
    );
    assert!(max_err <= 0.01, "max density error {max_err}");
    assert!(mean_speed < 0.01, "mean speed {mean_speed}");
    assert!(
        (num / den - 1.0).abs() < 0.15,
        "p / (ρ0 g depth) {}",
        num / den
    );
}
