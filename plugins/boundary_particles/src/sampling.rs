//! Boundary particles on a mesh surface: a barycentric lattice on every triangle at about the
//! fluid spacing, then one particle per half-spacing cell (shared edges and vertices are
//! sampled by both triangles; this removes the duplicates). The volume-based mass ψ makes up
//! for whatever unevenness remains.

use std::collections::HashSet;

use glam::Vec3;
use rainstain_mesh::TriMesh;

/// Points on the surface of `mesh`, about `spacing_m` apart. Degenerate triangles and
/// non-finite vertices are skipped; a non-positive spacing gives no points.
pub fn sample_mesh_surface(mesh: &TriMesh, spacing_m: f32) -> Vec<Vec3> {
    let mut out = Vec::new();
    if !(spacing_m > 0.0 && spacing_m.is_finite()) {
        return out;
    }
    let cell = 0.5 * spacing_m;
    let mut seen: HashSet<[i64; 3]> = HashSet::new();
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.triangle(t);
        if !(a.is_finite() && b.is_finite() && c.is_finite()) {
            continue;
        }
        let longest = (b - a).length().max((c - b).length()).max((a - c).length());
        if longest <= 0.0 {
            continue;
        }
        // Cap the subdivision: a triangle larger than 4096 spacings is a scene error, not a
        // reason to allocate without bound.
        let n = ((longest / spacing_m).ceil() as u32).clamp(1, 4096);
        for i in 0..=n {
            for j in 0..=(n - i) {
                let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
                let p = a + (b - a) * u + (c - a) * v;
                let key = (p / cell).floor().as_i64vec3().to_array();
                if seen.insert(key) {
                    out.push(p);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rainstain_mesh::box_mesh;

    #[test]
    fn a_cube_is_covered_at_about_the_spacing() {
        let s = 0.01;
        let pts = sample_mesh_surface(&box_mesh(Vec3::ZERO, Vec3::splat(0.1)), s);
        // 6 faces of 0.01 m² at one point per s² would be ~600; the half-spacing cells keep
        // somewhat more.
        assert!(pts.len() > 500 && pts.len() < 2500, "{}", pts.len());
        for p in &pts {
            let on_face = (0..3).any(|k| p[k].abs() < 1e-5 || (p[k] - 0.1).abs() < 1e-5);
            assert!(on_face, "{p}");
        }
        // Every point of a face has a sample within a spacing.
        for q in [Vec3::new(0.05, 0.05, 0.0), Vec3::new(0.0, 0.033, 0.071)] {
            assert!(pts.iter().any(|p| (*p - q).length() < s));
        }
        assert!(sample_mesh_surface(&box_mesh(Vec3::ZERO, Vec3::ONE), 0.0).is_empty());
    }
}
