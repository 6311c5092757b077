//! The scene files in `scenes/` parse, validate and round-trip.

use std::path::PathBuf;

use rainstain_scene::{BlockSection, RainSection, Scene, SceneKinds, Shape};

fn scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

fn load(name: &str) -> Scene {
    let scene = Scene::from_path(scenes_dir().join(name)).unwrap_or_else(|e| panic!("{e}"));
    if let Err(errors) = scene.validate() {
        let lines: Vec<String> = errors.iter().map(ToString::to_string).collect();
        panic!("{name} does not validate:\n{}", lines.join("\n"));
    }
    scene
}

#[test]
fn every_scene_file_parses_and_validates() {
    let mut count = 0;
    for entry in std::fs::read_dir(scenes_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            load(path.file_name().unwrap().to_str().unwrap());
            count += 1;
        }
    }
    assert!(
        count >= 4,
        "expected at least the four built-in scenes, found {count}"
    );
}

#[test]
fn default_scene_is_the_facade_in_the_rain() {
    let scene = Scene::default_scene();
    assert_eq!(scene, load("default.ron").with_base_dir(None));
    scene.validate().unwrap();
    assert!(matches!(scene.objects[0].shape, Shape::Facade(_)));
    assert!(scene.ground.is_some());
    assert_eq!(scene.emitters.len(), 1);
    assert!(scene.emitters[0].get::<RainSection>().is_some());
    assert_eq!(scene.dirt.len(), 2);
}

#[test]
fn bunny_scene_is_the_papers_experiment() {
    let scene = load("bunny.ron");
    // The walls' SDF at the default spacing (the paper's 64³ grid is an override).
    assert_eq!(scene.resolution.sdf_nodes, None);
    assert_eq!(scene.wall.adhesion_k_w, 10000.0);
    let Shape::Mesh(mesh) = &scene.objects[0].shape else {
        panic!("the bunny is a mesh")
    };
    assert_eq!(
        scene.resolve_path(&mesh.path),
        scenes_dir().join("bunny.obj")
    );
}

#[test]
fn dam_break_is_a_block_without_objects_of_its_own() {
    let scene = load("dam_break.ron");
    assert!(scene.dirt.is_empty());
    let block = scene.emitters[0].get::<BlockSection>().expect("a block");
    assert_eq!(block.particle_count(scene.sph.spacing_m), 25 * 40 * 40);
}

#[test]
fn pretty_output_round_trips() {
    for scene in [Scene::default(), Scene::default_scene(), load("bunny.ron")] {
        let text = scene.to_ron_string();
        let back = Scene::from_str(&text, "round-trip").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, scene.clone().with_base_dir(None));
    }
}

#[test]
fn empty_file_is_the_default_scene() {
    assert_eq!(Scene::from_str("()", "empty").unwrap(), Scene::default());
    Scene::default().validate().unwrap();
}

/// Every field of the schema (every key the serializer writes for the default scene and for
/// one value of each enum variant) appears in the commented reference scene.
#[test]
fn reference_scene_documents_every_field() {
    let reference = std::fs::read_to_string(scenes_dir().join("reference.ron")).unwrap();
    let mut everything = Scene::default_scene();
    everything.apply_override("threads=4").unwrap();
    everything
        .apply_override("outputs.particles_every_steps=100")
        .unwrap();
    everything
        .apply_override("outputs.timelapse_every_s=0.5")
        .unwrap();
    everything
        .apply_override("outputs.checkpoint_every_s=10")
        .unwrap();
    everything
        .apply_override("objects.0.fit_into=(min: [0, 0, 0], max: [1, 1, 1])")
        .unwrap();
    everything
        .apply_override("sph.particle_mass_kg=0.001")
        .unwrap();
    everything.apply_override("cameras=[()]").unwrap();
    everything
        .apply_override(
            "objects=[(shape: Mesh()), (shape: Facade()), (shape: Box()), (shape: Sphere()), \
             (shape: Incline())]",
        )
        .unwrap();
    everything
        .apply_override("emitters=[Rain(), DripLine(), Point(), Block()]")
        .unwrap();
    everything
        .apply_override("sph.pressure_solver=Dfsph()")
        .unwrap();
    let mut variants = vec![
        "Wcsph",
        "Dfsph",
        "Linear",
        "Tait",
        "Adaptive",
        "Fixed",
        "WallWeights",
        "BoundaryParticles",
        "MmPerHour",
        "DropsPerSecondPerM2",
        "Off",
        "LifetimeS",
        "RatePerS",
        "Insoluble",
        "Soluble",
    ];
    variants.extend(Shape::VARIANTS);
    variants.extend(SceneKinds::built_in().emitter_names());
    let mut missing: Vec<String> = variants
        .into_iter()
        .filter(|v| {
            !reference.contains(&format!("{v}("))
                && !reference.contains(&format!("{v},"))
                && !reference.contains(&format!("`{v}`"))
        })
        .map(String::from)
        .collect();
    // Fields of Fixed and Tait, which the scene above does not use.
    let mut fields = vec!["gamma".to_string(), "dt_s".to_string()];
    for line in everything.to_ron_string().lines() {
        if let Some((key, _)) = line.trim_start().split_once(':')
            && !key.is_empty()
            && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            fields.push(key.to_string());
        }
    }
    missing.extend(
        fields
            .into_iter()
            .filter(|f| !reference.contains(&format!("{f}:"))),
    );
    missing.sort();
    missing.dedup();
    assert!(
        missing.is_empty(),
        "scenes/reference.ron lacks: {missing:?}"
    );
}

#[test]
fn bunny_override_to_the_shared_test_model() {
    let mut scene = load("bunny.ron");
    scene
        .apply_override("objects.0.shape.path=../../shared/models/stanford-bunny-closed.obj")
        .unwrap();
    scene.validate().unwrap();
    let Shape::Mesh(mesh) = &scene.objects[0].shape else {
        panic!("the bunny is a mesh")
    };
    let path = scene.resolve_path(&mesh.path);
    if scenes_dir().join("../../shared/models").exists() {
        assert!(path.exists(), "{} does not exist", path.display());
    } else {
        eprintln!("skipped: no shared/models beside the repository");
    }
}
