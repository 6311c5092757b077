//! Convergence of the dirt numerics (issue 12 item 5, and the exchange interval of issue 14):
//! `scenes/sill_wall.ron` as shipped, then with the dirt exchange every step instead of every
//! `dirt_interval_steps`, then with the dirt cell halved. The streak figure below the sill and
//! the mass washed off the sill may change by at most 15 % (the bound) between the
//! shipped run and each of the others.
//!
//! And the time step (issue 11 item 5): the same scene with the Courant number halved. The dust
//! washed off the sill and the number of particles that evaporated may change by at most 10 %.

mod water_common;

use rainstain::dirt::INSOLUBLE;
use rainstain::scene::Scene;
use rainstain_sph::{ParticleCounters, SimClock};
use rainstain_tests::streaks::{figure, sill_windows, volume_of};

/// What one run of the sill wall gives.
struct SillRun {
    /// The streak figure below the sill.
    figure: f64,
    /// Insoluble dust washed off the sill, kg (its net loss).
    washed_kg: f64,
    /// Insoluble dust taken off the sill, summed voxel by voxel where it lost dust, kg.
    removed_kg: f64,
    /// Particles that evaporated.
    evaporated: u64,
}

/// One run of `scene`: the dust washed off the object `sill`, the figure on the object `wall`
/// below the first sill.
fn run_sill(scene: &Scene, sill: &str, wall: &str) -> SillRun {
    let mut app = rainstain::build_app(scene).expect("the scene builds");
    let world = app.world_mut();
    rainstain::step(world).unwrap();
    let start = rainstain::object_dirt::object_volumes(world);
    let sill_start = volume_of(world, sill).channel_total_kg(INSOLUBLE);
    let meshes = rainstain::scene_build::object_meshes(scene).unwrap();
    let windows = sill_windows(scene, &meshes);
    while world.resource::<SimClock>().time_s < scene.duration_s as f64 {
        rainstain::step(world).expect("no blow-up");
    }
    let washed = sill_start - volume_of(world, sill).channel_total_kg(INSOLUBLE);
    let moved =
        rainstain::object_dirt::object_dirt(&start, &rainstain::object_dirt::object_volumes(world));
    let removed = moved
        .iter()
        .find(|o| o.object == sill)
        .and_then(|o| o.kinds.get(INSOLUBLE))
        .map_or(0.0, |k| k.removed);
    let f = figure(&volume_of(world, wall), &windows[0].window);
    SillRun {
        figure: f.anisotropy(),
        washed_kg: washed,
        removed_kg: removed,
        evaporated: world.resource::<ParticleCounters>().removed_other,
    }
}

/// (streak figure below the sill, kg washed off the sill) of one run of `scene`.
fn run(scene: &Scene) -> (f64, f64) {
    let r = run_sill(scene, "sill", "wall");
    (r.figure, r.washed_kg)
}

fn shipped_sill_wall() -> Scene {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/sill_wall.ron");
    Scene::from_path(path).expect("sill_wall.ron parses")
}

/// Runs `scene` and `scene` with the Courant number halved; prints and returns the relative changes of the
/// dust taken off `sill` (voxel by voxel: what a facade loses under the sills is not offset by
/// what its lower parts gain) and of the evaporated particles.
fn courant_changes(scene: &Scene, sill: &str, wall: &str) -> (f64, f64) {
    let mut fine = scene.clone();
    water_common::halve_courant(&mut fine);
    let (a, b) = (run_sill(scene, sill, wall), run_sill(&fine, sill, wall));
    let dw = b.removed_kg / a.removed_kg - 1.0;
    let de = b.evaporated as f64 / a.evaporated.max(1) as f64 - 1.0;
    println!(
        "Courant halved: taken off {sill} {:.3e} -> {:.3e} kg ({:+.1} %), evaporated {} -> {} \
         ({:+.1} %)",
        a.removed_kg,
        b.removed_kg,
        100.0 * dw,
        a.evaporated,
        b.evaporated,
        100.0 * de,
    );
    assert!(a.removed_kg > 0.0, "nothing washed");
    (dw, de)
}

#[test]
fn the_dust_washed_off_the_sill_does_not_depend_on_the_time_step() {
    // Few particles dry on this wall in 2.5 s (2 at the shipped step), too few for a count to
    // converge: the evaporation is checked on the facade (the ignored test below).
    let (dw, _) = courant_changes(&shipped_sill_wall(), "sill", "wall");
    assert!(
        dw.abs() <= 0.10,
        "the dust taken off changed by {:.1} %",
        100.0 * dw
    );
}

/// The default facade (one minute a run, twice): the dust the facade loses and the particles
/// that evaporate, Courant number halved. The README quotes its figures.
#[test]
#[ignore = "two default-scene runs, minutes: run with --ignored"]
fn the_facade_washed_dust_and_evaporation_do_not_depend_on_the_time_step() {
    let (dw, de) = courant_changes(&Scene::default_scene(), "facade", "facade");
    assert!(
        dw.abs() <= 0.10,
        "the dust taken off changed by {:.1} %",
        100.0 * dw
    );
    assert!(
        de.abs() <= 0.10,
        "the evaporation changed by {:.1} %",
        100.0 * de
    );
}

#[test]
fn the_streaks_do_not_depend_on_the_exchange_interval_nor_on_the_dirt_cell() {
    let shipped = shipped_sill_wall();
    let mut every_step = shipped.clone();
    every_step.resolution.dirt_interval_steps = 1;
    let mut finer = shipped.clone();
    finer.resolution.dirt_cell_fraction *= 0.5;
    let (f0, w0) = run(&shipped);
    println!(
        "shipped (cell {} × spacing, exchange every {} steps): figure {f0:.2}, washed {w0:.3e} kg",
        shipped.resolution.dirt_cell_fraction, shipped.resolution.dirt_interval_steps
    );
    let mut worst = Vec::new();
    for (name, scene) in [("every step", &every_step), ("cell halved", &finer)] {
        let (f, w) = run(scene);
        let (df, dw) = ((f / f0 - 1.0).abs(), (w / w0 - 1.0).abs());
        println!(
            "{name}: figure {f:.2} ({:+.1} %), washed {w:.3e} kg ({:+.1} %)",
            100.0 * (f / f0 - 1.0),
            100.0 * (w / w0 - 1.0)
        );
        worst.push((name, df, dw));
    }
    for (name, df, dw) in worst {
        assert!(
            df <= 0.15,
            "{name}: the figure changed by {:.1} %",
            100.0 * df
        );
        assert!(
            dw <= 0.15,
            "{name}: the washed mass changed by {:.1} %",
            100.0 * dw
        );
    }
}
