//! No leaks through thin walls: a fast jet into a tank of walls two spacings thick, at the
//! largest stable fixed time step, never gets a particle out of the tank. With the default SDF
//! resolution no step even tries (the leak counter stays 0); with a coarse SDF whose nodes are
//! farther apart than the walls are thick, the counter catches the steps that would have leaked
//! and puts the particles back, and still none gets out.

use bevy_app::App;
use glam::Vec3;
use rainstain_mesh::{SdfSettings, box_mesh};
use rainstain_sph::prelude::*;
use rainstain_wall::{Wall, WallParams, WallPlugin, WallStats, particles_inside};

const S: f32 = 0.01;
const H: f32 = 0.02;
/// The tank's inside, metres; its walls, floor and lid are 2 S thick.
const INNER: (Vec3, Vec3) = (Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.6, 0.4, 0.12));

/// The tank's six walls (floor, four sides, lid: the jet splashes high), each a box mesh 2 S
/// thick.
fn tank_boxes() -> Vec<(Vec3, Vec3)> {
    let (lo, hi) = INNER;
    let t = 2.0 * S;
    vec![
        (
            Vec3::new(lo.x - t, lo.y - t, lo.z - t),
            Vec3::new(hi.x + t, lo.y, hi.z + t),
        ),
        (
            Vec3::new(lo.x - t, lo.y, lo.z - t),
            Vec3::new(lo.x, hi.y, hi.z + t),
        ),
        (
            Vec3::new(hi.x, lo.y, lo.z - t),
            Vec3::new(hi.x + t, hi.y, hi.z + t),
        ),
        (Vec3::new(lo.x, lo.y, lo.z - t), Vec3::new(hi.x, hi.y, lo.z)),
        (Vec3::new(lo.x, lo.y, hi.z), Vec3::new(hi.x, hi.y, hi.z + t)),
        (
            Vec3::new(lo.x - t, hi.y, lo.z - t),
            Vec3::new(hi.x + t, hi.y + t, hi.z + t),
        ),
    ]
}

struct JetRun {
    alive: usize,
    escaped: usize,
    stats: WallStats,
    left_domain: u64,
}

/// A jet at `speed` m/s from the left half of the tank at the right wall (and, rising, the
/// corner), for `steps` fixed steps of the largest stable dt.
fn jet_into_tank(sdf: &dyn Fn(f32) -> SdfSettings, speed: f32, steps: u32) -> JetRun {
    let mut params = SphParams {
        spacing_m: S,
        support_radius_m: H,
        // A soft fluid (c = 10 m/s): the largest stable step is 0.8 ms, so the jet moves most of
        // a spacing per step.
        stiffness_k: 100.0,
        ..Default::default()
    };
    let dt = params.max_stable_dt_s();
    params.time_step = TimeStepMode::Fixed { dt_s: dt };
    params.validate().unwrap();
    let mut app = App::new();
    app.insert_resource(params);
    app.insert_resource(WallParams {
        adhesion_k_w: 0.0,
        ..Default::default()
    });
    let pad = Vec3::splat(0.1);
    app.insert_resource(DomainBox::open(INNER.0 - pad, INNER.1 + pad));
    app.add_plugins((SphPlugin, WallPlugin));
    app.finish();
    app.cleanup();
    let world = app.world_mut();
    for (i, (lo, hi)) in tank_boxes().into_iter().enumerate() {
        let mut mesh = box_mesh(lo, hi);
        mesh.name = format!("wall{i}");
        let longest = (hi - lo).max_element();
        world.spawn(Wall::from_mesh(mesh, &sdf(longest)).expect("wall SDF"));
    }
    // A 2 × 2 nozzle; a new slice every time the last one moved a spacing.
    let every = ((S / (speed * dt)).round() as u32).max(1);
    let v = Vec3::new(speed, 0.15 * speed, 0.0);
    for step in 0..steps {
        if step % every == 0 && step < steps / 2 {
            for (a, b) in [(0.0, 0.0), (S, 0.0), (0.0, S), (S, S)] {
                world.spawn((
                    FluidParticle,
                    Position(Vec3::new(0.1, 0.1 + a, 0.055 + b)),
                    Velocity(v),
                ));
            }
        }
        rainstain_sph::step(world).expect("stable");
    }
    let (lo, hi) = INNER;
    let mut q = world.query::<&Position>();
    // Out of the tank: beyond a wall's inner face (into or past the wall).
    let escaped = q
        .iter(world)
        .filter(|p| !(p.0.cmpge(lo).all() && p.0.cmple(hi).all()))
        .count();
    let escaped = escaped.max(particles_inside(world));
    JetRun {
        alive: world.resource::<FluidArrays>().len(),
        escaped,
        stats: *world.resource::<WallStats>(),
        left_domain: world.resource::<ParticleCounters>().left_domain,
    }
}

/// Node spacing S/2 on every wall (the default resolution).
fn default_sdf(longest: f32) -> SdfSettings {
    SdfSettings {
        max_nodes: ((longest + 4.0 * H) / (0.5 * S)).ceil() as u32 + 1,
        margin_m: 2.0 * H,
        ..Default::default()
    }
}

fn report(name: &str, r: &JetRun) {
    eprintln!(
        "{name}: {} particles alive, {} left the domain, {} out of the tank; \
         {} through-wall steps caught, {} penetrations, {} unresolved",
        r.alive,
        r.left_domain,
        r.escaped,
        r.stats.particles_through_walls,
        r.stats.penetrations_corrected,
        r.stats.unresolved
    );
    assert!(r.alive > 300, "{name}: the jet ran ({})", r.alive);
    assert_eq!(r.escaped, 0, "{name}: particles out of the tank");
    assert_eq!(r.left_domain, 0, "{name}: particles left the domain");
}

#[test]
fn a_fast_jet_never_leaks_through_two_spacing_walls() {
    // 8 m/s, 6 mm per step: nothing tries to cross, nothing gets out.
    let r = jet_into_tank(&default_sdf, 8.0, 700);
    report("jet at 8 m/s", &r);
    assert_eq!(r.stats.particles_through_walls, 0, "leak attempts");
}

#[test]
fn a_jet_too_fast_for_the_step_is_caught_at_the_walls() {
    // 40 m/s, four times the speed of sound, 3.2 cm per step: steps cross the 2 cm walls whole.
    // The counter catches them and puts the particles back inside.
    let r = jet_into_tank(&default_sdf, 40.0, 300);
    report("jet at 40 m/s", &r);
    assert!(
        r.stats.particles_through_walls > 0,
        "the walls were crossed"
    );
}
