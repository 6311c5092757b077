//! `--set path=value` overrides and `--sweep path=a,b,c` sweeps.

use rainstain_scene::{
    Eos, Evaporation, Intensity, Override, RainSection, Scene, SceneError, Shape, Sweep,
};

fn set(scene: &mut Scene, spec: &str) {
    scene
        .apply_override(spec)
        .unwrap_or_else(|e| panic!("{spec}: {e}"));
}

fn set_err(spec: &str) -> String {
    let mut scene = Scene::default_scene();
    let before = scene.clone();
    let e = scene.apply_override(spec).unwrap_err();
    assert!(matches!(e, SceneError::Override { .. }), "{e:?}");
    assert_eq!(
        scene, before,
        "a failed override leaves the scene unchanged"
    );
    e.to_string()
}

#[test]
fn nested_fields() {
    let mut scene = Scene::default_scene();
    set(&mut scene, "wall.adhesion_k_w=100");
    set(&mut scene, "sph.spacing_m=0.005");
    set(&mut scene, "sph.eos=Tait(gamma: 3)");
    set(&mut scene, "sph.gravity_m_s2=[0, -1.62, 0]");
    set(&mut scene, "evaporation=RatePerS(0.5)");
    set(&mut scene, "resolution.sdf_nodes=128");
    assert_eq!(scene.wall.adhesion_k_w, 100.0);
    assert_eq!(scene.sph.spacing_m, 0.005);
    assert_eq!(scene.sph.eos, Eos::Tait { gamma: 3.0 });
    assert_eq!(scene.sph.gravity_m_s2, [0.0, -1.62, 0.0]);
    assert_eq!(scene.evaporation, Evaporation::RatePerS(0.5));
    assert_eq!(scene.resolution.sdf_nodes, Some(128));
}

#[test]
fn list_indices_and_variant_fields() {
    let mut scene = Scene::default_scene();
    set(&mut scene, "objects.0.transform.scale=[2,2,2]");
    set(&mut scene, "objects.0.transform.scale.1=3");
    set(&mut scene, "objects.0.shape.floors=3");
    set(&mut scene, "emitters.0.intensity=MmPerHour(50)");
    set(&mut scene, "emitters.0.area_max.1=0.3");
    assert_eq!(scene.objects[0].transform.scale, [2.0, 3.0, 2.0]);
    let Shape::Facade(facade) = &scene.objects[0].shape else {
        panic!()
    };
    assert_eq!(facade.floors, 3);
    let rain = scene.emitters[0].get::<RainSection>().unwrap();
    assert_eq!(rain.intensity, Intensity::MmPerHour(50.0));
    assert_eq!(rain.area_max, [0.6, 0.3]);
}

#[test]
fn options_lists_and_whole_sections() {
    let mut scene = Scene::default_scene();
    set(&mut scene, "threads=3");
    assert_eq!(scene.threads, Some(3));
    set(&mut scene, "threads=None");
    assert_eq!(scene.threads, None);
    set(&mut scene, "ground=None");
    assert_eq!(scene.ground, None);
    set(&mut scene, "ground=(height_m: 0.2)");
    set(&mut scene, "ground.height_m=0.1");
    assert_eq!(scene.ground.as_ref().unwrap().height_m, 0.1);
    set(&mut scene, "emitters.0.stop_s=2.5");
    let rain = scene.emitters[0].get::<RainSection>().unwrap();
    assert_eq!(rain.stop_s, Some(2.5));
    set(&mut scene, "emitters=[Point(position: [0, 1, 0.3])]");
    assert_eq!(scene.emitters.len(), 1);
    assert_eq!(scene.emitters[0].kind(), "Point");
    set(
        &mut scene,
        "objects.0.fit_into=(min: [-0.5, 0, -0.2], max: [0.5, 1.5, 0.2])",
    );
    set(&mut scene, "objects.0.fit_into.max.1=1.4");
    assert_eq!(
        scene.objects[0].fit_into.as_ref().unwrap().max,
        [0.5, 1.4, 0.2]
    );
}

#[test]
fn strings_may_be_unquoted() {
    let mut scene = Scene::default_scene();
    set(&mut scene, "name=rainy day");
    assert_eq!(scene.name, "rainy day");
    set(&mut scene, "name=\"quoted\"");
    assert_eq!(scene.name, "quoted");
    set(&mut scene, "objects.0.shape=Mesh(path: \"a.obj\")");
    set(&mut scene, "objects.0.shape.path=models/bunny, closed.obj");
    let Shape::Mesh(mesh) = &scene.objects[0].shape else {
        panic!()
    };
    assert_eq!(mesh.path, "models/bunny, closed.obj");
}

#[test]
fn base_dir_survives() {
    let mut scene = Scene::default_scene().with_base_dir(Some("scenes".into()));
    set(&mut scene, "seed=7");
    assert_eq!(
        scene.base_dir.as_deref(),
        Some(std::path::Path::new("scenes"))
    );
}

#[test]
fn unknown_paths_name_the_path_and_what_exists() {
    let e = set_err("wall.adhesion=100");
    assert!(e.contains("`wall` has no field `adhesion`"), "{e}");
    assert!(e.contains("adhesion_k_w"), "{e}");
    let e = set_err("emitters.0.intensty=MmPerHour(5)");
    assert!(
        e.contains("`emitters.0` (a `Rain`) has no field `intensty`"),
        "{e}"
    );
    let e = set_err("objects.4.name=x");
    assert!(
        e.contains("`objects` has 1 entries: index 4 is out of range"),
        "{e}"
    );
    let e = set_err("objects.first.name=x");
    assert!(e.contains("`objects` is a list"), "{e}");
    let e = set_err("sph.spacing_m.x=1");
    assert!(e.contains("`sph.spacing_m` is a plain value"), "{e}");
    let e = set_err("outputs.timelapse_every_s.x=1");
    assert!(e.contains("is None"), "{e}");
    let e = set_err("nope=1");
    assert!(e.contains("the scene has no field `nope`"), "{e}");
}

#[test]
fn wrong_types_name_the_path_and_the_expected_type() {
    let e = set_err("sph.spacing_m=[1, 2]");
    assert!(e.contains("cannot set `sph.spacing_m`"), "{e}");
    assert!(e.to_lowercase().contains("float"), "{e}");
    assert!(e.contains("the current value is `0.01`"), "{e}");
    let e = set_err("emitters.0.intensity=50");
    assert!(e.contains("variant name"), "{e}");
    assert!(e.contains("DropsPerSecondPerM2(3000.0)"), "{e}");
    let e = set_err("emitters.0.intensity=Inches(2)");
    assert!(e.contains("MmPerHour"), "the variants are listed: {e}");
    let e = set_err("objects.0.transform.scale=[1, 2]");
    assert!(e.contains("3 numbers"), "{e}");
    let e = set_err("seed=-1");
    assert!(e.contains("cannot set `seed`"), "{e}");
}

#[test]
fn malformed_specs() {
    assert!(set_err("no equals sign").contains("expected `path.to.field=value`"));
    assert!(set_err("=3").contains("path before `=` is empty"));
    assert!(set_err("seed=").contains("value after `=` is empty"));
    assert!(set_err("seed=1), name: (2").contains("not a RON value"));
    assert!(set_err("sph..spacing_m=1").contains("empty segment"));
}

#[test]
fn override_parsing() {
    let o: Override = "a.b = [1, 2]".parse().unwrap();
    assert_eq!(o.path, "a.b");
    assert_eq!(o.value, "[1, 2]");
    assert_eq!(o.spec(), "a.b=[1, 2]");
    let o = Override::parse("name=a=b").unwrap();
    assert_eq!(o.value, "a=b");
}

#[test]
fn sweep_splits_at_top_level_commas() {
    let s = Sweep::parse("wall.adhesion_k_w=100,10000").unwrap();
    assert_eq!(s.path, "wall.adhesion_k_w");
    assert_eq!(s.values, ["100", "10000"]);
    let s: Sweep = "objects.0.transform.scale=[1,1,1], [2, 2, 2],3"
        .parse()
        .unwrap();
    assert_eq!(s.values, ["[1,1,1]", "[2, 2, 2]", "3"]);
    let s = Sweep::parse("sph.eos=Tait(gamma: 7), Linear").unwrap();
    assert_eq!(s.values, ["Tait(gamma: 7)", "Linear"]);
    let s = Sweep::parse(r#"name="a,b","c\",d",e"#).unwrap();
    assert_eq!(s.values, [r#""a,b""#, r#""c\",d""#, "e"]);
    let s = Sweep::parse("seed=5").unwrap();
    assert_eq!(s.values, ["5"]);
    assert!(Sweep::parse("seed=1,,2").is_err());
    assert!(Sweep::parse("seed").is_err());
}

#[test]
fn sweep_makes_one_scene_per_value() {
    let base = Scene::default_scene();
    let scenes = Sweep::parse("wall.adhesion_k_w=100,10000")
        .unwrap()
        .scenes(&base)
        .unwrap();
    let k: Vec<f32> = scenes.iter().map(|s| s.wall.adhesion_k_w).collect();
    assert_eq!(k, [100.0, 10000.0]);
    assert_eq!(scenes[0].sph, base.sph);
    let e = Sweep::parse("wall.adhesion_k_w=100,strong")
        .unwrap()
        .scenes(&base)
        .unwrap_err();
    assert!(e.to_string().contains("strong"), "{e}");
}

#[test]
fn several_overrides_in_order() {
    let mut scene = Scene::default();
    scene
        .apply_overrides(["seed=1", "seed=2", "duration_s=5"])
        .unwrap();
    assert_eq!((scene.seed, scene.duration_s), (2, 5.0));
    assert!(scene.apply_overrides(["seed=3", "bad=1"]).is_err());
    assert_eq!(
        scene.seed, 3,
        "overrides before the failing one stay applied"
    );
}
