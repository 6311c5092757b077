//! A run checkpointed to disk and resumed in a fresh app ends bit-identical to one that was
//! never interrupted: every particle (in query order), every voxel, the ledger, the counters.

mod checkpoint_common;

use checkpoint_common::{box_rain, first_difference, run_until, snapshot};
use rainstain::checkpoint::{Checkpoint, RunBook};
use rainstain::scene::Scene;

/// Runs `scene` to its end straight, and again with a checkpoint at each of `splits` (seconds),
/// each written to disk, read back and resumed in a fresh app; the two must agree exactly.
fn check_resume(scene: &Scene, splits: &[f64]) {
    let end = scene.duration_s as f64;
    let mut straight = rainstain::build_app(scene).unwrap();
    run_until(straight.world_mut(), end);
    let expected = snapshot(straight.world_mut());

    let mut app = rainstain::build_app(scene).unwrap();
    for (n, &t) in splits.iter().enumerate() {
        run_until(app.world_mut(), t);
        let dir = tempfile::tempdir().unwrap();
        let mut cp = Checkpoint::capture(app.world_mut(), scene, RunBook::default(), &[]).unwrap();
        cp.write(dir.path()).unwrap();
        let before = snapshot(app.world_mut());
        drop(app);
        let read = Checkpoint::read(dir.path()).unwrap();
        app = read.restore().unwrap();
        let restored = snapshot(app.world_mut());
        assert!(
            before == restored,
            "split {n} at {t} s: the restored state differs: {}",
            first_difference(&before, &restored)
        );
    }
    run_until(app.world_mut(), end);
    let resumed = snapshot(app.world_mut());
    assert!(
        !expected.particles.is_empty()
            && expected.counters.left_domain + expected.counters.removed_other > 0,
        "the scene should have particles coming and going"
    );
    assert!(
        expected == resumed,
        "resumed at {splits:?} s: first difference: {}",
        first_difference(&expected, &resumed)
    );
}

#[test]
fn resumed_half_way_is_bit_identical() {
    check_resume(&box_rain(&[]), &[0.5]);
}

#[test]
fn resumed_before_the_first_step_and_before_the_block_is_bit_identical() {
    // Step 0: no volumes yet, nothing seeded. 0.05 s: the block (at 0.1 s) has not fired.
    check_resume(&box_rain(&["duration_s=0.4"]), &[0.0, 0.05]);
}

#[test]
fn resumed_twice_is_bit_identical() {
    check_resume(&box_rain(&[]), &[0.3, 0.65]);
}

#[test]
fn boundary_particles_resume_bit_identically() {
    check_resume(
        &box_rain(&["duration_s=0.5", "wall.boundary=BoundaryParticles"]),
        &[0.25],
    );
}

#[test]
fn fixed_time_step_and_lifetime_evaporation_resume_bit_identically() {
    check_resume(
        &box_rain(&["duration_s=0.6", "sph.time_step=Fixed(dt_s: 0.001)"]),
        &[0.2],
    );
}

#[test]
fn soluble_dirt_is_not_given_twice_to_restored_particles() {
    // The soluble model gives dirt on `Added<FluidParticle>`; restored particles must not
    // count as added. Booked initial soluble = particles emitted × concentration × mass.
    let scene = box_rain(&["duration_s=0.3"]);
    let mut app = rainstain::build_app(&scene).unwrap();
    run_until(app.world_mut(), 0.2);
    let mut cp = Checkpoint::capture(app.world_mut(), &scene, RunBook::default(), &[]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    cp.write(dir.path()).unwrap();
    let mut app = Checkpoint::read(dir.path()).unwrap().restore().unwrap();
    let w = app.world_mut();
    let initial = |w: &bevy_ecs::world::World| {
        w.resource::<rainstain::dirt::DirtLedger>()
            .by_name(rainstain::dirt::SOLUBLE)
            .unwrap()
            .initial_kg
    };
    let emitted =
        |w: &bevy_ecs::world::World| w.resource::<rainstain::sph::ParticleCounters>().emitted;
    let (kg0, n0) = (initial(w), emitted(w));
    rainstain::step(w).unwrap();
    let (kg1, n1) = (initial(w), emitted(w));
    let each = kg0 / n0 as f64;
    let given = (kg1 - kg0) / each;
    assert!(
        (given - (n1 - n0) as f64).abs() < 1e-6,
        "one step after resuming, {given} particles' worth of soluble dirt was given for {} new particles",
        n1 - n0
    );
}

#[test]
fn several_objects_resume_bit_identically() {
    // Two meshes and the ground: the walls' query order (nearest-wall ties, the boundary
    // particles' order) must survive the restore.
    for boundary in ["WallWeights", "BoundaryParticles"] {
        check_resume(
            &box_rain(&[
                "duration_s=0.5",
                &format!("wall.boundary={boundary}"),
                "objects=[(name: \"box\", shape: Box(min: [-0.1, 0.0, -0.1], max: [0.0, 0.2, 0.1])), \
                 (name: \"ball\", shape: Sphere(center: [0.08, 0.1, 0.0], radius_m: 0.07))]",
            ]),
            &[0.25],
        );
    }
}
