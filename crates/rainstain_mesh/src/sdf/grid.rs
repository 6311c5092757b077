//! The sampled signed distance field and its trilinear queries (the per-particle hot path).

use glam::{UVec3, Vec3};
use serde::{Deserialize, Serialize};

use super::SignedDistance;

/// A signed distance field sampled at grid nodes: node `(i, j, k)` sits at
/// `origin + cell_m * (i, j, k)` and its value is `values[i + dims.x * (j + dims.y * k)]`.
///
/// Distances are metres, negative inside the solid, positive outside (in the fluid).
/// Built by [`SdfGrid::build`](crate::SdfGrid::build).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SdfGrid {
    /// Position of node (0, 0, 0), metres.
    pub origin: Vec3,
    /// Node spacing, metres.
    pub cell_m: f32,
    /// Number of nodes along each axis (each at least 2 for a usable grid).
    pub dims: UVec3,
    /// Node values, x fastest, metres.
    pub values: Vec<f32>,
}

impl SdfGrid {
    /// The box covered by the nodes, `(min, max)` in metres.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let ext = (self.dims.max(UVec3::ONE) - UVec3::ONE).as_vec3() * self.cell_m;
        (self.origin, self.origin + ext)
    }

    /// The position of node `(i, j, k)`, metres.
    pub fn node_position(&self, i: u32, j: u32, k: u32) -> Vec3 {
        self.origin + Vec3::new(i as f32, j as f32, k as f32) * self.cell_m
    }

    /// The value at node `(i, j, k)` (`f32::MAX` outside the grid).
    pub fn node(&self, i: u32, j: u32, k: u32) -> f32 {
        if i >= self.dims.x || j >= self.dims.y || k >= self.dims.z {
            return f32::MAX;
        }
        let idx =
            i as usize + self.dims.x as usize * (j as usize + self.dims.y as usize * k as usize);
        self.values.get(idx).copied().unwrap_or(f32::MAX)
    }

    /// Signed distance at `p` (metres); see [`SdfGrid::distance_and_normal`].
    #[inline]
    pub fn distance(&self, p: Vec3) -> f32 {
        self.distance_and_normal(p).0
    }

    /// Unit outward normal (direction of increasing distance) at `p`.
    #[inline]
    pub fn normal(&self, p: Vec3) -> Vec3 {
        self.distance_and_normal(p).1
    }

    /// Signed distance (metres) and unit normal at `p`, from one trilinear cell lookup.
    ///
    /// * Inside the grid box: trilinear interpolation of the 8 surrounding nodes; the normal
    ///   is the normalised analytic gradient of that trilinear cell (continuous inside a cell,
    ///   may jump slightly across cell faces).
    /// * Outside the grid box: the value at the nearest point `q` of the box plus `|p - q|`
    ///   (an upper bound of the true distance, exact far from the box in directions where
    ///   the field is radial); the normal is the exact gradient of that expression: the
    ///   gradient at `q` with the clamped axes removed, plus `(p - q)/|p - q|`.
    /// * Where the gradient vanishes (or the grid is malformed) the normal is `+Y`; a
    ///   malformed grid (fewer than 2 nodes on an axis, wrong `values` length) answers
    ///   `f32::MAX`.
    ///
    /// No allocation, no panics.
    #[inline]
    pub fn distance_and_normal(&self, p: Vec3) -> (f32, Vec3) {
        let d = self.dims;
        let (nx, ny, nz) = (d.x as usize, d.y as usize, d.z as usize);
        if d.x < 2 || d.y < 2 || d.z < 2 || self.values.len() != nx * ny * nz {
            return (f32::MAX, Vec3::Y);
        }
        let (g, gc, cell, f) = locate(self.origin, self.cell_m, d, p);
        let (i, j, k) = (cell.x as usize, cell.y as usize, cell.z as usize);
        let base = i + nx * (j + ny * k);
        let (sy, sz) = (nx, nx * ny);
        let v = &self.values;
        let Some(&c111) = v.get(base + 1 + sy + sz) else {
            return (f32::MAX, Vec3::Y);
        };
        // All smaller offsets are in range once the largest is.
        let c000 = v[base];
        let c100 = v[base + 1];
        let c010 = v[base + sy];
        let c110 = v[base + 1 + sy];
        let c001 = v[base + sz];
        let c101 = v[base + 1 + sz];
        let c011 = v[base + sy + sz];

        let (value, grad) = trilinear([c000, c100, c010, c110, c001, c101, c011, c111], f);
        extend_outside(value, grad, g, gc, self.cell_m)
    }
}

/// Where `p` falls in a lattice of `dims` nodes (each ≥ 2): `(g, gc, cell, f)`, its position
/// in grid units, that position clamped into the node box, the cell holding the clamped point
/// and the fractions inside that cell. NaN input lands at the origin corner.
#[inline(always)]
pub(super) fn locate(origin: Vec3, cell_m: f32, dims: UVec3, p: Vec3) -> (Vec3, Vec3, Vec3, Vec3) {
    let inv = 1.0 / cell_m;
    let g = (p - origin) * inv;
    let top = (dims - UVec3::ONE).as_vec3();
    // NaN input clamps to NaN; map it to the origin corner so indexing stays in range.
    let gc = g.clamp(Vec3::ZERO, top);
    let gc = if gc.is_nan() { Vec3::ZERO } else { gc };
    let cell = gc.floor().min(top - Vec3::ONE);
    (g, gc, cell, gc - cell)
}

/// Value and (unnormalised) gradient, per cell unit, of the trilinear interpolant of a cell's
/// corners `[c000, c100, c010, c110, c001, c101, c011, c111]` at fractions `f` in the cell.
/// Shared by [`SdfGrid`] and [`SparseSdf`](super::SparseSdf) so both answer bit for bit alike.
#[inline(always)]
pub(super) fn trilinear(c: [f32; 8], f: Vec3) -> (f32, Vec3) {
    let [c000, c100, c010, c110, c001, c101, c011, c111] = c;
    let (fx, fy, fz) = (f.x, f.y, f.z);
    let x00 = c000 + (c100 - c000) * fx;
    let x10 = c010 + (c110 - c010) * fx;
    let x01 = c001 + (c101 - c001) * fx;
    let x11 = c011 + (c111 - c011) * fx;
    let y0 = x00 + (x10 - x00) * fy;
    let y1 = x01 + (x11 - x01) * fy;
    let value = y0 + (y1 - y0) * fz;

    let (gy, gz) = (1.0 - fy, 1.0 - fz);
    let dx = gy * gz * (c100 - c000)
        + fy * gz * (c110 - c010)
        + gy * fz * (c101 - c001)
        + fy * fz * (c111 - c011);
    let dy = (1.0 - fz) * (x10 - x00) + fz * (x11 - x01);
    let dz = y1 - y0;
    (value, Vec3::new(dx, dy, dz))
}

/// The answer at a point `g` (grid units) from the interpolant at its clamp `gc` into the
/// node box: inside, the value itself; outside, `value + |p - q|` with the exact gradient of
/// that expression (see [`SdfGrid::distance_and_normal`]).
#[inline(always)]
pub(super) fn extend_outside(
    value: f32,
    grad: Vec3,
    g: Vec3,
    gc: Vec3,
    cell_m: f32,
) -> (f32, Vec3) {
    let mut grad = grad;
    let out = (g - gc) * cell_m;
    let out_len = out.length();
    let dist = if out_len > 0.0 {
        // Clamped axes do not change the value any more.
        let clamped = out.cmpne(Vec3::ZERO);
        grad = Vec3::select(clamped, Vec3::ZERO, grad).normalize_or_zero() + out / out_len;
        value + out_len
    } else {
        value
    };
    (dist, grad.try_normalize().unwrap_or(Vec3::Y))
}

impl SignedDistance for SdfGrid {
    #[inline]
    fn distance_and_normal(&self, p: Vec3) -> (f32, Vec3) {
        SdfGrid::distance_and_normal(self, p)
    }
}
