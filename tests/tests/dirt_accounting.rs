//! Where dirt goes when water dries or leaves: evaporation deposits everything at the surface
//! point, and particles leaving the domain take their dirt into `left_domain_kg`.

mod dirt_common;

use dirt_common::*;
use glam::Vec3;
use rainstain_dirt::{DirtLedger, Evaporation, SOLUBLE};
use rainstain_mesh::box_mesh;
use rainstain_sph::prelude::*;

#[test]
fn resting_water_evaporates_and_leaves_its_stain() {
    let mut app = app(1000.0, 0.005);
    let world = app.world_mut();
    world.insert_resource(Evaporation {
        lifetime_s: 0.2,
        ..Default::default()
    });
    world.insert_resource(DomainBox::open(Vec3::splat(-0.3), Vec3::splat(0.3)));
    let slab = spawn_mesh_wall(
        world,
        box_mesh(Vec3::new(-0.1, -0.05, -0.1), Vec3::new(0.1, 0.0, 0.1)),
        0.005,
    );
    for x in 0..3 {
        for z in 0..3 {
            let p = Vec3::new(x as f32 - 1.0, 0.5, z as f32 - 1.0) * 0.03;
            world.spawn((FluidParticle, Position(p)));
        }
    }
    let report = run_checked(world, 1.5);
    let books = world
        .resource::<DirtLedger>()
        .by_name(SOLUBLE)
        .unwrap()
        .clone();
    let removed = world.resource::<ParticleCounters>().removed_other;
    let on_slab = sum_in_box(world, slab, SOLUBLE, Vec3::splat(-0.2), Vec3::splat(0.2));
    println!("{report:?}\nremoved {removed}, {books:?}, on slab {on_slab:.4e}");
    assert_eq!(report.alive, 0, "all nine drops dried");
    assert_eq!(removed, 9);
    assert!(books.evaporated_deposit_kg > 0.0);
    assert!(books.carried_kg == 0.0 && books.left_domain_kg == 0.0);
    assert!((on_slab - books.initial_kg).abs() <= 1e-9 * books.initial_kg);
    assert!(report.max_error.iter().all(|&e| e < CONSERVATION_TOL));
}

#[test]
fn dirt_that_leaves_the_domain_is_booked() {
    let mut app = app(1000.0, 0.005);
    let world = app.world_mut();
    world.insert_resource(DomainBox::open(Vec3::splat(-0.3), Vec3::splat(0.3)));
    spawn_mesh_wall(
        world,
        box_mesh(Vec3::new(-0.1, -0.05, -0.1), Vec3::new(0.1, 0.0, 0.1)),
        0.005,
    );
    // Drops beside the slab fall straight out of the bottom of the domain.
    for i in 0..5 {
        let p = Vec3::new(0.2, 0.1 + 0.03 * i as f32, 0.0);
        world.spawn((FluidParticle, Position(p)));
    }
    let report = run_checked(world, 0.5);
    let books = world
        .resource::<DirtLedger>()
        .by_name(SOLUBLE)
        .unwrap()
        .clone();
    println!("{report:?}\n{books:?}");
    assert_eq!(report.alive, 0);
    assert_eq!(world.resource::<ParticleCounters>().left_domain, 5);
    assert!(books.initial_kg > 0.0);
    assert_eq!(books.left_domain_kg, books.initial_kg);
    let mut q = world.query::<&rainstain_dirt::CarriedDirt>();
    assert_eq!(q.iter(world).count(), 0);
}
