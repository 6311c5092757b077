//! [`ExportPlan`]: what the exports need of a scene, taken from it once before the first step,
//! so that the renders and files are written from the plan, not from the whole scene.

use glam::Vec3;
use rainstain_output::Camera;
use rainstain_scene::{Outputs, Scene};

use crate::export::{file_stem, object_source, output_stem};

/// One of the scene's objects, as its exports name it.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedObject {
    /// The object's name (its dirt volume and surface carry it).
    pub name: String,
    /// The stem of its output files ([`output_stem`]).
    pub stem: String,
    /// What a warning about it names: its mesh file, or the object ([`object_source`]).
    pub source: String,
}

/// What the exports need of a scene: the `outputs` section, the cameras and the objects'
/// names. A surface of no listed object (the ground slab) is exported under its own name but
/// not drawn.
///
/// ```
/// use rainstain::export::ExportPlan;
/// let plan = ExportPlan::new(&rainstain::scene::Scene::default_scene());
/// assert!(plan.is_drawn("facade") && !plan.is_drawn("ground"));
/// assert_eq!(plan.stem("facade"), "facade");
/// assert_eq!(plan.outputs.texture_px, 2048);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ExportPlan {
    /// Which files, at which sizes.
    pub outputs: Outputs,
    /// The scene's cameras (none: a front and a three-quarter view framed on the objects).
    pub cameras: Vec<rainstain_scene::Camera>,
    /// The scene's objects, in scene order.
    pub objects: Vec<PlannedObject>,
}

impl ExportPlan {
    /// The plan for `scene`.
    pub fn new(scene: &Scene) -> Self {
        Self {
            outputs: scene.outputs.clone(),
            cameras: scene.cameras.clone(),
            objects: scene
                .objects
                .iter()
                .map(|o| PlannedObject {
                    name: o.name.clone(),
                    stem: output_stem(scene, &o.name),
                    source: object_source(scene, &o.name),
                })
                .collect(),
        }
    }

    fn object(&self, name: &str) -> Option<&PlannedObject> {
        self.objects.iter().find(|o| o.name == name)
    }

    /// Whether the surface called `name` is one of the scene's objects, drawn in the renders
    /// (the ground slab has a dirt volume and is exported, but is not in the picture).
    pub fn is_drawn(&self, name: &str) -> bool {
        self.object(name).is_some()
    }

    /// The stem of the output files of the surface called `name`.
    pub fn stem(&self, name: &str) -> String {
        self.object(name)
            .map_or_else(|| file_stem(name), |o| o.stem.clone())
    }

    /// What a warning about the surface called `name` names.
    pub fn source(&self, name: &str) -> String {
        self.object(name)
            .map_or_else(|| format!("object `{name}`"), |o| o.source.clone())
    }

    /// The cameras to render: the scene's, or a front and a three-quarter view of `bounds`.
    pub fn cameras(&self, bounds: (Vec3, Vec3)) -> Vec<(String, Camera)> {
        if self.cameras.is_empty() {
            return vec![
                ("front".into(), Camera::front(bounds.0, bounds.1)),
                (
                    "three_quarter".into(),
                    Camera::three_quarter(bounds.0, bounds.1),
                ),
            ];
        }
        self.cameras
            .iter()
            .map(|c| {
                (
                    c.name.clone(),
                    Camera {
                        eye: Vec3::from(c.eye),
                        target: Vec3::from(c.target),
                        up: Vec3::from(c.up),
                        fov_y_deg: c.fov_y_deg,
                    },
                )
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plan_names_files_and_views_as_the_scene_does() {
        let mut scene = Scene::default_scene();
        let spot = rainstain_scene::Object {
            shape: rainstain_scene::Shape::Mesh(rainstain_scene::MeshShape {
                path: "models/spot.obj".into(),
                ..Default::default()
            }),
            ..Default::default()
        };
        scene.objects.push(spot);
        let plan = ExportPlan::new(&scene);
        // Every name as the scene-taking functions give it, for objects and for the ground.
        for name in ["facade", "object", "ground", "a b"] {
            assert_eq!(plan.stem(name), output_stem(&scene, name), "{name}");
            assert_eq!(plan.source(name), object_source(&scene, name), "{name}");
        }
        assert_eq!(plan.stem("object"), "spot");
        assert!(plan.source("object").ends_with("spot.obj"));
        assert!(plan.is_drawn("object") && !plan.is_drawn("ground"));
        // The scene's cameras, or two views framed on the bounds when it has none.
        let bounds = (Vec3::ZERO, Vec3::ONE);
        let names = |p: &ExportPlan| -> Vec<String> {
            p.cameras(bounds).into_iter().map(|(n, _)| n).collect()
        };
        let scene_names: Vec<String> = scene.cameras.iter().map(|c| c.name.clone()).collect();
        assert_eq!(names(&plan), scene_names);
        scene.cameras.clear();
        assert_eq!(names(&ExportPlan::new(&scene)), ["front", "three_quarter"]);
    }
}
