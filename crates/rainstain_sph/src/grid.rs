//! The uniform neighbour grid: cell size ≥ h, rebuilt every step by a counting sort.
//!
//! The grid is laid over the axis-aligned bounds of the particles themselves, so no particle is
//! ever outside it, wherever it has flown. When those bounds would need more than
//! [`NeighbourGrid::max_cells`] cells of size h (sparse rain over a large domain), the cell size
//! grows instead: a cell of size ≥ h still holds every neighbour within the 3×3×3 block around a
//! particle, so queries stay exact and only the number of candidates rises.
//!
//! Cells are numbered x fastest, so the three cells of a row in x are contiguous in the sorted
//! order and a neighbour query scans nine contiguous ranges. The neighbour lists (compressed
//! rows) are built once per step in parallel and shared by the density and force stages.

use bevy_ecs::resource::Resource;
use glam::Vec3A;
use rayon::prelude::*;

/// Particles per parallel work item. Fixed, so results do not depend on the thread count.
const CHUNK: usize = 2048;

/// The neighbour grid and the per-particle neighbour lists of the current step.
#[derive(Resource, Debug, Default, Clone)]
pub struct NeighbourGrid {
    /// The corner of cell (0, 0, 0), metres.
    pub origin: Vec3A,
    /// The cell edge, metres (≥ the support radius).
    pub cell_m: f32,
    /// Cells along x, y and z.
    pub dims: [u32; 3],
    /// `order[slot]` = index, in the input order, of the particle stored at sorted `slot`.
    pub order: Vec<u32>,
    /// The cell of each sorted slot.
    sorted_cell: Vec<u32>,
    /// First sorted slot of each cell; one extra entry at the end.
    cell_start: Vec<u32>,
    /// The neighbour list of sorted slot i is `neighbours[neighbour_start[i]..neighbour_start[i+1]]`.
    neighbour_start: Vec<u32>,
    neighbours: Vec<u32>,
}

impl NeighbourGrid {
    /// The most cells the grid may use for `n` particles before it coarsens.
    pub fn max_cells(n: usize) -> usize {
        (8 * n).max(1 << 18)
    }

    /// Sorts `positions` (in any order) into cells of size at least `h`. Afterwards
    /// [`order`](Self::order) maps sorted slots to input indices.
    pub fn sort(&mut self, positions: &[Vec3A], h: f32) {
        let n = positions.len();
        let (lo, hi) = positions
            .par_chunks(CHUNK)
            .map(|c| {
                c.iter().fold(
                    (Vec3A::splat(f32::INFINITY), Vec3A::splat(f32::NEG_INFINITY)),
                    |(lo, hi), p| (lo.min(*p), hi.max(*p)),
                )
            })
            .reduce(
                || (Vec3A::splat(f32::INFINITY), Vec3A::splat(f32::NEG_INFINITY)),
                |a, b| (a.0.min(b.0), a.1.max(b.1)),
            );
        let (lo, hi) = if n == 0 {
            (Vec3A::ZERO, Vec3A::ZERO)
        } else {
            (lo, hi)
        };
        let extent = (hi - lo).max(Vec3A::ZERO);
        let mut cell = h;
        let max_cells = Self::max_cells(n) as f64;
        loop {
            let d = (extent / cell).floor() + 1.0;
            if (d.x as f64) * (d.y as f64) * (d.z as f64) <= max_cells {
                break;
            }
            cell *= 1.25;
        }
        let d = ((extent / cell).floor() + 1.0).as_uvec3();
        self.origin = lo;
        self.cell_m = cell;
        self.dims = [d.x, d.y, d.z];
        let ncells = (d.x * d.y * d.z) as usize;
        let inv = 1.0 / cell;
        let dims = self.dims;
        let keys: Vec<u32> = positions
            .par_iter()
            .with_min_len(CHUNK)
            .map(|p| {
                let c = ((*p - lo) * inv).as_uvec3();
                let c = c.min(glam::UVec3::new(dims[0] - 1, dims[1] - 1, dims[2] - 1));
                c.x + dims[0] * (c.y + dims[1] * c.z)
            })
            .collect();

        // Counting sort: stable, so the order inside a cell is the input order.
        self.cell_start.clear();
        self.cell_start.resize(ncells + 1, 0);
        for &k in &keys {
            self.cell_start[k as usize + 1] += 1;
        }
        for c in 0..ncells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        let mut next = self.cell_start.clone();
        self.order.clear();
        self.order.resize(n, 0);
        self.sorted_cell.clear();
        self.sorted_cell.resize(n, 0);
        for (i, &k) in keys.iter().enumerate() {
            let slot = next[k as usize] as usize;
            next[k as usize] += 1;
            self.order[slot] = i as u32;
            self.sorted_cell[slot] = k;
        }
    }

    /// Calls `f(range)` for the nine contiguous slot ranges that cover the 3×3×3 cells around `cell`.
    #[inline]
    fn for_each_row_around(&self, cell: u32, mut f: impl FnMut(std::ops::Range<usize>)) {
        let [dx, dy, dz] = self.dims;
        let cx = cell % dx;
        let cy = (cell / dx) % dy;
        let cz = cell / (dx * dy);
        let x0 = cx.saturating_sub(1);
        let x1 = (cx + 1).min(dx - 1);
        for z in cz.saturating_sub(1)..=(cz + 1).min(dz - 1) {
            for y in cy.saturating_sub(1)..=(cy + 1).min(dy - 1) {
                let row = dx * (y + dy * z);
                let start = self.cell_start[(row + x0) as usize] as usize;
                let end = self.cell_start[(row + x1) as usize + 1] as usize;
                f(start..end);
            }
        }
    }

    /// Builds the neighbour list of every sorted slot: the other slots closer than `h`.
    /// `sorted_positions` must be the positions in sorted order (`positions[order[i]]`).
    ///
    /// Particles of one cell share their 27-cell candidate set, so it is gathered once per cell
    /// into a contiguous scratch buffer; the distance test then runs branch-free over it.
    pub fn build_neighbour_lists(&mut self, sorted_positions: &[Vec3A], h: f32) {
        let n = sorted_positions.len();
        let h2 = h * h;
        let parts: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|chunk| {
                let range = chunk * CHUNK..((chunk + 1) * CHUNK).min(n);
                let mut counts = Vec::with_capacity(range.len());
                let mut list = Vec::with_capacity(range.len() * 32);
                let mut cand_pos: Vec<Vec3A> = Vec::new();
                let mut cand_idx: Vec<u32> = Vec::new();
                let mut hits: Vec<u32> = Vec::new();
                let mut current_cell = u32::MAX;
                for i in range {
                    let cell = self.sorted_cell[i];
                    if cell != current_cell {
                        current_cell = cell;
                        cand_pos.clear();
                        cand_idx.clear();
                        self.for_each_row_around(cell, |rows| {
                            cand_pos.extend_from_slice(&sorted_positions[rows.clone()]);
                            cand_idx.extend(rows.map(|j| j as u32));
                        });
                        hits.resize(cand_idx.len(), 0);
                    }
                    let pi = sorted_positions[i];
                    let mut k = 0usize;
                    for (p, &j) in cand_pos.iter().zip(&cand_idx) {
                        let r2 = (*p - pi).length_squared();
                        hits[k] = j;
                        k += ((r2 < h2) & (j as usize != i)) as usize;
                    }
                    list.extend_from_slice(&hits[..k]);
                    counts.push(k as u32);
                }
                (counts, list)
            })
            .collect();
        self.neighbour_start.clear();
        self.neighbour_start.reserve(n + 1);
        self.neighbour_start.push(0);
        self.neighbours.clear();
        let total: usize = parts.iter().map(|(_, l)| l.len()).sum();
        self.neighbours.reserve_exact(total);
        let mut running = 0u32;
        for (counts, list) in parts {
            for c in counts {
                running += c;
                self.neighbour_start.push(running);
            }
            self.neighbours.extend_from_slice(&list);
        }
        self.neighbours.shrink_to(total + total / 8 + 64);
    }

    /// The neighbours (sorted slots closer than h, itself excluded) of sorted slot `i`.
    #[inline]
    pub fn neighbours(&self, i: usize) -> &[u32] {
        let a = self.neighbour_start[i] as usize;
        let b = self.neighbour_start[i + 1] as usize;
        &self.neighbours[a..b]
    }

    /// Number of sorted slots with a neighbour list.
    pub fn len(&self) -> usize {
        self.neighbour_start.len().saturating_sub(1)
    }

    /// True when no particle is in the grid.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Mean neighbours per particle (itself excluded).
    pub fn mean_neighbours(&self) -> f64 {
        if self.is_empty() {
            0.0
        } else {
            self.neighbours.len() as f64 / self.len() as f64
        }
    }

    /// Calls `f(slot)` for every sorted slot within `radius` (≤ the cell size) of point `p`,
    /// which may be anywhere, inside the grid or not.
    pub fn for_each_within(
        &self,
        sorted_positions: &[Vec3A],
        p: Vec3A,
        radius: f32,
        mut f: impl FnMut(usize),
    ) {
        if sorted_positions.is_empty() {
            return;
        }
        debug_assert!(radius <= self.cell_m * 1.0001);
        let [dx, dy, dz] = self.dims;
        let g = (p - self.origin) / self.cell_m;
        // A point more than one cell outside the grid has no particle within one cell.
        let max = glam::Vec3A::new(dx as f32, dy as f32, dz as f32);
        if g.cmplt(Vec3A::splat(-1.0)).any() || g.cmpge(max + 1.0).any() {
            return;
        }
        let c = g.clamp(Vec3A::ZERO, max - 1.0).as_uvec3();
        let cell = c.x + dx * (c.y + dy * c.z);
        let r2 = radius * radius;
        self.for_each_row_around(cell, |rows| {
            for j in rows {
                if (sorted_positions[j] - p).length_squared() < r2 {
                    f(j);
                }
            }
        });
    }

    /// Bytes held by the grid's buffers.
    pub fn heap_bytes(&self) -> usize {
        4 * (self.order.capacity()
            + self.sorted_cell.capacity()
            + self.cell_start.capacity()
            + self.neighbour_start.capacity()
            + self.neighbours.capacity())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator, so the test needs no RNG crate.
    fn lcg(state: &mut u64) -> f32 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*state >> 40) as f32) / (1u64 << 24) as f32
    }

    fn check_against_brute_force(points: Vec<Vec3A>, h: f32) {
        let mut grid = NeighbourGrid::default();
        grid.sort(&points, h);
        let sorted: Vec<Vec3A> = grid.order.iter().map(|&i| points[i as usize]).collect();
        grid.build_neighbour_lists(&sorted, h);
        for i in 0..sorted.len() {
            let mut expected: Vec<u32> = (0..sorted.len())
                .filter(|&j| j != i && (sorted[j] - sorted[i]).length_squared() < h * h)
                .map(|j| j as u32)
                .collect();
            let mut got = grid.neighbours(i).to_vec();
            expected.sort();
            got.sort();
            assert_eq!(got, expected, "slot {i} at {:?}", sorted[i]);
            // The point query agrees as well (it includes the point itself).
            let mut q = Vec::new();
            grid.for_each_within(&sorted, sorted[i], h, |j| q.push(j as u32));
            q.retain(|&j| j as usize != i);
            q.sort();
            assert_eq!(q, expected);
        }
    }

    #[test]
    fn random_points_match_brute_force() {
        let mut s = 7u64;
        let h = 0.1;
        let points: Vec<Vec3A> = (0..3000)
            .map(|_| Vec3A::new(lcg(&mut s), lcg(&mut s) * 0.6, lcg(&mut s) * 0.4))
            .collect();
        check_against_brute_force(points, h);
    }

    #[test]
    fn points_exactly_on_cell_borders_match_brute_force() {
        // A lattice whose spacing is exactly the cell size, plus points at half cells, so many
        // pairs sit exactly on borders and at distance exactly h (which is excluded).
        let h = 0.25f32;
        let mut points = Vec::new();
        for i in 0..8 {
            for j in 0..8 {
                for k in 0..4 {
                    points.push(Vec3A::new(i as f32, j as f32, k as f32) * h);
                    points.push(Vec3A::new(i as f32 + 0.5, j as f32, k as f32 + 0.5) * h);
                }
            }
        }
        check_against_brute_force(points, h);
    }

    #[test]
    fn sparse_far_points_coarsen_the_grid_and_stay_exact() {
        let mut s = 99u64;
        let h = 0.01;
        // Two clusters 100 m apart: a grid of h-cells would need ~10^12 cells.
        let mut points: Vec<Vec3A> = (0..500)
            .map(|_| Vec3A::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 0.05)
            .collect();
        points.extend((0..500).map(|_| {
            Vec3A::new(100.0, 100.0, 100.0)
                + Vec3A::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 0.05
        }));
        let mut grid = NeighbourGrid::default();
        grid.sort(&points, h);
        assert!(grid.cell_m > h);
        check_against_brute_force(points, h);
    }

    #[test]
    fn empty_and_single_particle() {
        check_against_brute_force(vec![], 0.1);
        check_against_brute_force(vec![Vec3A::new(3.0, -2.0, 1.0)], 0.1);
    }
}
