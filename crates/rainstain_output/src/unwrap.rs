//! Automatic UVs for meshes without them: our own charting and packing.
//!
//! Hand-written because the crate made for the job does not work here: `xatlas-rs` 0.1.3 (the
//! only xatlas wrapper on crates.io) compiles, but its pre-generated bindings carry MSVC-mangled
//! symbol names (`?Destroy@xatlas@@...`) and fail to link on Linux (tried in this workspace).
//!
//! Charts grow over shared edges (vertices welded by position) from a seed triangle, taking
//! each neighbour whose normal is within [`CHART_CONE_DEG`] of the seed's; each chart is
//! projected orthographically onto the plane across its area-weighted mean normal (so a flat
//! face keeps its shape exactly). Charts are packed on shelves, tallest first, at one texel
//! density for the whole mesh, the largest that fits the square with `padding_px` texels
//! between charts.
//!
//! A projected chart can still fold over itself: a patch whose normals stay within the cone
//! but that curls round (the closed bunny's base, whose cap lies over the rim curling in under
//! it, claimed 2,282 texels twice at 2048²). The layout is therefore checked texel by texel
//! ([`uv_overlap`]); every chart with a triangle on a texel claimed twice is grown again at
//! half the cone, down to [`MIN_CONE_DEG`], and what still overlaps then is cut into single
//! triangles, which cannot overlap. Each round repacks the whole layout.

use std::collections::HashMap;

use glam::{Vec2, Vec3};
use rainstain_mesh::TriMesh;

use crate::OutputError;
use crate::uv_overlap::uv_overlap;

/// A chart takes a neighbour whose normal is within this angle of the chart's seed normal.
pub const CHART_CONE_DEG: f32 = 45.0;

/// The narrowest cone an overlapping chart is grown again with (45° halved three times);
/// below it, what overlaps becomes one chart per triangle.
pub const MIN_CONE_DEG: f32 = 5.625;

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
    let adjacency = Adjacency::new(mesh);
    let all: Vec<u32> = (0..mesh.triangles.len() as u32).collect();
    let mut charts = grow_charts(mesh, &adjacency, &all, CHART_CONE_DEG);
    let mut cone = CHART_CONE_DEG;
    loop {
        let out = layout(mesh, &charts, texture_px, padding_px)?;
        let overlap = uv_overlap(&out, texture_px);
        if overlap.is_clean() {
            return Ok(out);
        }
        cone *= 0.5;
        let last = cone < MIN_CONE_DEG;
        charts = charts
            .into_iter()
            .flat_map(|c| {
                if !c.iter().any(|&t| overlap.triangles[t as usize]) {
                    vec![c]
                } else if !last {
                    grow_charts(mesh, &adjacency, &c, cone)
                } else {
                    c.into_iter().map(|t| vec![t]).collect()
                }
            })
            .collect();
        if last {
            // Single triangles cannot overlap, and packed charts never overlap each other.
            return layout(mesh, &charts, texture_px, padding_px);
        }
    }
}

/// `mesh` with the UVs of `charts` packed into a `texture_px`² square (see [`auto_uvs`]).
fn layout(
    mesh: &TriMesh,
    charts: &[Vec<u32>],
    texture_px: u32,
    padding_px: u32,
) -> Result<TriMesh, OutputError> {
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

/// Which triangles share each edge, with vertices welded by position.
struct Adjacency {
    /// Position class of each vertex.
    pos_class: Vec<u32>,
    /// Triangles on each undirected edge of position classes.
    by_edge: HashMap<[u32; 2], Vec<u32>>,
}

impl Adjacency {
    fn new(mesh: &TriMesh) -> Self {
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
                by_edge
                    .entry(edge(&pos_class, tri, k))
                    .or_default()
                    .push(t as u32);
            }
        }
        Self { pos_class, by_edge }
    }
}

/// Edge `k` of `tri` as a sorted pair of position classes.
fn edge(pos_class: &[u32], tri: &[u32; 3], k: usize) -> [u32; 2] {
    let (a, b) = (
        pos_class[tri[k] as usize],
        pos_class[tri[(k + 1) % 3] as usize],
    );
    [a.min(b), a.max(b)]
}

/// `triangles` cut into charts (triangle indices per chart, in the order of their seed
/// triangles, each seed the first triangle of `triangles` not yet taken): a chart takes the
/// neighbours among `triangles` whose normals are within `cone_deg` of its seed's.
fn grow_charts(
    mesh: &TriMesh,
    adjacency: &Adjacency,
    triangles: &[u32],
    cone_deg: f32,
) -> Vec<Vec<u32>> {
    let cos_cone = cone_deg.to_radians().cos();
    let normal = |t: usize| {
        let [a, b, c] = mesh.triangle(t);
        (b - a).cross(c - a).normalize_or_zero()
    };
    let mut free = vec![false; mesh.triangles.len()];
    for &t in triangles {
        free[t as usize] = true;
    }
    let mut charts = Vec::new();
    for &seed in triangles {
        if !free[seed as usize] {
            continue;
        }
        let seed_n = normal(seed as usize);
        let mut members = vec![seed];
        free[seed as usize] = false;
        let mut next = 0;
        while next < members.len() {
            let tri = mesh.triangles[members[next] as usize];
            next += 1;
            for k in 0..3 {
                for &u in &adjacency.by_edge[&edge(&adjacency.pos_class, &tri, k)] {
                    if free[u as usize] && normal(u as usize).dot(seed_n) >= cos_cone {
                        free[u as usize] = false;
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

    fn overlapping_texels(m: &TriMesh, side: u32) -> usize {
        crate::uv_overlap::uv_overlap(m, side).texels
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

    /// A ramp winding round a post one and a half times, rising 1 cm per radian: its normals
    /// stay within 12° of up, so it is one chart, whose projection lies over itself.
    fn spiral_ramp() -> TriMesh {
        let (turns, steps) = (1.5f32, 96usize);
        let mut m = TriMesh {
            name: "ramp".into(),
            ..Default::default()
        };
        for k in 0..=steps {
            let a = turns * std::f32::consts::TAU * k as f32 / steps as f32;
            for r in [0.05f32, 0.1] {
                m.positions
                    .push(Vec3::new(r * a.cos(), 0.01 * a, -r * a.sin()));
            }
        }
        for k in 0..steps as u32 {
            let (i, o, i2, o2) = (2 * k, 2 * k + 1, 2 * k + 2, 2 * k + 3);
            m.triangles.extend([[i, o, o2], [i, o2, i2]]);
        }
        m
    }

    #[test]
    fn a_chart_that_lies_over_itself_is_cut_until_nothing_overlaps() {
        let ramp = spiral_ramp();
        let adjacency = Adjacency::new(&ramp);
        let all: Vec<u32> = (0..ramp.triangles.len() as u32).collect();
        let one = grow_charts(&ramp, &adjacency, &all, CHART_CONE_DEG);
        assert_eq!(one.len(), 1, "the whole ramp is one chart at 45°");
        let folded = layout(&ramp, &one, 512, 4).unwrap();
        assert!(
            overlapping_texels(&folded, 512) > 1000,
            "it lies over itself"
        );
        let m = auto_uvs(&ramp, 512, 4).unwrap();
        assert_eq!(overlapping_texels(&m, 512), 0);
        assert_eq!(m.triangles.len(), ramp.triangles.len());
        assert_eq!(open_edge_count(&m), open_edge_count(&ramp));
        // Cut only as far as needed: a few seams, not one chart per triangle (3 vertices each).
        eprintln!(
            "ramp: {} vertices, {} unwrapped",
            ramp.positions.len(),
            m.positions.len()
        );
        assert!(m.positions.len() < 2 * ramp.positions.len());
    }
}
