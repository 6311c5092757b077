//! The surface point under a particle: where dirt is deposited and sampled.

use glam::Vec3;
use rainstain_mesh::SignedDistance;

/// The closest surface point `x − d·n` of the wall to `x`, with `d` and `n` from its SDF
/// (`d` in metres, positive in the fluid; `n` the unit normal into the fluid).
///
/// Depositing and sampling at this point rather than at the particle's own voxel gives faces
/// that look down the same treatment as faces that look up (the paper's §5 problem).
///
/// ```
/// use glam::Vec3;
/// use rainstain_mesh::Plane;
/// // The underside of a slab at y = 1: the fluid is below, the normal points down.
/// let ceiling = Plane::through(Vec3::Y, -Vec3::Y);
/// let (p, d, n) = rainstain_dirt::surface_point(&ceiling, Vec3::new(0.3, 0.95, 0.0));
/// assert!((d - 0.05).abs() < 1e-6 && n == -Vec3::Y);
/// assert!((p - Vec3::new(0.3, 1.0, 0.0)).length() < 1e-6);
/// ```
pub fn surface_point(sdf: &(impl SignedDistance + ?Sized), x: Vec3) -> (Vec3, f32, Vec3) {
    let (d, n) = sdf.distance_and_normal(x);
    surface_point_from(x, d, n)
}

/// [`surface_point`] from an SDF's answer `(d, n)` at `x` already looked up: `(x, f32::MAX,
/// +Y)` for a broken one (non-finite, or farther than 10³⁰ m).
pub fn surface_point_from(x: Vec3, d: f32, n: Vec3) -> (Vec3, f32, Vec3) {
    if !d.is_finite() || !n.is_finite() || d.abs() > 1e30 {
        return (x, f32::MAX, Vec3::Y);
    }
    (x - d * n, d, n)
}
