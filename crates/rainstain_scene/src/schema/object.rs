//! `objects` and `ground`: the static things rain falls on.

use glam::{Affine3A, EulerRot, Quat, Vec3};
use serde::{Deserialize, Serialize};

use crate::serde_util::{scale3, struct_variant_enum, vec3};

/// One static object: a shape, placed by a transform (and optionally fitted into a box).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Object {
    /// Name used in outputs (per-object meshes and textures). Default `"object"`.
    pub name: String,
    /// The geometry. Default a `Box` of 0.2 m.
    pub shape: Shape,
    /// Scale, then rotation, then translation. Default identity.
    pub transform: Transform,
    /// When set, after the transform's scale and rotation, the object is scaled uniformly and
    /// moved so that its bounding box fits inside this box, centred in x and z and standing on
    /// `min.y`; the transform's translation is added after that. Default `None`.
    pub fit_into: Option<Aabb>,
}

impl Default for Object {
    fn default() -> Self {
        Self {
            name: "object".into(),
            shape: Shape::default(),
            transform: Transform::default(),
            fit_into: None,
        }
    }
}

/// The geometry of an object, in its local frame (before the transform).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A triangle mesh from a file.
    Mesh(MeshShape),
    /// A procedural building facade with windows, sills and a cornice.
    Facade(FacadeShape),
    /// An axis-aligned box.
    Box(BoxShape),
    /// A sphere.
    Sphere(SphereShape),
    /// A flat plate tilted about the x axis.
    Incline(InclineShape),
}

struct_variant_enum!(Shape {
    Mesh(MeshShape),
    Facade(FacadeShape),
    Box(BoxShape),
    Sphere(SphereShape),
    Incline(InclineShape),
});

impl Default for Shape {
    fn default() -> Self {
        Shape::Box(BoxShape::default())
    }
}

impl Shape {
    /// The shape's bounding box in its local frame, when it is known without loading a file
    /// (`None` for `Mesh`).
    pub fn local_bounds(&self) -> Option<Aabb> {
        match self {
            Shape::Mesh(_) => None,
            Shape::Facade(f) => Some(f.local_bounds()),
            Shape::Box(b) => Some(Aabb {
                min: b.min,
                max: b.max,
            }),
            Shape::Sphere(s) => {
                let r = s.radius_m;
                let c = s.center;
                Some(Aabb {
                    min: [c[0] - r, c[1] - r, c[2] - r],
                    max: [c[0] + r, c[1] + r, c[2] + r],
                })
            }
            Shape::Incline(i) => Some(i.local_bounds()),
        }
    }
}

/// `Mesh(path: "bunny.obj", object: None)`: a Wavefront OBJ file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct MeshShape {
    /// The OBJ file, relative to the scene file's folder (or absolute). Required (default `""`
    /// is a validation error).
    pub path: String,
    /// Which object (`o` record) of the file to use; `None` (default) = all of them merged.
    pub object: Option<String>,
}

/// `Facade(...)`: a procedural building front. Local frame: centred on x = 0, standing on
/// y = 0, the front face at z = 0 looking towards +z, the wall body in `-depth_m ..= 0`; sills
/// and cornice stick out towards +z.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FacadeShape {
    /// Width along x, metres. Default `1.2`.
    pub width_m: f32,
    /// Height along y, metres. Default `1.6`.
    pub height_m: f32,
    /// Wall thickness along z, metres. Default `0.2`.
    pub depth_m: f32,
    /// Storeys, one row of windows each. Default `2`.
    pub floors: u32,
    /// Windows in each row, evenly spaced. Default `2`.
    pub windows_per_floor: u32,
    /// Window opening width, metres. Default `0.3`.
    pub window_width_m: f32,
    /// Window opening height, metres. Default `0.4`.
    pub window_height_m: f32,
    /// How far the glass sits behind the front face, metres (< `depth_m`). Default `0.04`.
    pub window_recess_m: f32,
    /// How far each sill sticks out of the front face, metres. Default `0.05`.
    pub sill_depth_m: f32,
    /// Sill thickness, metres. Default `0.03`.
    pub sill_thickness_m: f32,
    /// How steeply each sill's top (with the recess floor behind it) falls towards its front
    /// edge, degrees, in `0 ..< 45`: a real sill sheds its water over the front edge, which is
    /// what draws streaks below it; 0 = flat (water stands against the glass). Default `10.0`.
    pub sill_slope_deg: f32,
    /// Height of each window's bottom above its floor line (the ground, or the ledge's centre
    /// line for upper floors), metres; none centres the window in its floor band. Default none.
    pub window_bottom_m: Option<f32>,
    /// How far the cornice (a ledge along the top) sticks out, metres; 0 = none. Default `0.06`.
    pub cornice_depth_m: f32,
    /// Cornice thickness, metres. Default `0.05`.
    pub cornice_height_m: f32,
}

impl Default for FacadeShape {
    fn default() -> Self {
        Self {
            width_m: 1.2,
            height_m: 1.6,
            depth_m: 0.2,
            floors: 2,
            windows_per_floor: 2,
            window_width_m: 0.3,
            window_height_m: 0.4,
            window_recess_m: 0.04,
            sill_depth_m: 0.05,
            sill_thickness_m: 0.03,
            sill_slope_deg: 10.0,
            window_bottom_m: None,
            cornice_depth_m: 0.06,
            cornice_height_m: 0.05,
        }
    }
}

impl FacadeShape {
    /// Bounding box in the local frame described on the type.
    pub fn local_bounds(&self) -> Aabb {
        let front = self.sill_depth_m.max(self.cornice_depth_m).max(0.0);
        Aabb {
            min: [-0.5 * self.width_m, 0.0, -self.depth_m],
            max: [0.5 * self.width_m, self.height_m, front],
        }
    }
}

/// `Box(min: [..], max: [..])`: an axis-aligned box, metres (local frame).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BoxShape {
    /// Lower corner, metres. Default `[-0.1, 0.0, -0.1]`.
    #[serde(with = "vec3")]
    pub min: [f32; 3],
    /// Upper corner, metres (> `min` on every axis). Default `[0.1, 0.2, 0.1]`.
    #[serde(with = "vec3")]
    pub max: [f32; 3],
}

impl Default for BoxShape {
    fn default() -> Self {
        Self {
            min: [-0.1, 0.0, -0.1],
            max: [0.1, 0.2, 0.1],
        }
    }
}

/// `Sphere(center: [..], radius_m: ..)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SphereShape {
    /// Centre, metres (local frame). Default `[0.0, 0.2, 0.0]`.
    #[serde(with = "vec3")]
    pub center: [f32; 3],
    /// Radius, metres, > 0. Default `0.2`.
    pub radius_m: f32,
}

impl Default for SphereShape {
    fn default() -> Self {
        Self {
            center: [0.0, 0.2, 0.0],
            radius_m: 0.2,
        }
    }
}

/// `Incline(angle_deg: 30, ...)`: a flat plate centred on the origin, tilted about the x axis
/// so that its upper face descends towards +z.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InclineShape {
    /// Tilt from horizontal, degrees, 0 ..< 90. Default `30.0`.
    pub angle_deg: f32,
    /// Length along the slope, metres. Default `1.0`.
    pub length_m: f32,
    /// Width along x, metres. Default `0.5`.
    pub width_m: f32,
    /// Plate thickness, metres. Default `0.05`.
    pub thickness_m: f32,
}

impl Default for InclineShape {
    fn default() -> Self {
        Self {
            angle_deg: 30.0,
            length_m: 1.0,
            width_m: 0.5,
            thickness_m: 0.05,
        }
    }
}

impl InclineShape {
    /// Bounding box of the tilted plate in the local frame.
    pub fn local_bounds(&self) -> Aabb {
        let (s, c) = self.angle_deg.to_radians().sin_cos();
        let half_y = 0.5 * (self.length_m * s + self.thickness_m * c);
        let half_z = 0.5 * (self.length_m * c + self.thickness_m * s);
        let half_x = 0.5 * self.width_m;
        Aabb {
            min: [-half_x, -half_y, -half_z],
            max: [half_x, half_y, half_z],
        }
    }
}

/// Scale, then rotation, then translation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Transform {
    /// Scale factors along x, y, z; one number = uniform (`scale: 2.0`). Each must be > 0.
    /// Default `[1.0, 1.0, 1.0]`.
    #[serde(with = "scale3")]
    pub scale: [f32; 3],
    /// Rotations about the world x, then y, then z axis, degrees (R = Rz·Ry·Rx).
    /// Default `[0.0, 0.0, 0.0]`.
    #[serde(with = "vec3")]
    pub rotation_deg: [f32; 3],
    /// Translation, metres. Default `[0.0, 0.0, 0.0]`.
    #[serde(with = "vec3")]
    pub translation: [f32; 3],
}

impl Default for Transform {
    fn default() -> Self {
        Self {
            scale: [1.0; 3],
            rotation_deg: [0.0; 3],
            translation: [0.0; 3],
        }
    }
}

impl Transform {
    /// The rotation as a quaternion (x first, then y, then z, about world axes).
    pub fn rotation(&self) -> Quat {
        let [x, y, z] = self.rotation_deg.map(f32::to_radians);
        Quat::from_euler(EulerRot::ZYX, z, y, x)
    }

    /// The whole transform as an affine map (local → world).
    pub fn to_affine(&self) -> Affine3A {
        Affine3A::from_scale_rotation_translation(
            Vec3::from_array(self.scale),
            self.rotation(),
            Vec3::from_array(self.translation),
        )
    }

    /// The world bounding box of a local box under this transform (of its 8 corners).
    pub fn transform_bounds(&self, local: &Aabb) -> Aabb {
        let m = self.to_affine();
        let mut out = Aabb {
            min: [f32::INFINITY; 3],
            max: [f32::NEG_INFINITY; 3],
        };
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 {
                    local.min[0]
                } else {
                    local.max[0]
                },
                if i & 2 == 0 {
                    local.min[1]
                } else {
                    local.max[1]
                },
                if i & 4 == 0 {
                    local.min[2]
                } else {
                    local.max[2]
                },
            );
            let p = m.transform_point3(corner).to_array();
            for (a, v) in p.into_iter().enumerate() {
                out.min[a] = out.min[a].min(v);
                out.max[a] = out.max[a].max(v);
            }
        }
        out
    }
}

impl Object {
    /// The object's world bounding box when it is known without loading a mesh: the `fit_into`
    /// box moved by the translation, or the transformed local bounds of an analytic shape.
    pub fn world_bounds(&self) -> Option<Aabb> {
        if let Some(fit) = &self.fit_into {
            let t = self.transform.translation;
            return Some(Aabb {
                min: [fit.min[0] + t[0], fit.min[1] + t[1], fit.min[2] + t[2]],
                max: [fit.max[0] + t[0], fit.max[1] + t[1], fit.max[2] + t[2]],
            });
        }
        let local = self.shape.local_bounds()?;
        Some(self.transform.transform_bounds(&local))
    }
}

/// An axis-aligned box, metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Aabb {
    /// Lower corner, metres. Default `[-0.5, 0.0, -0.5]`.
    #[serde(with = "vec3")]
    pub min: [f32; 3],
    /// Upper corner, metres (> `min` on every axis). Default `[0.5, 1.0, 0.5]`.
    #[serde(with = "vec3")]
    pub max: [f32; 3],
}

impl Default for Aabb {
    fn default() -> Self {
        Self {
            min: [-0.5, 0.0, -0.5],
            max: [0.5, 1.0, 0.5],
        }
    }
}

impl Aabb {
    /// Whether the two boxes share any point.
    pub fn overlaps(&self, min: [f32; 3], max: [f32; 3]) -> bool {
        (0..3).all(|i| self.min[i] <= max[i] && self.max[i] >= min[i])
    }
}

/// `ground: (height_m: 0.0)`: the plane y = `height_m`, solid below. Water hits it like an
/// object; it carries no dirt.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Ground {
    /// Height of the plane, metres, inside the domain's y range. Default `0.0`.
    pub height_m: f32,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f32; 3], b: [f32; 3]) -> bool {
        (0..3).all(|i| (a[i] - b[i]).abs() < 1e-5)
    }

    #[test]
    fn rotation_is_x_then_y_then_z_about_world_axes() {
        let t = Transform {
            rotation_deg: [90.0, 90.0, 0.0],
            ..Default::default()
        };
        // x by 90°: +y -> +z; then y by 90°: +z -> +x.
        let p = t.to_affine().transform_point3(Vec3::Y).to_array();
        assert!(close(p, [1.0, 0.0, 0.0]), "{p:?}");
    }

    #[test]
    fn world_bounds() {
        let o = Object {
            shape: Shape::Sphere(SphereShape {
                center: [0.0, 1.0, 0.0],
                radius_m: 0.5,
            }),
            transform: Transform {
                scale: [2.0; 3],
                translation: [1.0, 0.0, 0.0],
                ..Default::default()
            },
            fit_into: None,
            ..Default::default()
        };
        let b = o.world_bounds().unwrap();
        assert!(
            close(b.min, [0.0, 1.0, -1.0]) && close(b.max, [2.0, 3.0, 1.0]),
            "{b:?}"
        );
        let mesh = Object {
            shape: Shape::Mesh(MeshShape::default()),
            ..Default::default()
        };
        assert_eq!(mesh.world_bounds(), None);
    }

    #[test]
    fn incline_bounds() {
        let b = InclineShape {
            angle_deg: 90.0 - 1e-4,
            length_m: 1.0,
            width_m: 0.5,
            thickness_m: 0.0,
        }
        .local_bounds();
        assert!(close(b.max, [0.25, 0.5, 0.0]), "{b:?}");
    }
}
