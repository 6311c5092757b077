//! One channel's cells as a dirt model exchanges with them over a resolved footprint: the
//! surface density under it, a take and a deposit, each exactly conservative.
//!
//! [`DirtVolume::density_over_voxels`], [`DirtVolume::take_over_voxels`] and
//! [`DirtVolume::deposit_over_voxels`] are these on a volume's channel (and mark the written
//! bricks for the ledger); [`DirtExchange::run`](crate::DirtExchange::run) hands models a
//! [`ContactCells`], the same operations bound to their contact's footprint, for tiles of
//! contacts that run in parallel.

use std::marker::PhantomData;

use crate::footprint::{FootprintArea, VoxelFootprint, index_of_largest};

/// The amounts of one channel (kg per stored voxel), read and written through resolved
/// footprints. Models see them only through [`ContactCells`], bound to their contact's
/// footprint.
///
/// Made from the channel's values borrowed mutably. Inside this crate a copy may be handed to
/// each of several threads ([`ChannelCells::share`]) when the footprints each thread uses
/// never list the same voxel (the contact tiles guarantee it); every access is bounds-checked.
pub(crate) struct ChannelCells<'a> {
    ptr: *mut f64,
    len: usize,
    /// One voxel face, m² (the area of a voxel's surface where no area is stored).
    face_m2: f64,
    /// The store has a surface-area channel (then densities are over the footprint's area).
    has_area: bool,
    _data: PhantomData<&'a mut [f64]>,
}

// SAFETY: the cells are a `&mut [f64]` in all but name: sending or sharing them between
// threads is sound when no two threads touch the same index, which `share`'s contract and the
// contact tiles (footprints of concurrently processed tiles are disjoint) guarantee.
unsafe impl Send for ChannelCells<'_> {}
unsafe impl Sync for ChannelCells<'_> {}

impl<'a> ChannelCells<'a> {
    /// The cells of a channel's `values`, in a store of voxels `voxel_size_m` wide that has
    /// (`has_area`) or lacks a surface-area channel.
    pub(crate) fn new(values: &'a mut [f64], voxel_size_m: f32, has_area: bool) -> Self {
        Self {
            ptr: values.as_mut_ptr(),
            len: values.len(),
            face_m2: f64::from(voxel_size_m).powi(2),
            has_area,
            _data: PhantomData,
        }
    }

    /// Another handle on the same cells.
    ///
    /// # Safety
    /// While both are used, no index may be accessed through more than one of them.
    pub(crate) unsafe fn share(&self) -> Self {
        Self {
            ptr: self.ptr,
            len: self.len,
            face_m2: self.face_m2,
            has_area: self.has_area,
            _data: PhantomData,
        }
    }

    #[inline]
    fn get(&self, s: usize) -> f64 {
        assert!(s < self.len, "cell {s} of {}", self.len);
        // SAFETY: in bounds; no other handle touches `s` (see `share`).
        unsafe { *self.ptr.add(s) }
    }

    #[inline]
    fn set(&mut self, s: usize, v: f64) {
        assert!(s < self.len, "cell {s} of {}", self.len);
        // SAFETY: in bounds; no other handle touches `s` (see `share`).
        unsafe { *self.ptr.add(s) = v }
    }

    /// Surface density under `fp`, kg/m²: its weighted dirt over its weighted surface area
    /// (read when it was resolved); without an area channel, over voxel faces. 0 where the
    /// footprint sees less than a hundredth of a voxel face on average (no surface).
    pub(crate) fn density_kg_m2(&self, fp: &VoxelFootprint) -> f64 {
        if fp.total_weight <= 0.0 {
            return 0.0;
        }
        let m: f64 = fp.voxels.iter().map(|&(s, w)| w * self.get(s)).sum();
        if self.has_area {
            let a = fp.area.as_ref().map_or(0.0, |a| a.sum_m2);
            if a > 0.01 * self.face_m2 * fp.total_weight {
                m / a
            } else {
                0.0
            }
        } else {
            m / (self.face_m2 * fp.total_weight)
        }
    }

    /// Takes up to `want_kg` from under `fp`: every voxel gives the same fraction of its
    /// dust times its weight over the peak weight (so the dust goes evenly, never more than
    /// a voxel holds, and at most what lies under the footprint's centre line is taken in one
    /// step). Returns exactly what left the voxels, kg.
    pub(crate) fn take(&mut self, fp: &VoxelFootprint, want_kg: f64) -> f64 {
        if !(want_kg.is_finite() && want_kg > 0.0) || fp.peak <= 0.0 {
            return 0.0;
        }
        let available: f64 = fp
            .voxels
            .iter()
            .map(|&(s, w)| w / fp.peak * self.get(s).max(0.0))
            .sum();
        if !(available > 0.0 && available.is_finite()) {
            return 0.0;
        }
        let f = (want_kg / available).min(1.0);
        let mut taken = 0.0;
        for &(s, w) in &fp.voxels {
            let before = self.get(s);
            if before <= 0.0 {
                continue;
            }
            let part = (f * w / fp.peak * before).min(before);
            let after = before - part;
            self.set(s, after);
            // Count what actually left the voxel (after rounding), so the books balance.
            taken += before - after;
        }
        taken
    }

    /// Deposits `kg` under `fp`, each voxel in proportion to its weight times its surface
    /// area (an even layer in kg/m², shaped by the profile); by the weights alone where the
    /// footprint carries no area or its voxels see none. Returns what was added, kg: 0 for a
    /// bad amount or when no voxel is listed.
    pub(crate) fn deposit(&mut self, fp: &VoxelFootprint, kg: f64) -> f64 {
        self.deposit_shared(fp, fp.area.as_ref(), kg)
    }

    /// [`ChannelCells::deposit`] with the area given apart (`None`: by the weights).
    pub(crate) fn deposit_shared(
        &mut self,
        fp: &VoxelFootprint,
        area: Option<&FootprintArea>,
        kg: f64,
    ) -> f64 {
        if !(kg.is_finite() && kg > 0.0) || fp.is_empty() {
            return 0.0;
        }
        let by_area = area.filter(|a| a.sum_m2 > 0.0);
        let (sum, big) = match by_area {
            Some(a) => (a.sum_m2, a.largest),
            None => (
                fp.voxels.iter().map(|v| v.1).sum(),
                index_of_largest(fp.voxels.iter().map(|v| v.1)),
            ),
        };
        if !(sum > 0.0 && sum.is_finite()) {
            return 0.0;
        }
        let share = |j: usize| by_area.map_or(fp.voxels[j].1, |a| a.weighted_m2[j]);
        // The largest part is what is left, so the parts add up to `kg` (to one rounding)
        // and none is negative.
        let mut put = 0.0;
        for (j, &(s, _)) in fp.voxels.iter().enumerate() {
            if j != big {
                let part = kg * share(j) / sum;
                self.set(s, self.get(s) + part);
                put += part;
            }
        }
        let (s, _) = fp.voxels[big];
        let part = (kg - put).max(0.0);
        self.set(s, self.get(s) + part);
        put + part
    }
}

/// One contact's footprint on one channel: what a dirt model's exchange may read and write
/// ([`DirtExchange::run`](crate::DirtExchange::run)). It reaches only the voxels under that
/// footprint, which is what lets contacts of different tiles run at the same time.
pub struct ContactCells<'c, 'a> {
    cells: &'c mut ChannelCells<'a>,
    footprint: &'c VoxelFootprint,
}

impl<'c, 'a> ContactCells<'c, 'a> {
    pub(crate) fn new(cells: &'c mut ChannelCells<'a>, footprint: &'c VoxelFootprint) -> Self {
        Self { cells, footprint }
    }

    /// The contact's footprint on the store.
    pub fn footprint(&self) -> &VoxelFootprint {
        self.footprint
    }

    /// Surface density under the footprint, kg/m²: its weighted dirt over its weighted surface
    /// area; without an area channel, over voxel faces; 0 where it sees no surface.
    pub fn density_kg_m2(&self) -> f64 {
        self.cells.density_kg_m2(self.footprint)
    }

    /// Takes up to `want_kg` from under the footprint, evenly (every voxel gives the same
    /// fraction of its dust times its weight over the peak weight). Returns exactly what left
    /// the voxels, kg.
    pub fn take(&mut self, want_kg: f64) -> f64 {
        self.cells.take(self.footprint, want_kg)
    }

    /// Deposits `kg` under the footprint, by weight times surface area (an even layer in
    /// kg/m²). Returns what was added, kg: less than `kg` only where the footprint lists no
    /// stored voxel.
    pub fn deposit(&mut self, kg: f64) -> f64 {
        self.cells.deposit(self.footprint, kg)
    }
}
