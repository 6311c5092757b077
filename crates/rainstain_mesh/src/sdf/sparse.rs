//! Narrow-band sparse storage of a sampled SDF: memory follows the surface, not the box.
//!
//! Made two ways: packed from a dense [`SdfGrid`] ([`SparseSdf::from_grid`], what follows
//! describes), or built straight from a mesh ([`SparseSdf::build`], `sparse_build.rs`: only the
//! bricks near the surface are ever computed, so the build's time and peak memory follow the
//! surface too; its guarantees are the same, with exact distances throughout the band and
//! fills that are lower bounds of the true distance).
//!
//! The lattice's cells are cut into bricks of 8 × 8 × 8. A brick is stored, with all 9³ nodes
//! of its cells' corners (the far faces are repeated in the next brick, so that a lookup reads
//! one brick), when any of those nodes is closer to the surface than the band; every other
//! brick keeps one value, its clamped distance (its nodes' sign and smallest |d|, at least the
//! band).
//!
//! What that guarantees (tested against the dense grid in `tests/sdf_sparse.rs`):
//! * where the dense grid answers `|d| < band_m`, [`SparseSdf`] gives the same answer bit for
//!   bit: such a cell has a corner nearer than the band, so its brick is stored, and the
//!   corners go through the same arithmetic ([`trilinear`]);
//! * elsewhere the sign is the dense grid's and `|d| ≥ band_m`: every corner of such a cell is
//!   at least the band from the surface, and so is the value a left-out brick stands in with;
//!   the corners share one sign (a sign change between nodes means a surface within a cell,
//!   inside the band; a brick whose nodes change sign anyway, as in an open mesh's hole, is
//!   stored). The normal there is the gradient of that clamped field (`+Y` where it is flat).
//!
//! Hand-written: on crates.io `vdb-rs` (0.6) only reads `.vdb` files (no building, no
//! interpolating lookups) and no maintained sparse-grid crate with trilinear queries was
//! found. A lookup costs one table lookup more than the dense grid (measured in
//! `tests/sdf_lookup_bench.rs`). Bricks of 8³ nodes without the repeated faces would take 30 %
//! less memory, but a third of the cells then straddle bricks: measured 1.58× the dense
//! lookup time on the facade, against this layout's (see the benchmark).

use glam::{UVec3, Vec3};
use rayon::prelude::*;

use super::SignedDistance;
use super::grid::{SdfGrid, extend_outside, locate, trilinear};

/// Cells per brick along each axis.
pub(super) const SIDE: u32 = 8;
/// Stored nodes per brick along each axis (the cells' corners).
pub(super) const NODES: u32 = SIDE + 1;
/// Stored nodes per brick.
pub(super) const BRICK: usize = (NODES * NODES * NODES) as usize;
/// Table entry of a brick outside the band.
pub(super) const FAR: u32 = u32::MAX;

/// A narrow-band sparse SDF: the same node lattice as the [`SdfGrid`] it was made from
/// (`origin`, `cell_m`, `dims`), exact within `band_m` of the surface. Metres, positive in
/// the fluid.
#[derive(Clone, Debug, PartialEq)]
pub struct SparseSdf {
    /// Position of node (0, 0, 0), metres.
    pub origin: Vec3,
    /// Node spacing, metres.
    pub cell_m: f32,
    /// Nodes along each axis of the full lattice.
    pub dims: UVec3,
    /// Width of the stored band, metres: answers with `|d| < band_m` are exact.
    pub band_m: f32,
    /// Bricks along each axis.
    pub(super) bricks_dims: UVec3,
    /// The smallest value a lookup can give on the node box's faces (their nodes, and the
    /// fill of a left-out brick there): outside the box every answer is the interpolant on a
    /// face plus the distance to it (`extend_outside`), so at least this plus the distance to
    /// the box.
    pub(super) boundary_min: f32,
    /// Per brick (x fastest): its slot in `bricks`, or [`FAR`].
    pub(super) table: Vec<u32>,
    /// Per brick: the clamped distance a left-out brick answers with, metres.
    pub(super) fill: Vec<f32>,
    /// The stored bricks, [`BRICK`] nodes each, x fastest.
    pub(super) bricks: Vec<f32>,
}

impl SparseSdf {
    /// Keeps the bricks of `grid` that reach within `band_m` of the surface (`band_m` is
    /// raised to two cells if smaller).
    pub fn from_grid(grid: &SdfGrid, band_m: f32) -> SparseSdf {
        let dims = grid.dims;
        let band_m = band_m.max(2.0 * grid.cell_m);
        let total = dims.x as usize * dims.y as usize * dims.z as usize;
        let mut out = SparseSdf {
            origin: grid.origin,
            cell_m: grid.cell_m,
            dims: UVec3::ZERO,
            band_m,
            bricks_dims: UVec3::ZERO,
            boundary_min: f32::NEG_INFINITY,
            table: Vec::new(),
            fill: Vec::new(),
            bricks: Vec::new(),
        };
        if dims.min_element() < 2 || grid.values.len() != total {
            return out;
        }
        let top = dims - UVec3::ONE;
        let bd = (top + UVec3::splat(SIDE - 1)) / SIDE;
        let node = |n: UVec3| {
            let n = n.min(top);
            grid.node(n.x, n.y, n.z)
        };
        let ids: Vec<UVec3> = (0..bd.z)
            .flat_map(|k| (0..bd.y).flat_map(move |j| (0..bd.x).map(move |i| UVec3::new(i, j, k))))
            .collect();
        let kept: Vec<(f32, Option<Vec<f32>>)> = ids
            .par_iter()
            .map(|&b| {
                let lo = b * SIDE;
                let inside = node(lo).is_sign_negative();
                let (mut near, mut least) = (false, f32::INFINITY);
                let mut own = Vec::with_capacity(BRICK);
                for k in 0..NODES {
                    for j in 0..NODES {
                        for i in 0..NODES {
                            // Past the lattice's last node the brick repeats it (never read).
                            let d = node(lo + UVec3::new(i, j, k));
                            least = least.min(d.abs());
                            // A sign change far from the surface (an open mesh's hole) is
                            // stored too, so a left-out brick has one sign.
                            near |= d.abs() < band_m || d.is_sign_negative() != inside;
                            own.push(d);
                        }
                    }
                }
                let fill = if inside { -least } else { least };
                (fill, near.then_some(own))
            })
            .collect();
        for (fill, own) in kept {
            out.fill.push(fill);
            match own {
                Some(v) => {
                    out.table.push((out.bricks.len() / BRICK) as u32);
                    out.bricks.extend_from_slice(&v);
                }
                None => out.table.push(FAR),
            }
        }
        out.dims = dims;
        out.bricks_dims = bd;
        // A left-out brick on a face answers with its fill there, which may be below the
        // face's own nodes (it is the brick's least |d|).
        let fill_on_faces = ids
            .iter()
            .zip(out.fill.iter().zip(&out.table))
            .filter(|&(b, (_, &slot))| {
                slot == FAR && (b.cmpeq(UVec3::ZERO).any() || b.cmpeq(bd - UVec3::ONE).any())
            })
            .map(|(_, (&f, _))| f)
            .fold(f32::INFINITY, f32::min);
        out.boundary_min = boundary_min(grid).min(fill_on_faces);
        out
    }

    /// See [`SignedDistance::distance_lower_bound`]: outside the node box, the smallest
    /// value on its faces plus the distance to it, less a rounding margin; `−∞` inside.
    #[inline]
    pub fn distance_lower_bound(&self, p: Vec3) -> f32 {
        let (lo, hi) = self.bounds();
        let out = (p - p.clamp(lo, hi)).length();
        if out > 0.0 {
            self.boundary_min + out - ROUNDING_MARGIN_M
        } else {
            f32::NEG_INFINITY
        }
    }

    /// Bytes held by the field's arrays.
    pub fn memory_bytes(&self) -> usize {
        4 * (self.table.len() + self.fill.len() + self.bricks.len())
    }

    /// Bytes the dense grid of the same lattice holds.
    pub fn dense_bytes(&self) -> usize {
        4 * self.dims.x as usize * self.dims.y as usize * self.dims.z as usize
    }

    /// `(stored bricks, all bricks)`.
    pub fn brick_counts(&self) -> (usize, usize) {
        (self.bricks.len() / BRICK, self.table.len())
    }

    /// Whether the brick holding `p` (clamped into the node box) is stored; a left-out one
    /// answers its fill.
    pub fn brick_stored_at(&self, p: Vec3) -> bool {
        if self.dims.min_element() < 2 {
            return false;
        }
        let (_, _, cell, _) = locate(self.origin, self.cell_m, self.dims, p);
        let bi = self.brick_index(cell.as_uvec3() / SIDE);
        self.table.get(bi).is_some_and(|&s| s != FAR)
    }

    /// The box covered by the nodes, `(min, max)` in metres.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let ext = (self.dims.max(UVec3::ONE) - UVec3::ONE).as_vec3() * self.cell_m;
        (self.origin, self.origin + ext)
    }

    /// Signed distance (metres) and unit normal at `p`: as
    /// [`SdfGrid::distance_and_normal`] within the band; outside it, from the clamped field
    /// (see the module docs). No allocation, no panics; an empty field answers `f32::MAX`, `+Y`.
    #[inline]
    pub fn distance_and_normal(&self, p: Vec3) -> (f32, Vec3) {
        let d = self.dims;
        if d.x < 2 || d.y < 2 || d.z < 2 {
            return (f32::MAX, Vec3::Y);
        }
        let (g, gc, cell, f) = locate(self.origin, self.cell_m, d, p);
        let c = cell.as_uvec3();
        let b = c / SIDE;
        let bi = self.brick_index(b);
        let Some(&slot) = self.table.get(bi) else {
            return (f32::MAX, Vec3::Y);
        };
        let corners = if slot == FAR {
            [self.fill[bi]; 8]
        } else {
            let l = c - b * SIDE;
            let (sy, sz) = (NODES as usize, (NODES * NODES) as usize);
            let base = slot as usize * BRICK + l.x as usize + sy * l.y as usize + sz * l.z as usize;
            let v = &self.bricks;
            let Some(&c111) = v.get(base + 1 + sy + sz) else {
                return (f32::MAX, Vec3::Y);
            };
            // All smaller offsets are in range once the largest is.
            [
                v[base],
                v[base + 1],
                v[base + sy],
                v[base + 1 + sy],
                v[base + sz],
                v[base + 1 + sz],
                v[base + sy + sz],
                c111,
            ]
        };
        let (value, grad) = trilinear(corners, f);
        extend_outside(value, grad, g, gc, self.cell_m)
    }

    /// Whether `p` is inside the solid, proved by a corner of its cell: a node whose stored
    /// distance (exact within the band) exceeds its distance to `p` has no surface within
    /// that reach, so `p` lies on its side. `None` outside the node box, in a left-out brick
    /// or where no corner proves it (on the surface). For a closed mesh the nodes' signs are
    /// its winding number's, so the answer is the winding test's wherever it is given.
    pub fn proven_inside(&self, p: Vec3) -> Option<bool> {
        let d = self.dims;
        if d.x < 2 || d.y < 2 || d.z < 2 {
            return None;
        }
        let (g, gc, cell, _) = locate(self.origin, self.cell_m, d, p);
        if g != gc {
            return None;
        }
        let c = cell.as_uvec3();
        let b = c / SIDE;
        let bi = self.brick_index(b);
        let slot = *self.table.get(bi)?;
        let (sy, sz) = (NODES as usize, (NODES * NODES) as usize);
        if slot == FAR {
            return None;
        }
        let l = c - b * SIDE;
        let base = slot as usize * BRICK + l.x as usize + sy * l.y as usize + sz * l.z as usize;
        for k in 0..8u32 {
            let o = UVec3::new(k & 1, (k >> 1) & 1, k >> 2);
            let value = *self
                .bricks
                .get(base + o.x as usize + sy * o.y as usize + sz * o.z as usize)?;
            // Only values within the band are exact distances (past it a build may store an
            // estimate).
            if !(value.abs() < self.band_m) {
                continue;
            }
            let node = self.origin + (c + o).as_vec3() * self.cell_m;
            if value.abs() - (p - node).length() > super::PROOF_MARGIN_M + 1e-6 * value.abs() {
                return Some(value < 0.0);
            }
        }
        None
    }

    #[inline(always)]
    fn brick_index(&self, b: UVec3) -> usize {
        let bd = self.bricks_dims;
        b.x as usize + bd.x as usize * (b.y as usize + bd.y as usize * b.z as usize)
    }
}

/// Slack of [`SparseSdf::distance_lower_bound`], metres: a tenth of a millimetre covers the
/// rounding of the interpolant and of the distance to the box.
const ROUNDING_MARGIN_M: f32 = 1e-4;

/// The smallest node value on the six faces of `grid`'s node box (`−∞` for an empty grid or
/// a NaN node).
fn boundary_min(grid: &SdfGrid) -> f32 {
    let d = grid.dims;
    if d.min_element() < 2 || grid.values.len() != d.x as usize * d.y as usize * d.z as usize {
        return f32::NEG_INFINITY;
    }
    let mut least = f32::INFINITY;
    let mut nan = false;
    let mut see = |i: u32, j: u32, k: u32| {
        let v = grid.node(i, j, k);
        nan |= v.is_nan();
        least = least.min(v);
    };
    for k in [0, d.z - 1] {
        (0..d.y).for_each(|j| (0..d.x).for_each(|i| see(i, j, k)));
    }
    for j in [0, d.y - 1] {
        (0..d.z).for_each(|k| (0..d.x).for_each(|i| see(i, j, k)));
    }
    for i in [0, d.x - 1] {
        (0..d.z).for_each(|k| (0..d.y).for_each(|j| see(i, j, k)));
    }
    if nan { f32::NEG_INFINITY } else { least }
}

impl SignedDistance for SparseSdf {
    #[inline]
    fn distance_and_normal(&self, p: Vec3) -> (f32, Vec3) {
        SparseSdf::distance_and_normal(self, p)
    }

    #[inline]
    fn distance_lower_bound(&self, p: Vec3) -> f32 {
        SparseSdf::distance_lower_bound(self, p)
    }

    fn proven_inside(&self, p: Vec3) -> Option<bool> {
        SparseSdf::proven_inside(self, p)
    }
}

#[cfg(test)]
mod proof_tests {
    use super::*;
    use crate::{BoxSdf, SdfSettings, SignedDistance, box_mesh};

    #[test]
    fn a_proven_side_is_the_exact_side_and_most_points_off_the_surface_are_proven() {
        let (lo, hi) = (Vec3::new(-0.3, 0.0, -0.2), Vec3::new(0.3, 0.5, 0.2));
        let mesh = box_mesh(lo, hi);
        let settings = SdfSettings {
            cell_m: Some(0.02),
            margin_m: 0.06,
            ..Default::default()
        };
        let sdf = SparseSdf::build(&mesh, &settings, 0.04, 2.0).unwrap();
        let exact = BoxSdf::axis_aligned(lo, hi);
        let (mut proven, mut near) = (0, 0);
        let mut state = 3u64;
        for _ in 0..20_000 {
            let mut unit = || {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 40) as f32 / (1u64 << 24) as f32
            };
            let p = Vec3::new(unit() * 0.8 - 0.4, unit() * 0.7 - 0.1, unit() * 0.6 - 0.3);
            let d = exact.distance_and_normal(p).0;
            if let Some(inside) = sdf.proven_inside(p) {
                assert_eq!(inside, d < 0.0, "at {p}: exact {d}");
                proven += 1;
            }
            if d.abs() > 0.01 && d.abs() < 0.03 {
                near += 1;
                assert!(sdf.proven_inside(p).is_some() || d.abs() < 0.02, "{p} {d}");
            }
        }
        assert!(near > 1000 && proven > 2000, "{near} near, {proven} proven");
        assert_eq!(exact.proven_inside(Vec3::splat(0.1)), Some(true));
        assert_eq!(exact.proven_inside(Vec3::splat(1.0)), Some(false));
    }
}
