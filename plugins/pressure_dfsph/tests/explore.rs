mod common;
use common::*;
use glam::Vec3;
use rainstain_pressure_dfsph::{DfsphParams, DfsphStats};
use rainstain_sph::prelude::*;

#[test]
#[ignore]
fn explore_column() {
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
    for round in 0..10 {
        let err = run_for(&mut app, 0.1);
        let w = app.world();
        let st = w.resource::<DfsphStats>();
        let a = w.resource::<FluidArrays>();
        let vmax = a.velocity.iter().map(|v| v.length()).fold(0.0, f32::max);
        let pmax = a.pressure.iter().cloned().fold(0.0, f32::max);
        eprintln!(
            "t {:.2} maxerr {err:.4} it {} div {} derr {:.2e} vmax {vmax:.3} pmax {pmax:.0} (rho g H = {:.0}) dt {}",
            (round + 1) as f32 * 0.1,
            st.density_iterations,
            st.divergence_iterations,
            st.density_error,
            1000.0 * 9.81 * ny as f32 * s,
            w.resource::<SimClock>().dt_s
        );
    }
}

#[test]
#[ignore]
fn explore_steps() {
    let params = SphParams {
        viscosity_mu: std::env::var("MU")
            .ok()
            .and_then(|t| t.parse().ok())
            .unwrap_or(0.1),
        ..Default::default()
    };
    let s = params.spacing_m;
    let (nx, ny, nz) = (8, 20, 8);
    let tol: f32 = std::env::var("TOL")
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(0.001);
    let dt: f32 = std::env::var("DT")
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(0.004);
    let mut app = tank_app(
        params.clone(),
        Some(DfsphParams {
            density_tolerance: tol,
            max_density_tolerance: std::env::var("MAXTOL")
                .ok()
                .and_then(|t| t.parse().ok())
                .unwrap_or(0.005),
            max_dt_s: dt,
            relaxation: std::env::var("OMEGA")
                .ok()
                .and_then(|t| t.parse().ok())
                .unwrap_or(0.5),
            divergence_tolerance: std::env::var("DIVTOL")
                .ok()
                .and_then(|t| t.parse().ok())
                .unwrap_or(0.001),
            max_divergence_iterations: std::env::var("DIV")
                .ok()
                .and_then(|t| t.parse().ok())
                .unwrap_or(100),
            ..Default::default()
        }),
        Vec3::new(nx as f32 * s, 2.0, nz as f32 * s),
        (nx, ny, nz),
    );
    let steps: usize = std::env::var("STEPS")
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(40);
    for step in 0..steps {
        let w = app.world_mut();
        rainstain_sph::step(w).unwrap();
        let st = *w.resource::<DfsphStats>();
        let a = w.resource::<FluidArrays>();
        let e = rainstain_sph::stats::density_error(a, &params);
        let vmax = a.velocity.iter().map(|v| v.length()).fold(0.0, f32::max);
        let imax = (0..a.len())
            .max_by(|&x, &y| a.velocity[x].length().total_cmp(&a.velocity[y].length()))
            .unwrap();
        if step < 4 || step % 5 == 0 {
            eprintln!(
                "   fastest at {:?} v {:?} rho {}",
                a.position[imax], a.velocity[imax], a.density[imax]
            );
        }
        let pmax = a.pressure.iter().cloned().fold(0.0, f32::max);
        let minrho = a.density.iter().cloned().fold(1e9, f32::min);
        let miny = a.position.iter().map(|p| p.y).fold(1e9, f32::min);
        let meany = a.position.iter().map(|p| p.y).sum::<f32>() / a.len() as f32;
        let meanvy = a.velocity.iter().map(|p| p.y).sum::<f32>() / a.len() as f32;
        if std::env::var("Y").is_ok() {
            eprintln!("   miny {miny:.5} meany {meany:.5} meanvy {meanvy:.4}");
        }
        if std::env::var("LAYERS").is_ok() {
            let mut sums = vec![(0.0f32, 0.0f32, 0.0f32, 0usize); 24];
            for i in 0..a.len() {
                let l = ((a.position[i].y / s) as usize).min(23);
                sums[l].0 += a.velocity[i].y;
                sums[l].1 += a.density[i];
                sums[l].2 += a.pressure[i];
                sums[l].3 += 1;
            }
            for (l, (vy, rho, p, c)) in sums.iter().enumerate() {
                if *c > 0 {
                    eprintln!(
                        "   layer {l}: n {c} vy {:.4} rho {:.2} p {:.0}",
                        vy / *c as f32,
                        rho / *c as f32,
                        p / *c as f32
                    );
                }
            }
        }
        let meanv = a.velocity.iter().map(|v| v.length()).sum::<f32>() / a.len() as f32;
        eprintln!(
            "{step} meanv {meanv:.4} maxerr {:.4} meanc {:.5} minrho {minrho:.1} it {} div {} derr {:.2e} vmax {vmax:.3} pmax {pmax:.0}",
            e.max,
            e.mean_compressed,
            st.density_iterations,
            st.divergence_iterations,
            st.density_error
        );
    }
}

#[test]
#[ignore]
fn explore_blob() {
    use bevy_app::App;
    let params = SphParams {
        viscosity_mu: 0.1,
        gravity_m_s2: Vec3::ZERO,
        ..Default::default()
    };
    let s = params.spacing_m;
    let dt: f32 = std::env::var("DT")
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(0.001);
    let mut app = App::new();
    let g: f32 = std::env::var("G")
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(0.0);
    let params = SphParams {
        gravity_m_s2: Vec3::new(0.0, -g, 0.0),
        ..params
    };
    app.insert_resource(params.clone());
    if std::env::var("BOX").is_ok() {
        app.insert_resource(DomainBox {
            min: Vec3::ZERO,
            max: Vec3::splat(10.0 * s),
            walls: DomainWalls {
                floor: true,
                ceiling: true,
                sides: true,
            },
        });
    }
    app.insert_resource(DfsphParams {
        max_dt_s: dt,
        divergence_tolerance: 0.001,
        ..Default::default()
    });
    app.add_plugins((SphPlugin, rainstain_pressure_dfsph::DfsphPlugin));
    app.finish();
    app.cleanup();
    let w = app.world_mut();
    let n = 10;
    for idx in 0..n * n * n {
        let c = Vec3::new(
            (idx % n) as f32,
            ((idx / n) % n) as f32,
            (idx / (n * n)) as f32,
        );
        let h = (idx as u32).wrapping_mul(2654435761);
        let v = Vec3::new(
            (h % 101) as f32 / 100.0 - 0.5,
            ((h / 101) % 101) as f32 / 100.0 - 0.5,
            ((h / 10201) % 101) as f32 / 100.0 - 0.5,
        ) * 0.1;
        w.spawn((FluidParticle, Position((c + 0.5) * s), Velocity(v)));
    }
    for step in 0..400 {
        rainstain_sph::step(w).unwrap();
        if step % 40 == 0 || step == 399 {
            let a = w.resource::<FluidArrays>();
            let ke: f32 = a.velocity.iter().map(|v| v.length_squared()).sum::<f32>() * 0.5;
            let vmax = a.velocity.iter().map(|v| v.length()).fold(0.0, f32::max);
            let e = rainstain_sph::stats::density_error(a, &params);
            let st = w.resource::<DfsphStats>();
            let meanvy = a.velocity.iter().map(|v| v.y).sum::<f32>() / a.len() as f32;
            eprintln!(
                "{step} meanvy {meanvy:.4} ke {ke:.5} vmax {vmax:.3} maxerr {:.4} it {} div {}",
                e.max, st.density_iterations, st.divergence_iterations
            );
        }
    }
}
