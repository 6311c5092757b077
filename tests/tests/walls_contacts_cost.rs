//! The cost of the wall contacts (the per-particle SDF lookups, the walls' hot path) for 64k
//! particles. Ignored by default (a timing, not a check):
//! `cargo test --release -p rainstain_tests --test walls_contacts_cost -- --ignored --nocapture`

use std::time::Instant;

use bevy_ecs::system::RunSystemOnce;
use glam::Vec3;
use rainstain_mesh::{Plane, SdfSettings, uv_sphere};
use rainstain_sph::testing::{lattice, run_system, world_with_particles};
use rainstain_sph::{FluidArrays, SphParams};
use rainstain_wall::{Wall, WallContacts, compute_wall_contacts};

#[test]
#[ignore]
fn contacts_cost_for_64k_particles() {
    let params = SphParams {
        spacing_m: 0.01,
        support_radius_m: 0.02,
        ..Default::default()
    };
    // 40 × 40 × 40 = 64k particles in a 0.4 m cube around a sphere mesh SDF (64³) and a floor.
    let pts = lattice(Vec3::splat(-0.2), 40, 0.01);
    assert_eq!(pts.len(), 64_000);
    let mut world = world_with_particles(params, &pts, Vec3::ZERO);
    world.init_resource::<WallContacts>();
    let settings = SdfSettings {
        max_nodes: 64,
        margin_m: 0.04,
        ..Default::default()
    };
    world.spawn(Wall::from_mesh(uv_sphere(Vec3::ZERO, 0.12, 64), &settings).unwrap());
    world.spawn(Wall::analytic(
        "floor",
        Plane::through(Vec3::new(0.0, -0.21, 0.0), Vec3::Y),
    ));
    run_system(&mut world, rainstain_sph::arrays::gather_and_sort);
    world.run_system_once(compute_wall_contacts).unwrap();
    let runs = 50;
    let t0 = Instant::now();
    for _ in 0..runs {
        world.run_system_once(compute_wall_contacts).unwrap();
    }
    let per_step = t0.elapsed().as_secs_f64() / runs as f64;
    let c = world.resource::<WallContacts>();
    let touching = (0..c.len()).filter(|&i| c.in_contact(i)).count();
    let bytes = c.heap_bytes();
    let n = world.resource::<FluidArrays>().len();
    eprintln!(
        "contacts: {n} particles, 2 walls (sphere SDF 64³ + plane): {:.3} ms per step \
         ({:.1} ns per particle, {} threads), {touching} within h, {bytes} bytes",
        per_step * 1e3,
        per_step * 1e9 / n as f64,
        rayon::current_num_threads()
    );
    // For scale: the fluid's own density sum over the same particles.
    let t0 = Instant::now();
    for _ in 0..10 {
        world
            .run_system_once(rainstain_sph::density::compute_fluid_density)
            .unwrap();
    }
    eprintln!(
        "for scale: fluid density sum {:.3} ms per step",
        t0.elapsed().as_secs_f64() / 10.0 * 1e3
    );
    assert!(touching > 1000);
}
