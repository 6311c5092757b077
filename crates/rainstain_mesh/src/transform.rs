//! Placing meshes in the scene: scale, rotate, translate, and fit into a box.

use glam::{EulerRot, Mat3, Quat, Vec3};
use serde::{Deserialize, Serialize};

use crate::TriMesh;

/// An affine placement applied as `p' = R · (scale ⊙ p) + translation` (metres).
///
/// `R` is `Quat::from_euler(EulerRot::XYZ, x, y, z)` of `rotation_deg` converted to radians,
/// i.e. `R = Rx · Ry · Rz` (the z rotation acts on the point first).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeshTransform {
    /// Per-axis scale factors (a negative determinant flips triangle winding back to outward).
    pub scale: Vec3,
    /// Euler angles in degrees, XYZ order as above.
    pub rotation_deg: Vec3,
    /// Translation, metres.
    pub translation: Vec3,
}

impl Default for MeshTransform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl MeshTransform {
    /// The transform that changes nothing.
    pub const IDENTITY: Self = Self {
        scale: Vec3::ONE,
        rotation_deg: Vec3::ZERO,
        translation: Vec3::ZERO,
    };

    /// The rotation as a quaternion.
    pub fn rotation(&self) -> Quat {
        let r = self.rotation_deg * (std::f32::consts::PI / 180.0);
        Quat::from_euler(EulerRot::XYZ, r.x, r.y, r.z)
    }

    /// Transforms one point.
    pub fn apply_point(&self, p: Vec3) -> Vec3 {
        self.rotation() * (self.scale * p) + self.translation
    }

    /// Transforms every vertex of `mesh` in place. A mirroring scale (negative determinant)
    /// would turn the mesh inside out, so the triangle winding is reversed to stay outward.
    pub fn apply(&self, mesh: &mut TriMesh) {
        let m = Mat3::from_quat(self.rotation()) * Mat3::from_diagonal(self.scale);
        for p in &mut mesh.positions {
            *p = m * *p + self.translation;
        }
        if self.scale.x * self.scale.y * self.scale.z < 0.0 {
            for t in &mut mesh.triangles {
                t.swap(1, 2);
            }
        }
    }

    /// The uniform scale + translation that fits the bounds `(mesh_min, mesh_max)` into
    /// the box `(box_min, box_max)` (metres):
    ///
    /// * scale `s = min over axes of box_extent / mesh_extent` (axes where the mesh has no
    ///   extent are ignored), so the aspect ratio is kept and the mesh touches the box on at
    ///   least one axis;
    /// * centred in x and z (mesh bounds centre = box centre);
    /// * resting on the floor: the scaled mesh's min y equals `box_min.y`.
    ///
    /// Returns `None` if the bounds are empty/non-finite, the mesh is a single point, or the
    /// box is inverted or degenerate.
    pub fn fit_into_box(
        mesh_min: Vec3,
        mesh_max: Vec3,
        box_min: Vec3,
        box_max: Vec3,
    ) -> Option<Self> {
        let all_finite = [mesh_min, mesh_max, box_min, box_max]
            .iter()
            .all(|v| v.is_finite());
        if !all_finite {
            return None;
        }
        let me = mesh_max - mesh_min;
        let be = box_max - box_min;
        if me.min_element() < 0.0 || be.min_element() <= 0.0 {
            return None;
        }
        let mut s = f32::INFINITY;
        for a in 0..3 {
            if me[a] > 0.0 {
                s = s.min(be[a] / me[a]);
            }
        }
        if !s.is_finite() || s <= 0.0 {
            return None;
        }
        let mc = (mesh_min + mesh_max) * 0.5 * s;
        let bc = (box_min + box_max) * 0.5;
        let translation = Vec3::new(bc.x - mc.x, box_min.y - mesh_min.y * s, bc.z - mc.z);
        Some(Self {
            scale: Vec3::splat(s),
            rotation_deg: Vec3::ZERO,
            translation,
        })
    }
}
