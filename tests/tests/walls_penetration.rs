//! No penetration at any scale: fast rain on the closed Stanford bunny, at the largest fixed
//! time step the speed of sound allows, never leaves a particle inside the mesh.

use std::path::PathBuf;

use bevy_app::App;
use glam::{Vec2, Vec3};
use rainstain_mesh::{LoadSettings, Plane, SdfSettings, load_obj};
use rainstain_sph::prelude::*;
use rainstain_wall::{Wall, WallParams, WallPlugin, WallStats, particles_inside};

fn bunny_path() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/models"));
    let p = dir.join("stanford-bunny-closed.obj");
    if p.exists() {
        return Some(p);
    }
    let fallback = PathBuf::from("/work/shared/models/stanford-bunny-closed.obj");
    fallback.exists().then_some(fallback)
}

/// A deterministic generator, so the test needs no RNG crate.
fn lcg(state: &mut u64) -> f32 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 40) as f32) / (1u64 << 24) as f32
}

/// Rains on a bunny `height_h` support radii tall for `steps` steps; returns (particles alive,
/// wall stats, the most particles found inside at any check).
fn rain_on_bunny(
    path: &PathBuf,
    height_h: f32,
    stiffness_k: f32,
    steps: u32,
) -> (usize, WallStats, usize) {
    let (s, h) = (0.01, 0.02);
    let height = height_h * h;
    let settings = LoadSettings {
        merge: true,
        fit_into: Some((Vec3::new(-10.0, 0.0, -10.0), Vec3::new(10.0, height, 10.0))),
        ..Default::default()
    };
    let (mut meshes, _) = load_obj(path, &settings).expect("bunny loads");
    let mesh = meshes.remove(0);
    let (lo, hi) = mesh.bounds();
    assert!((hi.y - lo.y - height).abs() < 1e-3 * height);
    let sdf_settings = SdfSettings {
        max_nodes: 64,
        margin_m: 2.0 * h,
        ..Default::default()
    };
    let mut params = SphParams {
        spacing_m: s,
        support_radius_m: h,
        stiffness_k,
        ..Default::default()
    };
    params.time_step = TimeStepMode::Fixed {
        dt_s: params.max_stable_dt_s(),
    };
    params.validate().unwrap();
    let mut app = App::new();
    app.insert_resource(params);
    app.insert_resource(WallParams {
        adhesion_k_w: 10000.0,
        ..Default::default()
    });
    let margin = Vec3::new(0.1, 0.0, 0.1);
    app.insert_resource(DomainBox::open(
        lo - margin - Vec3::Y * 0.05,
        hi + margin + Vec3::Y,
    ));
    app.add_plugins((SphPlugin, WallPlugin));
    app.finish();
    app.cleanup();
    let world = app.world_mut();
    world.spawn(Wall::from_mesh(mesh, &sdf_settings).expect("bunny SDF"));
    world.spawn(Wall::analytic(
        "ground",
        Plane::through(Vec3::new(0.0, lo.y, 0.0), Vec3::Y),
    ));
    let mut seed = 11u64;
    let footprint = (Vec2::new(lo.x, lo.z), Vec2::new(hi.x, hi.z));
    let mut worst = 0;
    for step in 0..steps {
        // A few drops a step, at random over the bunny's footprint, 5-10 m/s downwards.
        for _ in 0..3 {
            let x = footprint.0.x + (footprint.1.x - footprint.0.x) * lcg(&mut seed);
            let z = footprint.0.y + (footprint.1.y - footprint.0.y) * lcg(&mut seed);
            let speed = 5.0 + 5.0 * lcg(&mut seed);
            world.spawn((
                FluidParticle,
                Position(Vec3::new(x, hi.y + 2.0 * h, z)),
                Velocity(Vec3::new(0.0, -speed, 0.0)),
            ));
        }
        rainstain_sph::step(world).expect("stable");
        if step % 50 == 49 {
            worst = worst.max(particles_inside(world));
        }
    }
    worst = worst.max(particles_inside(world));
    let alive = world.resource::<FluidArrays>().len();
    (alive, *world.resource::<WallStats>(), worst)
}

#[test]
fn fast_rain_never_ends_inside_the_bunny() {
    let Some(path) = bunny_path() else {
        println!("SKIPPED: stanford-bunny-closed.obj not found in shared/models");
        return;
    };
    // 15 h tall at the default stiffness; 20 h tall with a soft fluid (c = 10 m/s), whose
    // time step is three times longer, so the drops move about half a spacing per step.
    for (height_h, k, steps) in [(15.0, 1000.0, 800), (20.0, 100.0, 500)] {
        let (alive, stats, worst) = rain_on_bunny(&path, height_h, k, steps);
        eprintln!(
            "bunny {height_h} h tall, k = {k}: {steps} steps, {alive} particles alive, \
             {} penetrations and {} skin contacts corrected, {} unresolved, at most {worst} inside",
            stats.penetrations_corrected, stats.skin_corrections, stats.unresolved
        );
        assert!(alive > 500, "the rain fell: {alive}");
        assert!(
            stats.penetrations_corrected + stats.skin_corrections > 0,
            "it hit the bunny"
        );
        assert_eq!(worst, 0, "particles inside the bunny");
    }
}
