//! Kinds a plugin registers, run from a scene file: the sprinkler and the moss model are built
//! from `examples/scenes/moss_sprinkler.ron`, reachable by `--set`, and a checkpoint of the run
//! resumes bit-identically; a checkpoint refuses an emitter no registered kind saves.

use bevy_ecs::prelude::*;
use rainstain::Registry;
use rainstain::checkpoint::{Checkpoint, RunBook};
use rainstain::registry::EmitterContext;
use rainstain::scene::Scene;
use rainstain::scene_build::build_app_with;
use rainstain_examples::moss::MOSS;
use rainstain_examples::registry::example_registry;
use rainstain_examples::sprinkler::{SpiralSprinkler, SprinklerSection};
use rainstain_sph::SimClock;

const SCENE_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/moss_sprinkler.ron");

fn scene() -> Scene {
    example_registry()
        .read_scene(SCENE_PATH)
        .expect("the example scene parses")
}

fn run_until(world: &mut World, t_s: f64) {
    while world.resource::<SimClock>().time_s < t_s {
        rainstain_sph::step(world).expect("the run stays finite");
    }
}

/// Everything a checkpoint holds, as text (Rust prints floats so that they read back exactly,
/// so equal text is equal bits).
fn state_text(world: &mut World, scene: &Scene) -> String {
    let cp = Checkpoint::capture(world, scene, RunBook::default(), &[]).expect("capture");
    format!("{:?}\n{:?}\n{:?}", cp.state, cp.particles, cp.volumes)
}

#[test]
fn the_scene_runs_both_kinds_and_resumes_bit_identically() {
    let scene = scene();
    let registry = example_registry();
    let end = scene.duration_s as f64;

    let mut whole = build_app_with(&scene, &registry).expect("the scene builds");
    let world = whole.world_mut();
    run_until(world, end);
    let emitted: u64 = world
        .query::<&SpiralSprinkler>()
        .iter(world)
        .map(|s| s.emitted)
        .sum();
    assert!(emitted > 100, "the sprinkler sprays: {emitted} drops");
    let ledger = world.resource::<rainstain_dirt::DirtLedger>().clone();
    let moss = ledger.by_name(MOSS).expect("the moss kind is registered");
    assert!(
        moss.on_surface_kg > 0.0,
        "moss grows on the wet slab: {moss:?}"
    );
    assert!(moss.conservation_error < 1e-9, "{moss:?}");
    let expected = state_text(world, &scene);

    let mut first = build_app_with(&scene, &registry).unwrap();
    run_until(first.world_mut(), 0.5 * end);
    let dir = std::env::temp_dir().join(format!("rainstain-scene-plugins-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut cp = Checkpoint::capture(first.world_mut(), &scene, RunBook::default(), &[]).unwrap();
    cp.write(&dir).unwrap();
    drop(first);
    let read = Checkpoint::read_with(&dir, &registry).unwrap();
    assert!(
        read.state
            .emitters
            .iter()
            .any(|s| s.kind == "sprinkler" && s.components.len() == 1),
        "the checkpoint saves the sprinkler: {:?}",
        read.state.emitters
    );
    let mut resumed = read
        .restore_with(&registry)
        .expect("the checkpoint restores");
    let world = resumed.world_mut();
    run_until(world, end);
    let got = state_text(world, &scene);
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        got == expected,
        "the resumed run differs from the whole run"
    );
}

#[test]
fn a_checkpoint_refuses_an_emitter_no_registered_kind_saves() {
    let scene = scene();
    let mut app = build_app_with(&scene, &example_registry()).unwrap();
    let world = app.world_mut();
    rainstain_sph::step(world).unwrap();
    // The same world, as seen by a registry that does not know the sprinkler.
    world.insert_resource(Registry::standard());
    let err = Checkpoint::capture(world, &scene, RunBook::default(), &[]).unwrap_err();
    assert!(
        err.to_string().contains("1 emitter entity")
            && err.to_string().contains("no kind the registry saves"),
        "the error says what would be lost: {err}"
    );
}

#[test]
fn unknown_kinds_are_errors_naming_the_file_and_line() {
    // Read without the example registry's table, the scene names its first unknown kind.
    let err = Scene::from_path(SCENE_PATH).expect_err("the built-in table has no sprinkler");
    let text = err.to_string();
    assert!(
        text.contains("moss_sprinkler.ron:16:9:") && text.contains("`Sprinkler`"),
        "the file, the line and the kind: {text}"
    );
}

#[test]
fn a_plugin_section_is_checked_and_read_like_a_built_in_one() {
    // Its own rules run with the scene's (the field is named as `--set` takes it).
    let mut bad = scene();
    bad.apply_override("emitters.0.arms=0").unwrap();
    let errors = bad.validate().unwrap_err();
    assert_eq!(errors[0].field(), Some("emitters.0.arms"), "{errors:?}");
    // The builder refuses it too, naming the section.
    let err = build_app_with(&bad, &example_registry()).expect_err("0 arms is refused");
    assert!(err.to_string().contains("emitters.0"), "{err}");
    // A misspelt field is refused where it is written, and the scene is unchanged.
    let mut typo = scene();
    let err = typo
        .apply_override("emitters.0=Sprinkler(rate_drop_per_s: 5.0)")
        .unwrap_err()
        .to_string();
    assert!(err.contains("rate_drop_per_s"), "{err}");
    assert_eq!(typo, scene());
    let mut dirt = scene();
    dirt.apply_override("dirt.0.growth_kg_per_s=-1").unwrap();
    let errors = dirt.validate().unwrap_err();
    assert_eq!(
        errors[0].field(),
        Some("dirt.0.growth_kg_per_s"),
        "{errors:?}"
    );
}

#[test]
fn set_reaches_a_plugin_section() {
    let mut scene = scene();
    scene
        .apply_override("emitters.0.rate_drops_per_s=1600")
        .expect("a path into the section");
    let mut app = build_app_with(&scene, &example_registry()).unwrap();
    let world = app.world_mut();
    let rates: Vec<f64> = world
        .query::<&SpiralSprinkler>()
        .iter(world)
        .map(|s| s.rate_drops_per_s)
        .collect();
    assert_eq!(rates, vec![1600.0]);
    // The saved scene (scene.ron, checkpoints) reads back to the same section.
    let again = example_registry()
        .parse_scene(&scene.to_ron_string(), "saved")
        .unwrap();
    assert_eq!(again.emitters, scene.emitters);
    assert_eq!(again.dirt, scene.dirt);
    // And a sweep over it makes one scene per value.
    let sweep: rainstain::scene::Sweep = "emitters.0.arms=1,3".parse().unwrap();
    let arms: Vec<u32> = sweep
        .scenes(&scene)
        .unwrap()
        .iter()
        .map(|s| s.emitters[0].get::<SprinklerSection>().unwrap().arms)
        .collect();
    assert_eq!(arms, [1, 3]);
}

#[test]
fn every_registered_kind_documents_defaults_that_read_back() {
    let registry = example_registry();
    let ctx = EmitterContext {
        seed: 1,
        event_start_s: 0.0,
    };
    for kind in registry.emitter_kinds() {
        let mut world = World::new();
        let before = world.query::<Entity>().iter(&world).count();
        let section = registry.scene_kinds().emitter_defaults(kind.name).unwrap();
        kind.spawn(&mut world, &section, &ctx)
            .unwrap_or_else(|e| panic!("`{}` defaults: {e}", kind.name));
        assert_eq!(
            world.query::<Entity>().iter(&world).count(),
            before + 1,
            "`{}` spawns one emitter",
            kind.name
        );
    }
    for kind in registry.dirt_model_kinds() {
        let mut app = bevy_app::App::new();
        app.add_plugins((rainstain_sph::SphPlugin, rainstain_dirt::DirtPlugin));
        let section = registry
            .scene_kinds()
            .dirt_model_defaults(kind.name)
            .unwrap();
        kind.build(&mut app, &section)
            .unwrap_or_else(|e| panic!("`{}` defaults: {e}", kind.name));
    }
    // What `describe` prints for every kind reads back as a scene with the registry.
    let text = registry.describe();
    let (emitters, dirt) = text.split_once("dirt: [").unwrap();
    let (dirt, rest) = dirt.split_once("outputs: (formats: [").unwrap();
    let (formats, _boundary_methods) = rest.split_once("\n]),").unwrap();
    let scene = registry
        .parse_scene(
            &format!(
                "(emitters: [{}], dirt: [{}], outputs: (formats: [{}]))",
                &emitters["emitters: [".len()..]
                    .trim()
                    .trim_end_matches("],"),
                dirt.trim().trim_end_matches("],"),
                formats.trim()
            ),
            "described.ron",
        )
        .unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(scene.emitters.len(), registry.emitter_kinds().len());
    assert_eq!(scene.dirt.len(), registry.dirt_model_kinds().len());
    assert_eq!(
        scene.outputs.formats.len(),
        registry.output_format_kinds().len()
    );
    assert!(!registry.output_format_kinds().is_empty());
    // Every format's defaults pass its rules.
    for kind in registry.output_format_kinds() {
        let section = registry
            .scene_kinds()
            .output_format_defaults(kind.name)
            .unwrap();
        let mut scene = Scene::default();
        scene.outputs.formats = vec![section];
        let errors = scene.validate().err().unwrap_or_default();
        assert!(
            errors
                .iter()
                .all(|e| !e.field().is_some_and(|f| f.starts_with("outputs.formats"))),
            "`{}` defaults break its rules: {errors:?}",
            kind.name
        );
    }
}
