//! A kind registered at run time reads, checks, overrides and writes back like a built-in one.

use rainstain_scene::{
    Checker, DirtRules, EmitterRules, Intensity, Override, Scene, SceneKinds, Sweep,
};
use serde::{Deserialize, Serialize};

/// An emitter section of another crate: a vector field, an enum field and a number.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Tap {
    #[serde(with = "rainstain_scene::fields::vec3")]
    position: [f32; 3],
    intensity: Intensity,
    rate_drops_per_s: f32,
    start_s: f32,
}

impl Default for Tap {
    fn default() -> Self {
        Tap {
            position: [0.0, 0.5, 0.0],
            intensity: Intensity::MmPerHour(5.0),
            rate_drops_per_s: 10.0,
            start_s: 0.0,
        }
    }
}

impl EmitterRules for Tap {
    fn start_s(&self) -> f32 {
        self.start_s
    }
    fn check(&self, _scene: &Scene, at: &str, c: &mut Checker) {
        c.positive(&format!("{at}.rate_drops_per_s"), self.rate_drops_per_s);
    }
}

/// A dirt model section of another crate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Lichen {
    growth_kg_per_s: f32,
}

impl Default for Lichen {
    fn default() -> Self {
        Lichen {
            growth_kg_per_s: 1e-6,
        }
    }
}

impl DirtRules for Lichen {
    fn check(&self, at: &str, c: &mut Checker) {
        c.non_negative(&format!("{at}.growth_kg_per_s"), self.growth_kg_per_s);
    }
}

fn kinds() -> SceneKinds {
    SceneKinds::built_in()
        .emitter::<Tap>("Tap")
        .dirt_model::<Lichen>("Lichen")
}

const SCENE: &str = "(
    emitters: [
        Tap(intensity: DropsPerSecondPerM2(30), position: [0.1, 0.2, 0.3]),
        Point(rate_drops_per_s: 2),
    ],
    dirt: [Lichen(growth_kg_per_s: 2e-6), Insoluble()],
)";

fn scene() -> Scene {
    Scene::from_str_with(SCENE, "taps.ron", &kinds()).expect("the scene reads with its kinds")
}

#[test]
fn a_plugin_section_reads_its_vectors_enums_and_defaults() {
    let scene = scene();
    let tap = scene.emitters[0].get::<Tap>().expect("a Tap");
    assert_eq!(scene.emitters[0].kind(), "Tap");
    assert_eq!(tap.position, [0.1, 0.2, 0.3]);
    assert_eq!(tap.intensity, Intensity::DropsPerSecondPerM2(30.0));
    assert_eq!(
        tap.rate_drops_per_s, 10.0,
        "a field left out takes the default"
    );
    assert!(
        scene.emitters[0]
            .get::<rainstain_scene::PointSection>()
            .is_none()
    );
    assert_eq!(scene.dirt[0].kind(), "Lichen");
    assert_eq!(scene.dirt[0].get::<Lichen>().unwrap().growth_kg_per_s, 2e-6);
    assert_eq!(scene.dirt[1].kind(), "Insoluble");
}

#[test]
fn a_scene_with_plugin_kinds_writes_back_what_it_read() {
    let scene = scene();
    let text = scene.to_ron_string();
    assert!(
        text.contains("Tap("),
        "the kind is written by its name: {text}"
    );
    let again = Scene::from_str_with(&text, "again.ron", &kinds()).expect("reads back");
    assert_eq!(again.emitters, scene.emitters);
    assert_eq!(again.dirt, scene.dirt);
}

#[test]
fn an_error_inside_a_plugin_section_names_its_line_and_column() {
    let text =
        "(\n    emitters: [\n        Tap(\n            rate_drop_per_s: 3,\n        ),\n    ],\n)";
    let err = Scene::from_str_with(text, "taps.ron", &kinds())
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("taps.ron:4:"),
        "the line of the misspelt field: {err}"
    );
    assert!(err.contains("rate_drop_per_s"), "names the field: {err}");
    assert!(
        err.contains("rate_drops_per_s"),
        "names the fields it has: {err}"
    );

    let text = "(emitters: [Tap(intensity: MmPerDay(3))])";
    let err = Scene::from_str_with(text, "taps.ron", &kinds())
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("taps.ron:1:"), "{err}");
    assert!(
        err.contains("MmPerHour"),
        "names the variants of the enum: {err}"
    );
}

#[test]
fn an_unknown_kind_lists_the_kinds_and_the_old_form_gets_a_hint() {
    let err = Scene::from_str("(emitters: [Tap()])", "taps.ron")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("taps.ron:1:"), "{err}");
    assert!(
        err.contains("`Tap`") && err.contains("Rain, DripLine, Point, Block"),
        "{err}"
    );

    let old = "(emitters: [Plugin(kind: \"tap\", params: ())])";
    let err = Scene::from_str_with(old, "old.ron", &kinds())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("unknown emitter kind `Plugin`") && err.contains("rather than `Plugin("),
        "a hint to the new form: {err}"
    );

    let err = Scene::from_str_with("(dirt: [Moss()])", "d.ron", &kinds())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("dirt model kind `Moss`") && err.contains("Lichen"),
        "{err}"
    );
}

#[test]
fn the_checks_of_a_plugin_section_run_with_the_scene() {
    let text = "(emitters: [Tap(rate_drops_per_s: -1)], dirt: [Lichen(growth_kg_per_s: -1)])";
    let scene = Scene::from_str_with(text, "taps.ron", &kinds()).expect("parses");
    let errors: Vec<String> = scene
        .validate()
        .unwrap_err()
        .iter()
        .map(|e| e.to_string())
        .collect();
    assert!(
        errors
            .iter()
            .any(|e| e.starts_with("emitters.0.rate_drops_per_s: must be > 0")),
        "{errors:?}"
    );
    assert!(
        errors
            .iter()
            .any(|e| e.starts_with("dirt.0.growth_kg_per_s: must be >= 0")),
        "{errors:?}"
    );
}

#[test]
fn set_and_sweep_reach_a_plugin_section() {
    let mut scene = scene();
    scene
        .apply(&Override::parse("emitters.0.rate_drops_per_s=25").unwrap())
        .expect("sets a plugin field");
    scene
        .apply(&Override::parse("emitters.0.intensity=MmPerHour(12)").unwrap())
        .expect("sets an enum field");
    let tap = scene.emitters[0].get::<Tap>().unwrap();
    assert_eq!(tap.rate_drops_per_s, 25.0);
    assert_eq!(tap.intensity, Intensity::MmPerHour(12.0));
    assert_eq!(
        scene.kinds,
        kinds(),
        "the scene keeps its kinds through an override"
    );

    let err = scene
        .apply(&Override::parse("emitters.0.rate=1").unwrap())
        .unwrap_err()
        .to_string();
    assert!(err.contains("emitters.0.rate"), "names the path: {err}");

    let sweep = Sweep::parse("dirt.0.growth_kg_per_s=1e-6,3e-6").unwrap();
    let scenes = sweep.scenes(&scene).expect("sweeps a plugin field");
    let growth: Vec<f32> = scenes
        .iter()
        .map(|s| s.dirt[0].get::<Lichen>().unwrap().growth_kg_per_s)
        .collect();
    assert_eq!(growth, vec![1e-6, 3e-6]);
}

#[test]
fn the_defaults_of_each_kind_read_back() {
    let kinds = kinds();
    for name in kinds.emitter_names() {
        let defaults = kinds.emitter_defaults(name).unwrap();
        let scene = Scene {
            emitters: vec![defaults.clone()],
            kinds: kinds.clone(),
            ..Scene::default()
        };
        let again = Scene::from_str_with(&scene.to_ron_string(), "d.ron", &kinds).unwrap();
        assert_eq!(again.emitters, vec![defaults], "{name}");
    }
    assert_eq!(
        kinds.dirt_model_names(),
        vec!["Insoluble", "Soluble", "Lichen"]
    );
}

#[test]
fn registering_the_same_kind_twice_is_harmless() {
    let twice = kinds().emitter::<Tap>("Tap");
    assert_eq!(twice, kinds());
}

#[test]
#[should_panic(expected = "registered twice")]
fn two_types_under_one_name_are_a_programming_error() {
    let _ = kinds().emitter::<Lichen2>("Tap");
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Lichen2 {
    x: f32,
}

impl EmitterRules for Lichen2 {}

#[test]
fn boundary_methods_are_named_from_the_table() {
    use rainstain_scene::BoundaryMethod;
    let scene = Scene::from_str("(wall: (boundary: BoundaryParticles))", "b.ron").unwrap();
    assert_eq!(scene.wall.boundary, BoundaryMethod::BOUNDARY_PARTICLES);
    assert!(
        scene
            .to_ron_string()
            .contains("boundary: BoundaryParticles")
    );
    assert_eq!(Scene::default().wall.boundary.name(), "WallWeights");

    let text = "(\n    wall: (boundary: Ghost),\n)";
    let err = Scene::from_str(text, "b.ron").unwrap_err().to_string();
    assert!(err.starts_with("b.ron:2:"), "the line: {err}");
    assert!(
        err.contains("unknown boundary method `Ghost`")
            && err.contains("WallWeights, BoundaryParticles"),
        "{err}"
    );

    let with_ghost = kinds().boundary_method("Ghost");
    let mut scene = Scene::from_str_with(text, "b.ron", &with_ghost).expect("a registered method");
    assert_eq!(scene.wall.boundary.name(), "Ghost");
    scene
        .apply(&Override::parse("wall.boundary=WallWeights").unwrap())
        .expect("--set names a method");
    assert_eq!(scene.wall.boundary, BoundaryMethod::WALL_WEIGHTS);
    scene
        .apply(&Override::parse("wall.boundary=Ghost").unwrap())
        .expect("the scene keeps its table");
    assert!(
        scene
            .apply(&Override::parse("wall.boundary=Phantom").unwrap())
            .is_err()
    );
}
