//! The indexed triangle mesh every other part of rainstain shares.

use std::collections::HashMap;

use glam::{Vec2, Vec3};

/// An indexed triangle mesh in world units (metres).
///
/// Triangles are counter-clockwise seen from outside, so face normals point outwards.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// A human-readable name (the OBJ object name or the procedural shape).
    pub name: String,
    /// Vertex positions, metres.
    pub positions: Vec<Vec3>,
    /// Triangles as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
    /// Optional per-vertex texture coordinates (same length as `positions`).
    pub uvs: Option<Vec<Vec2>>,
}

impl TriMesh {
    /// The three corners of triangle `t`.
    pub fn triangle(&self, t: usize) -> [Vec3; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Axis-aligned bounds (min, max) of the vertices used by triangles.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for tri in &self.triangles {
            for &i in tri {
                let p = self.positions[i as usize];
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        (lo, hi)
    }

    /// Area-weighted vertex normals (unit length; zero for unused vertices).
    pub fn vertex_normals(&self) -> Vec<Vec3> {
        let mut n = vec![Vec3::ZERO; self.positions.len()];
        for (t, tri) in self.triangles.iter().enumerate() {
            let [a, b, c] = self.triangle(t);
            let face = (b - a).cross(c - a);
            for &i in tri {
                n[i as usize] += face;
            }
        }
        n.iter().map(|v| v.normalize_or_zero()).collect()
    }

    /// Appends `other` to this mesh (UVs are kept only if both have them).
    pub fn append(&mut self, other: &TriMesh) {
        let base = self.positions.len() as u32;
        self.uvs = match (self.uvs.take(), &other.uvs) {
            (Some(mut a), Some(b)) => {
                a.extend_from_slice(b);
                Some(a)
            }
            _ => None,
        };
        self.positions.extend_from_slice(&other.positions);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    /// Enclosed volume in m³ (divergence theorem, f64). Positive for a closed, outward
    /// (counter-clockwise) mesh; meaningless for open meshes.
    pub fn signed_volume(&self) -> f64 {
        let mut v = 0.0;
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.triangle(t).map(|p| p.as_dvec3());
            v += a.dot(b.cross(c));
        }
        v / 6.0
    }

    /// Twice the area of triangle `t` as an f64 cross product (m²).
    pub fn double_area(&self, t: usize) -> f64 {
        let [a, b, c] = self.triangle(t).map(|p| p.as_dvec3());
        (b - a).cross(c - a).length()
    }

    /// Undirected edges (as vertex index pairs, smaller first) used by exactly one triangle:
    /// the rims of holes. Empty for a watertight mesh.
    pub fn boundary_edges(&self) -> Vec<[u32; 2]> {
        let mut out: Vec<[u32; 2]> = self
            .edge_use()
            .into_iter()
            .filter(|(_, (n, _))| *n == 1)
            .map(|(e, _)| e)
            .collect();
        out.sort_unstable();
        out
    }

    /// True if every undirected edge is used by exactly two triangles, in opposite directions
    /// (closed, manifold and consistently oriented).
    pub fn is_watertight(&self) -> bool {
        !self.triangles.is_empty()
            && self
                .edge_use()
                .values()
                .all(|&(n, forward)| n == 2 && forward == 1)
    }

    /// Edge -> (number of uses, number of uses in the smaller-to-larger direction).
    fn edge_use(&self) -> HashMap<[u32; 2], (u32, u32)> {
        let mut m: HashMap<[u32; 2], (u32, u32)> = HashMap::with_capacity(self.triangles.len() * 2);
        for t in &self.triangles {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let e = if a < b { [a, b] } else { [b, a] };
                let entry = m.entry(e).or_default();
                entry.0 += 1;
                entry.1 += u32::from(a < b);
            }
        }
        m
    }

    /// Merges several meshes into one (UVs kept only if all have them).
    pub fn merged(name: &str, parts: &[TriMesh]) -> TriMesh {
        let mut out = TriMesh {
            name: name.to_string(),
            uvs: if parts.iter().all(|p| p.uvs.is_some()) {
                Some(Vec::new())
            } else {
                None
            },
            ..Default::default()
        };
        for p in parts {
            out.append(p);
        }
        out
    }
}
