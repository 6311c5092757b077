//! Building a [`SparseSdf`] straight from a mesh, without the dense grid: only the bricks near
//! the surface are computed and stored, so build time and memory follow the surface's area,
//! not its bounding box (the dense build's time and ~10 bytes per node do).
//!
//! The lattice is the dense build's ([`Lattice`]: same origin, spacing and nodes), cut into the
//! bricks of [`SparseSdf`] (8³ cells, 9³ stored nodes). Grid units (cell = 1) throughout, as in
//! the dense build, so both compute every distance from the same f32 numbers.
//!
//! 1. Triangles are binned to the bricks whose node box meets their bounding box grown by the
//!    reach (the band plus half a cell's diagonal, see below) and the slab of that width about
//!    their plane. These are the candidate bricks; the surface lies in their union.
//! 2. Per candidate brick (in parallel): each of its triangles lowers the nodes of the brick
//!    within its grown box to the exact point-triangle distance, so every node nearer than
//!    the reach to the surface is exact (f32, the dense build's arithmetic); the others are
//!    known to be at least the reach away and are clamped to it. Signs from the generalized
//!    winding number ([`WindingTree`]) in octree blocks, as the dense build does: a block
//!    whose representative node is farther from the surface (its clamped value is a lower
//!    bound) than the block's other nodes takes its sign; otherwise it is split.
//! 3. Every node has one owner brick (node `n` along an axis belongs to brick `n / 8`, the
//!    last brick also owning the far face), which signs it, so two bricks sharing a face agree
//!    on it. A brick that is not a candidate owns nodes all farther than the reach from the
//!    surface, in a box free of surface: one winding query at its representative node signs
//!    them all.
//! 4. A brick is stored when any of its nodes is nearer than `band + ½√3` cells (so every
//!    point of a left-out brick is at least the band from the surface: each point is within
//!    half a cell diagonal of a node), or when its nodes' signs differ (an open mesh's hole
//!    far from the surface: the dense grid's rule, so a left-out brick has one sign and
//!    neighbouring left-out bricks have the same sign).
//! 5. A left-out brick answers its sign times a lower bound on the distance from any of its
//!    points to the surface: the band, or more where the nearest candidate brick is farther
//!    (the gap between the boxes: Chebyshev distance in bricks, minus one, times the brick).
//!
//! Compared with [`SparseSdf::from_grid`] of the dense grid: node values nearer than the band
//! are the same bit for bit wherever the dense build is exact there (its own band,
//! `band_cells`, reaches that far); past the reach, kept bricks hold the clamped value (the
//! reach) where the dense grid has the eikonal estimate; left-out bricks hold a lower bound,
//! not the dense grid's least node value. Slightly more bricks are stored (the half-diagonal).
//! The signs are the same wherever the winding number is not near ½ (closed meshes: all of
//! them; an open mesh's hole: the octree blocks differ).

use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};

use glam::{UVec3, Vec3};
use rayon::prelude::*;

use super::build::{
    Lattice, SdfError, SdfSettings, padded_bounds, sign_octree, slab_row, valid_triangles,
};
use super::geom::point_triangle_dist2;
use super::sparse::{BRICK, FAR, NODES, SIDE, SparseSdf};
use super::winding::WindingTree;
use crate::TriMesh;

/// The most nodes along one axis of a sparse field: grid units stay exact enough in f32
/// (a 2⁻⁸-cell ulp at the far end).
pub const MAX_SPARSE_AXIS_NODES: u32 = 1 << 16;
/// The most memory a sparse build may use, bytes (2 GiB): the brick table over the box, the
/// triangle bins and the candidate bricks, which the stored field is at most.
pub const MAX_SPARSE_BUILD_BYTES: u64 = 2 << 30;

/// Bytes per brick of the box while building: table, fill, candidate slot, mark, owner sign,
/// kept flag, distance in bricks.
const BYTES_PER_BRICK: u64 = 4 + 4 + 4 + 1 + 1 + 1 + 1;
/// Bytes per candidate brick: its nodes and their signs.
const BYTES_PER_CANDIDATE: u64 = 4 * BRICK as u64 + 8 * SIGN_WORDS as u64;
/// Bytes per (brick, triangle) pair of the bins.
const BYTES_PER_PAIR: u64 = 8;
/// Words of the per-brick sign bits.
const SIGN_WORDS: usize = BRICK.div_ceil(64);
/// Half a cell's diagonal, cells: every point of a brick is this close to one of its nodes.
const HALF_CELL_DIAGONAL: f32 = 0.866_026;
/// Slack on the triangles' reach, cells, so that rounding cannot leave out a node that needs it.
const REACH_SLACK: f32 = 0.01;

/// How far (grid units) a node's ball must reach past a neighbour to sign it: well above the
/// rounding of the f32 distances.
const PROOF_SLACK: f32 = 1e-3;

/// The 26 neighbours of a node, nearest first (faces, edges, corners), in a fixed order.
const NEIGHBOURS: [glam::IVec3; 26] = {
    let mut out = [glam::IVec3::ZERO; 26];
    let mut n = 0;
    let mut ring = 1;
    while ring <= 3 {
        let mut k = -1;
        while k <= 1 {
            let mut j = -1;
            while j <= 1 {
                let mut i = -1;
                while i <= 1 {
                    let r = (i * i + j * j + k * k) as usize;
                    if r == ring {
                        out[n] = glam::IVec3::new(i, j, k);
                        n += 1;
                    }
                    i += 1;
                }
                j += 1;
            }
            k += 1;
        }
        ring += 1;
    }
    out
};
/// How far (in bricks) the distance to the nearest candidate brick is followed.
const MAX_BRICK_DISTANCE: u8 = 255;

impl SparseSdf {
    /// Builds the narrow-band SDF of `mesh` directly (see the module docs), on the lattice
    /// [`SdfGrid::build`](crate::SdfGrid::build) would use with `settings` (`band_cells` is
    /// not used: every node within the band is exact). The band is `band_m` plus
    /// `band_nodes` node spacings (the spacing is known only once the lattice is laid out,
    /// e.g. from `max_nodes`), at least two spacings. No node cap along the box beyond
    /// [`MAX_SPARSE_AXIS_NODES`]; refused instead when it would need more than
    /// [`MAX_SPARSE_BUILD_BYTES`].
    pub fn build(
        mesh: &TriMesh,
        settings: &SdfSettings,
        band_m: f32,
        band_nodes: f32,
    ) -> Result<SparseSdf, SdfError> {
        let tris = valid_triangles(mesh);
        if tris.is_empty() {
            return Err(SdfError::Empty(mesh.name.clone()));
        }
        let (lo, hi) = padded_bounds(&tris, settings.margin_m);
        let lattice = Lattice::lay_out(
            &mesh.name,
            &tris,
            lo,
            hi,
            settings,
            MAX_SPARSE_AXIS_NODES,
            None,
        )?;
        let band_m = band_m + band_nodes * lattice.cell_m;
        build_sparse(
            &mesh.name,
            lattice,
            settings.winding_beta,
            band_m,
            mesh.is_watertight(),
        )
    }
}

/// The lattice's bricks and the reach of the triangles, grid units.
struct Bricks {
    /// Bricks along each axis.
    dims: UVec3,
    /// The lattice's last node.
    top: UVec3,
    /// Triangles visit (and bin to) what lies within this of their bounding box.
    reach: f32,
}

impl Bricks {
    fn index(&self, b: UVec3) -> usize {
        let d = self.dims;
        b.x as usize + d.x as usize * (b.y as usize + d.y as usize * b.z as usize)
    }

    fn brick(&self, i: usize) -> UVec3 {
        let (x, y) = (self.dims.x as usize, self.dims.y as usize);
        UVec3::new((i % x) as u32, (i / x % y) as u32, (i / (x * y)) as u32)
    }

    /// The brick that owns node `n` (and signs it).
    fn owner(&self, n: UVec3) -> UVec3 {
        (n / SIDE).min(self.dims - UVec3::ONE)
    }

    /// The nodes brick `b` owns, `lo..hi` (exclusive), global.
    fn owned(&self, b: UVec3) -> (UVec3, UVec3) {
        let lo = b * SIDE;
        let last = b.cmpeq(self.dims - UVec3::ONE);
        let hi = UVec3::select(last, self.top + UVec3::ONE, lo + UVec3::splat(SIDE));
        (lo, hi)
    }

    /// Calls `f` with the index of every brick near triangle `t`: its node box meets the
    /// triangle's bounding box grown by the reach, and the slab of that half-width about the
    /// triangle's plane (the box's extent along the normal counted).
    fn near(&self, t: &[Vec3; 3], mut f: impl FnMut(usize)) {
        let top = self.top.as_vec3();
        let (tlo, thi) = (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
        let (lo, hi) = (tlo - self.reach, thi + self.reach);
        if lo.cmpgt(top).any() || hi.cmplt(Vec3::ZERO).any() {
            return;
        }
        let last = (self.dims - UVec3::ONE).as_vec3();
        let blo = (lo.max(Vec3::ZERO) / SIDE as f32)
            .floor()
            .min(last)
            .as_uvec3();
        let bhi = (hi.min(top) / SIDE as f32).floor().min(last).as_uvec3();
        let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero();
        let c = n.dot(t[0]);
        let half = 0.5 * SIDE as f32;
        let slab = self.reach + half * n.abs().element_sum();
        // Rows along the normal's largest axis, each cut to the slab.
        let a = n.abs().max_position();
        let (u, v) = ((a + 1) % 3, (a + 2) % 3);
        for bv in blo[v]..=bhi[v] {
            for bu in blo[u]..=bhi[u] {
                let (mut r0, mut r1) = (blo[a], bhi[a]);
                if n[a] != 0.0 {
                    let rest = n[u] * (bu as f32 * SIDE as f32 + half)
                        + n[v] * (bv as f32 * SIDE as f32 + half);
                    let (x0, x1) = ((c - rest - slab) / n[a], (c - rest + slab) / n[a]);
                    let (x0, x1) = (x0.min(x1), x0.max(x1));
                    // Brick centres (SIDE·b + half) within [x0, x1], a brick's slack each way.
                    let b0 = ((x0 - half) / SIDE as f32).floor() - 1.0;
                    let b1 = ((x1 - half) / SIDE as f32).ceil() + 1.0;
                    if b1 < r0 as f32 || b0 > r1 as f32 {
                        continue;
                    }
                    r0 = r0.max(b0.max(0.0) as u32);
                    r1 = r1.min(b1.max(0.0) as u32);
                }
                for ba in r0..=r1 {
                    let mut b = UVec3::ZERO;
                    b[a] = ba;
                    b[u] = bu;
                    b[v] = bv;
                    f(self.index(b));
                }
            }
        }
    }
}

/// The local index of node `l` (each component ≤ 8) in a brick.
#[inline]
fn local(l: UVec3) -> usize {
    (l.x + NODES * (l.y + NODES * l.z)) as usize
}

/// `closed`: the mesh is watertight, so its winding number is an integer off the surface and a
/// node's ball (no surface within its distance) proves its neighbours' signs.
fn build_sparse(
    name: &str,
    lattice: Lattice,
    beta: f32,
    band_m: f32,
    closed: bool,
) -> Result<SparseSdf, SdfError> {
    let Lattice {
        origin,
        cell_m,
        dims,
        gtris,
    } = lattice;
    let band_m = band_m.max(2.0 * cell_m);
    if !band_m.is_finite() {
        return Err(SdfError::BadGrid {
            name: name.to_string(),
            detail: format!("band {band_m} m"),
        });
    }
    let band = band_m / cell_m;
    // Nodes nearer than `keep` make their brick stored; nodes at least that far are clamped
    // to it (a lower bound of their distance, never above the band's ½√3 cells more).
    let keep = band + HALF_CELL_DIAGONAL;
    let keep_m = keep * cell_m;
    let top = dims - UVec3::ONE;
    let bricks = Bricks {
        dims: (top + UVec3::splat(SIDE - 1)) / SIDE,
        top,
        reach: keep + REACH_SLACK,
    };
    let bd = bricks.dims;
    let all = bd.x as u64 * bd.y as u64 * bd.z as u64;
    let mb = |bytes: u64| bytes as f64 / 1e6;
    let cap = MAX_SPARSE_BUILD_BYTES;
    let too_large = |detail: String| SdfError::TooLarge {
        name: name.to_string(),
        detail,
    };
    if all * BYTES_PER_BRICK > cap {
        return Err(too_large(format!(
            "{all} bricks of {SIDE}³ cells over the box ({dims} nodes at {cell_m} m) need \
             {:.0} MB for their table alone, more than the {:.0} MB a sparse SDF may use",
            mb(all * BYTES_PER_BRICK),
            mb(cap)
        )));
    }
    let all = all as usize;

    // 1. Which bricks are candidates, and how many (brick, triangle) pairs bin them: counted
    // before anything per pair or per candidate is allocated.
    let marks: Vec<AtomicBool> = (0..all).map(|_| AtomicBool::new(false)).collect();
    let pairs: u64 = gtris
        .par_iter()
        .map(|t| {
            let mut count = 0u64;
            bricks.near(t, |b| {
                marks[b].store(true, Ordering::Relaxed);
                count += 1;
            });
            count
        })
        .sum();
    let candidate: Vec<bool> = marks.into_iter().map(AtomicBool::into_inner).collect();
    let candidates = candidate.iter().filter(|&&c| c).count() as u64;
    let need =
        all as u64 * BYTES_PER_BRICK + pairs * BYTES_PER_PAIR + candidates * BYTES_PER_CANDIDATE;
    if need > cap {
        return Err(too_large(format!(
            "{candidates} bricks of {SIDE}³ cells at {cell_m} m near its surface (band \
             {band_m} m) of {all} over the box need about {:.0} MB to build, more than the \
             {:.0} MB a sparse SDF may use",
            mb(need),
            mb(cap)
        )));
    }

    // 2. The bins: per candidate brick, its triangles (sorted, so deterministic).
    let mut bins: Vec<u64> = gtris
        .par_iter()
        .enumerate()
        .flat_map_iter(|(ti, t)| {
            let mut v = Vec::new();
            bricks.near(t, |b| v.push(((b as u64) << 32) | ti as u64));
            v
        })
        .collect();
    bins.par_sort_unstable();
    let mut ids: Vec<u32> = Vec::with_capacity(candidates as usize);
    let mut starts: Vec<usize> = Vec::with_capacity(candidates as usize + 1);
    for (i, &p) in bins.iter().enumerate() {
        let b = (p >> 32) as u32;
        if ids.last() != Some(&b) {
            ids.push(b);
            starts.push(i);
        }
    }
    starts.push(bins.len());
    let mut slot = vec![FAR; all];
    for (s, &b) in ids.iter().enumerate() {
        slot[b as usize] = s as u32;
    }
    drop(candidate);

    // 3. Candidates' nodes (grid units, unsigned, exact below the reach) and owned signs.
    let tree = WindingTree::new(gtris.clone(), beta);
    let mut values = vec![f32::INFINITY; ids.len() * BRICK];
    let mut signs = vec![[0u64; SIGN_WORDS]; ids.len()];
    values
        .par_chunks_mut(BRICK)
        .zip(signs.par_iter_mut())
        .enumerate()
        .for_each(|(s, (u, inside))| {
            let b = bricks.brick(ids[s] as usize);
            let tris = bins[starts[s]..starts[s + 1]]
                .iter()
                .map(|&p| &gtris[(p & u32::MAX as u64) as usize]);
            distances(u, b * SIDE, top, bricks.reach, tris);
            // Signs in octree blocks over the owned nodes; a clamped node's distance is at
            // least `keep`.
            let (lo, hi) = bricks.owned(b);
            let base = b * SIDE;
            let u: &[f32] = u;
            let safe = |n: UVec3| u[local(n - base)].min(keep - REACH_SLACK);
            // The nodes signed so far and their signs: on a closed mesh a node whose ball (its
            // distance) holds the next one signs it without a winding query (most of the
            // band's nodes). Not on an open one: its winding number varies off the surface,
            // and a chain of such balls can cross ½ near a hole.
            let signed: [Cell<u64>; SIGN_WORDS] = Default::default();
            let ins: [Cell<u64>; SIGN_WORDS] = Default::default();
            let bit = |w: &[Cell<u64>; SIGN_WORDS], l: usize| w[l / 64].get() >> (l % 64) & 1 == 1;
            let proven = |n: UVec3| {
                if !closed {
                    return None;
                }
                let n = n.as_ivec3();
                for m in NEIGHBOURS {
                    let m = n + m;
                    if m.cmplt(lo.as_ivec3()).any() || m.cmpge(hi.as_ivec3()).any() {
                        continue;
                    }
                    let m = m.as_uvec3();
                    let l = local(m - base);
                    if bit(&signed, l)
                        && safe(m) - (m.as_vec3() - n.as_vec3()).length() > PROOF_SLACK
                    {
                        return Some(bit(&ins, l));
                    }
                }
                None
            };
            sign_octree(&tree, lo, hi, &safe, &proven, &mut |n, inside| {
                let l = local(n - base);
                signed[l / 64].set(signed[l / 64].get() | 1 << (l % 64));
                if inside {
                    ins[l / 64].set(ins[l / 64].get() | 1 << (l % 64));
                }
            });
            for (word, w) in inside.iter_mut().zip(&ins) {
                *word = w.get();
            }
        });
    drop(bins);

    // Non-candidates: one sign for the whole brick (its box is free of surface).
    let uniform: Vec<bool> = (0..all)
        .into_par_iter()
        .map(|i| {
            if slot[i] != FAR {
                return false;
            }
            let (lo, hi) = bricks.owned(bricks.brick(i));
            tree.winding(((lo + hi - UVec3::ONE) / 2).as_vec3()) > 0.5
        })
        .collect();
    let inside_at = |n: UVec3| {
        let o = bricks.owner(n);
        let oi = bricks.index(o);
        match slot[oi] {
            FAR => uniform[oi],
            s => {
                let l = local(n - o * SIDE);
                signs[s as usize][l / 64] >> (l % 64) & 1 == 1
            }
        }
    };
    // The brick's nodes, global (past the lattice's last node it repeats it, as `from_grid`).
    let node_of = |b: UVec3, l: UVec3| (b * SIDE + l).min(top);
    let all_nodes = || {
        (0..NODES).flat_map(|k| {
            (0..NODES).flat_map(move |j| (0..NODES).map(move |i| UVec3::new(i, j, k)))
        })
    };

    // 4. Which bricks are stored: a node nearer than `keep`, or signs that differ.
    let kept: Vec<bool> = (0..all)
        .into_par_iter()
        .map(|i| {
            let b = bricks.brick(i);
            let first = inside_at(node_of(b, UVec3::ZERO));
            if slot[i] != FAR {
                let u = &values[slot[i] as usize * BRICK..][..BRICK];
                if u.iter().any(|&v| v < keep) {
                    return true;
                }
            } else {
                // Its own nodes share one sign: only the far faces, owned by the neighbours,
                // can differ.
                let neighbours_agree = (0..8u32).all(|m| {
                    let o = (b + UVec3::new(m & 1, m >> 1 & 1, m >> 2 & 1)).min(bd - UVec3::ONE);
                    let oi = bricks.index(o);
                    slot[oi] == FAR && uniform[oi] == first
                });
                if neighbours_agree {
                    return false;
                }
            }
            all_nodes().any(|l| inside_at(node_of(b, l)) != first)
        })
        .collect();

    // 5. Left-out bricks' fill: the band, or the gap to the nearest candidate brick.
    let far = brick_distances(&slot, bd);
    let fill: Vec<f32> = (0..all)
        .into_par_iter()
        .map(|i| {
            let b = bricks.brick(i);
            let gap_m = (far[i].saturating_sub(1) as u32 * SIDE) as f32 * cell_m;
            let d = band_m.max(gap_m);
            if inside_at(node_of(b, UVec3::ZERO)) {
                -d
            } else {
                d
            }
        })
        .collect();
    drop(far);

    // 6. The stored bricks, signed, metres: candidates in place, then compacted in order; then
    // the bricks stored only for their signs.
    values
        .par_chunks_mut(BRICK)
        .enumerate()
        .filter(|(s, _)| kept[ids[*s] as usize])
        .for_each(|(s, u)| {
            let b = bricks.brick(ids[s] as usize);
            let own = <[f32; BRICK]>::try_from(&*u).unwrap_or([f32::INFINITY; BRICK]);
            for l in all_nodes() {
                let n = node_of(b, l);
                let d = own[local(n - b * SIDE)];
                let d = if d < keep { d * cell_m } else { keep_m };
                u[local(l)] = if inside_at(n) { -d } else { d };
            }
        });
    let mut table = vec![FAR; all];
    let mut stored = 0usize;
    for (s, &b) in ids.iter().enumerate() {
        if kept[b as usize] {
            values.copy_within(s * BRICK..(s + 1) * BRICK, stored * BRICK);
            table[b as usize] = stored as u32;
            stored += 1;
        }
    }
    values.truncate(stored * BRICK);
    for i in 0..all {
        if kept[i] && slot[i] == FAR {
            let b = bricks.brick(i);
            values.extend(all_nodes().map(|l| {
                if inside_at(node_of(b, l)) {
                    -keep_m
                } else {
                    keep_m
                }
            }));
            table[i] = stored as u32;
            stored += 1;
        }
    }
    values.shrink_to_fit();

    // The smallest value on the node box's faces: stored nodes there and left-out bricks'
    // fills (see `SparseSdf::boundary_min`).
    let on_face = |n: UVec3| n.cmpeq(UVec3::ZERO).any() || n.cmpeq(top).any();
    let boundary_min = (0..all)
        .filter(|&i| {
            let b = bricks.brick(i);
            b.cmpeq(UVec3::ZERO).any() || b.cmpeq(bd - UVec3::ONE).any()
        })
        .map(|i| match table[i] {
            FAR => fill[i],
            s => {
                let b = bricks.brick(i);
                let v = &values[s as usize * BRICK..][..BRICK];
                all_nodes()
                    .filter(|&l| on_face(node_of(b, l)))
                    .map(|l| v[local(l)])
                    .fold(f32::INFINITY, f32::min)
            }
        })
        .fold(f32::INFINITY, f32::min);

    Ok(SparseSdf {
        origin,
        cell_m,
        dims,
        band_m,
        bricks_dims: bd,
        boundary_min,
        table,
        fill,
        bricks: values,
    })
}

/// Lowers the nodes `lo + (0..=8)³` (up to the lattice's last node `top`) of `u` (local
/// layout, `INFINITY` to start with) to their distance from each triangle whose grown box
/// (by `reach`) holds them: exact for every node nearer than `reach` to the surface.
fn distances<'a>(
    u: &mut [f32],
    lo: UVec3,
    top: UVec3,
    reach: f32,
    tris: impl Iterator<Item = &'a [Vec3; 3]>,
) {
    let hi = (lo + UVec3::splat(SIDE)).min(top);
    // Squared distances while gathering; the square root at the end (it keeps their order).
    for t in tris {
        let (tlo, thi) = (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
        let a = (tlo - reach).ceil().max(lo.as_vec3());
        let b = (thi + reach).floor().min(hi.as_vec3());
        if a.cmpgt(b).any() {
            continue;
        }
        let (a, b) = (a.as_uvec3(), b.as_uvec3());
        // Big slanted triangles: limit each x row to the slab within `reach` of the plane
        // (as the dense build's narrow band).
        let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero();
        let c = n.dot(t[0]);
        for k in a.z..=b.z {
            for j in a.y..=b.y {
                // The row's nodes within `reach` of the triangle's box (a rounded box, not
                // the grown box's corners).
                let dyz = Vec3::new(
                    0.0,
                    (tlo.y - j as f32).max(j as f32 - thi.y).max(0.0),
                    (tlo.z - k as f32).max(k as f32 - thi.z).max(0.0),
                );
                let left = reach * reach - dyz.length_squared();
                if left < 0.0 {
                    continue;
                }
                let w = left.sqrt();
                let (r0, r1) = ((tlo.x - w).ceil(), (thi.x + w).floor());
                if r1 < a.x as f32 || r0 > b.x as f32 {
                    continue;
                }
                let (x0, x1) = (a.x.max(r0.max(0.0) as u32), b.x.min(r1.max(0.0) as u32));
                if x0 > x1 {
                    continue;
                }
                let Some((x0, x1)) = slab_row(n, c, j, k, reach, x0, x1) else {
                    continue;
                };
                for i in x0..=x1 {
                    let p = Vec3::new(i as f32, j as f32, k as f32);
                    let at = &mut u[local(UVec3::new(i, j, k) - lo)];
                    // The box's distance first: most far nodes stop there.
                    if (p - p.clamp(tlo, thi)).length_squared() >= *at {
                        continue;
                    }
                    *at = at.min(point_triangle_dist2(p, t[0], t[1], t[2]));
                }
            }
        }
    }
    for v in u.iter_mut() {
        *v = v.sqrt();
    }
}

/// Per brick, the Chebyshev distance in bricks to the nearest candidate (`slot` not
/// [`FAR`]), capped at [`MAX_BRICK_DISTANCE`]: two raster passes of the 26-neighbour chamfer,
/// exact for this metric.
fn brick_distances(slot: &[u32], bd: UVec3) -> Vec<u8> {
    let (nx, ny, nz) = (bd.x as i64, bd.y as i64, bd.z as i64);
    let mut d: Vec<u8> = slot
        .iter()
        .map(|&s| if s == FAR { MAX_BRICK_DISTANCE } else { 0 })
        .collect();
    let at = |x: i64, y: i64, z: i64| (x + nx * (y + ny * z)) as usize;
    for forward in [true, false] {
        let s: i64 = if forward { 1 } else { -1 };
        let range = |n: i64| -> Vec<i64> {
            if forward {
                (0..n).collect()
            } else {
                (0..n).rev().collect()
            }
        };
        for z in range(nz) {
            for y in range(ny) {
                for x in range(nx) {
                    let mut best = d[at(x, y, z)];
                    // The 13 neighbours already visited in this raster order.
                    for (dx, dy, dz) in PREVIOUS {
                        let (px, py, pz) = (x - s * dx, y - s * dy, z - s * dz);
                        if (0..nx).contains(&px) && (0..ny).contains(&py) && (0..nz).contains(&pz) {
                            best = best.min(d[at(px, py, pz)].saturating_add(1));
                        }
                    }
                    d[at(x, y, z)] = best;
                }
            }
        }
    }
    d
}

/// The neighbour offsets that precede a cell in a forward raster scan (x fastest).
const PREVIOUS: [(i64, i64, i64); 13] = [
    (1, 0, 0),
    (-1, 1, 0),
    (0, 1, 0),
    (1, 1, 0),
    (-1, -1, 1),
    (0, -1, 1),
    (1, -1, 1),
    (-1, 0, 1),
    (0, 0, 1),
    (1, 0, 1),
    (-1, 1, 1),
    (0, 1, 1),
    (1, 1, 1),
];
