//! Area samples of a mesh's exposed surface: what seeding and the area channel splat.

use glam::Vec3;
use rainstain_mesh::{TriMesh, WindingTree};

/// Most sub-triangles per triangle edge, so a huge triangle cannot stall the start.
const MAX_SUBDIVISIONS: u32 = 2048;

/// One piece of surface: its centroid (metres), unit outward normal and area (m²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceSample {
    /// Centroid, metres.
    pub point: Vec3,
    /// Unit outward normal of its triangle.
    pub normal: Vec3,
    /// Area, m².
    pub area_m2: f64,
}

/// Sub-triangles per edge of a coarse sub-triangle: the buried test runs once per coarse
/// sub-triangle (edges up to `BURIED_TEST_SPLIT × max_edge_m`, a brick of the dirt store), not
/// per sample: at a quarter of the spacing it was 16× the winding queries, minutes of setup.
const BURIED_TEST_SPLIT: u32 = 4;

/// Splits every triangle of `mesh` into sub-triangles with edges at most `max_edge_m` and
/// returns those on the exposed surface. Faces buried inside the solid (a merged mesh of
/// overlapping parts, like the facade's boxes) are left out: a point just off such a face, on
/// its outer side, is still inside the solid (winding number > ½), water never reaches it.
/// That test is made per coarse sub-triangle of [`BURIED_TEST_SPLIT`]² samples.
pub fn surface_samples(mesh: &TriMesh, max_edge_m: f32) -> Vec<SurfaceSample> {
    let valid = |t: usize| {
        mesh.triangles[t]
            .iter()
            .all(|&i| (i as usize) < mesh.positions.len())
    };
    let soup: Vec<[Vec3; 3]> = (0..mesh.triangles.len())
        .filter(|&t| valid(t))
        .map(|t| mesh.triangle(t))
        .collect();
    let winding = WindingTree::new(soup, 2.0);
    let k = BURIED_TEST_SPLIT;
    let coarse_edge = max_edge_m * k as f32;
    let off = 0.25 * coarse_edge;
    let buried = |p: Vec3, n: Vec3| winding.winding(p + n * off) > 0.5;
    let mut out = Vec::new();
    let mut coarse_buried: Vec<Option<bool>> = Vec::new();
    for t in (0..mesh.triangles.len()).filter(|&t| valid(t)) {
        let [a, b, c] = mesh.triangle(t);
        let cross = (b - a).cross(c - a);
        let area = 0.5 * f64::from(cross.length());
        let Some(n) = cross.try_normalize() else {
            continue;
        };
        if !(area > 0.0 && area.is_finite()) {
            continue;
        }
        let edge = (b - a).length().max((c - b).length()).max((a - c).length());
        let mc = ((edge / coarse_edge).ceil() as u32).clamp(1, MAX_SUBDIVISIONS / k);
        let m = mc * k;
        let part = area / f64::from(m * m);
        let (u, v) = ((b - a) / m as f32, (c - a) / m as f32);
        // Per coarse sub-triangle (its up or down half of cell (I, J)): buried, once known.
        coarse_buried.clear();
        coarse_buried.resize((mc * mc * 2) as usize, None);
        let mut is_buried = |ci: u32, cj: u32, up: bool| {
            let slot = &mut coarse_buried[((ci * mc + cj) * 2 + u32::from(!up)) as usize];
            *slot.get_or_insert_with(|| {
                let corner = a + (u * ci as f32 + v * cj as f32) * k as f32;
                let f = if up { 1.0 / 3.0 } else { 2.0 / 3.0 };
                buried(corner + (u + v) * (k as f32 * f), n)
            })
        };
        for i in 0..m {
            for j in 0..(m - i) {
                let corner = a + u * i as f32 + v * j as f32;
                let (ci, cj, l) = (i / k, j / k, i % k + j % k);
                // The "up" sub-triangle at (i, j), then the "down" one beside it; each lies in
                // the up half of its coarse cell when its centroid does.
                let up = corner + (u + v) / 3.0;
                if !is_buried(ci, cj, l < k) {
                    out.push(SurfaceSample {
                        point: up,
                        normal: n,
                        area_m2: part,
                    });
                }
                let down = corner + (u + v) * (2.0 / 3.0);
                if i + j + 1 < m && !is_buried(ci, cj, l + 1 < k) {
                    out.push(SurfaceSample {
                        point: down,
                        normal: n,
                        area_m2: part,
                    });
                }
            }
        }
    }
    out
}
