//! The wall lookups' share of a step (issue 10, item 6: at most 15 %), on the shipped default
//! scene (the facade in rain) once the water is on it. Ignored by default (a timing, not a
//! check; the machine is shared, so only the ratio means much):
//! `cargo test --release -p rainstain_tests --test walls_step_share -- --ignored --nocapture`
//!
//! A step is timed whole; then, on the same state, the two systems that query the SDFs: the
//! contacts (every wall's SDF at every particle) and the collision with its leak check (the
//! SDFs again at the end of the motion). The wall density and force loops only read the stored
//! contacts and are timed with them as "wall terms".

use std::time::Instant;

use bevy_ecs::system::RunSystemOnce;
use rainstain::scene::Scene;
use rainstain_sph::{FluidArrays, SimClock};
use rainstain_wall::{
    add_wall_density, apply_wall_adhesion, apply_wall_drag, apply_wall_friction,
    apply_wall_pressure, compute_wall_contacts, resolve_wall_collisions,
};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[test]
#[ignore]
fn wall_lookups_share_of_a_default_scene_step() {
    share(Scene::default_scene(), "default scene");
}

/// The same at the default SDF resolution (nodes half the particle spacing apart, sparse),
/// which the shipped scene does not use yet (it keeps `sdf_nodes: 64`).
#[test]
#[ignore]
fn wall_lookups_share_at_the_default_sdf_spacing() {
    let mut scene = Scene::default_scene();
    scene.apply_override("resolution.sdf_nodes=None").unwrap();
    share(scene, "default scene, 5 mm SDF");
}

fn share(scene: Scene, what: &str) {
    let mut app = rainstain::build_app(&scene).expect("the default scene builds");
    let world = app.world_mut();
    // Rain until 1.5 s: the facade is wet and the sills run.
    while world.resource::<SimClock>().time_s < 1.5 {
        rainstain::step(world).expect("no blow-up");
    }
    let runs = 15;
    let (mut step, mut lookups, mut terms) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..runs {
        let t = Instant::now();
        rainstain::step(world).unwrap();
        step.push(t.elapsed().as_secs_f64());
        // The same state again (the step's end): the SDF queries of a step.
        let t = Instant::now();
        world.run_system_once(compute_wall_contacts).unwrap();
        world.run_system_once(resolve_wall_collisions).unwrap();
        lookups.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        world.run_system_once(add_wall_density).unwrap();
        world.run_system_once(apply_wall_pressure).unwrap();
        world.run_system_once(apply_wall_friction).unwrap();
        world.run_system_once(apply_wall_adhesion).unwrap();
        world.run_system_once(apply_wall_drag).unwrap();
        terms.push(t.elapsed().as_secs_f64());
    }
    let n = world.resource::<FluidArrays>().len();
    let (s, l, w) = (median(step), median(lookups), median(terms));
    eprintln!(
        "{what} at t = {:.2} s, {n} particles, {} threads: step {:.2} ms (median of \
         {runs}); SDF lookups (contacts + collision) {:.2} ms = {:.1} % of the step; wall \
         terms (density, pressure, friction, adhesion, drag) {:.2} ms = {:.1} %",
        world.resource::<SimClock>().time_s,
        rayon::current_num_threads(),
        s * 1e3,
        l * 1e3,
        100.0 * l / s,
        w * 1e3,
        100.0 * w / s,
    );
    assert!(n > 1000, "water in the scene: {n}");
}
