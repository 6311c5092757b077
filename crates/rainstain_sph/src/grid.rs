//! The uniform neighbour grid: cell size ≥ h, rebuilt every step by a counting sort.
//!
//! The grid is laid over the axis-aligned bounds of the particles themselves, so no particle is
//! ever outside it, wherever it has flown. When those bounds would need more than
//! [`NeighbourGrid::max_cells`] cells (sparse rain over a large domain), the cell size grows
//! instead: with cells of size ≥ h the 3×3×3 block around a particle still holds every
//! neighbour within h, so queries stay exact and only the number of candidates rises.
//!
//! Cells are numbered x fastest, so the three cells of a row in x are contiguous in the sorted
//! order and a neighbour query scans nine contiguous ranges. Half-h cells (a 5×5×5 block, 40%
//! less volume to test) were measured slower on the 64k dam break (list build 21.9 ms against
//! 17.5 ms): the eight particles of a whole cell share one gathered candidate set, the one
//! particle of a half cell does not. The neighbour lists (compressed
//! rows) are built once per step in parallel and shared by the density and force stages.

use bevy_ecs::resource::Resource;
use glam::Vec3A;
use rayon::prelude::*;

/// Particles per parallel work item. Fixed, so results do not depend on the thread count.
const CHUNK: usize = 2048;

/// Cells per support radius: the cell edge is at least h / CELLS_PER_H (see the module docs).
const CELLS_PER_H: f32 = 1.0;

/// Cells searched on each side of a particle's own cell.
const REACH: u32 = 1;

/// Chunks built in parallel before they are appended to the lists.
const WAVE: usize = 16;

/// One chunk's lists: counts per slot, absolute neighbour slots, and the 16-bit offsets when
/// they all fit.
type ChunkLists = (Vec<u32>, Vec<u32>, Option<Vec<i16>>);

/// The lists of a chunk starting at slot `first` as 16-bit offsets from each slot, or `None`
/// when one does not fit.
fn narrow_offsets(first: usize, counts: &[u32], list: &[u32]) -> Option<Vec<i16>> {
    let mut out = Vec::with_capacity(list.len());
    let mut k = 0usize;
    for (i, &c) in (first..).zip(counts) {
        for &j in &list[k..k + c as usize] {
            out.push(i16::try_from(j as i64 - i as i64).ok()?);
        }
        k += c as usize;
    }
    Some(out)
}

/// Neighbour lists stored as offsets from the particle's own slot: 16 bits each while every
/// offset fits (the usual case: neighbours sit within two cell layers in the sorted order),
/// 32-bit slots otherwise. Halves the largest per-particle buffer (about 120 → 60 bytes).
#[derive(Debug, Clone)]
enum NeighbourStore {
    Narrow(Vec<i16>),
    Wide(Vec<u32>),
}

impl Default for NeighbourStore {
    fn default() -> Self {
        NeighbourStore::Narrow(Vec::new())
    }
}

impl NeighbourStore {
    fn clear(&mut self) {
        *self = NeighbourStore::Narrow(match std::mem::take(self) {
            NeighbourStore::Narrow(mut v) => {
                v.clear();
                v
            }
            NeighbourStore::Wide(_) => Vec::new(),
        });
    }

    /// Switches to absolute 32-bit slots; `starts` holds the list starts of the slots so far
    /// (one more entry than slots stored).
    fn widen(&mut self, starts: &[u32]) {
        if let NeighbourStore::Narrow(v) = self {
            let mut wide = Vec::with_capacity(v.capacity());
            for slot in 0..starts.len().saturating_sub(1) {
                let (a, b) = (starts[slot] as usize, starts[slot + 1] as usize);
                wide.extend(v[a..b].iter().map(|&o| (slot as i64 + o as i64) as u32));
            }
            *self = NeighbourStore::Wide(wide);
        }
    }

    /// Reserves room for `extra` more neighbours.
    fn reserve(&mut self, extra: usize) {
        match self {
            NeighbourStore::Narrow(v) => v.reserve(extra),
            NeighbourStore::Wide(v) => v.reserve(extra),
        }
    }

    /// Gives back capacity beyond a quarter more than the length.
    fn trim(&mut self) {
        fn trim<T>(v: &mut Vec<T>) {
            if v.capacity() > v.len() + v.len() / 4 + 1024 {
                v.shrink_to(v.len() + v.len() / 16);
            }
        }
        match self {
            NeighbourStore::Narrow(v) => trim(v),
            NeighbourStore::Wide(v) => trim(v),
        }
    }

    fn len(&self) -> usize {
        match self {
            NeighbourStore::Narrow(v) => v.len(),
            NeighbourStore::Wide(v) => v.len(),
        }
    }

    fn capacity_bytes(&self) -> usize {
        match self {
            NeighbourStore::Narrow(v) => 2 * v.capacity(),
            NeighbourStore::Wide(v) => 4 * v.capacity(),
        }
    }

    #[inline]
    fn for_each(&self, range: std::ops::Range<usize>, i: usize, mut f: impl FnMut(usize)) {
        match self {
            NeighbourStore::Narrow(v) => {
                for &o in &v[range] {
                    f((i as isize + o as isize) as usize);
                }
            }
            NeighbourStore::Wide(v) => {
                for &j in &v[range] {
                    f(j as usize);
                }
            }
        }
    }
}

/// The neighbour grid and the per-particle neighbour lists of the current step.
#[derive(Resource, Debug, Default, Clone)]
pub struct NeighbourGrid {
    /// The corner of cell (0, 0, 0), metres.
    pub origin: Vec3A,
    /// The cell edge, metres (≥ the support radius).
    pub cell_m: f32,
    /// Cells along x, y and z.
    pub dims: [u32; 3],
    /// `order[slot]` = index, in the input order, of the particle stored at sorted `slot`
    /// (filled by [`sort`](Self::sort) only).
    pub order: Vec<u32>,
    /// `rank[input index]` = the sorted slot of that particle.
    pub rank: Vec<u32>,
    sorted_cell_scratch: Vec<u32>,
    /// The cell of each sorted slot.
    sorted_cell: Vec<u32>,
    /// First sorted slot of each cell; one extra entry at the end.
    cell_start: Vec<u32>,
    /// The neighbour list of sorted slot i is `neighbours[neighbour_start[i]..neighbour_start[i+1]]`.
    neighbour_start: Vec<u32>,
    neighbours: NeighbourStore,
}

fn empty_bounds() -> (Vec3A, Vec3A) {
    (Vec3A::splat(f32::INFINITY), Vec3A::splat(f32::NEG_INFINITY))
}

fn grow(b: (Vec3A, Vec3A), p: Vec3A) -> (Vec3A, Vec3A) {
    (b.0.min(p), b.1.max(p))
}

/// The bounds of some points: (min, max), infinite when empty.
pub fn bounds_of(points: impl Iterator<Item = Vec3A>) -> (Vec3A, Vec3A) {
    points.fold(empty_bounds(), grow)
}

impl NeighbourGrid {
    /// The most cells the grid may use for `n` particles before it coarsens.
    pub fn max_cells(n: usize) -> usize {
        (8 * n).max(1 << 18)
    }

    /// Sorts `positions` (in any order) into cells of size at least `h`. Afterwards
    /// [`order`](Self::order) maps sorted slots to input indices.
    pub fn sort(&mut self, positions: &[Vec3A], h: f32) {
        let (lo, hi) = positions
            .par_chunks(CHUNK)
            .map(|c| c.iter().fold(empty_bounds(), |b, p| grow(b, *p)))
            .reduce(empty_bounds, |a, b| (a.0.min(b.0), a.1.max(b.1)));
        self.lay_out(lo, hi, positions.len(), h);
        let mut keys = std::mem::take(&mut self.sorted_cell);
        keys.clear();
        keys.par_extend(
            positions
                .par_iter()
                .with_min_len(CHUNK)
                .map(|p| self.cell_key(*p)),
        );
        self.counting_sort(&keys);
        self.order.clear();
        self.order.resize(keys.len(), 0);
        for (i, &slot) in self.rank.iter().enumerate() {
            self.order[slot as usize] = i as u32;
        }
        self.sorted_cell = keys;
        self.fill_sorted_cells();
    }

    /// Step 1 of a sort: lays the grid over the bounds `[lo, hi]` of `n` particles.
    pub fn lay_out(&mut self, lo: Vec3A, hi: Vec3A, n: usize, h: f32) {
        let (lo, hi) = if n == 0 || !(lo.is_finite() && hi.is_finite()) {
            (lo.min(Vec3A::ZERO).max(Vec3A::ZERO), Vec3A::ZERO)
        } else {
            (lo, hi)
        };
        let extent = (hi - lo).max(Vec3A::ZERO);
        let mut cell = h / CELLS_PER_H;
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
    }

    /// Step 2: the cell of a point (clamped into the grid).
    #[inline]
    pub fn cell_key(&self, p: Vec3A) -> u32 {
        let [dx, dy, dz] = self.dims;
        let c = ((p - self.origin) / self.cell_m)
            .max(Vec3A::ZERO)
            .as_uvec3();
        let c = c.min(glam::UVec3::new(dx - 1, dy - 1, dz - 1));
        c.x + dx * (c.y + dy * c.z)
    }

    /// Step 3: a stable counting sort of the particles' cells `keys` (in input order). Sets
    /// [`rank`](Self::rank) (input index → slot) and the cell ranges.
    pub fn counting_sort(&mut self, keys: &[u32]) {
        let [dx, dy, dz] = self.dims;
        let ncells = (dx * dy * dz) as usize;
        self.cell_start.clear();
        self.cell_start.resize(ncells + 1, 0);
        for &k in keys {
            self.cell_start[k as usize + 1] += 1;
        }
        for c in 0..ncells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        // `rank` doubles as the running insertion point of each cell while it is filled.
        self.rank.clear();
        self.rank.reserve(keys.len());
        let next = &mut self.sorted_cell_scratch;
        next.clear();
        next.extend_from_slice(&self.cell_start[..ncells]);
        for &k in keys {
            let slot = next[k as usize];
            next[k as usize] += 1;
            self.rank.push(slot);
        }
        next.clear();
        next.shrink_to_fit();
    }

    /// Lends the per-slot cell buffer (emptied) to hold the keys of a sort.
    pub fn take_cell_buffer(&mut self) -> Vec<u32> {
        let mut v = std::mem::take(&mut self.sorted_cell);
        v.clear();
        v
    }

    /// Gives the buffer lent by [`take_cell_buffer`](Self::take_cell_buffer) back.
    pub fn return_cell_buffer(&mut self, buffer: Vec<u32>) {
        self.sorted_cell = buffer;
    }

    /// Step 4: the cell of every sorted slot, from the cell ranges.
    pub fn fill_sorted_cells(&mut self) {
        let n = *self.cell_start.last().unwrap_or(&0) as usize;
        self.sorted_cell.clear();
        self.sorted_cell.resize(n, 0);
        for c in 0..self.cell_start.len().saturating_sub(1) {
            let (a, b) = (self.cell_start[c] as usize, self.cell_start[c + 1] as usize);
            self.sorted_cell[a..b].fill(c as u32);
        }
    }

    /// Calls `f(range)` for the contiguous slot ranges (one per row in x) that cover the
    /// 3×3×3 cells around `cell`.
    #[inline]
    fn for_each_row_around(&self, cell: u32, mut f: impl FnMut(std::ops::Range<usize>)) {
        let [dx, dy, dz] = self.dims;
        let cx = cell % dx;
        let cy = (cell / dx) % dy;
        let cz = cell / (dx * dy);
        let x0 = cx.saturating_sub(REACH);
        let x1 = (cx + REACH).min(dx - 1);
        for z in cz.saturating_sub(REACH)..=(cz + REACH).min(dz - 1) {
            for y in cy.saturating_sub(REACH)..=(cy + REACH).min(dy - 1) {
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
    /// Particles of one cell share their 3×3×3-cell candidate set, so it is gathered once per
    /// cell into a contiguous scratch buffer; the distance test then runs branch-free over it.
    /// Chunks are built in parallel a wave at a time and appended in chunk order, so the
    /// transient memory is a few chunks, not a second copy of all the lists.
    pub fn build_neighbour_lists(&mut self, sorted_positions: &[Vec3A], h: f32) {
        let n = sorted_positions.len();
        let h2 = h * h;
        self.neighbour_start.clear();
        self.neighbour_start.reserve_exact(n + 1);
        self.neighbour_start.push(0);
        let mut lists = std::mem::take(&mut self.neighbours);
        let previous = lists.len();
        lists.clear();
        // About last step's size, so the lists rarely grow by doubling (up to 2× the memory).
        lists.reserve(previous + previous / 16);
        let chunks = n.div_ceil(CHUNK);
        let mut running = 0u32;
        for wave in (0..chunks).step_by(WAVE) {
            let parts: Vec<ChunkLists> = (wave..(wave + WAVE).min(chunks))
                .into_par_iter()
                .map(|chunk| {
                    let (counts, list) = self.chunk_lists(sorted_positions, h2, chunk);
                    let narrow = narrow_offsets(chunk * CHUNK, &counts, &list);
                    (counts, list, narrow)
                })
                .collect();
            for (chunk, (counts, list, narrow)) in (wave..).zip(parts) {
                match (&mut lists, narrow) {
                    (NeighbourStore::Narrow(v), Some(offsets)) => v.extend_from_slice(&offsets),
                    _ => {
                        // Rare: an offset does not fit in 16 bits; store absolute slots.
                        lists.widen(&self.neighbour_start);
                        if let NeighbourStore::Wide(v) = &mut lists {
                            v.extend_from_slice(&list);
                        }
                    }
                }
                for c in counts {
                    running += c;
                    self.neighbour_start.push(running);
                }
                let _ = chunk;
            }
        }
        lists.trim();
        self.neighbours = lists;
    }

    /// The lists of one chunk of sorted slots: (count per slot, neighbours in slot order).
    fn chunk_lists(
        &self,
        sorted_positions: &[Vec3A],
        h2: f32,
        chunk: usize,
    ) -> (Vec<u32>, Vec<u32>) {
        let n = sorted_positions.len();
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
    }

    /// Calls `f(j)` for every neighbour j (a sorted slot closer than h, itself excluded) of
    /// sorted slot `i`, in a fixed order.
    #[inline]
    pub fn for_each_neighbour(&self, i: usize, f: impl FnMut(usize)) {
        let a = self.neighbour_start[i] as usize;
        let b = self.neighbour_start[i + 1] as usize;
        self.neighbours.for_each(a..b, i, f);
    }

    /// The neighbours of sorted slot `i`, as a new vector (for tests and tools; the stages use
    /// [`for_each_neighbour`](Self::for_each_neighbour)).
    pub fn neighbours(&self, i: usize) -> Vec<u32> {
        let mut out = Vec::new();
        self.for_each_neighbour(i, |j| out.push(j as u32));
        out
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

    /// Calls `f(slot)` for every sorted slot within `radius` (≤ the cell size, so at least the
    /// support radius) of point `p`, which may be anywhere, inside the grid or not.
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
        debug_assert!(radius <= self.cell_m * REACH as f32 * 1.0001);
        let [dx, dy, dz] = self.dims;
        let g = (p - self.origin) / self.cell_m;
        // A point more than REACH cells outside the grid has no particle within REACH cells.
        let max = glam::Vec3A::new(dx as f32, dy as f32, dz as f32);
        let reach = REACH as f32;
        if g.cmplt(Vec3A::splat(-reach)).any() || g.cmpge(max + reach).any() {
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
            + self.rank.capacity()
            + self.sorted_cell.capacity()
            + self.cell_start.capacity()
            + self.neighbour_start.capacity())
            + self.neighbours.capacity_bytes()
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
            let mut got = grid.neighbours(i);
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
        // A lattice whose spacing is exactly the cell size h, plus points at half cells, so
        // many pairs sit exactly on borders and at distance exactly h (which is excluded).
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
    fn offsets_too_large_for_16_bits_switch_to_wide_slots() {
        // Three layers of 190 × 190 points, the first two in the first z row of cells, the
        // third in the next: a particle's neighbour across that border sits some 70,000 slots
        // away in the sorted order.
        let h = 0.1f32;
        let s = 0.09f32;
        let mut points = Vec::new();
        for z in [0.0, 0.099, 0.19] {
            for i in 0..190 {
                for j in 0..190 {
                    points.push(Vec3A::new(i as f32 * s, j as f32 * s, z));
                }
            }
        }
        let mut grid = NeighbourGrid::default();
        grid.sort(&points, h);
        let sorted: Vec<Vec3A> = grid.order.iter().map(|&i| points[i as usize]).collect();
        grid.build_neighbour_lists(&sorted, h);
        assert!(matches!(grid.neighbours, NeighbourStore::Wide(_)));
        for i in (0..sorted.len()).step_by(997) {
            let mut expected: Vec<u32> = (0..sorted.len())
                .filter(|&j| j != i && (sorted[j] - sorted[i]).length_squared() < h * h)
                .map(|j| j as u32)
                .collect();
            let mut got = grid.neighbours(i);
            expected.sort();
            got.sort();
            assert_eq!(got, expected, "slot {i}");
        }
    }

    #[test]
    fn empty_and_single_particle() {
        check_against_brute_force(vec![], 0.1);
        check_against_brute_force(vec![Vec3A::new(3.0, -2.0, 1.0)], 0.1);
    }
}
