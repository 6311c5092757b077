//! The sparse layout behind [`DirtVolume`](crate::DirtVolume): voxels stored in bricks of
//! [`BRICK`]³, allocated only where the surface is.
//!
//! Written by hand (`cargo info`, 2026-12-17): `vdb-rs` 0.6 is built around reading OpenVDB
//! files into its own f32/half trees, `building-blocks` 0.7.1 (archived by its author) is a
//! chunk map for meshing with hashed chunks, `ilattice` is lattice maths only. We need three
//! things: a dense brick table (one `u32` per brick, a lookup is one load), bricks in the order
//! they were allocated (so sums and files have a fixed, thread-independent order), and f64
//! channels laid out brick after brick.
//!
//! A brick of 4³ voxels: at a quarter of the particle spacing a brick is one spacing wide, so a
//! surface allocates a band one or two bricks thick; 8³ bricks would hold mostly empty voxels
//! (measured on the facade: see the README's dirt-store section).

use glam::UVec3;

/// Voxels along each edge of a brick.
pub const BRICK: u32 = 4;
/// Voxels in a brick.
pub const BRICK_VOXELS: usize = (BRICK * BRICK * BRICK) as usize;
/// The brick table's entry for a brick that is not allocated.
const NONE: u32 = u32::MAX;

/// Which bricks of a grid are allocated, and where each one's voxels are stored.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Bricks {
    /// Bricks along x, y and z (the voxel dims over [`BRICK`], rounded up).
    grid: UVec3,
    /// Per brick of the grid (x fastest): its slot in `coords`, or `NONE`.
    table: Vec<u32>,
    /// The allocated bricks' coordinates (in bricks), in allocation order.
    coords: Vec<UVec3>,
}

impl Bricks {
    /// No brick allocated, over a grid of `dims` voxels.
    pub fn new(dims: UVec3) -> Self {
        let grid = (dims.saturating_add(UVec3::splat(BRICK - 1)) / BRICK).max(UVec3::ONE);
        let n = grid.x as usize * grid.y as usize * grid.z as usize;
        Self {
            grid,
            table: vec![NONE; n],
            coords: Vec::new(),
        }
    }

    /// The allocated bricks `coords` (in bricks, in storage order) over `dims` voxels; an error
    /// names the first brick that is outside the grid or listed twice.
    pub fn from_coords(dims: UVec3, coords: Vec<UVec3>) -> Result<Self, String> {
        let mut b = Self::new(dims);
        for (slot, &c) in coords.iter().enumerate() {
            if c.cmpge(b.grid).any() {
                return Err(format!(
                    "brick {slot} at {c} is outside the grid {}",
                    b.grid
                ));
            }
            let t = b.table_index(c);
            if b.table[t] != NONE {
                return Err(format!("brick {slot} at {c} is listed twice"));
            }
            b.table[t] = slot as u32;
        }
        b.coords = coords;
        Ok(b)
    }

    fn table_index(&self, brick: UVec3) -> usize {
        brick.x as usize
            + self.grid.x as usize * (brick.y as usize + self.grid.y as usize * brick.z as usize)
    }

    /// Number of allocated bricks.
    pub fn len(&self) -> usize {
        self.coords.len()
    }

    /// The allocated bricks' coordinates (in bricks), in storage order.
    pub fn coords(&self) -> &[UVec3] {
        &self.coords
    }

    /// Bytes of the table and the brick list.
    pub fn memory_bytes(&self) -> u64 {
        (self.table.len() * 4 + self.coords.len() * 12) as u64
    }

    /// The storage index of voxel `v` (voxel coordinates inside the grid), if its brick is
    /// allocated.
    #[inline]
    pub fn slot(&self, v: UVec3) -> Option<usize> {
        let b = v / BRICK;
        if b.cmpge(self.grid).any() {
            return None;
        }
        let s = self.table[self.table_index(b)];
        (s != NONE).then(|| s as usize * BRICK_VOXELS + local(v))
    }

    /// The storage index of voxel `v` and whether its brick was added now (then every channel
    /// must grow by [`BRICK_VOXELS`] zeros); `None` outside the grid.
    pub fn slot_or_allocate(&mut self, v: UVec3) -> Option<(usize, bool)> {
        let b = v / BRICK;
        if b.cmpge(self.grid).any() {
            return None;
        }
        let t = self.table_index(b);
        let mut added = false;
        if self.table[t] == NONE {
            self.table[t] = self.coords.len() as u32;
            self.coords.push(b);
            added = true;
        }
        Some((self.table[t] as usize * BRICK_VOXELS + local(v), added))
    }

    /// Bricks along x, y and z.
    pub fn grid(&self) -> UVec3 {
        self.grid
    }

    /// The storage slot (in bricks) of brick `b` (in bricks), if it is allocated.
    #[inline]
    pub fn brick_slot(&self, b: UVec3) -> Option<usize> {
        if b.cmpge(self.grid).any() {
            return None;
        }
        let s = self.table[self.table_index(b)];
        (s != NONE).then_some(s as usize)
    }

    /// The voxel at storage index `slot`.
    pub fn voxel(&self, slot: usize) -> UVec3 {
        let (b, l) = (slot / BRICK_VOXELS, (slot % BRICK_VOXELS) as u32);
        self.coords[b] * BRICK + UVec3::new(l % BRICK, (l / BRICK) % BRICK, l / (BRICK * BRICK))
    }
}

/// A voxel's index inside its brick (x fastest).
#[inline]
pub(crate) fn local(v: UVec3) -> usize {
    let l = v % BRICK;
    (l.x + BRICK * (l.y + BRICK * l.z)) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_round_trip_and_allocation_is_in_order() {
        let mut b = Bricks::new(UVec3::new(10, 9, 5));
        assert_eq!(b.slot(UVec3::new(3, 3, 3)), None);
        let (s, added) = b.slot_or_allocate(UVec3::new(9, 8, 4)).unwrap();
        assert!(added && b.voxel(s) == UVec3::new(9, 8, 4));
        let (t, added) = b.slot_or_allocate(UVec3::new(1, 2, 3)).unwrap();
        assert!(added && t >= BRICK_VOXELS && b.voxel(t) == UVec3::new(1, 2, 3));
        assert_eq!(b.slot_or_allocate(UVec3::ZERO), Some((BRICK_VOXELS, false)));
        assert_eq!(b.slot_or_allocate(UVec3::new(12, 0, 0)), None);
        assert_eq!(b.coords(), &[UVec3::new(2, 2, 1), UVec3::ZERO]);
        let c = Bricks::from_coords(UVec3::new(10, 9, 5), b.coords().to_vec()).unwrap();
        assert_eq!(c, b);
        assert!(Bricks::from_coords(UVec3::new(10, 9, 5), vec![UVec3::new(3, 0, 0)]).is_err());
        assert!(Bricks::from_coords(UVec3::new(10, 9, 5), vec![UVec3::ZERO; 2]).is_err());
    }
}
