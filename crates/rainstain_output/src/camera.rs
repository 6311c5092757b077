//! The perspective camera and default views of a bounding box.
//!
//! The project's world is y-up (gravity along -y), metres. The "front" view looks along -z from
//! the +z side, so an OBJ model authored y-up facing +z (like the Stanford bunny) faces the
//! viewer.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::OutputError;

/// A pinhole perspective camera.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    /// Eye position, metres.
    pub eye: Vec3,
    /// The point the camera looks at, metres.
    pub target: Vec3,
    /// The world direction that should appear upwards in the image.
    pub up: Vec3,
    /// Vertical field of view, degrees (0 < fov < 180).
    pub fov_y_deg: f32,
}

/// The default vertical field of view of the helper views, degrees.
pub const DEFAULT_FOV_Y_DEG: f32 = 30.0;

impl Camera {
    /// Front view of the box `[min, max]`: from +z looking along -z, y up, far enough that the
    /// box's bounding sphere fits the vertical field of view (for images at least as wide as
    /// high).
    pub fn front(min: Vec3, max: Vec3) -> Self {
        Self::viewing_box(min, max, Vec3::Z)
    }

    /// Three-quarter view of the box `[min, max]`: 45 degrees round to the right (+x) and 25
    /// degrees above the front view.
    pub fn three_quarter(min: Vec3, max: Vec3) -> Self {
        let (az, el) = (45f32.to_radians(), 25f32.to_radians());
        let dir = Vec3::new(az.sin() * el.cos(), el.sin(), az.cos() * el.cos());
        Self::viewing_box(min, max, dir)
    }

    /// A camera on the side `from_dir` of the box `[min, max]`, looking at its centre and
    /// framing its bounding sphere with a small margin.
    pub fn viewing_box(min: Vec3, max: Vec3, from_dir: Vec3) -> Self {
        let centre = (min + max) * 0.5;
        let radius = ((max - min).length() * 0.5).max(1e-6);
        let half_fov = (DEFAULT_FOV_Y_DEG * 0.5).to_radians();
        let distance = radius / half_fov.sin() * 1.08;
        let dir = from_dir.try_normalize().unwrap_or(Vec3::Z);
        Camera {
            eye: centre + dir * distance,
            target: centre,
            up: Vec3::Y,
            fov_y_deg: DEFAULT_FOV_Y_DEG,
        }
    }

    /// The orthonormal camera basis `(right, up, forward)`; errors if the camera is degenerate.
    /// An `up` parallel to the view direction is replaced by a perpendicular one rather than
    /// refused, because top-down views are legitimate.
    pub fn basis(&self) -> Result<(Vec3, Vec3, Vec3), OutputError> {
        if !(self.eye.is_finite() && self.target.is_finite() && self.up.is_finite()) {
            return Err(OutputError::Invalid("camera has non-finite vectors".into()));
        }
        if !(self.fov_y_deg > 0.0 && self.fov_y_deg < 180.0) {
            return Err(OutputError::Invalid(format!(
                "camera field of view {} deg is not in (0, 180)",
                self.fov_y_deg
            )));
        }
        let forward = (self.target - self.eye)
            .try_normalize()
            .ok_or_else(|| OutputError::Invalid("camera eye equals its target".into()))?;
        let right = forward
            .cross(self.up)
            .try_normalize()
            .unwrap_or_else(|| forward.any_orthonormal_vector());
        let up = right.cross(forward);
        Ok((right, up, forward))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_looks_along_minus_z() {
        let c = Camera::front(Vec3::splat(-1.0), Vec3::splat(1.0));
        let (r, u, f) = c.basis().unwrap();
        assert!((f - -Vec3::Z).length() < 1e-6);
        assert!((u - Vec3::Y).length() < 1e-6);
        assert!((r - Vec3::X).length() < 1e-6);
        assert!(c.eye.z > 1.0);
    }

    #[test]
    fn degenerate_cameras() {
        let mut c = Camera::front(Vec3::ZERO, Vec3::ONE);
        c.up = c.target - c.eye;
        assert!(c.basis().is_ok(), "parallel up is repaired");
        c.target = c.eye;
        assert!(c.basis().is_err());
        let mut d = Camera::three_quarter(Vec3::ZERO, Vec3::ONE);
        d.fov_y_deg = 0.0;
        assert!(d.basis().is_err());
    }
}
