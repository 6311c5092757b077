//! The built-in kinds go through the registry like any plugin kind: `Registry::standard`
//! registers every built-in section kind of the schema (the same table the scene crate reads
//! with on its own), a kind is built from the section the scene holds, and every kind's
//! documented defaults read back.

use bevy_ecs::prelude::*;
use rainstain::Registry;
use rainstain::emit::{DripLineEmitter, PointEmitter};
use rainstain::registry::EmitterContext;
use rainstain::scene::{Scene, SceneKinds};
use rainstain::scene_build::{BuildError, build_app, build_app_with};

#[test]
fn the_standard_registry_has_every_built_in_section_of_the_schema() {
    let registry = Registry::standard();
    // The same kinds, of the same section types, in the same order.
    assert_eq!(registry.scene_kinds(), &SceneKinds::built_in());
    let emitters: Vec<&str> = registry.emitter_kinds().iter().map(|k| k.name).collect();
    assert_eq!(emitters, SceneKinds::built_in().emitter_names());
    let dirt: Vec<&str> = registry.dirt_model_kinds().iter().map(|k| k.name).collect();
    assert_eq!(dirt, SceneKinds::built_in().dirt_model_names());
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
        let section = registry
            .scene_kinds()
            .emitter_defaults(kind.name)
            .expect("every emitter kind has a section kind");
        kind.spawn(&mut world, &section, &ctx)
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
fn a_kind_builds_from_its_section() {
    let line = only::<DripLineEmitter>(&scene_with(
        "DripLine(from: [-0.2, 1, 0], to: [0.2, 1, 0], rate_drops_per_s: 80, start_s: 0.1)",
    ));
    assert_eq!(line.rate_drops_per_s, 80.0);
    assert_eq!(line.start_s, 0.1f32 as f64);
    let point = only::<PointEmitter>(&scene_with("Point(position: [0, 1, 0.5])"));
    assert_eq!(point.position.z, 0.5);
}

#[test]
fn a_kind_the_registry_cannot_build_names_the_section() {
    // Read with the built-in table, built with a registry that lacks `Point`'s builder.
    let scene = scene_with("Point(position: [0, 1, 0.5])");
    let rain_only = Registry::default()
        .boundary_method("WallWeights", rainstain::kinds::add_wall_weights)
        .emitter::<rainstain::scene::RainSection, _>(
            "Rain",
            |_, _| -> Result<rainstain::emit::RainEmitter, String> { Err("unused".into()) },
        );
    let Err(BuildError::Field { field, message }) = build_app_with(&scene, &rain_only) else {
        panic!("a kind without a builder builds");
    };
    assert_eq!(field, "emitters.0");
    assert!(message.contains("no emitter kind `Point`"), "{message}");
    assert!(message.contains("registered: Rain"), "{message}");
}

#[test]
fn an_unknown_kind_or_a_misspelt_field_is_a_parse_error_at_its_line() {
    let unknown = Scene::from_str("(duration_s: 0.5,\n emitters: [Hose(rate: 1)])", "hose.ron")
        .unwrap_err()
        .to_string();
    assert!(unknown.starts_with("hose.ron:2:"), "{unknown}");
    assert!(unknown.contains("unknown emitter kind `Hose`"), "{unknown}");
    assert!(
        unknown.contains("Rain, DripLine, Point, Block"),
        "{unknown}"
    );
    let typo = Scene::from_str(
        "(duration_s: 0.5,\n emitters: [Point(rate_drops_per_s: 5,\n   nozzle: 1)])",
        "typo.ron",
    )
    .unwrap_err()
    .to_string();
    assert!(typo.starts_with("typo.ron:3:"), "{typo}");
    assert!(typo.contains("nozzle"), "{typo}");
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
    let (dirt, rest) = dirt.split_once("outputs: (formats: [").unwrap();
    let (formats, methods) = rest.split_once("\n]),").unwrap();
    // The standard registry has no output format; the last line names the boundary methods.
    assert_eq!(formats.trim(), "", "{text}");
    assert!(Registry::standard().output_format_kinds().is_empty());
    assert_eq!(
        methods.trim(),
        "// wall: (boundary: NAME), NAME one of: WallWeights, BoundaryParticles",
        "{text}"
    );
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

/// Marks an app built with the test's own boundary method.
#[derive(Resource)]
struct GhostWalls;

/// A boundary method of the test's own: the built-in walls, plus its mark.
fn add_ghost_walls(app: &mut bevy_app::App) {
    app.add_plugins(rainstain::wall::WallPlugin);
    app.insert_resource(GhostWalls);
}

#[test]
fn a_boundary_method_is_registered_in_one_line_and_chosen_by_name() {
    let registry = Registry::standard().boundary_method("Ghost", add_ghost_walls);
    assert_eq!(
        registry.boundary_method_names(),
        ["WallWeights", "BoundaryParticles", "Ghost"]
    );
    assert_eq!(
        Registry::standard().scene_kinds().boundary_method_names(),
        SceneKinds::built_in().boundary_method_names()
    );
    let text = "(duration_s: 0.01, wall: (boundary: Ghost))";
    let scene = registry
        .parse_scene(text, "ghost.ron")
        .expect("the registry's method");
    let app = build_app_with(&scene, &registry).expect("builds");
    assert!(app.world().contains_resource::<GhostWalls>());
    // The built-in methods still build; the standard registry does not know the test's.
    let particles = Scene::from_str("(wall: (boundary: BoundaryParticles))", "b.ron").unwrap();
    let app = build_app(&particles).expect("builds");
    assert!(!app.world().contains_resource::<GhostWalls>());
    let err = Scene::from_str(text, "ghost.ron").unwrap_err().to_string();
    assert!(err.contains("unknown boundary method `Ghost`"), "{err}");
    // A scene built in code naming a method its registry lacks names the field.
    let mut odd = Scene::default_scene();
    odd.wall.boundary = rainstain::scene::BoundaryMethod::named("Ghost");
    match build_app(&odd) {
        Err(e) => {
            let e = e.to_string();
            assert!(
                e.contains("wall.boundary") && e.contains("no boundary method `Ghost`"),
                "{e}"
            );
        }
        Ok(_) => panic!("the standard registry has no `Ghost`"),
    }
}
