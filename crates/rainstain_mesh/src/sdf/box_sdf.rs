//! A solid rectangular box in any orientation as an exact, analytic wall.
//!
//! Box objects, the ground slab and the incline are boxes. Sampled on a grid their field is
//! exact only on the nodes and costs a brick lookup and eight loads per query (on a 64k dam
//! break in four Box walls, the lookups and their lower bounds were a quarter of the step).
//! The exact field costs a few multiplies, needs no build, and cannot leak however thin the
//! box is. [`BoxSdf::from_mesh`] recognises a mesh that is exactly a box's surface (what
//! [`box_mesh`](crate::box_mesh) makes, moved, rotated or scaled), so a scene gets it without
//! asking.

use glam::Vec3;

use super::SignedDistance;
use crate::TriMesh;

/// A solid box: `center`, three orthonormal `axes` and the `half` extents along them
/// (metres). Distance positive outside (in the fluid), negative inside; the normal is the
/// field's gradient, pointing out of the box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxSdf {
    center: Vec3,
    axes: [Vec3; 3],
    half: Vec3,
}

impl BoxSdf {
    /// The axis-aligned box `min..max` (corners in either order), metres.
    pub fn axis_aligned(min: Vec3, max: Vec3) -> Self {
        Self {
            center: (min + max) * 0.5,
            axes: [Vec3::X, Vec3::Y, Vec3::Z],
            half: (max - min).abs() * 0.5,
        }
    }

    /// The box whose surface `mesh` is, if it is one: eight distinct corners of a rectangular
    /// box (to 1e-5 of its diagonal), every triangle on one of its faces, and the triangles
    /// closing it facing outwards (enclosed volume and area those of the box, to 1e-4).
    /// `None` for anything else, including a box with a face missing or turned inside out.
    pub fn from_mesh(mesh: &TriMesh) -> Option<Self> {
        let mut corners: Vec<Vec3> = Vec::with_capacity(8);
        for p in &mesh.positions {
            if !p.is_finite() {
                return None;
            }
            if !corners.contains(p) {
                if corners.len() == 8 {
                    return None;
                }
                corners.push(*p);
            }
        }
        if corners.len() != 8 || mesh.triangles.len() < 12 {
            return None;
        }
        let origin = corners[0];
        let mut from: Vec<Vec3> = corners[1..].iter().map(|&p| p - origin).collect();
        from.sort_by(|a, b| a.length_squared().total_cmp(&b.length_squared()));
        let diagonal = from[6].length();
        let tol = 1e-5 * diagonal;
        if !(diagonal > 0.0) {
            return None;
        }
        // The three edges at `origin`: the shortest vector, then the next shortest ones at
        // right angles to those taken.
        let mut edges: Vec<Vec3> = Vec::with_capacity(3);
        for v in &from {
            let square = edges
                .iter()
                .all(|e| v.dot(*e).abs() <= 1e-5 * v.length() * e.length());
            if square && v.length() > tol {
                edges.push(*v);
                if edges.len() == 3 {
                    break;
                }
            }
        }
        let [e0, e1, e2] = <[Vec3; 3]>::try_from(edges).ok()?;
        // Every corner is one of the eight sums of the edges.
        for bits in 0..8u32 {
            let want = origin
                + e0 * (bits & 1) as f32
                + e1 * ((bits >> 1) & 1) as f32
                + e2 * ((bits >> 2) & 1) as f32;
            if !corners.iter().any(|c| c.distance(want) <= tol) {
                return None;
            }
        }
        let len = Vec3::new(e0.length(), e1.length(), e2.length());
        let b = Self {
            center: origin + (e0 + e1 + e2) * 0.5,
            axes: [e0 / len.x, e1 / len.y, e2 / len.z],
            half: len * 0.5,
        };
        // Every triangle lies on a face; together they enclose the box, facing out.
        let (mut volume, mut area) = (0.0f64, 0.0f64);
        for t in &mesh.triangles {
            let p = t.map(|i| mesh.positions.get(i as usize).copied());
            let [Some(a), Some(c1), Some(c2)] = p else {
                return None;
            };
            let local = [a, c1, c2].map(|q| b.local(q));
            let on_face = (0..3).any(|k| {
                let s = local[0][k];
                (s.abs() - b.half[k]).abs() <= tol && local.iter().all(|l| (l[k] - s).abs() <= tol)
            });
            if !on_face {
                return None;
            }
            volume += f64::from(a.dot(c1.cross(c2))) / 6.0;
            area += 0.5 * f64::from((c1 - a).cross(c2 - a).length());
        }
        let box_volume = f64::from(len.x) * f64::from(len.y) * f64::from(len.z);
        let box_area = 2.0 * f64::from(len.x * len.y + len.y * len.z + len.z * len.x);
        let close = |got: f64, want: f64| (got - want).abs() <= 1e-4 * want;
        // The volume about the origin: translate-free only for a closed surface, which the
        // area check (no face covered twice or left open) pins down with it.
        (close(volume, box_volume) && close(area, box_area)).then_some(b)
    }

    /// The box's centre, metres.
    pub fn center(&self) -> Vec3 {
        self.center
    }

    /// Half its extents along its axes, metres.
    pub fn half_extents(&self) -> Vec3 {
        self.half
    }

    /// `p` in the box's frame (centre at the origin, its axes along x, y, z).
    #[inline]
    fn local(&self, p: Vec3) -> Vec3 {
        let d = p - self.center;
        Vec3::new(
            d.dot(self.axes[0]),
            d.dot(self.axes[1]),
            d.dot(self.axes[2]),
        )
    }

    /// The signed distance alone, metres.
    #[inline]
    pub fn distance(&self, p: Vec3) -> f32 {
        let q = self.local(p).abs() - self.half;
        let outside = q.max(Vec3::ZERO).length();
        if outside > 0.0 {
            outside
        } else {
            q.max_element()
        }
    }
}

impl SignedDistance for BoxSdf {
    fn proven_inside(&self, p: Vec3) -> Option<bool> {
        let d = self.distance_and_normal(p).0;
        (d.abs() > super::PROOF_MARGIN_M).then_some(d < 0.0)
    }

    #[inline]
    fn distance_and_normal(&self, p: Vec3) -> (f32, Vec3) {
        let l = self.local(p);
        let s = Vec3::select(l.cmplt(Vec3::ZERO), -Vec3::ONE, Vec3::ONE);
        let q = l.abs() - self.half;
        let o = q.max(Vec3::ZERO);
        let outside = o.length();
        let (d, n) = if outside > 0.0 {
            (outside, o * s / outside)
        } else {
            // Inside: the nearest face (the first of equals).
            let k = if q.x >= q.y && q.x >= q.z {
                0
            } else if q.y >= q.z {
                1
            } else {
                2
            };
            let mut n = Vec3::ZERO;
            n[k] = s[k];
            (q[k], n)
        };
        (
            d,
            self.axes[0] * n.x + self.axes[1] * n.y + self.axes[2] * n.z,
        )
    }

    /// The largest distance past the faces' planes: the distance inside, never above it
    /// outside (no square root: queries call it once per wall).
    #[inline]
    fn distance_lower_bound(&self, p: Vec3) -> f32 {
        (self.local(p).abs() - self.half).max_element()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{MeshTransform, box_mesh};

    #[test]
    fn exact_distance_and_normal_outside_inside_and_at_edges() {
        let b = BoxSdf::axis_aligned(
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::ZERO + Vec3::new(0.0, 2.0, 4.0),
        );
        let cases = [
            (Vec3::new(0.5, 3.0, 2.0), 1.0, Vec3::Y),
            (Vec3::new(0.5, 1.0, -0.5), 0.5, -Vec3::Z),
            (
                Vec3::new(2.0, 3.0, 2.0),
                2f32.sqrt(),
                Vec3::new(1.0, 1.0, 0.0).normalize(),
            ),
            (Vec3::new(0.9, 1.0, 2.0), -0.1, Vec3::X),
            (Vec3::new(0.5, 0.2, 2.0), -0.2, -Vec3::Y),
        ];
        for (p, d, n) in cases {
            let (got, gn) = b.distance_and_normal(p);
            assert!(
                (got - d).abs() < 1e-6 && gn.distance(n) < 1e-6,
                "{p}: {got} {gn}"
            );
            let bound = b.distance_lower_bound(p);
            assert!(
                bound <= got + 1e-7 && (got > 0.0 || bound == got),
                "{p}: {bound} {got}"
            );
        }
    }

    #[test]
    fn a_moved_rotated_box_mesh_is_recognised_with_its_exact_field() {
        let mut m = box_mesh(Vec3::new(-0.1, -0.03, -0.045), Vec3::new(0.1, 0.0, 0.045));
        MeshTransform {
            rotation_deg: Vec3::new(10.0, 25.0, -40.0),
            translation: Vec3::new(0.3, 1.2, -0.5),
            ..MeshTransform::IDENTITY
        }
        .apply(&mut m);
        let b = BoxSdf::from_mesh(&m).expect("a box");
        assert!(
            b.half_extents()
                .abs_diff_eq(Vec3::new(0.1, 0.015, 0.045), 1e-6)
                || {
                    // The edges may be found in another order.
                    let mut h = b.half_extents().to_array();
                    h.sort_by(f32::total_cmp);
                    Vec3::from(h).abs_diff_eq(Vec3::new(0.015, 0.045, 0.1), 1e-6)
                }
        );
        // On the mesh's faces the field is zero; just off them, the distance to the mesh.
        for t in &m.triangles {
            let c = (m.positions[t[0] as usize]
                + m.positions[t[1] as usize]
                + m.positions[t[2] as usize])
                / 3.0;
            let (d, n) = b.distance_and_normal(c);
            assert!(d.abs() < 1e-6, "centroid {c}: {d}");
            let (d_out, _) = b.distance_and_normal(c + 0.004 * n);
            let (d_in, _) = b.distance_and_normal(c - 0.004 * n);
            assert!((d_out - 0.004).abs() < 1e-6 && (d_in + 0.004).abs() < 1e-6);
        }
    }

    #[test]
    fn other_meshes_are_not_taken_for_boxes() {
        let good = box_mesh(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0));
        assert!(BoxSdf::from_mesh(&good).is_some());
        // Inside out.
        let mut inverted = good.clone();
        inverted.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        assert!(BoxSdf::from_mesh(&inverted).is_none());
        // A face missing.
        let mut open = good.clone();
        open.triangles.truncate(10);
        assert!(BoxSdf::from_mesh(&open).is_none());
        // Sheared: a parallelepiped.
        let mut sheared = good.clone();
        sheared.positions.iter_mut().for_each(|p| p.x += 0.3 * p.y);
        assert!(BoxSdf::from_mesh(&sheared).is_none());
        // A ninth vertex (a box with a dent would need one).
        let mut more = good.clone();
        more.positions.push(Vec3::splat(0.5));
        assert!(BoxSdf::from_mesh(&more).is_none());
        // A triangle across the inside.
        let mut across = good;
        across.triangles[0] = [0, 7, 3];
        assert!(BoxSdf::from_mesh(&across).is_none());
    }
}
