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
//! particle of a half cell does not. The neighbour lists (one set per chunk of slots, kept
//! between steps) are built once per step in parallel and shared by the density and force stages.

use bevy_ecs::resource::Resource;
use glam::Vec3A;
use rayon::prelude::*;

/// Particles per parallel work item. Fixed, so results do not depend on the thread count.
const CHUNK: usize = 2048;

/// Cells per support radius: the cell edge is at least h / CELLS_PER_H (see the module docs).
const CELLS_PER_H: f32 = 1.0;

/// Cells searched on each side of a particle's own cell.
const REACH: u32 = 1;

/// The neighbour lists of one chunk of [`CHUNK`] sorted slots, kept from step to step so that
/// rebuilding them allocates nothing once they have grown (building into fresh per-chunk
/// vectors, then copying them into one list, cost a page fault per 4 KiB every step).
///
/// Neighbours are stored as offsets from the particle's own slot: 16 bits each while every
/// offset of the chunk fits (the usual case: neighbours sit within two cell layers in the
/// sorted order), absolute 32-bit slots otherwise. Halves the largest per-particle buffer
/// (about 120 → 60 bytes).
#[derive(Debug, Clone, Default)]
struct ChunkLists {
    /// List start of each slot of the chunk (relative to the chunk's lists); one extra entry.
    starts: Vec<u32>,
    /// 16-bit offsets from the slot, while `wide` is off.
    narrow: Vec<i16>,
    /// Absolute slots, once an offset of this chunk did not fit in 16 bits.
    wide: Vec<u32>,
    is_wide: bool,
}

impl ChunkLists {
    fn clear(&mut self) {
        self.starts.clear();
        self.starts.push(0);
        self.narrow.clear();
        self.wide.clear();
        self.is_wide = false;
    }

    fn len(&self) -> usize {
        *self.starts.last().unwrap_or(&0) as usize
    }

    /// Appends the neighbours `hits` (ascending absolute slots) of slot `i`.
    #[inline]
    fn push(&mut self, i: usize, hits: &[u32]) {
        if let (false, Some(&lo), Some(&hi)) = (self.is_wide, hits.iter().min(), hits.iter().max())
        {
            let fits = i - (lo as usize).min(i) <= -(i16::MIN as isize) as usize
                && (hi as usize).saturating_sub(i) <= i16::MAX as usize;
            if !fits {
                self.widen(i);
            }
        }
        if self.is_wide {
            self.wide.extend_from_slice(hits);
        } else {
            self.narrow
                .extend(hits.iter().map(|&j| (j as isize - i as isize) as i16));
        }
        self.starts
            .push(self.starts.last().unwrap_or(&0) + hits.len() as u32);
    }

    /// Rare: switches this chunk to absolute slots; `next` is the slot about to be pushed, so
    /// the slots stored so far are `next - (starts.len() - 1) .. next`.
    fn widen(&mut self, next: usize) {
        let first = next - (self.starts.len() - 1);
        self.wide.clear();
        for (k, w) in self.starts.windows(2).enumerate() {
            let slot = (first + k) as isize;
            let r = w[0] as usize..w[1] as usize;
            self.wide
                .extend(self.narrow[r].iter().map(|&o| (slot + o as isize) as u32));
        }
        self.narrow.clear();
        self.is_wide = true;
    }

    /// Gives back capacity beyond a quarter more than the length.
    fn trim(&mut self) {
        fn trim<T>(v: &mut Vec<T>) {
            if v.capacity() > v.len() + v.len() / 4 + 1024 {
                v.shrink_to(v.len() + v.len() / 16);
            }
        }
        trim(&mut self.narrow);
        trim(&mut self.wide);
    }

    fn capacity_bytes(&self) -> usize {
        4 * self.starts.capacity() + 2 * self.narrow.capacity() + 4 * self.wide.capacity()
    }

    /// Calls `f(j)` for the neighbours of slot `i`, which is slot `local` of this chunk.
    #[inline]
    fn for_each(&self, local: usize, i: usize, mut f: impl FnMut(usize)) {
        let range = self.starts[local] as usize..self.starts[local + 1] as usize;
        if self.is_wide {
            for &j in &self.wide[range] {
                f(j as usize);
            }
        } else {
            for &o in &self.narrow[range] {
                f((i as isize + o as isize) as usize);
            }
        }
    }
}

/// The candidate neighbours of one cell (the particles of the 3×3×3 cells around it), as
/// separate x, y, z arrays, so that the distance test vectorises over candidates (measured only
/// together with [`ChunkLists`]: the README's issue-14 figures).
#[derive(Default)]
struct Candidates {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    slot: Vec<u32>,
    /// Squared distances to the current particle, then the slots within h.
    r2: Vec<f32>,
    hits: Vec<u32>,
}

impl Candidates {
    fn clear(&mut self) {
        self.x.clear();
        self.y.clear();
        self.z.clear();
        self.slot.clear();
    }

    fn extend(&mut self, sorted_positions: &[Vec3A], rows: std::ops::Range<usize>) {
        let p = &sorted_positions[rows.clone()];
        self.x.extend(p.iter().map(|p| p.x));
        self.y.extend(p.iter().map(|p| p.y));
        self.z.extend(p.iter().map(|p| p.z));
        self.slot.extend(rows.map(|j| j as u32));
    }

    /// The candidates closer than √`h2` to `p`, slot `i` itself left out, in candidate order.
    #[inline]
    fn within(&mut self, p: Vec3A, h2: f32, i: usize) -> &[u32] {
        let m = self.slot.len();
        self.r2.resize(m, 0.0);
        self.hits.resize(m, 0);
        let (x, y, z) = (&self.x[..m], &self.y[..m], &self.z[..m]);
        // Vectorised: no branch, no dependence between candidates.
        for (k, r2) in self.r2.iter_mut().enumerate() {
            let (dx, dy, dz) = (x[k] - p.x, y[k] - p.y, z[k] - p.z);
            *r2 = dx * dx + dy * dy + dz * dz;
        }
        let mut c = 0usize;
        for (&r2, &j) in self.r2.iter().zip(&self.slot) {
            self.hits[c] = j;
            c += ((r2 < h2) & (j as usize != i)) as usize;
        }
        &self.hits[..c]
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
    /// The other per-slot buffer: the keys of the last sort, reused by the next.
    sorted_cell_scratch: Vec<u32>,
    /// The cell of each sorted slot.
    sorted_cell: Vec<u32>,
    /// First sorted slot of each cell; one extra entry at the end.
    cell_start: Vec<u32>,
    /// The neighbour lists, chunk `c` holding those of sorted slots `c·CHUNK ..`.
    chunks: Vec<ChunkLists>,
    /// Sorted slots with a neighbour list.
    listed: usize,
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
        // `cell_start[c]` doubles as the running insertion point of cell c while the ranks are
        // handed out; afterwards it holds the start of cell c + 1, so it is shifted back by one
        // cell (no per-step scratch as large as the grid: the grid spans the particles' box,
        // hundreds of thousands of cells for a few thousand raindrops).
        self.rank.clear();
        self.rank.reserve(keys.len());
        for &k in keys {
            let slot = self.cell_start[k as usize];
            self.cell_start[k as usize] += 1;
            self.rank.push(slot);
        }
        self.cell_start.copy_within(0..ncells, 1);
        self.cell_start[0] = 0;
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

    /// Step 4: the cell of every sorted slot. The per-slot buffer must hold the sort's keys in
    /// input order (as both sorts leave it); each key moves to its slot (one pass over the
    /// particles, not over the grid's cells).
    pub fn fill_sorted_cells(&mut self) {
        let keys = std::mem::take(&mut self.sorted_cell);
        debug_assert_eq!(keys.len(), self.rank.len());
        let mut out = std::mem::take(&mut self.sorted_cell_scratch);
        out.clear();
        out.resize(keys.len(), 0);
        for (&k, &slot) in keys.iter().zip(&self.rank) {
            out[slot as usize] = k;
        }
        self.sorted_cell = out;
        self.sorted_cell_scratch = keys;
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
    /// Each chunk of slots is built in parallel into its own `ChunkLists`, kept between steps.
    pub fn build_neighbour_lists(&mut self, sorted_positions: &[Vec3A], h: f32) {
        let n = sorted_positions.len();
        let h2 = h * h;
        let mut chunks = std::mem::take(&mut self.chunks);
        chunks.resize_with(n.div_ceil(CHUNK), ChunkLists::default);
        chunks.par_iter_mut().enumerate().for_each(|(c, lists)| {
            self.chunk_lists(sorted_positions, h2, c, lists);
            lists.trim();
        });
        self.chunks = chunks;
        self.listed = n;
    }

    /// Fills `lists` with the lists of chunk `chunk` of sorted slots.
    fn chunk_lists(
        &self,
        sorted_positions: &[Vec3A],
        h2: f32,
        chunk: usize,
        lists: &mut ChunkLists,
    ) {
        let n = sorted_positions.len();
        let range = chunk * CHUNK..((chunk + 1) * CHUNK).min(n);
        lists.clear();
        let mut cand = Candidates::default();
        let mut current_cell = u32::MAX;
        for i in range {
            let cell = self.sorted_cell[i];
            if cell != current_cell {
                current_cell = cell;
                cand.clear();
                self.for_each_row_around(cell, |rows| cand.extend(sorted_positions, rows));
            }
            lists.push(i, cand.within(sorted_positions[i], h2, i));
        }
    }

    /// Calls `f(j)` for every neighbour j (a sorted slot closer than h, itself excluded) of
    /// sorted slot `i`, in a fixed order.
    #[inline]
    pub fn for_each_neighbour(&self, i: usize, f: impl FnMut(usize)) {
        self.chunks[i / CHUNK].for_each(i % CHUNK, i, f);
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
        self.listed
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
            let total: usize = self.chunks[..self.listed.div_ceil(CHUNK)]
                .iter()
                .map(ChunkLists::len)
                .sum();
            total as f64 / self.len() as f64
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
            + self.cell_start.capacity())
            + self
                .chunks
                .iter()
                .map(ChunkLists::capacity_bytes)
                .sum::<usize>()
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
        assert!(grid.chunks.iter().any(|c| c.is_wide));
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
