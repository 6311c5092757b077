//! The local thickness of a solid at a point of its surface: the length of a ray cast from
//! the point into the solid until it leaves it (the helper of [`super::thin`]).

use std::collections::HashMap;

use glam::{IVec3, Vec3};

use super::geom::ray_triangle;
use super::winding::WindingTree;

/// What a ray from a surface point into the solid found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Thickness {
    /// The ray left the solid after this many metres (less than the probe's reach).
    Thin(f32),
    /// Nothing within reach: at least as thick as the reach.
    Thick,
    /// Not a wall surface: solid on both sides (a face buried where parts of a union
    /// overlap) or on neither (an open sheet).
    NotAWall,
}

/// Rays of length `reach_m` against the triangles, binned in cells at least `reach_m` wide
/// (a ray then meets at most 2 × 2 × 2 of them), and the winding number for inside.
pub(super) struct ThicknessProbe<'a> {
    tris: &'a [[Vec3; 3]],
    bins: HashMap<IVec3, Vec<u32>>,
    lo: Vec3,
    cell_m: f32,
    reach_m: f32,
    eps_m: f32,
    tree: WindingTree,
}

impl<'a> ThicknessProbe<'a> {
    pub(super) fn new(tris: &'a [[Vec3; 3]], reach_m: f32) -> Self {
        let (lo, hi) = tris.iter().flatten().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(a, b), p| (a.min(*p), b.max(*p)),
        );
        // At most 256 cells along the box, so big triangles do not fill millions of cells.
        let cell_m = reach_m.max((hi - lo).max_element() / 256.0);
        let mut probe = Self {
            tris,
            bins: HashMap::new(),
            lo,
            cell_m,
            reach_m,
            eps_m: 1e-3 * reach_m,
            tree: WindingTree::new(tris.to_vec(), 2.0),
        };
        for (n, t) in tris.iter().enumerate() {
            let (a, b) = (
                probe.key(t[0].min(t[1]).min(t[2])),
                probe.key(t[0].max(t[1]).max(t[2])),
            );
            for z in a.z..=b.z {
                for y in a.y..=b.y {
                    for x in a.x..=b.x {
                        probe
                            .bins
                            .entry(IVec3::new(x, y, z))
                            .or_default()
                            .push(n as u32);
                    }
                }
            }
        }
        probe
    }

    fn key(&self, p: Vec3) -> IVec3 {
        ((p - self.lo) / self.cell_m).floor().as_ivec3()
    }

    fn inside(&self, p: Vec3) -> bool {
        self.tree.winding(p) > 0.5
    }

    /// Ray parameters in `(eps, reach)` where `c + s dir` meets a triangle other than `face`.
    fn hits(&self, c: Vec3, dir: Vec3, face: usize) -> Vec<f32> {
        let end = c + self.reach_m * dir;
        let (a, b) = (self.key(c.min(end)), self.key(c.max(end)));
        let mut hits = Vec::new();
        for z in a.z..=b.z {
            for y in a.y..=b.y {
                for x in a.x..=b.x {
                    for &m in self.bins.get(&IVec3::new(x, y, z)).into_iter().flatten() {
                        if m as usize == face {
                            continue;
                        }
                        if let Some(s) = ray_triangle(c, dir, &self.tris[m as usize])
                            && s > self.eps_m
                            && s < self.reach_m
                        {
                            hits.push(s);
                        }
                    }
                }
            }
        }
        hits
    }

    /// The thickness at point `c` of triangle `face` with unit normal `normal`: the ray goes
    /// to the side the winding number calls inside (if exactly one is), and leaves the solid
    /// at the first hit beyond which the winding number says outside (so where two parts of
    /// a union overlap, the ray goes on through the buried faces).
    pub(super) fn at(&self, c: Vec3, normal: Vec3, face: usize) -> Thickness {
        // Rays first (cheap); the winding number only where a ray met something.
        let (back, front) = (self.hits(c, -normal, face), self.hits(c, normal, face));
        if back.is_empty() && front.is_empty() {
            return Thickness::Thick;
        }
        let eps = self.eps_m;
        let (dir, mut hits) = match (self.inside(c - eps * normal), self.inside(c + eps * normal)) {
            (true, false) => (-normal, back),
            (false, true) => (normal, front),
            _ => return Thickness::NotAWall,
        };
        hits.sort_unstable_by(f32::total_cmp);
        hits.dedup();
        hits.into_iter()
            .find(|&s| !self.inside(c + (s + eps) * dir))
            .map_or(Thickness::Thick, Thickness::Thin)
    }
}
