//! Automatic UVs for meshes without them: our own charting and packing.
//!
//! Hand-written because the crate made for the job does not work here: `xatlas-rs` 0.1.3 (the
//! only xatlas wrapper on crates.io) compiles, but its pre-generated bindings carry MSVC-mangled
//! symbol names (`?Destroy@xatlas@@...`) and fail to link on Linux (tried in this workspace).
//!
//! Charts grow over shared edges (vertices welded by position) from a seed triangle, taking
//! each neighbour whose normal is within [`CHART_CONE_DEG`] of the seed's; each chart is
//! projected orthographically onto the plane across its area-weighted mean normal (so a flat
//! face keeps its shape exactly and a curved patch is stretched by at most 1/cos 45°). Charts
//! are packed on shelves, tallest first, at one texel density for the whole mesh, the largest
//! that fits the square with `padding_px` texels between charts.

use std::collections::HashMap;

use glam::{Vec2, Vec3};
use rainstain_mesh::TriMesh;

use crate::OutputError;

/// A chart takes a neighbour whose normal is within this angle of the chart's seed normal.
pub const CHART_CONE_DEG: f32 = 45.0;

/// `mesh` with UVs in `[0, 1]²`, packed for a `texture_px`² texture with `padding_px` texels
/// between charts (see the module docs). Vertices are split along chart seams (each output
/// vertex copies its input vertex's position); triangles keep their order and orientation.
/// A mesh that already has UVs is returned as it is.
pub fn auto_uvs(mesh: &TriMesh, texture_px: u32, padding_px: u32) -> Result<TriMesh, OutputError> {
    if mesh.uvs.is_some() {
        return Ok(mesh.clone());
    }
    let n = mesh.positions.len();
    if n == 0 || mesh.triangles.is_empty() {
        return Err(OutputError::Invalid(format!(
            "mesh '{}' has no triangles to unwrap",
            mesh.name
        )));
    }
    if mesh.triangles.iter().flatten().any(|&i| i as usize >= n)
        || !mesh.positions.iter().all(|p| p.is_finite())
    {
        return Err(OutputError::Invalid(format!(
            "mesh '{}': bad indices or positions",
            mesh.name
        )));
    }
    let charts = grow_charts(mesh);
    let projected: Vec<Projected> = charts.iter().map(|c| project(mesh, c)).collect();
    let placed = pack(&projected, texture_px as f32, padding_px as f32).ok_or_else(|| {
        OutputError::Invalid(format!(
            "mesh '{}': {} charts do not fit a {texture_px}² texture",
            mesh.name,
            charts.len()
        ))
    })?;

    let mut out = TriMesh {
        name: mesh.name.clone(),
        positions: Vec::new(),
        triangles: vec![[0; 3]; mesh.triangles.len()],
        uvs: Some(Vec::new()),
    };
    let uvs_out = out.uvs.get_or_insert_with(Vec::new);
    for (c, chart) in charts.iter().enumerate() {
        let (offset, scale) = placed[c];
        let p = &projected[c];
        let mut local: HashMap<u32, u32> = HashMap::new();
        for &t in chart {
            let tri = mesh.triangles[t as usize];
            out.triangles[t as usize] = tri.map(|i| {
                *local.entry(i).or_insert_with(|| {
                    out.positions.push(mesh.positions[i as usize]);
                    let q = (p.coords[&i] - p.min) * scale + offset;
                    // Texels count from the top; OBJ's v = 0 is the bottom.
                    uvs_out.push(Vec2::new(q.x, texture_px as f32 - q.y) / texture_px as f32);
                    (out.positions.len() - 1) as u32
                })
            });
        }
    }
    Ok(out)
}

/// Triangle indices per chart, charts in the order of their seed triangles.
fn grow_charts(mesh: &TriMesh) -> Vec<Vec<u32>> {
    let cos_cone = CHART_CONE_DEG.to_radians().cos();
    let mut class: HashMap<[u32; 3], u32> = HashMap::new();
    let pos_class: Vec<u32> = mesh
        .positions
        .iter()
        .map(|p| {
            let next = class.len() as u32;
            *class
                .entry((*p + Vec3::ZERO).to_array().map(f32::to_bits))
                .or_insert(next)
        })
        .collect();
    let mut by_edge: HashMap<[u32; 2], Vec<u32>> = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (
                pos_class[tri[k] as usize],
                pos_class[tri[(k + 1) % 3] as usize],
            );
            by_edge
                .entry([a.min(b), a.max(b)])
                .or_default()
                .push(t as u32);
        }
    }
    let normal = |t: usize| {
        let [a, b, c] = mesh.triangle(t);
        (b - a).cross(c - a).normalize_or_zero()
    };
    let mut chart_of = vec![u32::MAX; mesh.triangles.len()];
    let mut charts = Vec::new();
    for seed in 0..mesh.triangles.len() {
        if chart_of[seed] != u32::MAX {
            continue;
        }
        let id = charts.len() as u32;
        let seed_n = normal(seed);
        let mut members = vec![seed as u32];
        chart_of[seed] = id;
        let mut next = 0;
        while next < members.len() {
            let t = members[next] as usize;
            next += 1;
            let tri = mesh.triangles[t];
            for k in 0..3 {
                let (a, b) = (
                    pos_class[tri[k] as usize],
                    pos_class[tri[(k + 1) % 3] as usize],
                );
                for &u in &by_edge[&[a.min(b), a.max(b)]] {
                    if chart_of[u as usize] == u32::MAX
                        && normal(u as usize).dot(seed_n) >= cos_cone
                    {
                        chart_of[u as usize] = id;
                        members.push(u);
                    }
                }
            }
        }
        charts.push(members);
    }
    charts
}

/// A chart's vertices projected onto its plane, metres, with their bounds.
struct Projected {
    coords: HashMap<u32, Vec2>,
    min: Vec2,
    size: Vec2,
}

fn project(mesh: &TriMesh, chart: &[u32]) -> Projected {
    let mut n = Vec3::ZERO;
    for &t in chart {
        let [a, b, c] = mesh.triangle(t as usize);
        n += (b - a).cross(c - a);
    }
    let n = n.try_normalize().unwrap_or(Vec3::Y);
    // A right-handed basis (u, v, n): seen from outside, the chart keeps its orientation.
    let axis = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    let u = n.cross(axis).normalize();
    let v = n.cross(u);
    let mut coords = HashMap::new();
    let (mut lo, mut hi) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN));
    for &t in chart {
        for i in mesh.triangles[t as usize] {
            let p = mesh.positions[i as usize];
            // The image's y grows downwards, so v is negated to keep the winding.
            let q = Vec2::new(p.dot(u), -p.dot(v));
            lo = lo.min(q);
            hi = hi.max(q);
            coords.insert(i, q);
        }
    }
    Projected {
        coords,
        min: lo,
        size: hi - lo,
    }
}

/// Places every chart on shelves in a `side`² texel square at one scale (texels per metre),
/// the largest that fits; returns each chart's (top-left corner in texels, scale).
fn pack(charts: &[Projected], side: f32, padding: f32) -> Option<Vec<(Vec2, f32)>> {
    let mut order: Vec<usize> = (0..charts.len()).collect();
    order.sort_by(|&a, &b| {
        charts[b]
            .size
            .y
            .total_cmp(&charts[a].size.y)
            .then(a.cmp(&b))
    });
    let try_scale = |scale: f32| -> Option<Vec<(Vec2, f32)>> {
        let mut placed = vec![(Vec2::ZERO, scale); charts.len()];
        let (mut x, mut y, mut shelf) = (0.0f32, 0.0f32, 0.0f32);
        for &c in &order {
            let w = (charts[c].size.x * scale).ceil() + padding;
            let h = (charts[c].size.y * scale).ceil() + padding;
            if w > side {
                return None;
            }
            if x + w > side {
                y += shelf;
                x = 0.0;
                shelf = 0.0;
            }
            if y + h > side {
                return None;
            }
            placed[c].0 = Vec2::new(x, y) + 0.5 * padding;
            x += w;
            shelf = shelf.max(h);
        }
        Some(placed)
    };
    let area: f32 = charts.iter().map(|c| c.size.x * c.size.y).sum();
    let mut hi = side / area.max(1e-12).sqrt();
    let mut lo = 0.0f32;
    let mut best = try_scale(lo)?;
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        match try_scale(mid) {
            Some(p) => {
                lo = mid;
                best = p;
            }
            None => hi = mid,
        }
    }
    Some(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{open_edge_count, weld_for_export};
    use rainstain_mesh::{box_mesh, uv_sphere};

    /// Texel centres of a `side`² texture covered by more than one triangle.
    fn overlapping_texels(m: &TriMesh, side: usize) -> usize {
        let uvs = m.uvs.as_ref().unwrap();
        let mut hits = vec![0u8; side * side];
        for t in &m.triangles {
            let p = t.map(|i| uvs[i as usize] * side as f32);
            let area = (p[1] - p[0]).perp_dot(p[2] - p[0]);
            let lo = p[0].min(p[1]).min(p[2]).floor().max(Vec2::ZERO);
            let hi = p[0]
                .max(p[1])
                .max(p[2])
                .ceil()
                .min(Vec2::splat(side as f32));
            for y in lo.y as usize..hi.y as usize {
                for x in lo.x as usize..hi.x as usize {
                    let c = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                    let b0 = (p[2] - p[1]).perp_dot(c - p[1]) / area;
                    let b1 = (p[0] - p[2]).perp_dot(c - p[2]) / area;
                    if b0 > 1e-4 && b1 > 1e-4 && 1.0 - b0 - b1 > 1e-4 {
                        hits[y * side + x] = hits[y * side + x].saturating_add(1);
                    }
                }
            }
        }
        hits.iter().filter(|&&h| h > 1).count()
    }

    #[test]
    fn a_box_gets_one_chart_per_face_at_one_texel_density() {
        let cube = weld_for_export(&box_mesh(Vec3::ZERO, Vec3::new(1.0, 2.0, 0.5)), 40.0);
        let m = auto_uvs(&cube, 512, 4).unwrap();
        assert_eq!(m.triangles.len(), cube.triangles.len());
        assert_eq!(m.positions.len(), 24);
        assert_eq!(open_edge_count(&m), 0);
        let uvs = m.uvs.as_ref().unwrap();
        assert!(
            uvs.iter()
                .all(|uv| (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y))
        );
        let uv_area = |t: &[u32; 3]| {
            let [a, b, c] = t.map(|i| uvs[i as usize]);
            0.5 * (b - a).perp_dot(c - a)
        };
        // Counter-clockwise in UV as on the surface, and one texel density everywhere.
        let density: Vec<f32> = (0..m.triangles.len())
            .map(|t| uv_area(&m.triangles[t]) / (0.5 * m.double_area(t) as f32))
            .collect();
        let (lo, hi) = density
            .iter()
            .fold((f32::MAX, 0f32), |(l, h), &d| (l.min(d), h.max(d)));
        assert!(lo > 0.0 && hi / lo < 1.05, "{lo} .. {hi}");
        let total: f32 = m.triangles.iter().map(uv_area).sum();
        assert!(total > 0.3, "the charts fill {total} of the square");
        assert_eq!(overlapping_texels(&m, 512), 0);
        assert_eq!(auto_uvs(&cube, 512, 4).unwrap(), m, "deterministic");
    }

    #[test]
    fn a_sphere_unwraps_without_overlaps() {
        let mut s = uv_sphere(Vec3::ZERO, 1.0, 32);
        s.uvs = None;
        let welded = weld_for_export(&s, 40.0);
        let m = auto_uvs(&welded, 1024, 4).unwrap();
        assert_eq!(open_edge_count(&m), 0);
        assert_eq!(overlapping_texels(&m, 1024), 0);
    }
}
