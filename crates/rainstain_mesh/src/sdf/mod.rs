//! Signed distances: the sampled [`SdfGrid`] built from meshes, the narrow-band [`SparseSdf`]
//! (packed from a grid, or built straight from a mesh with memory that follows its surface),
//! analytic walls ([`BoxSdf`], [`Plane`], [`BoxInterior`]), unions.
//!
//! Convention everywhere: distance is positive in the fluid (outside solids, inside the
//! domain box), negative in solids, metres; the normal is the unit gradient, pointing into
//! the fluid.

mod box_sdf;
mod build;
mod geom;
mod grid;
mod sparse;
mod sparse_build;
mod thickness;
mod thin;
mod winding;

use glam::Vec3;

pub use box_sdf::BoxSdf;
pub use build::{MAX_AXIS_NODES, MAX_TOTAL_NODES, SdfError, SdfSettings};
pub use geom::{point_segment_dist2, point_triangle_dist2, ray_triangle};
pub use grid::SdfGrid;
pub use sparse::SparseSdf;
pub use sparse_build::{MAX_SPARSE_AXIS_NODES, MAX_SPARSE_BUILD_BYTES};
pub use thin::{ThinPart, thinnest_part};
pub use winding::WindingTree;

/// Anything that answers signed distance and normal at a point (metres).
pub trait SignedDistance {
    /// Signed distance (positive in the fluid) and unit normal (pointing into the fluid).
    fn distance_and_normal(&self, p: Vec3) -> (f32, Vec3);

    /// A value the distance at `p` is never below, found without a lookup (`−∞` where there
    /// is none). Lets a query over several walls skip one that cannot be the nearest.
    #[inline]
    fn distance_lower_bound(&self, _p: Vec3) -> f32 {
        f32::NEG_INFINITY
    }

    /// Whether `p` is inside the solid (where the distance is negative), when the field can
    /// prove it without interpolating: `None` where it cannot (near the surface, between
    /// nodes), and then a winding-number query decides. An exact field proves it wherever
    /// `p` is off the surface.
    #[inline]
    fn proven_inside(&self, _p: Vec3) -> Option<bool> {
        None
    }
}

/// Distances (metres) an exact field needs from the surface to prove a side: well above f32
/// rounding at building scale.
pub(crate) const PROOF_MARGIN_M: f32 = 1e-5;

/// A half-space wall `normal · p = offset`: fluid on the side the normal points to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Unit normal, pointing into the fluid.
    pub normal: Vec3,
    /// Signed distance of the plane from the origin along `normal`, metres.
    pub offset: f32,
}

impl Plane {
    /// A plane with `normal` (normalised here; `+Y` if zero) through `point`.
    pub fn through(point: Vec3, normal: Vec3) -> Self {
        let normal = normal.try_normalize().unwrap_or(Vec3::Y);
        Self {
            normal,
            offset: normal.dot(point),
        }
    }
}

impl SignedDistance for Plane {
    #[inline]
    fn distance_and_normal(&self, p: Vec3) -> (f32, Vec3) {
        (self.normal.dot(p) - self.offset, self.normal)
    }

    fn proven_inside(&self, p: Vec3) -> Option<bool> {
        let d = self.distance_and_normal(p).0;
        (d.abs() > PROOF_MARGIN_M).then_some(d < 0.0)
    }
}

/// The inside of an axis-aligned box as the fluid domain: positive inside (distance to the
/// nearest face, normal pointing away from it, inwards), negative outside (Euclidean
/// distance to the box, normal pointing back towards it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxInterior {
    /// Box minimum corner, metres.
    pub min: Vec3,
    /// Box maximum corner, metres.
    pub max: Vec3,
}

impl SignedDistance for BoxInterior {
    #[inline]
    fn distance_and_normal(&self, p: Vec3) -> (f32, Vec3) {
        let q = p.clamp(self.min.min(self.max), self.max.max(self.min));
        let out = q - p;
        let ol = out.length();
        if ol > 0.0 {
            return (-ol, out / ol);
        }
        let lo = p - self.min;
        let hi = self.max - p;
        let mut best = (lo.x, Vec3::X);
        for (d, n) in [
            (hi.x, -Vec3::X),
            (lo.y, Vec3::Y),
            (hi.y, -Vec3::Y),
            (lo.z, Vec3::Z),
            (hi.z, -Vec3::Z),
        ] {
            if d < best.0 {
                best = (d, n);
            }
        }
        best
    }
}

/// The union of solids: the minimum distance of its parts (and that part's normal).
/// Exact outside the union; inside, |distance| may be underestimated, which is harmless.
#[derive(Default)]
pub struct SdfUnion {
    /// The parts.
    pub parts: Vec<Box<dyn SignedDistance + Send + Sync>>,
}

impl SdfUnion {
    /// Adds a part (builder style).
    pub fn with(mut self, part: impl SignedDistance + Send + Sync + 'static) -> Self {
        self.parts.push(Box::new(part));
        self
    }
}

impl SignedDistance for SdfUnion {
    #[inline]
    fn distance_and_normal(&self, p: Vec3) -> (f32, Vec3) {
        let mut best = (f32::MAX, Vec3::Y);
        for part in &self.parts {
            let r = part.distance_and_normal(p);
            if r.0 < best.0 {
                best = r;
            }
        }
        best
    }
}

impl<T: SignedDistance + ?Sized> SignedDistance for &T {
    #[inline]
    fn distance_and_normal(&self, p: Vec3) -> (f32, Vec3) {
        (**self).distance_and_normal(p)
    }
}

impl<T: SignedDistance + ?Sized> SignedDistance for Box<T> {
    #[inline]
    fn distance_and_normal(&self, p: Vec3) -> (f32, Vec3) {
        (**self).distance_and_normal(p)
    }
}
