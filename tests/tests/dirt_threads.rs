//! Dirt results do not depend on the number of threads: the same drip scene with 1 and 2
//! rayon threads gives bit-identical dirt volumes, particles and books.

mod dirt_common;

use bevy_ecs::prelude::*;
use dirt_common::*;
use glam::Vec3;
use rainstain_dirt::{CarriedDirt, DirtLedger, DirtVolume};
use rainstain_mesh::box_mesh;
use rainstain_sph::prelude::*;

/// Every volume channel, every particle's carried dirt (by entity bits) and the books.
type Outcome = (Vec<Vec<f64>>, Vec<(u64, [f64; 8])>, DirtLedger);

fn run() -> Outcome {
    let mut app = app(1000.0, 0.005);
    let world = app.world_mut();
    world.insert_resource(rainstain_sph::DomainBox::open(
        Vec3::new(-0.3, -0.05, -0.2),
        Vec3::new(0.3, 0.5, 0.3),
    ));
    let wall = box_mesh(Vec3::new(-0.15, 0.0, -0.1), Vec3::new(0.15, 0.3, 0.0));
    spawn_mesh_wall(world, wall, 0.005);
    spawn_plane(world, Vec3::ZERO, Vec3::Y);
    spawn_drip(
        world,
        Vec3::new(-0.02, 0.33, 0.006),
        Vec3::new(0.02, 0.33, 0.006),
        150.0,
        0.5,
    );
    run_checked(world, 0.6);
    let mut q = world.query::<(Entity, &DirtVolume)>();
    let mut vols: Vec<_> = q.iter(world).collect();
    vols.sort_by_key(|(e, _)| *e);
    let channels = vols
        .iter()
        .flat_map(|(_, v)| v.channels().iter().map(|c| c.stored_kg().to_vec()))
        .collect();
    let mut q = world.query_filtered::<(Entity, &CarriedDirt), With<FluidParticle>>();
    let mut carried: Vec<_> = q.iter(world).map(|(e, c)| (e.to_bits(), c.kg)).collect();
    carried.sort_by_key(|(e, _)| *e);
    (channels, carried, world.resource::<DirtLedger>().clone())
}

#[test]
fn one_and_two_threads_agree_bit_for_bit() {
    let with = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(run)
    };
    let (a, b) = (with(1), with(2));
    assert!(!a.1.is_empty(), "particles are still around");
    assert!(a.0 == b.0, "dirt volumes differ between 1 and 2 threads");
    assert!(a.1 == b.1, "carried dirt differs between 1 and 2 threads");
    assert!(a.2 == b.2, "ledgers differ between 1 and 2 threads");
    let total: f64 = a.0.iter().flatten().sum();
    println!(
        "identical: {} channels, {} particles, {total:.6e} kg on surfaces",
        a.0.len(),
        a.1.len()
    );
}
