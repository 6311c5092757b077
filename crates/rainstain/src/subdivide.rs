//! A dense remesh for output, on request: every edge split until it is short enough to carry
//! the dirt pattern per vertex, without cracks.

use std::collections::HashMap;

use rainstain_mesh::TriMesh;

/// Splits edges at their midpoints, in passes, until no edge is longer than `max_edge_m`
/// (the length grows by 1.25 while the result would exceed `max_triangles`). A pass marks
/// every edge longer than the limit and splits each triangle by its marked edges (one: in two,
/// two: in three, three: in four); as a mark depends only on the edge, both triangles of an
/// edge split it at the same new vertex, so a watertight input stays watertight and its
/// vertices stay shared. Midpoints are keyed by vertex indices: two corners at one position
/// with different UVs (a seam) get two midpoints at one position, as the input has there.
/// UVs are interpolated; orientation is kept.
pub fn refine(mesh: &TriMesh, max_edge_m: f32, max_triangles: usize) -> TriMesh {
    let mut edge = max_edge_m.max(1e-6);
    while estimate(mesh, edge) > max_triangles {
        edge *= 1.25;
    }
    let mut out = mesh.clone();
    loop {
        let long = |m: &TriMesh, a: u32, b: u32| {
            (m.positions[a as usize] - m.positions[b as usize]).length() > edge
        };
        if !out
            .triangles
            .iter()
            .any(|t| (0..3).any(|k| long(&out, t[k], t[(k + 1) % 3])))
        {
            return out;
        }
        let mut mid: HashMap<[u32; 2], u32> = HashMap::new();
        let mut midpoint = |m: &mut TriMesh, a: u32, b: u32| -> u32 {
            let key = [a.min(b), a.max(b)];
            *mid.entry(key).or_insert_with(|| {
                let [p, q] = key.map(|i| m.positions[i as usize]);
                m.positions.push((p + q) * 0.5);
                if let Some(uv) = &mut m.uvs {
                    let [s, t] = key.map(|i| uv[i as usize]);
                    uv.push((s + t) * 0.5);
                }
                (m.positions.len() - 1) as u32
            })
        };
        let old = std::mem::take(&mut out.triangles);
        for t in old {
            // Rotate so the marked edges come first in a fixed pattern.
            let marked = [0, 1, 2].map(|k| long(&out, t[k], t[(k + 1) % 3]));
            let count = marked.iter().filter(|&&m| m).count();
            let r = match count {
                1 => marked.iter().position(|&m| m).unwrap_or(0),
                2 => marked.iter().position(|&m| !m).map_or(0, |k| (k + 1) % 3),
                _ => 0,
            };
            let [a, b, c] = [t[r], t[(r + 1) % 3], t[(r + 2) % 3]];
            match count {
                0 => out.triangles.push([a, b, c]),
                // a-b marked.
                1 => {
                    let m = midpoint(&mut out, a, b);
                    out.triangles.extend([[a, m, c], [m, b, c]]);
                }
                // a-b and b-c marked (c-a not).
                2 => {
                    let (m1, m2) = (midpoint(&mut out, a, b), midpoint(&mut out, b, c));
                    out.triangles.extend([[a, m1, c], [m1, m2, c], [m1, b, m2]]);
                }
                _ => {
                    let (m1, m2, m3) = (
                        midpoint(&mut out, a, b),
                        midpoint(&mut out, b, c),
                        midpoint(&mut out, c, a),
                    );
                    out.triangles
                        .extend([[a, m1, m3], [m1, b, m2], [m3, m2, c], [m1, m2, m3]]);
                }
            }
        }
    }
}

/// About how many triangles [`refine`] makes at edge length `edge`: each triangle becomes
/// about (longest edge / edge)² pieces, rounded up to a power of four per pass.
fn estimate(mesh: &TriMesh, edge: f32) -> usize {
    (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.triangle(t);
            let longest = (b - a).length().max((c - b).length()).max((a - c).length());
            let passes = (longest / edge).max(1.0).log2().ceil() as u32;
            4usize.saturating_pow(passes.min(30))
        })
        .fold(0usize, usize::saturating_add)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use rainstain_mesh::{box_mesh, uv_sphere};
    use rainstain_output::{open_edge_count, weld_for_export};

    #[test]
    fn refinement_keeps_the_surface_closed_and_shortens_edges() {
        let cube = weld_for_export(&box_mesh(Vec3::ZERO, Vec3::ONE), 40.0);
        let fine = refine(&cube, 0.1, 1_000_000);
        let area = |m: &TriMesh| -> f64 { (0..m.triangles.len()).map(|t| m.double_area(t)).sum() };
        assert!((area(&fine) - area(&cube)).abs() < 1e-3 * area(&cube));
        for t in 0..fine.triangles.len() {
            let [a, b, c] = fine.triangle(t);
            assert!((b - a).length().max((c - b).length()).max((a - c).length()) <= 0.1);
        }
        // Orientation is kept: the signed volume is still the cube's.
        assert!((fine.signed_volume() - 1.0).abs() < 1e-3);
        assert_eq!(open_edge_count(&fine), open_edge_count(&cube));
        assert!(refine(&cube, 0.001, 5000).triangles.len() <= 5000);
    }

    #[test]
    fn a_watertight_mesh_stays_watertight_and_shares_its_vertices() {
        let sphere = uv_sphere(Vec3::ZERO, 1.0, 24);
        let welded = weld_for_export(&sphere, 40.0);
        let fine = refine(&welded, 0.05, 2_000_000);
        assert!(fine.triangles.len() > 20 * sphere.triangles.len());
        assert_eq!(open_edge_count(&fine), open_edge_count(&welded));
        // Shared: about one vertex per two triangles, as on any closed triangle mesh.
        let ratio = fine.positions.len() as f64 / fine.triangles.len() as f64;
        assert!(ratio < 0.52, "{ratio} vertices per triangle");
    }
}
