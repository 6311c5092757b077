//! The input topology made fit for export: welded vertices, smooth normals below a crease angle.
//!
//! An OBJ loaded with one index per corner repeats a vertex for every distinct (position, UV)
//! pair, and procedural shapes may repeat corners too. [`weld_for_export`] shares one vertex
//! between all corners with the same position and UV whose faces belong to the same smoothing
//! group, so that [`TriMesh::vertex_normals`] of the result gives smooth normals over curved
//! surfaces (the bunny) and crisp ones across creases (a box edge). [`open_edge_count`] counts
//! the holes' rims after welding by position alone, the measure a remesh must not change.

use std::collections::HashMap;

use glam::{Vec2, Vec3};
use rainstain_mesh::TriMesh;

/// Faces meeting at a vertex at more than this angle (degrees) get separate normals there.
pub const DEFAULT_CREASE_DEG: f32 = 40.0;

fn key3(p: Vec3) -> [u32; 3] {
    // +0.0 and -0.0 are the same point.
    (p + Vec3::ZERO).to_array().map(f32::to_bits)
}

fn key2(p: Vec2) -> [u32; 2] {
    (p + Vec2::ZERO).to_array().map(f32::to_bits)
}

/// Position-welded vertex index of each vertex (the first vertex with the same position).
fn position_classes(mesh: &TriMesh) -> (Vec<u32>, usize) {
    let mut first: HashMap<[u32; 3], u32> = HashMap::with_capacity(mesh.positions.len());
    let mut class = Vec::with_capacity(mesh.positions.len());
    for &p in &mesh.positions {
        let next = first.len() as u32;
        class.push(*first.entry(key3(p)).or_insert(next));
    }
    (class, first.len())
}

/// `mesh` with corners that share a position, a UV and a smoothing group merged into one
/// vertex. Smoothing groups are edge-based, as Blender's "smooth by angle": two triangles that
/// share an edge are smooth across it when their normals are within `crease_deg`, and the
/// corners at a position fall into the groups connected that way round it. (Comparing every
/// face of a fan with the fan's first face instead split the fans of the bunny's ear rim,
/// whose faces turn by a few steps of less than 40° each, into a saw-tooth of crisp edges.)
/// Unused vertices are dropped; the triangle list, its order and orientation are kept.
pub fn weld_for_export(mesh: &TriMesh, crease_deg: f32) -> TriMesh {
    let cos_crease = crease_deg.to_radians().cos();
    let (class, _) = position_classes(mesh);
    let face_n: Vec<Vec3> = (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.triangle(t);
            (b - a).cross(c - a).normalize_or_zero()
        })
        .collect();
    // Corners (3 t + k) joined across the smooth edges: per edge of position classes, the
    // corner at each end of every triangle on it.
    let mut by_edge: HashMap<[u32; 2], Vec<[u32; 2]>> = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let k2 = (k + 1) % 3;
            let (a, b) = (class[tri[k] as usize], class[tri[k2] as usize]);
            if a == b {
                continue;
            }
            let (ca, cb) = ((3 * t + k) as u32, (3 * t + k2) as u32);
            let (key, ends) = if a < b {
                ([a, b], [ca, cb])
            } else {
                ([b, a], [cb, ca])
            };
            by_edge.entry(key).or_default().push(ends);
        }
    }
    let mut group: Vec<u32> = (0..3 * mesh.triangles.len() as u32).collect();
    fn root(group: &mut [u32], mut c: u32) -> u32 {
        while group[c as usize] != c {
            group[c as usize] = group[group[c as usize] as usize];
            c = group[c as usize];
        }
        c
    }
    let mut edges: Vec<_> = by_edge.into_iter().collect();
    edges.sort_unstable_by_key(|(k, _)| *k);
    for (_, ends) in edges {
        for (i, e) in ends.iter().enumerate() {
            for f in &ends[i + 1..] {
                if face_n[e[0] as usize / 3].dot(face_n[f[0] as usize / 3]) >= cos_crease {
                    for end in 0..2 {
                        let (x, y) = (root(&mut group, e[end]), root(&mut group, f[end]));
                        // The smaller corner leads, so the grouping does not depend on order.
                        group[x.max(y) as usize] = x.min(y);
                    }
                }
            }
        }
    }
    let mut out = TriMesh {
        name: mesh.name.clone(),
        positions: Vec::new(),
        triangles: Vec::with_capacity(mesh.triangles.len()),
        uvs: mesh.uvs.as_ref().map(|_| Vec::new()),
    };
    let mut vertex: HashMap<(u32, u32, [u32; 2]), u32> = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let mut corners = [0u32; 3];
        for k in 0..3 {
            let i = tri[k];
            let g = root(&mut group, (3 * t + k) as u32);
            let uv = mesh.uvs.as_ref().map_or(Vec2::ZERO, |u| u[i as usize]);
            corners[k] = *vertex
                .entry((class[i as usize], g, key2(uv)))
                .or_insert_with(|| {
                    out.positions.push(mesh.positions[i as usize]);
                    if let Some(u) = &mut out.uvs {
                        u.push(uv);
                    }
                    (out.positions.len() - 1) as u32
                });
        }
        out.triangles.push(corners);
    }
    out
}

/// The normal at each corner of each triangle of `mesh` as the export shades it: the smooth
/// normal of the welded topology (by position and smoothing group, [`weld_for_export`]),
/// whatever UV seams split the vertices. Triangles keep their order.
pub fn corner_normals(mesh: &TriMesh, crease_deg: f32) -> Vec<[Vec3; 3]> {
    let bare = TriMesh {
        name: String::new(),
        positions: mesh.positions.clone(),
        triangles: mesh.triangles.clone(),
        uvs: None,
    };
    let welded = weld_for_export(&bare, crease_deg);
    let normals = welded.vertex_normals();
    welded
        .triangles
        .iter()
        .map(|t| t.map(|i| normals[i as usize]))
        .collect()
}

/// One normal per vertex of `mesh` for export: the smooth normal of its position and smoothing
/// group ([`corner_normals`]), so the copies of a vertex on the two sides of a UV seam get the
/// same normal and an engine shows no seam. A vertex no triangle uses gets +y.
pub fn seamless_vertex_normals(mesh: &TriMesh, crease_deg: f32) -> Vec<Vec3> {
    let mut out = vec![Vec3::ZERO; mesh.positions.len()];
    for (tri, normals) in mesh.triangles.iter().zip(corner_normals(mesh, crease_deg)) {
        for (&v, n) in tri.iter().zip(normals) {
            out[v as usize] = n;
        }
    }
    // glTF requires unit normals; a vertex of degenerate faces only has none.
    out.into_iter()
        .map(|n| if n == Vec3::ZERO { Vec3::Y } else { n })
        .collect()
}

/// Undirected edges used by exactly one triangle once vertices are welded by position:
/// 0 for a watertight surface, whatever its UV seams and creases.
pub fn open_edge_count(mesh: &TriMesh) -> usize {
    let (class, _) = position_classes(mesh);
    let mut uses: HashMap<[u32; 2], u32> = HashMap::with_capacity(mesh.triangles.len() * 2);
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (class[t[k] as usize], class[t[(k + 1) % 3] as usize]);
            if a != b {
                *uses.entry([a.min(b), a.max(b)]).or_default() += 1;
            }
        }
    }
    uses.values().filter(|&&n| n == 1).count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rainstain_mesh::{box_mesh, uv_sphere};

    /// Every triangle with its own three vertices, as a per-face subdivision writes it.
    fn unshared(m: &TriMesh) -> TriMesh {
        let mut out = TriMesh {
            name: m.name.clone(),
            uvs: m.uvs.as_ref().map(|_| Vec::new()),
            ..Default::default()
        };
        for (t, tri) in m.triangles.iter().enumerate() {
            let base = out.positions.len() as u32;
            out.positions.extend(m.triangle(t));
            if let (Some(src), Some(dst)) = (&m.uvs, &mut out.uvs) {
                dst.extend(tri.map(|i| src[i as usize]));
            }
            out.triangles.push([base, base + 1, base + 2]);
        }
        out
    }

    #[test]
    fn a_box_keeps_crisp_faces_and_a_sphere_gets_smooth_normals() {
        let cube = weld_for_export(&unshared(&box_mesh(Vec3::ZERO, Vec3::ONE)), 40.0);
        // Four corners per face: no normal is shared across a 90° edge.
        assert_eq!(cube.positions.len(), 24);
        for (v, n) in cube.vertex_normals().iter().enumerate() {
            assert!(n.abs().max_element() > 0.999, "vertex {v}: {n}");
        }
        let sphere = uv_sphere(Vec3::ZERO, 1.0, 32);
        let welded = weld_for_export(&unshared(&sphere), 40.0);
        assert_eq!(welded.positions.len(), sphere.positions.len());
        for (p, n) in welded.positions.iter().zip(welded.vertex_normals()) {
            assert!(p.normalize().dot(n) > 0.99);
        }
        assert_eq!(open_edge_count(&welded), 0);
    }

    #[test]
    fn the_two_sides_of_a_uv_seam_get_one_normal() {
        // A sphere cut open along its 0/1 meridian in UV: the welded mesh keeps two vertices
        // per seam point (different u), and each side's own normal would see half the faces.
        let mut sphere = uv_sphere(Vec3::ZERO, 1.0, 16);
        let uvs: Vec<Vec2> = sphere
            .positions
            .iter()
            .map(|p| {
                Vec2::new(
                    0.5 + p.z.atan2(p.x) / std::f32::consts::TAU,
                    0.5 + 0.5 * p.y,
                )
            })
            .collect();
        sphere.uvs = Some(uvs);
        let mut soup = unshared(&sphere);
        // Corners of faces that straddle the seam take u + 1 on the far side, as an unwrap does.
        for t in 0..soup.triangles.len() {
            let tri = soup.triangles[t];
            let u = soup.uvs.as_mut().unwrap();
            let us = tri.map(|i| u[i as usize].x);
            let (lo, hi) = (
                us.iter().cloned().fold(1.0, f32::min),
                us.iter().cloned().fold(0.0, f32::max),
            );
            if hi - lo > 0.5 {
                for i in tri {
                    if u[i as usize].x < 0.5 {
                        u[i as usize].x += 1.0;
                    }
                }
            }
        }
        let welded = weld_for_export(&soup, DEFAULT_CREASE_DEG);
        assert!(
            welded.positions.len() > sphere.positions.len(),
            "the seam splits vertices"
        );
        let per_chart = welded.vertex_normals();
        let seamless = seamless_vertex_normals(&welded, DEFAULT_CREASE_DEG);
        let worst = |n: &[Vec3]| {
            welded
                .positions
                .iter()
                .zip(n)
                .map(|(p, n)| p.normalize().dot(*n))
                .fold(1.0f32, f32::min)
        };
        // Each side alone leans away from the seam; both together point outwards.
        assert!(worst(&per_chart) < 0.99, "{}", worst(&per_chart));
        assert!(worst(&seamless) > 0.995, "{}", worst(&seamless));
    }

    #[test]
    fn a_fan_that_turns_in_small_steps_is_one_smooth_vertex() {
        // A blunt cone (faces 30° off its axis, 24 round): neighbours differ by 8°, faces across
        // the apex by 60°. Smooth across every edge, so the apex is one vertex along the axis;
        // comparing with the fan's first face split it into two groups (a crease through it).
        let n = 24;
        let mut cone = TriMesh {
            name: "cone".into(),
            positions: vec![Vec3::Y],
            ..Default::default()
        };
        let slope = 30f32.to_radians().tan();
        for k in 0..n {
            let a = std::f32::consts::TAU * k as f32 / n as f32;
            cone.positions
                .push(Vec3::new(a.cos(), 1.0 - slope, -a.sin()));
        }
        for k in 0..n {
            cone.triangles
                .push([0, 1 + k as u32, 1 + ((k + 1) % n) as u32]);
        }
        let welded = weld_for_export(&unshared(&cone), DEFAULT_CREASE_DEG);
        let apex: Vec<usize> = (0..welded.positions.len())
            .filter(|&v| welded.positions[v] == Vec3::Y)
            .collect();
        assert_eq!(apex.len(), 1, "{apex:?}");
        assert!(welded.vertex_normals()[apex[0]].dot(Vec3::Y) > 0.999);
        // Open at its base: the rim's n edges.
        assert_eq!(open_edge_count(&welded), n);
    }

    #[test]
    fn open_edges_count_the_rims_of_holes() {
        let mut cube = box_mesh(Vec3::ZERO, Vec3::ONE);
        assert_eq!(open_edge_count(&unshared(&cube)), 0);
        cube.triangles.truncate(10); // drop the +z face
        assert_eq!(open_edge_count(&unshared(&cube)), 4);
    }
}
