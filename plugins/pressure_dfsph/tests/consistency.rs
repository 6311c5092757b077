//! The solver's linearisation against finite differences: the density rate it predicts for a
//! velocity field against the change the next density stage measures (they differ by the
//! kernels: the rate uses ∇W_spiky, the density W_poly6), and its factor D_i against the
//! change of ρ_i that particle i's own κ causes (exact).

use bevy_ecs::prelude::*;
use glam::{Vec3, Vec3A};
use rainstain_pressure_dfsph::passes::Frame;
use rainstain_pressure_dfsph::{DfsphState, compute_alpha_factors};
use rainstain_sph::arrays::gather_and_sort;
use rainstain_sph::density::compute_fluid_density;
use rainstain_sph::domain::{DomainWallTable, add_domain_wall_density};
use rainstain_sph::testing::{lattice, run_system, world_with_particles};
use rainstain_sph::{DomainBox, FluidArrays, NeighbourGrid, SphParams};
use rainstain_wall::{WallCornerTable, update_wall_corner_table};

fn world_at(positions: &[Vec3], params: &SphParams, tank: Vec3) -> World {
    let mut world = world_with_particles(params.clone(), positions, Vec3::ZERO);
    world.insert_resource(DomainBox::tank(Vec3::ZERO, tank));
    world.init_resource::<DomainWallTable>();
    world.init_resource::<WallCornerTable>();
    world.init_resource::<DfsphState>();
    run_system(&mut world, gather_and_sort);
    run_system(&mut world, update_wall_corner_table);
    run_system(&mut world, compute_fluid_density);
    run_system(&mut world, add_domain_wall_density);
    run_system(&mut world, compute_alpha_factors);
    world
}

/// Densities by input index (the sort permutes the slots).
fn densities(world: &World) -> Vec<f32> {
    let a = world.resource::<FluidArrays>();
    let rank = &world.resource::<NeighbourGrid>().rank;
    rank.iter().map(|&s| a.density[s as usize]).collect()
}

#[test]
fn predicted_density_rate_matches_finite_differences_near_walls() {
    let params = SphParams::default();
    let s = params.spacing_m;
    let tank = Vec3::new(6.0 * s, 1.0, 6.0 * s);
    let pts: Vec<Vec3> = lattice(Vec3::splat(0.5 * s), 6, s);
    // A smooth, compressive velocity field, m/s.
    let vel = |p: Vec3| Vec3::new(-(p.x - 0.06), -(p.y - 0.03) * 2.0, 0.5 * (p.z - 0.06)) * 3.0;
    let world = world_at(&pts, &params, tank);
    let rho0 = densities(&world);
    let a = world.resource::<FluidArrays>();
    let grid = world.resource::<NeighbourGrid>();
    let state = world.resource::<DfsphState>();
    let v_sorted: Vec<Vec3A> = a
        .position
        .iter()
        .map(|p| vel(Vec3::from(*p)).into())
        .collect();
    let frame = Frame::new(&params, grid, &a.position, &state.wall_gradient);
    let predicted: Vec<f32> = grid
        .rank
        .iter()
        .map(|&slot| frame.density_rate(slot as usize, &v_sorted))
        .collect();
    let dt = 1e-4f32;
    let moved: Vec<Vec3> = pts.iter().map(|&p| p + vel(p) * dt).collect();
    let rho1 = densities(&world_at(&moved, &params, tank));
    let scale = predicted.iter().fold(0.0f32, |m, r| m.max(r.abs()));
    assert!(scale > 100.0, "the field compresses: {scale}");
    let (mut worst_inner, mut worst_all) = (0.0f32, 0.0f32);
    for i in 0..pts.len() {
        let fd = (rho1[i] - rho0[i]) / dt;
        let off = (fd - predicted[i]).abs() / fd.abs().max(0.05 * scale);
        // A whole neighbourhood: at least h from the walls and from the free top.
        let c = pts[i] / s;
        if c.min_element() >= 2.5 && c.max_element() <= 3.5 {
            worst_inner = worst_inner.max(off);
        }
        worst_all = worst_all.max(off);
        assert_eq!(
            fd.signum(),
            predicted[i].signum(),
            "{c}: measured {fd}, predicted {}",
            predicted[i]
        );
    }
    eprintln!("worst relative mismatch: inner {worst_inner:.3}, all {worst_all:.3}");
    // Measured: 10 % in a whole neighbourhood, 37 % next to the walls (the poly6 walls'
    // gradient with the spiky fluid sum). Bounds just above, to catch a change.
    assert!(worst_inner < 0.12, "inner {worst_inner}");
    assert!(worst_all < 0.45, "all {worst_all}");
}

#[test]
fn the_factor_is_the_density_change_of_a_particles_own_kappa() {
    let params = SphParams::default();
    let s = params.spacing_m;
    let tank = Vec3::new(6.0 * s, 1.0, 6.0 * s);
    let pts: Vec<Vec3> = lattice(Vec3::splat(0.5 * s), 6, s);
    let world = world_at(&pts, &params, tank);
    let a = world.resource::<FluidArrays>();
    let grid = world.resource::<NeighbourGrid>();
    let state = world.resource::<DfsphState>();
    let frame = Frame::new(&params, grid, &a.position, &state.wall_gradient);
    let n = a.len();
    let dt = 1e-3f32;
    let mut checked = 0;
    // Interior, floor, edge and corner particles.
    for probe in [
        Vec3::new(2.5, 2.5, 2.5),
        Vec3::new(2.5, 0.5, 2.5),
        Vec3::new(0.5, 0.5, 2.5),
        Vec3::splat(0.5),
    ] {
        let target = probe * s;
        let i = (0..n)
            .min_by(|&x, &y| {
                (Vec3::from(a.position[x]) - target)
                    .length()
                    .total_cmp(&(Vec3::from(a.position[y]) - target).length())
            })
            .unwrap();
        let mut k = vec![0.0f32; n];
        k[i] = 1e-6;
        let mut v = vec![Vec3A::ZERO; n];
        frame.push(&k, dt, &mut v);
        let d_rho = dt * frame.density_rate(i, &v);
        let expected = -dt * dt * k[i] / state.inv_denominator[i];
        eprintln!("probe {probe}: Δρ {d_rho:e} expected {expected:e}");
        assert!(
            (d_rho - expected).abs() < 1e-3 * expected.abs(),
            "{probe}: {d_rho} vs {expected}"
        );
        checked += 1;
    }
    assert_eq!(checked, 4);
}
