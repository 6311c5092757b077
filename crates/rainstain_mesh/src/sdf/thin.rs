//! Thin parts: where a solid is thinner than a sampled SDF resolves, over a patch of its
//! surface, not just at a point.
//!
//! A sampled SDF resolves a part only if about two nodes fit across it; thinner, the field can
//! miss the inside entirely and particles pass through. [`thinnest_part`] finds such parts so
//! that a scene can refine its grid there or be refused.
//!
//! Why a patch: every sharp edge thins to nothing at its tip, so the thickness at a point says
//! nothing about whether the SDF keeps the part. A wedge of interior angle α is thinner than
//! two nodes only within `2 nodes / tan α` of its edge; the field rounds that off, as it
//! rounds every corner, but keeps the rest. A plate thinner than two nodes is lost all over.
//! So a part counts as thin only where the solid is thinner than two nodes over the whole patch
//! within two nodes of a surface point, and its thickness is the largest one measured over that
//! patch: a wedge is thin only if sharper than about 45° (two nodes in from its edge it is `2 nodes
//! × tan α` thick), and then it is as thin as it is two nodes in. (The capped Stanford bunny's base
//! has 52-66° folds where its caps were ear-clipped over non-planar holes; measured at the
//! centroids of the caps' needle triangles, 0.2 mm from a fold, they read 0.5-1.5 mm thick.)

use std::collections::{HashMap, HashSet};

use glam::{IVec3, Vec3};
use rayon::prelude::*;

use super::build::valid_triangles;
use super::thickness::{Thickness, ThicknessProbe};
use crate::TriMesh;

/// Sample spacing, in `below_m`: the patch (radius `below_m`) holds a few samples across.
const SPACING: f32 = 0.5;
/// Sub-triangles along a face's longest edge at most (so one huge face stays bounded).
const MAX_SPLITS: usize = 256;
/// Patch faces are on the same side as the point when their normals are within 60°.
const SAME_SIDE_COS: f32 = 0.5;

/// A part of a solid thinner than asked, where it is thinnest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinPart {
    /// Thickness of the part: the largest measured over the patch around `at`, metres.
    pub thickness_m: f32,
    /// The surface point at the patch's centre, metres.
    pub at: Vec3,
}

/// A point of the surface where the thickness was measured.
struct Sample {
    p: Vec3,
    normal: Vec3,
    area_m2: f32,
    /// Metres; `INFINITY` at least `below_m`, `NAN` not a wall surface.
    thickness_m: f32,
}

/// The thinnest part of `mesh` thinner than `below_m` (two nodes of the SDF asked for), if
/// any.
///
/// The surface is sampled at the centroids of sub-triangles at most `below_m / 2` across
/// (each face at least once), and at each sample a ray goes into the solid to where it leaves
/// it (inside is the generalized winding number, so the buried faces of a union's overlapping
/// parts neither count as thin nor end a ray). A sample is in a thin part when every sample
/// within `below_m` of it on the same side of the part (normals within 60°) is thinner than
/// `below_m` and they cover at least `(below_m / 2)²` (a scan's folded speck does not count);
/// the part's thickness is the largest among them. The answer does not depend on the thread
/// count (samples are taken in thickness, then index, order).
pub fn thinnest_part(mesh: &TriMesh, below_m: f32) -> Option<ThinPart> {
    if !(below_m > 0.0 && below_m.is_finite()) {
        return None;
    }
    let tris = valid_triangles(mesh);
    if tris.is_empty() {
        return None;
    }
    let probe = ThicknessProbe::new(&tris, below_m);
    let samples: Vec<Sample> = tris
        .par_iter()
        .enumerate()
        .flat_map_iter(|(n, t)| {
            let probe = &probe;
            face_samples(t, SPACING * below_m).map(move |(p, normal, area_m2)| Sample {
                p,
                normal,
                area_m2,
                thickness_m: match probe.at(p, normal, n) {
                    Thickness::Thin(s) => s,
                    Thickness::Thick => f32::INFINITY,
                    Thickness::NotAWall => f32::NAN,
                },
            })
        })
        .collect();
    let mut candidates: Vec<u32> = (0..samples.len() as u32)
        .filter(|&i| samples[i as usize].thickness_m < below_m)
        .collect();
    if candidates.is_empty() {
        return None;
    }
    candidates.sort_unstable_by(|&a, &b| {
        let (ta, tb) = (
            samples[a as usize].thickness_m,
            samples[b as usize].thickness_m,
        );
        ta.total_cmp(&tb).then(a.cmp(&b))
    });
    // Samples binned in cells `below_m` wide, only around the candidates.
    let radius = below_m;
    let key = |p: Vec3| (p / radius).floor().as_ivec3();
    let near: HashSet<IVec3> = candidates
        .iter()
        .flat_map(|&i| neighbours(key(samples[i as usize].p)))
        .collect();
    let mut bins: HashMap<IVec3, Vec<u32>> = HashMap::new();
    for (i, s) in samples.iter().enumerate() {
        let k = key(s.p);
        if near.contains(&k) {
            bins.entry(k).or_default().push(i as u32);
        }
    }
    let min_area = 0.25 * below_m * below_m;
    let mut best: Option<ThinPart> = None;
    for &i in &candidates {
        let c = &samples[i as usize];
        // The patch's thickness is at least the centre's: nothing thinner can follow.
        let bound = best.map_or(below_m, |b| b.thickness_m);
        if c.thickness_m >= bound {
            break;
        }
        let (mut thickest, mut area) = (c.thickness_m, 0.0);
        'patch: for k in neighbours(key(c.p)) {
            for &j in bins.get(&k).into_iter().flatten() {
                let s = &samples[j as usize];
                if s.thickness_m.is_nan()
                    || s.normal.dot(c.normal) <= SAME_SIDE_COS
                    || s.p.distance_squared(c.p) > radius * radius
                {
                    continue;
                }
                thickest = thickest.max(s.thickness_m);
                area += s.area_m2;
                if thickest >= bound {
                    break 'patch;
                }
            }
        }
        if thickest < bound && area >= min_area {
            best = Some(ThinPart {
                thickness_m: thickest,
                at: c.p,
            });
        }
    }
    best
}

/// The 27 cells around and including `k`.
fn neighbours(k: IVec3) -> impl Iterator<Item = IVec3> {
    (-1..=1).flat_map(move |z| {
        (-1..=1).flat_map(move |y| (-1..=1).map(move |x| k + IVec3::new(x, y, z)))
    })
}

/// Points of triangle `t` (centroids of its sub-triangles at most `spacing_m` across, up to
/// [`MAX_SPLITS`] along an edge), each with the face's unit normal and its share of the area.
/// A degenerate triangle has none.
fn face_samples(t: &[Vec3; 3], spacing_m: f32) -> impl Iterator<Item = (Vec3, Vec3, f32)> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let cross = e1.cross(e2);
    let normal = cross.try_normalize();
    let longest = e1.length().max(e2.length()).max((t[2] - t[1]).length());
    let k = if normal.is_some() {
        ((longest / spacing_m).ceil() as usize).clamp(1, MAX_SPLITS)
    } else {
        0
    };
    let area = 0.5 * cross.length() / (k * k).max(1) as f32;
    let (o, normal, inv) = (t[0], normal.unwrap_or(Vec3::Y), 1.0 / k.max(1) as f32);
    (0..k).flat_map(move |i| {
        (0..k - i).flat_map(move |j| {
            // The upward sub-triangle at (i, j), and the downward one beside it if any.
            let up = [(i as f32 + 1.0 / 3.0) * inv, (j as f32 + 1.0 / 3.0) * inv];
            let down = [(i as f32 + 2.0 / 3.0) * inv, (j as f32 + 2.0 / 3.0) * inv];
            let has_down = i + j + 1 < k;
            std::iter::once(up)
                .chain(has_down.then_some(down))
                .map(move |[a, b]| (o + a * e1 + b * e2, normal, area))
        })
    })
}
