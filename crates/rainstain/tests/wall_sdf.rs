//! Wall SDF resolution: from the particle spacing by default, `sdf_nodes` as an override, thin
//! parts refined (or refused when that cannot fit), sharp edges not mistaken for thin parts,
//! and the shipped scenes' parts (the bunny's included) all at least two nodes thick at the
//! default.

use std::path::{Path, PathBuf};

use glam::Vec3;
use rainstain::mesh::{TriMesh, box_mesh, thinnest_part};
use rainstain::scene_build::object_meshes;
use rainstain::wall_sdf::wall_sdf;
use rainstain_scene::Scene;

const H: f32 = 0.02;

#[test]
fn the_default_node_spacing_is_half_the_particle_spacing() {
    let scene = Scene::default();
    assert_eq!(scene.resolution.sdf_nodes, None);
    assert_eq!(scene.resolution.sdf_spacing_fraction, 0.5);
    let cube = box_mesh(Vec3::ZERO, Vec3::splat(0.2));
    let built = wall_sdf(&scene, &cube, "objects.0", H).unwrap();
    assert_eq!(built.sdf.cell_m, 0.5 * scene.sph.spacing_m);
    assert_eq!((built.refined_from_m, built.thin), (None, None));
    // The explicit override wins: 8 nodes along the box's 0.28 m.
    let mut coarse = scene.clone();
    coarse.apply_override("resolution.sdf_nodes=8").unwrap();
    let built = wall_sdf(&coarse, &cube, "objects.0", H).unwrap();
    assert!(
        (built.sdf.cell_m - 0.28 / 7.0).abs() < 1e-6,
        "{}",
        built.sdf.cell_m
    );
}

#[test]
fn a_slab_of_one_and_a_half_nodes_is_refined_to_two() {
    let scene = Scene::default();
    let node = 0.5 * scene.sph.spacing_m;
    let slab = box_mesh(Vec3::ZERO, Vec3::new(0.4, 1.5 * node, 0.3));
    let built = wall_sdf(&scene, &slab, "objects.0", H).unwrap();
    let thin = built.thin.expect("the slab is thinner than two nodes");
    assert!((thin.thickness_m - 1.5 * node).abs() < 1e-6);
    assert_eq!(built.refined_from_m, Some(node));
    assert!(2.0 * built.sdf.cell_m <= thin.thickness_m);
    // Its inside is resolved: the mid-plane is inside the solid.
    let mid = Vec3::new(0.2, 0.75 * node, 0.15);
    assert!(built.sdf.distance_and_normal(mid).0 < 0.0);
    // With an explicit sdf_nodes the grid is built as asked (a warning, no refinement).
    let mut fixed = scene.clone();
    fixed.apply_override("resolution.sdf_nodes=64").unwrap();
    let built = wall_sdf(&fixed, &slab, "objects.0", H).unwrap();
    assert!(built.thin.is_some() && built.refined_from_m.is_none());
}

#[test]
fn a_part_too_thin_to_refine_is_refused_naming_the_object_and_its_thickness() {
    let scene = Scene::default();
    // 0.2 mm thick and 1 m wide: 0.1 mm nodes would need over 10 000 along the box.
    let foil = box_mesh(Vec3::ZERO, Vec3::new(1.0, 0.0002, 0.5));
    let e = wall_sdf(&scene, &foil, "objects.3", H)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("objects.3"), "{e}");
    assert!(e.contains("0.20 mm thick"), "{e}");
    // The hint says what can be done: thicken it to two nodes, or give it an object of its own.
    assert!(
        e.contains("at least 10.0 mm") && e.contains("object of its own"),
        "{e}"
    );
}

#[test]
fn an_object_too_large_for_the_sparse_cap_is_refused_naming_it() {
    let scene = Scene::default();
    // 60 m × 60 m at 5 mm nodes: some 7 million bricks near its two faces, ~20 GB.
    let slab = box_mesh(Vec3::ZERO, Vec3::new(60.0, 0.3, 60.0));
    let e = wall_sdf(&scene, &slab, "objects.5", H)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("objects.5"), "{e}");
    assert!(e.contains("SDF too large") && e.contains("MB"), "{e}");
    assert!(e.contains("split the object"), "{e}");
}

/// A triangular prism `length_m` long (along z) whose cross-section is an isosceles triangle
/// with its apex angle `apex_deg` at height `depth_m` above a base on y = 0: a wedge.
fn prism(apex_deg: f32, depth_m: f32, length_m: f32) -> TriMesh {
    let w = depth_m * (0.5 * apex_deg).to_radians().tan();
    let (d, l) = (depth_m, length_m);
    TriMesh {
        name: format!("{apex_deg}° wedge"),
        positions: vec![
            Vec3::new(-w, 0.0, 0.0),
            Vec3::new(w, 0.0, 0.0),
            Vec3::new(0.0, d, 0.0),
            Vec3::new(-w, 0.0, l),
            Vec3::new(w, 0.0, l),
            Vec3::new(0.0, d, l),
        ],
        // Outward (counter-clockwise seen from outside): ends, base, right and left sides.
        triangles: vec![
            [0, 2, 1],
            [3, 4, 5],
            [0, 1, 4],
            [0, 4, 3],
            [1, 2, 5],
            [1, 5, 4],
            [0, 5, 2],
            [0, 3, 5],
        ],
        uvs: None,
    }
}

#[test]
fn a_sharp_edge_is_not_a_thin_part_and_a_knife_edge_is_refined_two_nodes_in() {
    let scene = Scene::default();
    let node = 0.5 * scene.sph.spacing_m;
    // A 60° edge (the capped bunny's base has 52-66° folds): the SDF rounds off its tip, as
    // any corner, and keeps the rest. Not thin, built at the default spacing.
    let blunt = prism(60.0, 0.05, 0.05);
    let built = wall_sdf(&scene, &blunt, "objects.0", H).unwrap();
    assert_eq!((built.thin, built.refined_from_m), (None, None));
    assert_eq!(built.sdf.cell_m, node);
    // Two nodes from its apex (1 node deep) it is inside.
    let in_blunt = Vec3::new(0.0, 0.05 - 2.0 * node, 0.025);
    assert!(built.sdf.distance_and_normal(in_blunt).0 < 0.0);
    // A 10° edge 10 cm deep: under two nodes thick for its last 5.7 cm, so it is refined,
    // and not refused: its thickness is the one about two nodes in from the edge (2 node
    // tan 10°; the patch's centre is a sample near, not at, the apex), not the tip's (zero),
    // which no grid resolves.
    let knife = prism(10.0, 0.1, 0.05);
    let built = wall_sdf(&scene, &knife, "objects.2", H).unwrap();
    let thin = built
        .thin
        .expect("the knife edge is thinner than two nodes");
    let two_nodes_in = 2.0 * node * 10f32.to_radians().tan();
    assert!(
        thin.thickness_m > 0.5 * two_nodes_in && thin.thickness_m < 1.25 * two_nodes_in,
        "{thin:?}, two nodes in: {two_nodes_in}"
    );
    assert!(thin.at.y > 0.1 - 2.0 * node, "{thin:?}");
    assert_eq!(built.refined_from_m, Some(node));
    assert!((built.sdf.cell_m - 0.5 * thin.thickness_m).abs() < 1e-6);
    // The line is at about 45°, where two nodes in from the edge the solid is two nodes thick.
    for (deg, thin) in [(40.0, true), (50.0, false)] {
        let found = thinnest_part(&prism(deg, 0.1, 0.05), 2.0 * node);
        assert_eq!(found.is_some(), thin, "{deg}°: {found:?}");
    }
    // Refined, the blade is inside two nodes from its apex (where it is 0.9 mm thick).
    let in_knife = Vec3::new(0.0, 0.1 - 2.0 * node, 0.025);
    assert!(built.sdf.distance_and_normal(in_knife).0 < 0.0);
}

fn scenes() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

/// The scene at `path` at the default resolution (its `sdf_nodes` override removed).
fn at_default(path: &Path) -> Scene {
    let mut scene = Scene::from_path(path).unwrap();
    scene.apply_override("resolution.sdf_nodes=None").unwrap();
    scene
}

#[test]
fn the_shipped_scenes_have_no_part_under_two_default_nodes() {
    let bunny = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/models/stanford-bunny-closed.obj");
    for name in ["default.ron", "sill_wall.ron", "dam_break.ron", "bunny.ron"] {
        let mut scene = at_default(&scenes().join(name));
        if name == "bunny.ron" {
            if !bunny.is_file() {
                eprintln!("skipping bunny.ron: ../shared/models not found");
                continue;
            }
            let spec = format!("objects.0.shape.path={}", bunny.display());
            scene.apply_override(&spec).unwrap();
        }
        let node = scene.resolution.sdf_spacing_fraction * scene.sph.spacing_m;
        for (i, mesh) in object_meshes(&scene).unwrap().iter().enumerate() {
            // The capped bunny's base folds (52-66°) read 0.5-1.5 mm thick at points; over
            // a patch two nodes across they are not thin.
            let thin = thinnest_part(mesh, 2.0 * node);
            assert_eq!(thin, None, "{name} objects.{i} `{}`", mesh.name);
        }
    }
}
