//! Building an [`SdfGrid`] from a triangle mesh: the dense grid, time and memory following the
//! bounding box (`--which sdf` bench, [`SdfGrid`] users). The walls' narrow-band fields are
//! built straight from the mesh instead, in time and memory that follow its surface
//! (`sparse_build.rs`); both sample the same [`Lattice`].
//!
//! 1. Exact unsigned distance in a narrow band: every triangle visits the nodes of its
//!    bounding box grown by `band_cells` and lowers them to the exact point-triangle
//!    distance (parallel over triangles, atomic min). Every node whose true distance is
//!    ≤ `band_cells` cells is therefore exact (to f32 rounding).
//! 2. Farther out, the distance is propagated by fast sweeping of the eikonal equation
//!    (8 Gauss-Seidel sweeps, first-order Godunov). This is an approximation, fine away
//!    from walls: measured ≤ 3.5 % relative error outside a sphere, but where fronts meet
//!    (medial axis, e.g. deep inside a box) it underestimates |d| by up to ~15 %.
//! 3. The sign comes from the generalized winding number (`w > 0.5` = inside), which is
//!    robust for open meshes (scans with holes) and for overlapping closed parts. Because
//!    the sign cannot change inside a ball free of surface, nodes are signed in octree
//!    blocks: a block whose centre node is farther from the surface than the block's
//!    half-diagonal (with a safety factor for step 2) takes the centre's sign; otherwise
//!    the block is split, down to single nodes near the surface.
//!
//! Geometry is converted to grid units (cell = 1, origin = node 0) before any of this, so
//! huge or tiny coordinates (1e9 scales) neither overflow nor underflow in f32.
//!
//! Why not the `mesh_to_sdf` crate (0.4.0)? Measured on this 2-core machine (a scratch crate
//! outside the repository, `generate_grid_sdf` on the open bunny, 128³ nodes over its bounds,
//! while another build ran): 15.1 s with `SignMethod::Raycast` and 16.6 s with `Normal`, and
//! their signs agree with the capped bunny's at 99.951 % and 99.911 % of all nodes. Ours: 0.43 s
//! on an idle machine and 0.7-1.2 s under similar load, so 12× faster or more, and 99.997 %
//! agreement at the nodes
//! farther than 2h from the holes (its disagreements all lie in the hole openings). It would
//! also bring nalgebra, cgmath, bvh and a second glam.

use std::sync::atomic::{AtomicU32, Ordering};

use glam::{UVec3, Vec3};
use rayon::prelude::*;

use super::geom::point_triangle_dist2;
use super::winding::WindingTree;
use crate::{SdfGrid, TriMesh};

/// How to sample an [`SdfGrid`].
#[derive(Clone, Debug, PartialEq)]
pub struct SdfSettings {
    /// Nodes along the longest axis of the grid box (clamped to 4..=1024; 64..256 is
    /// typical), used when `cell_m` is `None`. Memory is 4 bytes per node.
    pub max_nodes: u32,
    /// Node spacing, metres: when set it wins over `max_nodes` (each axis gets as many
    /// nodes as the box needs, at most [`MAX_AXIS_NODES`]; more is an error, not a clamp).
    pub cell_m: Option<f32>,
    /// Margin added around the mesh bounds on every side, metres. Use at least the SPH
    /// support radius h so particles near the mesh are inside the grid.
    pub margin_m: f32,
    /// Width of the narrow band with exact distances, in cells (≥ 1).
    pub band_cells: f32,
    /// Barnes-Hut acceptance for the winding number (≥ 1; larger = more accurate, slower).
    pub winding_beta: f32,
}

impl Default for SdfSettings {
    fn default() -> Self {
        Self {
            max_nodes: 128,
            cell_m: None,
            margin_m: 0.05,
            band_cells: 3.0,
            winding_beta: 2.0,
        }
    }
}

/// The most nodes along one axis of a dense grid when the node spacing is given
/// ([`SdfSettings::cell_m`]). The walls' sparse fields are built without it
/// ([`SparseSdf::build`](super::SparseSdf::build)).
pub const MAX_AXIS_NODES: u32 = 2048;
/// The most nodes in all of a dense grid when the node spacing is given: the dense build takes
/// ~10 bytes per node while it runs (1.3 GB here), however sparse the field packed from it.
pub const MAX_TOTAL_NODES: u64 = 1 << 27;

/// Why an SDF could not be built.
#[derive(Debug, thiserror::Error)]
pub enum SdfError {
    /// No (valid) triangle to measure against.
    #[error("mesh `{0}`: no valid triangles to build an SDF from")]
    Empty(String),
    /// Bounds, margin or box are not finite or have no extent.
    #[error("mesh `{name}`: cannot lay out an SDF grid: {detail}")]
    BadGrid {
        /// The mesh name.
        name: String,
        /// What was wrong.
        detail: String,
    },
    /// The sparse field would need more memory than [`MAX_SPARSE_BUILD_BYTES`](super::MAX_SPARSE_BUILD_BYTES).
    #[error("mesh `{name}`: SDF too large: {detail}")]
    TooLarge {
        /// The mesh name.
        name: String,
        /// What it would need.
        detail: String,
    },
}

impl SdfGrid {
    /// Builds the SDF of `mesh` over its bounds plus `settings.margin_m`.
    pub fn build(mesh: &TriMesh, settings: &SdfSettings) -> Result<SdfGrid, SdfError> {
        let tris = valid_triangles(mesh);
        if tris.is_empty() {
            return Err(SdfError::Empty(mesh.name.clone()));
        }
        let (lo, hi) = padded_bounds(&tris, settings.margin_m);
        Self::build_tris(&mesh.name, tris, lo, hi, settings)
    }

    /// Builds the SDF of `mesh` over the given box `(min, max)` (metres), e.g. the whole
    /// scene; `settings.margin_m` is ignored.
    pub fn build_in_box(
        mesh: &TriMesh,
        min: Vec3,
        max: Vec3,
        settings: &SdfSettings,
    ) -> Result<SdfGrid, SdfError> {
        let tris = valid_triangles(mesh);
        if tris.is_empty() {
            return Err(SdfError::Empty(mesh.name.clone()));
        }
        Self::build_tris(&mesh.name, tris, min.min(max), max.max(min), settings)
    }

    fn build_tris(
        name: &str,
        tris: Vec<[Vec3; 3]>,
        lo: Vec3,
        hi: Vec3,
        s: &SdfSettings,
    ) -> Result<SdfGrid, SdfError> {
        let Lattice {
            origin,
            cell_m: cell,
            dims,
            gtris,
        } = Lattice::lay_out(
            name,
            &tris,
            lo,
            hi,
            s,
            MAX_AXIS_NODES,
            Some(MAX_TOTAL_NODES),
        )?;
        let band = s.band_cells.clamp(1.0, 64.0);
        let mut u = narrow_band(&gtris, dims, band);
        sweep(&mut u, dims, band);
        let tree = WindingTree::new(gtris, s.winding_beta);
        apply_sign(&mut u, dims, band, &tree);
        for v in &mut u {
            *v *= cell;
        }
        Ok(SdfGrid {
            origin,
            cell_m: cell,
            dims,
            values: u,
        })
    }
}

/// Triangles with in-range indices and finite corners (others are skipped, never panic).
pub(super) fn valid_triangles(mesh: &TriMesh) -> Vec<[Vec3; 3]> {
    let n = mesh.positions.len();
    mesh.triangles
        .iter()
        .filter(|t| t.iter().all(|&i| (i as usize) < n))
        .map(|t| t.map(|i| mesh.positions[i as usize]))
        .filter(|t| t.iter().all(|p| p.is_finite()))
        .collect()
}

/// The node lattice an SDF is sampled on, and the triangles in its grid units (cell = 1,
/// origin = node 0). Shared by the dense build and [`SparseSdf::build`](super::SparseSdf::build),
/// so both sample the same nodes.
pub(super) struct Lattice {
    /// Position of node (0, 0, 0), metres.
    pub(super) origin: Vec3,
    /// Node spacing, metres.
    pub(super) cell_m: f32,
    /// Nodes along each axis (each ≥ 2).
    pub(super) dims: UVec3,
    /// The finite triangles, in grid units.
    pub(super) gtris: Vec<[Vec3; 3]>,
}

impl Lattice {
    /// The nodes over the box `lo..hi` (metres) at `s.cell_m` (at most `max_axis` along an
    /// axis, and `max_total` in all when given) or `s.max_nodes` along the longest side.
    pub(super) fn lay_out(
        name: &str,
        tris: &[[Vec3; 3]],
        lo: Vec3,
        hi: Vec3,
        s: &SdfSettings,
        max_axis: u32,
        max_total: Option<u64>,
    ) -> Result<Lattice, SdfError> {
        let bad = |detail: String| SdfError::BadGrid {
            name: name.to_string(),
            detail,
        };
        let ext = hi - lo;
        if !lo.is_finite() || !hi.is_finite() || !ext.is_finite() || ext.max_element() <= 0.0 {
            return Err(bad(format!("box {lo}..{hi}")));
        }
        let (cell, n) = match s.cell_m {
            Some(cell) => {
                let need = (ext.max_element() / cell).ceil() + 1.0;
                if !(cell > 0.0 && cell.is_finite()) {
                    return Err(bad(format!("node spacing {cell} m")));
                }
                if !(need <= max_axis as f32) {
                    return Err(bad(format!(
                        "a node spacing of {cell} m needs {need} nodes along the box's longest \
                         side ({} m), more than {max_axis}",
                        ext.max_element()
                    )));
                }
                if let Some(max_total) = max_total {
                    let total = ((ext / cell).ceil() + 1.0).as_dvec3();
                    let total = total.x * total.y * total.z;
                    if !(total <= max_total as f64) {
                        return Err(bad(format!(
                            "a node spacing of {cell} m needs {total:.3e} nodes over the box \
                             {ext} m, more than {max_total}"
                        )));
                    }
                }
                (cell, need as u32)
            }
            None => {
                let n = s.max_nodes.clamp(4, 1024);
                (ext.max_element() / (n - 1) as f32, n)
            }
        };
        if !(cell > 0.0 && cell.is_finite()) {
            return Err(bad(format!("cell size {cell}")));
        }
        let counts = (ext / cell).ceil().min(Vec3::splat((n - 1) as f32));
        let dims = counts.as_uvec3() + UVec3::ONE;
        let dims = dims.max(UVec3::splat(2));
        // Centre the (slightly larger) node box on the requested box.
        let origin = lo - ((dims - UVec3::ONE).as_vec3() * cell - ext) * 0.5;
        let inv = 1.0 / cell;
        let gtris: Vec<[Vec3; 3]> = tris
            .iter()
            .map(|t| t.map(|p| (p - origin) * inv))
            .filter(|t| t.iter().all(|p| p.is_finite()))
            .collect();
        if gtris.is_empty() {
            return Err(bad("triangles not finite in grid units".into()));
        }
        Ok(Lattice {
            origin,
            cell_m: cell,
            dims,
            gtris,
        })
    }
}

/// The bounds of `tris` grown by `margin_m` on every side, metres.
pub(super) fn padded_bounds(tris: &[[Vec3; 3]], margin_m: f32) -> (Vec3, Vec3) {
    let (lo, hi) = tris.iter().flatten().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(a, b), p| (a.min(*p), b.max(*p)),
    );
    let m = Vec3::splat(margin_m.abs());
    (lo - m, hi + m)
}

#[inline]
fn index(dims: UVec3, i: u32, j: u32, k: u32) -> usize {
    i as usize + dims.x as usize * (j as usize + dims.y as usize * k as usize)
}

/// Step 1: exact unsigned distance (grid units) near the triangles, `INFINITY` elsewhere.
fn narrow_band(tris: &[[Vec3; 3]], dims: UVec3, band: f32) -> Vec<f32> {
    let total = dims.x as usize * dims.y as usize * dims.z as usize;
    let grid: Vec<AtomicU32> = (0..total)
        .map(|_| AtomicU32::new(f32::INFINITY.to_bits()))
        .collect();
    let top = (dims - UVec3::ONE).as_vec3();
    tris.par_iter().with_min_len(256).for_each(|t| {
        let lo = (t[0].min(t[1]).min(t[2]) - band)
            .ceil()
            .clamp(Vec3::ZERO, top);
        let hi = (t[0].max(t[1]).max(t[2]) + band)
            .floor()
            .clamp(Vec3::ZERO, top);
        let (lo, hi) = (lo.as_uvec3(), hi.as_uvec3());
        // Big slanted triangles have huge boxes: limit each x row to the slab of nodes
        // within `band` of the triangle's plane (n · p = c, n unit).
        let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero();
        let c = n.dot(t[0]);
        for k in lo.z..=hi.z {
            for j in lo.y..=hi.y {
                let Some((x0, x1)) = slab_row(n, c, j, k, band, lo.x, hi.x) else {
                    continue;
                };
                for i in x0..=x1 {
                    let p = Vec3::new(i as f32, j as f32, k as f32);
                    let d = point_triangle_dist2(p, t[0], t[1], t[2]).sqrt();
                    // Non-negative f32 order equals their bit patterns' u32 order.
                    let cell = &grid[index(dims, i, j, k)];
                    if d.to_bits() < cell.load(Ordering::Relaxed) {
                        cell.fetch_min(d.to_bits(), Ordering::Relaxed);
                    }
                }
            }
        }
    });
    grid.into_iter()
        .map(|a| f32::from_bits(a.into_inner()))
        .collect()
}

/// The nodes `x0..=x1` of row `(j, k)` (grid units) within `band` of the plane `n · p = c`
/// (`n` unit), a node of slack each way; `None` when there are none. A plane within 84° of
/// the row's direction (|n.x| ≤ 0.1) leaves the row as it is. Shared with the sparse build.
pub(super) fn slab_row(
    n: Vec3,
    c: f32,
    j: u32,
    k: u32,
    band: f32,
    x0: u32,
    x1: u32,
) -> Option<(u32, u32)> {
    if n.x.abs() <= 0.1 {
        return Some((x0, x1));
    }
    let rest = c - n.y * j as f32 - n.z * k as f32;
    let (a, b) = ((rest - band) / n.x, (rest + band) / n.x);
    let (a, b) = (a.min(b).floor() - 1.0, a.max(b).ceil() + 1.0);
    if b < x0 as f32 || a > x1 as f32 {
        return None;
    }
    Some((x0.max(a.max(0.0) as u32), x1.min(b.max(0.0) as u32)))
}

/// Step 2: fast sweeping (Zhao 2005) of |∇u| = 1 from the band outwards, grid units.
fn sweep(u: &mut [f32], dims: UVec3, band: f32) {
    let frozen: Vec<bool> = u.iter().map(|&v| v <= band).collect();
    let (nx, ny, nz) = (dims.x as usize, dims.y as usize, dims.z as usize);
    let (sy, sz) = (nx, nx * ny);
    for dir in 0..8u32 {
        let xs: Vec<usize> = order(nx, dir & 1 != 0);
        let ys: Vec<usize> = order(ny, dir & 2 != 0);
        let zs: Vec<usize> = order(nz, dir & 4 != 0);
        for &k in &zs {
            for &j in &ys {
                for &i in &xs {
                    let c = i + sy * j + sz * k;
                    if frozen[c] {
                        continue;
                    }
                    let nb = |stride: usize, at: usize, n: usize| {
                        let a = if at > 0 { u[c - stride] } else { f32::INFINITY };
                        let b = if at + 1 < n {
                            u[c + stride]
                        } else {
                            f32::INFINITY
                        };
                        a.min(b)
                    };
                    let mut a = [nb(1, i, nx), nb(sy, j, ny), nb(sz, k, nz)];
                    a.sort_unstable_by(f32::total_cmp);
                    let v = eikonal(a);
                    if v < u[c] {
                        u[c] = v;
                    }
                }
            }
        }
    }
}

fn order(n: usize, reverse: bool) -> Vec<usize> {
    if reverse {
        (0..n).rev().collect()
    } else {
        (0..n).collect()
    }
}

/// Godunov update for sorted neighbour minima `a0 ≤ a1 ≤ a2`, unit spacing.
#[inline]
fn eikonal([a0, a1, a2]: [f32; 3]) -> f32 {
    if !a0.is_finite() {
        return f32::INFINITY;
    }
    let u = a0 + 1.0;
    if u <= a1 {
        return u;
    }
    let d = a0 - a1;
    let u = 0.5 * (a0 + a1 + (2.0 - d * d).max(0.0).sqrt());
    if u <= a2 {
        return u;
    }
    let s = a0 + a1 + a2;
    let q = s * s - 3.0 * (a0 * a0 + a1 * a1 + a2 * a2 - 1.0);
    (s + q.max(0.0).sqrt()) / 3.0
}

/// Step 3: negate the nodes whose winding number says "inside".
fn apply_sign(u: &mut [f32], dims: UVec3, band: f32, tree: &WindingTree) {
    const TOP: u32 = 16;
    let mut blocks = Vec::new();
    for k in (0..dims.z).step_by(TOP as usize) {
        for j in (0..dims.y).step_by(TOP as usize) {
            for i in (0..dims.x).step_by(TOP as usize) {
                let lo = UVec3::new(i, j, k);
                blocks.push((lo, (lo + UVec3::splat(TOP)).min(dims)));
            }
        }
    }
    let field: &[f32] = u;
    let inside: Vec<Vec<usize>> = blocks
        .par_iter()
        .map(|&(lo, hi)| {
            let mut out = Vec::new();
            sign_block(field, dims, band, tree, lo, hi, &mut out);
            out
        })
        .collect();
    for c in inside.into_iter().flatten() {
        u[c] = -u[c];
    }
}

/// Signs nodes `lo..hi` (exclusive), pushing the inside ones.
fn sign_block(
    u: &[f32],
    dims: UVec3,
    band: f32,
    tree: &WindingTree,
    lo: UVec3,
    hi: UVec3,
    out: &mut Vec<usize>,
) {
    // Exact within the band; outside, allow for the sweep's overestimate.
    let safe = |n: UVec3| {
        let d = u[index(dims, n.x, n.y, n.z)];
        if d <= band { d } else { 0.9 * d - 0.5 }
    };
    sign_octree(tree, lo, hi, &safe, &|_| None, &mut |n, inside| {
        if inside {
            out.push(index(dims, n.x, n.y, n.z))
        }
    });
}

/// Signs nodes `lo..hi` (grid units, exclusive), calling `sign` with each node and whether it
/// is inside: a block whose representative node is farther from the surface (`safe`, a lower
/// bound of its distance) than the block's farthest node takes its sign (the sign cannot
/// change in a ball free of surface); otherwise each axis with more than one node is halved,
/// down to single nodes. A representative's sign is `proven`'s where it gives one (a signed
/// node whose ball holds it), else the winding number's. Shared by the dense and the sparse
/// build.
pub(super) fn sign_octree(
    tree: &WindingTree,
    lo: UVec3,
    hi: UVec3,
    safe: &impl Fn(UVec3) -> f32,
    proven: &impl Fn(UVec3) -> Option<bool>,
    sign: &mut impl FnMut(UVec3, bool),
) {
    let rep = (lo + hi - UVec3::ONE) / 2;
    let reach = (rep - lo).max(hi - UVec3::ONE - rep).as_vec3().length();
    let single = hi - lo == UVec3::ONE;
    if single || safe(rep) > reach {
        let inside = proven(rep).unwrap_or_else(|| tree.winding(rep.as_vec3()) > 0.5);
        for k in lo.z..hi.z {
            for j in lo.y..hi.y {
                for i in lo.x..hi.x {
                    sign(UVec3::new(i, j, k), inside);
                }
            }
        }
        return;
    }
    // Split each axis that has more than one node (an empty second half otherwise).
    let mid = (lo + hi + UVec3::ONE) / 2;
    let halves = |a: usize| -> [(u32, u32); 2] {
        if hi[a] - lo[a] > 1 {
            [(lo[a], mid[a]), (mid[a], hi[a])]
        } else {
            [(lo[a], hi[a]), (hi[a], hi[a])]
        }
    };
    for (z0, z1) in halves(2) {
        for (y0, y1) in halves(1) {
            for (x0, x1) in halves(0) {
                if x0 < x1 && y0 < y1 && z0 < z1 {
                    let (l, h) = (UVec3::new(x0, y0, z0), UVec3::new(x1, y1, z1));
                    sign_octree(tree, l, h, safe, proven, sign);
                }
            }
        }
    }
}
