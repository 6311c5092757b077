//! Streaks below a sill (issue 12, STREAKS.md): `scenes/sill_wall.ron`, a plain wall with one
//! sloped sill under random rain, with the default scene's SPH, wall and dirt parameters and
//! the default wash, carry and deposit law. The rain washes the sill; the water running off its
//! front edge clings round the underside and runs down the wall in rivulets, which wash clean
//! paths and leave the sill's dust along them. Over the 30 cm below the sill (from one particle
//! spacing under it: the sill's own drip band is not the wall) the pattern is at least 8 times
//! longer along the fall line than across it, with a coefficient of variation of at least 0.2
//! (the target); dust is conserved to 1e-6 every step.

use rainstain::dirt::{DirtLedger, INSOLUBLE};
use rainstain::scene::Scene;
use rainstain_sph::SimClock;
use rainstain_tests::streaks::{figure, sill_windows, volume_of};

#[test]
fn rain_on_a_sill_draws_streaks_on_the_wall_below() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/sill_wall.ron");
    let scene = Scene::from_path(path).expect("sill_wall.ron parses");
    let mut app = rainstain::build_app(&scene).expect("the scene builds");
    let world = app.world_mut();
    rainstain::step(world).unwrap();
    let sill_start = volume_of(world, "sill").channel_total_kg(INSOLUBLE);
    let meshes = rainstain::scene_build::object_meshes(&scene).unwrap();
    let windows = sill_windows(&scene, &meshes);
    assert_eq!(windows.len(), 1);
    let before = figure(&volume_of(world, "wall"), &windows[0].window);
    while world.resource::<SimClock>().time_s < scene.duration_s as f64 {
        rainstain::step(world).expect("no blow-up");
        let ledger = world.resource::<DirtLedger>();
        assert!(ledger.check(1e-6).is_ok(), "{:?}", ledger.check(1e-6));
    }
    let sill = volume_of(world, "sill").channel_total_kg(INSOLUBLE);
    let wall = volume_of(world, "wall");
    let f = figure(&wall, &windows[0].window);
    let washed = 1.0 - sill / sill_start;
    let w = &windows[0].window;
    let area = f64::from(w.width_m * w.height_m);
    let gained = (f.mean_kg_m2 - before.mean_kg_m2) * area;
    println!("below the sill: {f}");
    println!(
        "sill washed {:.1} % ({:.3e} kg); the 30 cm below it gained {:.3e} kg ({:.1} % of it)",
        100.0 * washed,
        sill_start - sill,
        gained,
        100.0 * gained / (sill_start - sill)
    );
    assert!(washed > 0.02, "the rain washes the sill: {washed}");
    assert!(f.cv >= 0.2, "a pattern, not an even wall: {f}");
    assert!(
        f.anisotropy() >= 8.0,
        "streaks at least 8 times longer than wide: {f}"
    );
    assert!(
        gained > 0.0,
        "the wall below keeps some of the sill's dust: {gained:e} kg"
    );
}
