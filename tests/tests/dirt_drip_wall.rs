//! A vertical wall under a drip line: a washed stripe along the path, the washed dust carried
//! off by the water (water leaving a wall keeps its load; the ground here is a plane with no
//! dirt volume, so it stays in the water), conservation within 1e-6 every step, and soluble
//! stain that never decreases.

mod dirt_common;

use dirt_common::*;
use glam::Vec3;
use rainstain_dirt::{DirtLedger, INSOLUBLE, SOLUBLE};
use rainstain_mesh::box_mesh;

#[test]
fn drip_line_washes_a_stripe_and_carries_the_dust_off() {
    let mut app = app(1000.0, 0.005);
    let world = app.world_mut();
    world.insert_resource(rainstain_sph::DomainBox::open(
        Vec3::new(-0.3, -0.05, -0.2),
        Vec3::new(0.3, 0.5, 0.3),
    ));
    // The wall's front face is z = 0, facing +z; it stands on the ground y = 0.
    let wall = spawn_mesh_wall(
        world,
        box_mesh(Vec3::new(-0.15, 0.0, -0.1), Vec3::new(0.15, 0.3, 0.0)),
        0.005,
    );
    spawn_plane(world, Vec3::ZERO, Vec3::Y);
    spawn_drip(
        world,
        Vec3::new(-0.01, 0.33, 0.006),
        Vec3::new(0.01, 0.33, 0.006),
        40.0,
        1.2,
    );
    // One step seeds the dust: remember the initial field.
    rainstain_sph::step(world).unwrap();
    let initial = world
        .get::<rainstain_dirt::DirtVolume>(wall)
        .unwrap()
        .clone();
    // 2.2 s: with the wall drag (water slides at ~0.3 m/s, not freely) the first water reaches
    // the foot after about a second.
    let report = run_checked(world, 2.2);

    let region = |v: &rainstain_dirt::DirtVolume, lo: Vec3, hi: Vec3| {
        let c = v.channel_index(INSOLUBLE).unwrap();
        v.stored_voxels(c)
            .filter(|(at, _)| {
                let x = v.voxel_centre(at.x, at.y, at.z);
                x.cmpge(lo).all() && x.cmple(hi).all()
            })
            .map(|(_, kg)| kg)
            .sum::<f64>()
    };
    // The face under the drip line, and a strip of the same size 7.5 cm to the side.
    let (slo, shi) = (Vec3::new(-0.015, 0.05, -0.01), Vec3::new(0.015, 0.25, 0.01));
    let side = Vec3::new(0.075, 0.0, 0.0);
    let now = world
        .get::<rainstain_dirt::DirtVolume>(wall)
        .unwrap()
        .clone();
    let stripe = (region(&initial, slo, shi), region(&now, slo, shi));
    let beside = (
        region(&initial, slo + side, shi + side),
        region(&now, slo + side, shi + side),
    );
    let (flo, fhi) = (Vec3::new(-0.06, -0.02, -0.02), Vec3::new(0.06, 0.03, 0.03));
    let foot_initial = region(&initial, flo, fhi);
    let foot = region(&now, flo, fhi);
    let soluble_path = sum_in_box(
        world,
        wall,
        SOLUBLE,
        Vec3::new(-0.03, 0.05, -0.01),
        Vec3::new(0.03, 0.28, 0.01),
    );
    let ledger = world.resource::<DirtLedger>().clone();
    println!("report {report:?}");
    println!(
        "stripe: initial {:.4e} now {:.4e} ratio {:.3}",
        stripe.0,
        stripe.1,
        stripe.1 / stripe.0
    );
    println!(
        "beside: initial {:.4e} now {:.4e} ratio {:.3}",
        beside.0,
        beside.1,
        beside.1 / beside.0
    );
    println!(
        "foot: initial {foot_initial:.4e} now {foot:.4e} ratio {:.3}",
        foot / foot_initial
    );
    println!("soluble on the path {soluble_path:.4e}");
    println!("{:#?}", ledger);
    assert!(stripe.1 < 0.85 * stripe.0, "the path is washed");
    assert!(
        (beside.1 - beside.0).abs() < 0.05 * beside.0,
        "beside the path nothing changes"
    );
    let washed = stripe.0 - stripe.1;
    let dust = ledger.by_name(INSOLUBLE).unwrap();
    assert!(
        dust.carried_kg + dust.left_domain_kg > 0.5 * washed,
        "the water carries off what it washed: {:.3e} kg carried, {washed:.3e} kg washed",
        dust.carried_kg
    );
    assert_eq!(report.soluble_decreases, 0);
    assert!(soluble_path > 0.0);
    assert!(report.max_error.iter().all(|&e| e < CONSERVATION_TOL));
}
