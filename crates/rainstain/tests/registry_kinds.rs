//! The built-in kinds go through the registry like any plugin kind: `Registry::standard`
//! registers every built-in section of the schema, a built-in kind named through
//! `Plugin(kind: ..., params: ...)` builds the same emitter as its typed section, and every
//! kind's documented defaults read back.

use bevy_ecs::prelude::*;
use rainstain::Registry;
use rainstain::emit::{DripLineEmitter, PointEmitter};
use rainstain::registry::EmitterContext;
use rainstain::scene::{DirtModel, EmitterSection, KindParams, Scene};
use rainstain::scene_build::{BuildError, build_app};

/// The schema's built-in variant names (all but `Plugin`).
fn builtin(variants: &[&'static str]) -> Vec<&'static str> {
    variants
        .iter()
        .copied()
        .filter(|v| *v != "Plugin")
        .collect()
}

#[test]
fn the_standard_registry_has_every_built_in_section_of_the_schema() {
    let registry = Registry::standard();
    let emitters: Vec<&str> = registry.emitter_kinds().iter().map(|k| k.name).collect();
    assert_eq!(emitters, builtin(EmitterSection::VARIANTS));
    let dirt: Vec<&str> = registry.dirt_model_kinds().iter().map(|k| k.name).collect();
    assert_eq!(dirt, builtin(DirtModel::VARIANTS));
    // Checkpoints keep the names they always had.
    let saved: Vec<&str> = registry
        .saved_kinds()
        .iter()
        .map(|k| k.name.as_str())
        .collect();
    assert_eq!(saved, ["rain", "drip_line", "point", "block"]);
}

#[test]
fn every_built_in_kind_spawns_from_its_documented_defaults() {
    let registry = Registry::standard();
    let ctx = EmitterContext {
        seed: 3,
        event_start_s: 0.0,
    };
    for kind in registry.emitter_kinds() {
        let mut world = World::new();
        let before = world.query::<Entity>().iter(&world).count();
        kind.spawn(&mut world, KindParams::Text(&kind.defaults_ron), &ctx)
            .unwrap_or_else(|e| panic!("`{}`: {e}", kind.name));
        let after = world.query::<Entity>().iter(&world).count();
        assert_eq!(after, before + 1, "`{}`", kind.name);
    }
}

/// A scene with one emitter section, written as given.
fn scene_with(emitter: &str) -> Scene {
    Scene::from_str(
        &format!(
            "(duration_s: 0.5, domain: (min: [-1, -0.1, -1], max: [1, 2, 1]), \
             emitters: [{emitter}])"
        ),
        "kinds.ron",
    )
    .unwrap()
}

fn only<C: Component + Clone>(scene: &Scene) -> C {
    let mut app = build_app(scene).unwrap();
    let world = app.world_mut();
    let mut q = world.query::<&C>();
    let all: Vec<C> = q.iter(world).cloned().collect();
    assert_eq!(all.len(), 1);
    all[0].clone()
}

#[test]
fn a_built_in_kind_named_as_a_plugin_builds_the_same_emitter() {
    let typed = only::<DripLineEmitter>(&scene_with(
        "DripLine(from: [-0.2, 1, 0], to: [0.2, 1, 0], rate_drops_per_s: 80, start_s: 0.1)",
    ));
    let named = only::<DripLineEmitter>(&scene_with(
        "Plugin(kind: \"DripLine\", params: (from: [-0.2, 1, 0], to: [0.2, 1, 0], \
         rate_drops_per_s: 80, start_s: 0.1))",
    ));
    assert_eq!(named, typed);
    assert_eq!(typed.rate_drops_per_s, 80.0);
    assert_eq!(typed.start_s, 0.1f32 as f64);
    let point = only::<PointEmitter>(&scene_with("Point(position: [0, 1, 0.5])"));
    assert_eq!(point.position.z, 0.5);
}

#[test]
fn an_unknown_kind_or_bad_params_name_the_field() {
    let Err(BuildError::Field { field, message }) =
        build_app(&scene_with("Plugin(kind: \"Hose\", params: ())"))
    else {
        panic!("an unknown kind builds");
    };
    assert_eq!(field, "emitters.0.kind");
    assert!(
        message.contains("Rain, DripLine, Point, Block"),
        "{message}"
    );
    let Err(BuildError::Field { field, message }) = build_app(&scene_with(
        "Plugin(kind: \"Point\", params: (rate_drops_per_s: 5, nozzle: 1))",
    )) else {
        panic!("a misspelt field builds");
    };
    assert_eq!(field, "emitters.0.params");
    assert!(message.contains("nozzle"), "{message}");
}

#[test]
fn a_dirt_model_listed_twice_is_an_error_naming_the_second() {
    let scene =
        Scene::from_str("(dirt: [Soluble(), Insoluble(), Soluble()])", "twice.ron").unwrap();
    let errors = scene.validate().unwrap_err();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!(errors[0].field(), Some("dirt.2"));
    assert!(errors[0].to_string().contains("dirt.0"), "{}", errors[0]);
}

#[test]
fn every_entry_that_describe_prints_builds_as_a_scene_entry() {
    // What `rainstain kinds` prints: each line is a scene entry a user can paste.
    let text = Registry::standard().describe();
    let (emitters, dirt) = text.split_once("dirt: [").unwrap();
    let entries = |block: &str| -> Vec<String> {
        block
            .lines()
            .map(str::trim)
            .filter(|l| l.ends_with("),"))
            .map(|l| l.trim_end_matches(',').to_string())
            .collect()
    };
    let emitters = entries(emitters);
    assert_eq!(
        emitters.len(),
        Registry::standard().emitter_kinds().len(),
        "{text}"
    );
    for e in &emitters {
        let scene = scene_with(e);
        let mut app = build_app(&scene).unwrap_or_else(|err| panic!("{e}: {err}"));
        let world = app.world_mut();
        let n = world
            .query::<&rainstain::emit::EmitterEntity>()
            .iter(world)
            .count();
        assert_eq!(n, 1, "{e}");
    }
    let dirt = entries(dirt);
    assert_eq!(
        dirt.len(),
        Registry::standard().dirt_model_kinds().len(),
        "{text}"
    );
    for d in &dirt {
        let scene = Scene::from_str(&format!("(duration_s: 0.5, dirt: [{d}])"), "kinds.ron")
            .unwrap_or_else(|err| panic!("{d}: {err}"));
        let _app = build_app(&scene).unwrap_or_else(|err| panic!("{d}: {err}"));
    }
}
