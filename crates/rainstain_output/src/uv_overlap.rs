//! Whether a UV layout can hold a bake: texels claimed by two triangles, UVs outside `[0, 1]²`.
//!
//! A bake writes one value per texel, so where two triangles share texels (mirrored or stacked
//! UV islands, a chart that folds over itself) one of them shows the other's dirt. The check
//! rasterises every triangle at the texture's resolution with the bake's rule (a texel belongs
//! to a triangle that covers its centre) and counts the texel centres strictly inside two or
//! more triangles; neighbours that share an edge do not count.

use glam::Vec2;
use rainstain_mesh::TriMesh;

use crate::uv_bake::texel_centres;

/// What [`uv_overlap`] found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct UvOverlap {
    /// Texel centres strictly inside two or more triangles.
    pub texels: usize,
    /// Per triangle: whether it shares a texel with another.
    pub triangles: Vec<bool>,
    /// Triangles with a UV outside `[0, 1]²` (the texture is clamped there: the part outside
    /// reads the edge texels).
    pub outside_unit_square: usize,
}

impl UvOverlap {
    /// Whether no texel is claimed twice.
    pub fn is_clean(&self) -> bool {
        self.texels == 0
    }
}

/// Barycentric margin inside which a texel centre counts as on an edge, not inside.
const EDGE_EPS: f32 = 1e-4;

/// The overlap of `mesh`'s UVs on a `side`² texture (OBJ convention, as [`crate::bake_uv`]).
/// A mesh without UVs, or with a UV count that does not match its vertices, has none.
pub fn uv_overlap(mesh: &TriMesh, side: u32) -> UvOverlap {
    let n = mesh.positions.len();
    let mut out = UvOverlap {
        triangles: vec![false; mesh.triangles.len()],
        ..Default::default()
    };
    let Some(uvs) = mesh.uvs.as_ref().filter(|u| u.len() == n) else {
        return out;
    };
    let s = side as usize;
    // The first triangle that claimed each texel (u32::MAX: none).
    let mut owner = vec![u32::MAX; s * s];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if tri.iter().any(|&i| i as usize >= n) {
            continue;
        }
        let uv = tri.map(|i| uvs[i as usize]);
        if uv
            .iter()
            .any(|q| !(0.0..=1.0).contains(&q.x) || !(0.0..=1.0).contains(&q.y))
        {
            out.outside_unit_square += 1;
        }
        let p = uv.map(|q| Vec2::new(q.x * side as f32, (1.0 - q.y) * side as f32));
        texel_centres(p, side, side, |x, y, b| {
            if b.iter().any(|&b| b <= EDGE_EPS) {
                return;
            }
            let o = &mut owner[y * s + x];
            if *o == u32::MAX {
                *o = t as u32;
            } else {
                out.texels += 1;
                out.triangles[*o as usize] = true;
                out.triangles[t] = true;
            }
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// Two unit quads side by side in 3-D, each mapped onto the UV square `uv_b` puts the
    /// second one at.
    fn two_quads(uv_b: [Vec2; 4]) -> TriMesh {
        let q = |x: f32| [0.0, 1.0, 1.0, 0.0].map(|d| x + d);
        let xs = [q(0.0), q(1.0)];
        let mut positions = Vec::new();
        for x in xs {
            positions.extend([
                Vec3::new(x[0], 0.0, 0.0),
                Vec3::new(x[1], 0.0, 0.0),
                Vec3::new(x[2], 1.0, 0.0),
                Vec3::new(x[3], 1.0, 0.0),
            ]);
        }
        let a = [0.0, 0.5, 0.5, 0.0];
        let uv_a = [0, 1, 2, 3].map(|k| Vec2::new(a[k], [0.0, 0.0, 1.0, 1.0][k]));
        TriMesh {
            name: "quads".into(),
            positions,
            triangles: vec![[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]],
            uvs: Some(uv_a.into_iter().chain(uv_b).collect()),
        }
    }

    #[test]
    fn islands_side_by_side_are_clean_and_stacked_ones_are_not() {
        let right =
            [0, 1, 2, 3].map(|k| Vec2::new([0.5, 1.0, 1.0, 0.5][k], [0.0, 0.0, 1.0, 1.0][k]));
        let clean = uv_overlap(&two_quads(right), 64);
        assert!(clean.is_clean(), "{clean:?}");
        assert_eq!(clean.outside_unit_square, 0);
        // The second quad mirrored onto the first one's half: every texel there twice.
        let mirrored =
            [0, 1, 2, 3].map(|k| Vec2::new([0.5, 0.0, 0.0, 0.5][k], [0.0, 0.0, 1.0, 1.0][k]));
        let stacked = uv_overlap(&two_quads(mirrored), 64);
        // (The diagonals run between texel centres at 64², so no texel is on an edge.)
        assert_eq!(stacked.texels, 32 * 64, "{stacked:?}");
        assert!(stacked.triangles.iter().all(|&b| b));
        // Shifted past the square's edge: counted as outside.
        let past = right.map(|q| q + Vec2::new(0.25, 0.0));
        assert_eq!(uv_overlap(&two_quads(past), 64).outside_unit_square, 2);
    }
}
