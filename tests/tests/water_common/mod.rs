//! Water-on-wall test helpers: apps built from the *shipped* default scene (its SPH, wall and
//! surface parameters) with the scene's objects, rain and dirt replaced by a test geometry and
//! hand-placed water, so the behaviour tested is the behaviour of the pictures.

#![allow(dead_code)]

use bevy_app::App;
use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain_scene::{BoxShape, Evaporation, Object, Scene, Shape, TimeStep};
use rainstain_sph::prelude::*;

/// The default scene's parameters, no objects, ground, rain, dirt or evaporation, in `domain`.
pub fn shipped_scene(domain_min: [f32; 3], domain_max: [f32; 3]) -> Scene {
    let mut scene = Scene::default_scene();
    scene.objects.clear();
    scene.ground = None;
    scene.emitters.clear();
    scene.dirt.clear();
    scene.evaporation = Evaporation::Off;
    scene.domain.min = domain_min;
    scene.domain.max = domain_max;
    scene
}

/// A box object named `name`.
pub fn box_object(name: &str, min: [f32; 3], max: [f32; 3]) -> Object {
    Object {
        name: name.into(),
        shape: Shape::Box(BoxShape { min, max }),
        ..Default::default()
    }
}

/// Halves the Courant number (and the step cap) of an adaptive time step.
pub fn halve_courant(scene: &mut Scene) {
    if let TimeStep::Adaptive { cfl, max_dt_s } = &mut scene.sph.time_step {
        *cfl *= 0.5;
        *max_dt_s *= 0.5;
    } else {
        panic!("the shipped scene has an adaptive step");
    }
}

/// The app for `scene`.
pub fn app(scene: &Scene) -> App {
    rainstain::build_app(scene).expect("the test scene builds")
}

/// Spawns particles at rest at `points`.
pub fn spawn_points(world: &mut World, points: &[Vec3]) {
    for &p in points {
        world.spawn((FluidParticle, Position(p), Velocity(Vec3::ZERO)));
    }
}

/// A lattice block of `n` points at `spacing`, centred at `centre`.
pub fn block(centre: Vec3, n: [u32; 3], spacing: f32) -> Vec<Vec3> {
    let mut out = Vec::new();
    let half = Vec3::new(n[0] as f32 - 1.0, n[1] as f32 - 1.0, n[2] as f32 - 1.0) * 0.5;
    for i in 0..n[0] {
        for j in 0..n[1] {
            for k in 0..n[2] {
                out.push(centre + (Vec3::new(i as f32, j as f32, k as f32) - half) * spacing);
            }
        }
    }
    out
}

/// Positions and velocities of every particle.
pub fn particles(world: &mut World) -> Vec<(Vec3, Vec3)> {
    let mut q = world.query_filtered::<(&Position, &Velocity), With<FluidParticle>>();
    q.iter(world).map(|(p, v)| (p.0, v.0)).collect()
}

/// Simulated time, seconds.
pub fn time(world: &World) -> f64 {
    world.resource::<SimClock>().time_s
}

/// Steps until `t_s`.
pub fn run_until(world: &mut World, t_s: f64) {
    while time(world) < t_s {
        rainstain::step(world).expect("stable");
    }
}
