//! Thin parts: the local thickness of a solid, measured by rays from its faces inwards.
//!
//! A sampled SDF resolves a part only if about two nodes fit across it; thinner, the field can
//! miss the inside entirely and particles pass through. [`thinnest_part`] finds such parts so
//! that a scene can refine its grid there or be refused.

use std::collections::HashMap;

use glam::{IVec3, Vec3};
use rayon::prelude::*;

use super::build::valid_triangles;
use super::winding::WindingTree;
use crate::TriMesh;

/// A part of a solid thinner than asked, where it is thinnest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinPart {
    /// Thickness measured across the part, metres.
    pub thickness_m: f32,
    /// The face point the measurement starts from, metres.
    pub at: Vec3,
}

/// The thinnest part of `mesh` thinner than `below_m`, if any: the smallest thickness shared
/// or undercut by faces of at least `(below_m / 2)²` in all (about one node across when
/// `below_m` is two nodes).
///
/// From each triangle's centroid a ray goes into the solid (against the face's outward side)
/// and the distance to where it leaves the solid is the local thickness. "Inside" is the
/// generalized winding number (> 0.5), so faces with the solid on both sides (where the boxes
/// of a union overlap) or on neither (an open sheet) are skipped, and a ray only leaves where
/// the winding number beyond the hit says outside: overlapping parts do not count as thin.
/// The answer does not depend on the thread count (faces are taken in thickness, then index,
/// order).
pub fn thinnest_part(mesh: &TriMesh, below_m: f32) -> Option<ThinPart> {
    if !(below_m > 0.0 && below_m.is_finite()) {
        return None;
    }
    let tris = valid_triangles(mesh);
    if tris.is_empty() {
        return None;
    }
    let (lo, hi) = tris.iter().flatten().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(a, b), p| (a.min(*p), b.max(*p)),
    );
    // Cells at least the ray length (a ray then meets at most 2 × 2 × 2 of them) and at most
    // 256 along the box, so big triangles do not fill millions of cells.
    let cell = below_m.max((hi - lo).max_element() / 256.0);
    let key = |p: Vec3| ((p - lo) / cell).floor().as_ivec3();
    let mut bins: HashMap<IVec3, Vec<u32>> = HashMap::new();
    for (n, t) in tris.iter().enumerate() {
        let (a, b) = (key(t[0].min(t[1]).min(t[2])), key(t[0].max(t[1]).max(t[2])));
        for z in a.z..=b.z {
            for y in a.y..=b.y {
                for x in a.x..=b.x {
                    bins.entry(IVec3::new(x, y, z)).or_default().push(n as u32);
                }
            }
        }
    }
    let tree = WindingTree::new(tris.clone(), 2.0);
    let inside = |p: Vec3| tree.winding(p) > 0.5;
    let eps = 1e-3 * below_m;
    let found = tris
        .par_iter()
        .enumerate()
        .filter_map(|(n, t)| {
            let normal = (t[1] - t[0]).cross(t[2] - t[0]).try_normalize()?;
            let c = (t[0] + t[1] + t[2]) / 3.0;
            let hits = |dir: Vec3| -> Vec<f32> {
                let end = c + below_m * dir;
                let (a, b) = (key(c.min(end)), key(c.max(end)));
                let mut hits = Vec::new();
                for z in a.z..=b.z {
                    for y in a.y..=b.y {
                        for x in a.x..=b.x {
                            for &m in bins.get(&IVec3::new(x, y, z)).into_iter().flatten() {
                                if m as usize == n {
                                    continue;
                                }
                                if let Some(s) = ray_triangle(c, dir, &tris[m as usize])
                                    && s > eps
                                    && s < below_m
                                {
                                    hits.push(s);
                                }
                            }
                        }
                    }
                }
                hits
            };
            // Rays first (cheap); the winding number only where a ray met something.
            let (back, front) = (hits(-normal), hits(normal));
            if back.is_empty() && front.is_empty() {
                return None;
            }
            // Into the solid: the side the winding number calls inside, if exactly one is.
            let (dir, mut hits) = match (inside(c - eps * normal), inside(c + eps * normal)) {
                (true, false) => (-normal, back),
                (false, true) => (normal, front),
                _ => return None,
            };
            hits.sort_unstable_by(f32::total_cmp);
            hits.dedup();
            let exit = hits.into_iter().find(|&s| !inside(c + (s + eps) * dir))?;
            let area = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length();
            Some((exit, n, c, area))
        })
        .collect::<Vec<_>>();
    // A part is a patch at least a node across: the thinnest thickness that faces of
    // (below_m / 2)² in all share or undercut. Specks (a scan's folded triangle) do not count.
    let mut found = found;
    found.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let patch = 0.25 * below_m * below_m;
    let mut area = 0.0;
    found.into_iter().find_map(|(thickness_m, _, at, a)| {
        area += a;
        (area >= patch).then_some(ThinPart { thickness_m, at })
    })
}

/// Möller-Trumbore: the ray parameter where `o + s d` meets triangle `t`, if it does.
fn ray_triangle(o: Vec3, d: Vec3, t: &[Vec3; 3]) -> Option<f32> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - t[0];
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some(e2.dot(q) * inv)
}
