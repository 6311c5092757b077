//! Subdividing meshes for output, so per-vertex dirt can show streaks finer than the mesh.

use rainstain_mesh::TriMesh;

/// Splits every triangle into n² smaller ones (n from its longest edge), so that no edge is
/// longer than `max_edge_m`, up to `max_triangles` in all (the edge length grows to fit).
/// UVs are interpolated. Vertices are not shared across original triangles: fine for
/// rendering and export, where seams sit on the original edges.
pub fn subdivide(mesh: &TriMesh, max_edge_m: f32, max_triangles: usize) -> TriMesh {
    let longest = |t: usize| {
        let [a, b, c] = mesh.triangle(t);
        (b - a).length().max((c - b).length()).max((a - c).length())
    };
    let mut edge = max_edge_m.max(1e-6);
    let count = |edge: f32| -> usize {
        (0..mesh.triangles.len())
            .map(|t| {
                let n = (longest(t) / edge).ceil().max(1.0) as usize;
                n * n
            })
            .sum()
    };
    while count(edge) > max_triangles {
        edge *= 1.25;
    }
    let mut out = TriMesh {
        name: mesh.name.clone(),
        positions: Vec::new(),
        triangles: Vec::new(),
        uvs: mesh.uvs.as_ref().map(|_| Vec::new()),
    };
    for t in 0..mesh.triangles.len() {
        let n = (longest(t) / edge).ceil().max(1.0) as u32;
        let [ia, ib, ic] = mesh.triangles[t].map(|i| i as usize);
        let [a, b, c] = mesh.triangle(t);
        let base = out.positions.len() as u32;
        // Vertex (i, j) with i + j ≤ n sits at a + (b − a)·i/n + (c − a)·j/n.
        let index = |i: u32, j: u32| base + j * (n + 1) - j * (j.saturating_sub(1)) / 2 + i;
        let mut rows = Vec::new();
        for j in 0..=n {
            for i in 0..=(n - j) {
                let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
                out.positions.push(a + (b - a) * u + (c - a) * v);
                if let (Some(src), Some(dst)) = (&mesh.uvs, &mut out.uvs) {
                    dst.push(src[ia] + (src[ib] - src[ia]) * u + (src[ic] - src[ia]) * v);
                }
                rows.push((i, j));
            }
        }
        debug_assert_eq!(index(n, 0) + 1, base + n + 1);
        for j in 0..n {
            for i in 0..(n - j) {
                out.triangles
                    .push([index(i, j), index(i + 1, j), index(i, j + 1)]);
                if i + j + 1 < n {
                    out.triangles
                        .push([index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)]);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use rainstain_mesh::box_mesh;

    #[test]
    fn subdivision_keeps_the_surface_and_shortens_edges() {
        let cube = box_mesh(Vec3::ZERO, Vec3::ONE);
        let fine = subdivide(&cube, 0.1, 1_000_000);
        let area = |m: &TriMesh| -> f64 { (0..m.triangles.len()).map(|t| m.double_area(t)).sum() };
        assert!((area(&fine) - area(&cube)).abs() < 1e-3 * area(&cube));
        for t in 0..fine.triangles.len() {
            let [a, b, c] = fine.triangle(t);
            assert!((b - a).length().max((c - b).length()).max((a - c).length()) <= 0.1 * 1.5);
        }
        // Orientation is kept: the signed volume is still the cube's.
        assert!((fine.signed_volume() - 1.0).abs() < 1e-3);
        assert!(subdivide(&cube, 0.001, 5000).triangles.len() <= 5000);
    }
}
