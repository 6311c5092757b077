//! Convergence of the dirt numerics (issue 12 item 5, and the exchange interval of issue 14):
//! `scenes/sill_wall.ron` as shipped, then with the dirt exchange every step instead of every
//! `dirt_interval_steps`, then with the dirt cell halved. The streak figure below the sill and
//! the mass washed off the sill may change by at most 15 % (the bound) between the
//! shipped run and each of the others.

use rainstain::dirt::INSOLUBLE;
use rainstain::scene::Scene;
use rainstain_sph::SimClock;
use rainstain_tests::streaks::{figure, sill_windows, volume_of};

/// (streak figure below the sill, kg washed off the sill) of one run of `scene`.
fn run(scene: &Scene) -> (f64, f64) {
    let mut app = rainstain::build_app(scene).expect("the scene builds");
    let world = app.world_mut();
    rainstain::step(world).unwrap();
    let sill_start = volume_of(world, "sill").channel_total_kg(INSOLUBLE);
    let meshes = rainstain::scene_build::object_meshes(scene).unwrap();
    let windows = sill_windows(scene, &meshes);
    while world.resource::<SimClock>().time_s < scene.duration_s as f64 {
        rainstain::step(world).expect("no blow-up");
    }
    let washed = sill_start - volume_of(world, "sill").channel_total_kg(INSOLUBLE);
    let f = figure(&volume_of(world, "wall"), &windows[0].window);
    (f.anisotropy(), washed)
}

#[test]
fn the_streaks_do_not_depend_on_the_exchange_interval_nor_on_the_dirt_cell() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/sill_wall.ron");
    let shipped = Scene::from_path(path).expect("sill_wall.ron parses");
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
