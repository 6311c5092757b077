//! The `DirtVolume`: a sparse voxel grid of dirt amounts around one object's surface.

use bevy_ecs::component::Component;
use glam::{UVec3, Vec3};

use crate::brick_sums::BrickSums;
use crate::bricks::Bricks;
pub use crate::bricks::{BRICK, BRICK_VOXELS};
use crate::mesh_samples::ExposedSurface;

/// One named dirt kind stored in a volume (for example `"insoluble"` or `"soluble"`).
#[derive(Clone, Debug, PartialEq)]
pub struct DirtChannel {
    /// The dirt kind's name, unique within a volume.
    pub name: String,
    /// Amount of dirt per stored voxel, kilograms, [`BRICK_VOXELS`] values per allocated
    /// brick in the volume's brick order (read it through the volume's accessors).
    pub(crate) amount_kg: Vec<f64>,
}

impl DirtChannel {
    /// The stored amounts, kg, brick after brick in allocation order (for sums and bitwise
    /// comparisons; [`DirtVolume::voxel_kg`] reads one voxel).
    pub fn stored_kg(&self) -> &[f64] {
        &self.amount_kg
    }
}

/// The dirt around an object's surface: a sparse voxel grid, one channel per dirt kind.
///
/// Voxel `(i, j, k)` has its centre at `origin + (i + 0.5, j + 0.5, k + 0.5) * voxel_size_m`.
/// Only bricks of [`BRICK`]³ voxels that something was written to are stored (the surface
/// band: the area channel is splatted first, from the surface samples); a voxel outside them
/// reads 0. Amounts are f64 so that conservation accounting holds to 1e-6 over long runs.
#[derive(Component, Clone, Debug)]
pub struct DirtVolume {
    /// The corner of voxel (0, 0, 0), metres.
    pub origin: Vec3,
    /// The edge length of one cubic voxel, metres.
    pub voxel_size_m: f32,
    /// Voxels along x, y and z.
    pub dims: UVec3,
    pub(crate) bricks: Bricks,
    pub(crate) channels: Vec<DirtChannel>,
    /// Each brick's sums, for the ledger's recount (a cache: not part of the store's value).
    pub(crate) sums: BrickSums,
}

impl PartialEq for DirtVolume {
    fn eq(&self, o: &Self) -> bool {
        (self.origin, self.voxel_size_m, self.dims) == (o.origin, o.voxel_size_m, o.dims)
            && self.bricks == o.bricks
            && self.channels == o.channels
    }
}

/// A stencil: up to eight stored voxels (storage index, weight), unallocated corners left out.
pub(crate) type Stencil = ([(usize, f64); 8], usize);

impl DirtVolume {
    /// An empty volume (no channels, no bricks) covering `[min, max]` with cubic voxels of
    /// `voxel_size_m`.
    pub fn covering(min: Vec3, max: Vec3, voxel_size_m: f32) -> Self {
        let extent = (max - min).max(Vec3::splat(voxel_size_m));
        let dims = (extent / voxel_size_m).ceil().as_uvec3().max(UVec3::ONE);
        Self {
            origin: min,
            voxel_size_m,
            dims,
            bricks: Bricks::new(dims),
            channels: Vec::new(),
            sums: BrickSums::default(),
        }
    }

    /// A volume with the given layout, allocated bricks (brick coordinates, in storage order)
    /// and channels (`(name, amounts)`, [`BRICK_VOXELS`] values per brick): what a file holds.
    /// An error says what does not fit.
    pub fn from_parts(
        origin: Vec3,
        voxel_size_m: f32,
        dims: UVec3,
        bricks: Vec<UVec3>,
        channels: Vec<(String, Vec<f64>)>,
    ) -> Result<Self, String> {
        let bricks = Bricks::from_coords(dims, bricks)?;
        let n = bricks.len() * BRICK_VOXELS;
        let mut out = Vec::with_capacity(channels.len());
        for (name, amount_kg) in channels {
            if amount_kg.len() != n {
                return Err(format!(
                    "channel '{name}' has {} values, {} bricks need {n}",
                    amount_kg.len(),
                    bricks.len()
                ));
            }
            out.push(DirtChannel { name, amount_kg });
        }
        Ok(Self {
            origin,
            voxel_size_m,
            dims,
            sums: BrickSums::new(out.len(), bricks.len()),
            bricks,
            channels: out,
        })
    }

    /// Number of voxels of the grid (stored or not).
    pub fn voxel_count(&self) -> usize {
        (self.dims.x as usize) * (self.dims.y as usize) * (self.dims.z as usize)
    }

    /// The allocated bricks (brick coordinates; voxel `brick * BRICK + (i, j, k)`), in storage
    /// order.
    pub fn bricks(&self) -> &[UVec3] {
        self.bricks.coords()
    }

    /// The channels, in order (their names and stored amounts).
    pub fn channels(&self) -> &[DirtChannel] {
        &self.channels
    }

    /// The centre of voxel `(i, j, k)`, metres.
    pub fn voxel_centre(&self, i: u32, j: u32, k: u32) -> Vec3 {
        self.origin + (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * self.voxel_size_m
    }

    /// The amount of `channel` in voxel `v`, kg (0 outside the stored bricks or the grid).
    pub fn voxel_kg(&self, channel: usize, v: UVec3) -> f64 {
        if v.cmpge(self.dims).any() {
            return 0.0;
        }
        match (self.channels.get(channel), self.bricks.slot(v)) {
            (Some(c), Some(s)) => c.amount_kg[s],
            _ => 0.0,
        }
    }

    /// Sets the amount of `channel` in voxel `v` to `kg`, allocating its brick. Ignored for a
    /// voxel outside the grid or a missing channel (for tests and tools that fill a field by
    /// hand; physics adds and takes through the stencil).
    pub fn set_voxel_kg(&mut self, channel: usize, v: UVec3, kg: f64) {
        if v.cmpge(self.dims).any() || channel >= self.channels.len() {
            return;
        }
        if let Some(s) = self.slot_or_allocate(v) {
            self.channels[channel].amount_kg[s] = kg;
            self.sums.mark(channel, s);
        }
    }

    /// Every stored voxel of the grid and its amount of `channel`, kg, in storage order.
    pub fn stored_voxels(&self, channel: usize) -> impl Iterator<Item = (UVec3, f64)> + '_ {
        let data = self
            .channels
            .get(channel)
            .map_or(&[][..], |c| &c.amount_kg[..]);
        data.iter().enumerate().filter_map(move |(s, &kg)| {
            let v = self.bricks.voxel(s);
            v.cmplt(self.dims).all().then_some((v, kg))
        })
    }

    /// The storage index of voxel `v`, if it is inside the grid and its brick is stored.
    #[inline]
    pub(crate) fn stored_slot(&self, v: UVec3) -> Option<usize> {
        if v.cmpge(self.dims).any() {
            return None;
        }
        self.bricks.slot(v)
    }

    /// The storage index of voxel `v`, allocating its brick (`None` outside the grid).
    pub(crate) fn allocated_slot(&mut self, v: UVec3) -> Option<usize> {
        if v.cmpge(self.dims).any() {
            return None;
        }
        self.slot_or_allocate(v)
    }

    /// The centre of the voxel at storage index `slot`, metres.
    pub fn voxel_centre_of_slot(&self, slot: usize) -> Vec3 {
        let v = self.bricks.voxel(slot);
        self.voxel_centre(v.x, v.y, v.z)
    }

    fn slot_or_allocate(&mut self, v: UVec3) -> Option<usize> {
        let (s, added) = self.bricks.slot_or_allocate(v)?;
        if added {
            for c in &mut self.channels {
                c.amount_kg.resize(c.amount_kg.len() + BRICK_VOXELS, 0.0);
            }
            self.sums.add_brick();
        }
        Some(s)
    }

    /// The channel index of dirt kind `name`, adding a zeroed channel if it is new.
    pub fn ensure_channel(&mut self, name: &str) -> usize {
        if let Some(c) = self.channel_index(name) {
            return c;
        }
        self.channels.push(DirtChannel {
            name: name.to_string(),
            amount_kg: vec![0.0; self.bricks.len() * BRICK_VOXELS],
        });
        self.sums.add_channel();
        self.channels.len() - 1
    }

    /// The channel index of dirt kind `name`, if present.
    pub fn channel_index(&self, name: &str) -> Option<usize> {
        self.channels.iter().position(|c| c.name == name)
    }

    /// The channel of dirt kind `name`, if present.
    pub fn channel(&self, name: &str) -> Option<&DirtChannel> {
        self.channels.iter().find(|c| c.name == name)
    }

    /// Bytes the store holds for this object: every channel's stored amounts (dirt kinds and
    /// the surface area), 8 bytes a stored voxel each, plus the brick table.
    pub fn memory_bytes(&self) -> u64 {
        self.channels
            .iter()
            .map(|c| (c.amount_kg.len() * std::mem::size_of::<f64>()) as u64)
            .sum::<u64>()
            + self.bricks.memory_bytes()
    }

    /// Total amount in a channel, kilograms: each stored brick's sum (kept from the last
    /// [`DirtVolume::refresh_sums`] for bricks not written since), summed in storage order,
    /// so the result does not depend on the threads nor on when sums were refreshed.
    pub fn total_kg(&self, channel: usize) -> f64 {
        self.channels
            .get(channel)
            .map_or(0.0, |c| self.sums.total(channel, &c.amount_kg))
    }

    /// Takes the sums of the bricks written since the last call (the ledger calls it every
    /// step, so [`DirtVolume::total_kg`] reads the store's bricks written in that step only).
    pub fn refresh_sums(&mut self) {
        let data: Vec<&[f64]> = self.channels.iter().map(|c| &c.amount_kg[..]).collect();
        self.sums.refresh(&data);
    }

    /// The eight voxels around `p` (clamped to the grid) and their trilinear weights.
    pub(crate) fn corners(&self, p: Vec3) -> [(UVec3, f64); 8] {
        let g = (p - self.origin) / self.voxel_size_m - 0.5;
        let max = (self.dims.as_vec3() - 1.0).max(Vec3::ZERO);
        let g = g.clamp(Vec3::ZERO, max);
        let base = g
            .floor()
            .as_uvec3()
            .min(self.dims.saturating_sub(UVec3::ONE));
        let f = g - base.as_vec3();
        let mut out = [(UVec3::ZERO, 0f64); 8];
        for (n, slot) in out.iter_mut().enumerate() {
            let o = UVec3::new((n & 1) as u32, ((n >> 1) & 1) as u32, ((n >> 2) & 1) as u32);
            let c = (base + o).min(self.dims - 1);
            let w = (if o.x == 1 { f.x } else { 1.0 - f.x })
                * (if o.y == 1 { f.y } else { 1.0 - f.y })
                * (if o.z == 1 { f.z } else { 1.0 - f.z });
            *slot = (c, w as f64);
        }
        out
    }

    /// The stored voxels of the trilinear stencil at `p` and their weights (corners whose
    /// brick is not allocated hold nothing and are left out). Used to sample and to take.
    pub(crate) fn stencil(&self, p: Vec3) -> Stencil {
        let mut out = [(0usize, 0f64); 8];
        let mut n = 0;
        for (c, w) in self.corners(p) {
            if let Some(s) = self.bricks.slot(c) {
                out[n] = (s, w);
                n += 1;
            }
        }
        (out, n)
    }

    /// As [`DirtVolume::stencil`], allocating the bricks of the corners with a weight (used to
    /// deposit, so a deposit always lands whole).
    fn stencil_allocating(&mut self, p: Vec3) -> Stencil {
        let mut out = [(0usize, 0f64); 8];
        let mut n = 0;
        for (c, w) in self.corners(p) {
            if w > 0.0
                && let Some(s) = self.slot_or_allocate(c)
            {
                out[n] = (s, w);
                n += 1;
            }
        }
        (out, n)
    }

    /// Trilinearly interpolated amount of `channel` at point `p`, kilograms per voxel.
    pub fn sample(&self, channel: usize, p: Vec3) -> f64 {
        let Some(c) = self.channels.get(channel) else {
            return 0.0;
        };
        let (st, n) = self.stencil(p);
        st[..n].iter().map(|&(i, w)| c.amount_kg[i] * w).sum()
    }
}

/// Why a volume could not be laid out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VolumeError {
    /// The voxel size is not a positive finite number.
    #[error("dirt volume: voxel size must be positive and finite, got {0} m")]
    BadVoxelSize(f32),
    /// The box is empty or not finite (an empty mesh, NaN coordinates).
    #[error("dirt volume: bounds are empty or not finite ({min:?} .. {max:?})")]
    BadBounds {
        /// Minimum corner, metres.
        min: Vec3,
        /// Maximum corner, metres.
        max: Vec3,
    },
    /// The grid would hold more than [`DirtVolume::MAX_VOXELS`] voxels.
    #[error("dirt volume: {0} voxels is too many (at most {max}); use larger voxels", max = DirtVolume::MAX_VOXELS)]
    TooManyVoxels(u64),
}

impl DirtVolume {
    /// The most voxels a volume built by [`DirtVolume::around_box`] may have (2 G: its brick
    /// table is then 128 MB; only the bricks over the surface hold amounts), so a typo in the
    /// voxel size cannot exhaust memory.
    pub const MAX_VOXELS: u64 = 2 << 30;

    /// A volume around the box `[min, max]` grown by `margin_m` on every side, with cubic voxels
    /// of `voxel_size_m` (use at most the SDF's cell size so the volume is at least as fine).
    pub fn around_box(
        min: Vec3,
        max: Vec3,
        margin_m: f32,
        voxel_size_m: f32,
    ) -> Result<Self, VolumeError> {
        if !(voxel_size_m.is_finite() && voxel_size_m > 0.0) {
            return Err(VolumeError::BadVoxelSize(voxel_size_m));
        }
        let margin = if margin_m.is_finite() {
            margin_m.abs()
        } else {
            0.0
        };
        let (lo, hi) = (min - margin, max + margin);
        if !(lo.is_finite() && hi.is_finite()) || hi.cmplt(lo).any() {
            return Err(VolumeError::BadBounds { min, max });
        }
        let n = ((hi - lo).max(Vec3::splat(voxel_size_m)) / voxel_size_m)
            .ceil()
            .as_dvec3();
        let count = n.x * n.y * n.z;
        if count > Self::MAX_VOXELS as f64 {
            return Err(VolumeError::TooManyVoxels(count as u64));
        }
        Ok(Self::covering(lo, hi, voxel_size_m))
    }

    /// A volume around a mesh's bounds grown by `margin_m`, voxels of `voxel_size_m`.
    pub fn around_mesh(
        mesh: &rainstain_mesh::TriMesh,
        margin_m: f32,
        voxel_size_m: f32,
    ) -> Result<Self, VolumeError> {
        let (min, max) = mesh.bounds();
        Self::around_box(min, max, margin_m, voxel_size_m)
    }

    /// The box covered by the voxels, `(min, max)` in metres.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (
            self.origin,
            self.origin + self.dims.as_vec3() * self.voxel_size_m,
        )
    }

    /// Total amount of dirt kind `name`, kilograms (0 if the channel is missing).
    pub fn channel_total_kg(&self, name: &str) -> f64 {
        self.channel_index(name).map_or(0.0, |c| self.total_kg(c))
    }

    /// Adds `kg` of `channel` at point `p` through the trilinear stencil (weights sum to 1, so
    /// exactly `kg` is added, up to rounding). Returns the amount added: 0 for a missing channel
    /// or an amount that is negative or not finite.
    pub fn deposit_at(&mut self, channel: usize, p: Vec3, kg: f64) -> f64 {
        if !(kg.is_finite() && kg > 0.0 && p.is_finite()) || channel >= self.channels.len() {
            return 0.0;
        }
        let (st, n) = self.stencil_allocating(p);
        let data = &mut self.channels[channel].amount_kg;
        // The f32 weights sum to 1 only to ~1e-7: normalise in f64 so the deposit is exact to
        // ~1e-16, and every part is non-negative (a deposit never lowers a voxel).
        let wsum: f64 = st[..n].iter().map(|&(_, w)| w.max(0.0)).sum();
        if wsum <= 0.0 {
            return 0.0;
        }
        for &(i, w) in &st[..n] {
            data[i] += kg * (w.max(0.0) / wsum);
            self.sums.mark(channel, i);
        }
        kg
    }

    /// Takes up to `want_kg` of `channel` from the stencil at `p`, each voxel giving in
    /// proportion to its weighted content `w_i · m_i`, so no voxel gives more than it holds.
    /// At most the sampled amount `Σ w_i m_i` can be taken. Returns the amount taken, which is
    /// exactly what left the voxels.
    pub fn take_at(&mut self, channel: usize, p: Vec3, want_kg: f64) -> f64 {
        if !(want_kg.is_finite() && want_kg > 0.0 && p.is_finite())
            || channel >= self.channels.len()
        {
            return 0.0;
        }
        let st = self.stencil(p);
        self.take_from(channel, &st, want_kg)
    }

    /// [`DirtVolume::take_at`] over a stencil already read (a valid channel and amount).
    pub(crate) fn take_from(&mut self, channel: usize, st: &Stencil, want_kg: f64) -> f64 {
        let (st, n) = st;
        let data = &mut self.channels[channel].amount_kg;
        let available: f64 = st[..*n].iter().map(|&(i, w)| w * data[i].max(0.0)).sum();
        if !(available > 0.0 && want_kg > 0.0) {
            return 0.0;
        }
        let f = (want_kg / available).min(1.0);
        let mut taken = 0.0;
        for &(i, w) in &st[..*n] {
            let before = data[i];
            let part = (f * w * before.max(0.0)).min(before.max(0.0));
            data[i] = before - part;
            self.sums.mark(channel, i);
            // Count what actually left the voxel (after rounding), so the books balance.
            taken += before - data[i];
        }
        taken
    }
}

/// The name of the channel holding the surface area splatted into each voxel, m² (see
/// [`DirtVolume::splat_surface_area`]). Not a dirt kind: the ledger never counts it.
pub const AREA_CHANNEL: &str = "area_m2";

impl DirtVolume {
    /// Fills the [`AREA_CHANNEL`] with the area of `samples` (`(point, area m²)` pairs, as from
    /// [`surface_samples`](crate::surface_samples)), splatted with the same stencil as the dirt,
    /// so that dirt over area sampled at a surface point is kilograms per square metre whatever
    /// the surface's offset inside a voxel. Returns the total area, m².
    pub fn splat_surface_area(&mut self, samples: impl IntoIterator<Item = (Vec3, f64)>) -> f64 {
        let a = self.ensure_channel(AREA_CHANNEL);
        self.channels[a].amount_kg.fill(0.0);
        self.sums.mark_all(a);
        samples
            .into_iter()
            .map(|(p, area)| self.deposit_at(a, p, area))
            .sum()
    }

    /// [`splat_surface_area`](Self::splat_surface_area) of a mesh's exposed samples, streamed
    /// (the facade has about ten million; they are not collected).
    pub fn splat_exposed_surface(&mut self, surface: &ExposedSurface) -> f64 {
        let a = self.ensure_channel(AREA_CHANNEL);
        self.channels[a].amount_kg.fill(0.0);
        self.sums.mark_all(a);
        self.deposit_stream(a, &|f: &mut dyn FnMut(Vec3, f64)| {
            surface.for_each_sample(|s| f(s.point, s.area_m2));
        })
    }

    /// Surface density of `channel` at the surface point `point`, kg/m²: the stencil's dirt
    /// over the stencil's surface area ([`AREA_CHANNEL`]). Without an area channel, the
    /// voxel's kilograms over a voxel face. `normal` (the surface's outward unit normal) is
    /// part of the interface for stores that keep the two sides of a thin part apart.
    pub fn surface_density_kg_m2(&self, channel: usize, point: Vec3, normal: Vec3) -> f64 {
        let _ = normal;
        if channel >= self.channels.len() || !point.is_finite() {
            return 0.0;
        }
        let face = f64::from(self.voxel_size_m).powi(2);
        let Some(a) = self.channel_index(AREA_CHANNEL) else {
            return self.sample(channel, point) / face;
        };
        let (dirt, area) = (
            &self.channels[channel].amount_kg,
            &self.channels[a].amount_kg,
        );
        let (mut m, mut s) = (0.0, 0.0);
        let (st, n) = self.stencil(point);
        for &(i, w) in &st[..n] {
            m += w * dirt[i];
            s += w * area[i];
        }
        // Below a hundredth of a voxel face the ratio is noise (far from any surface).
        if s > 0.01 * face { m / s } else { 0.0 }
    }

    /// The surface area the stencil at `p` sees, m² (0 without an area channel).
    pub fn area_at(&self, p: Vec3) -> f64 {
        self.channel_index(AREA_CHANNEL)
            .map_or(0.0, |a| self.sample(a, p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn volume() -> (DirtVolume, usize) {
        let mut v = DirtVolume::around_box(Vec3::ZERO, Vec3::ONE, 0.1, 0.1).unwrap();
        let c = v.ensure_channel("dust");
        (v, c)
    }

    #[test]
    fn totals_do_not_depend_on_when_the_brick_sums_were_refreshed() {
        let (mut v, c) = volume();
        for i in 0..500 {
            let p = Vec3::new(i as f32 * 0.002, 0.5, 0.3 + (i % 9) as f32 * 0.05);
            v.deposit_at(c, p, 1e-6 * (1 + i % 3) as f64);
        }
        let fresh = v.total_kg(c);
        v.refresh_sums();
        assert_eq!(v.total_kg(c).to_bits(), fresh.to_bits());
        // A take after the refresh: the written bricks are summed again, the rest kept.
        v.take_at(c, Vec3::new(0.1, 0.5, 0.3), 1e-6);
        let after = v.total_kg(c);
        let mut w = v.clone();
        w.refresh_sums();
        assert_eq!(w.total_kg(c).to_bits(), after.to_bits());
        let naive: f64 = v.channels()[c].stored_kg().iter().sum();
        assert!((after - naive).abs() < 1e-15, "{after} vs {naive}");
        assert!(v.bricks().len() > 1);
    }

    #[test]
    fn deposit_is_exact_and_never_negative() {
        let (mut v, c) = volume();
        let mut expected = 0.0;
        for i in 0..1000 {
            let p = Vec3::new(i as f32 * 0.0013, 0.5 + (i % 7) as f32 * 0.01, 1.0);
            v.deposit_at(c, p, 1e-6 * (1 + i % 5) as f64);
            expected += 1e-6 * (1 + i % 5) as f64;
        }
        assert!((v.total_kg(c) - expected).abs() < 1e-12 * expected);
        assert!(v.channels()[c].stored_kg().iter().all(|&m| m >= 0.0));
        // Bad input adds nothing and does not panic.
        assert_eq!(v.deposit_at(c, Vec3::NAN, 1.0), 0.0);
        assert_eq!(v.deposit_at(c, Vec3::ZERO, f64::NAN), 0.0);
        assert_eq!(v.deposit_at(c, Vec3::ZERO, -1.0), 0.0);
        assert_eq!(v.deposit_at(99, Vec3::ZERO, 1.0), 0.0);
    }

    #[test]
    fn take_is_proportional_bounded_and_exact() {
        let (mut v, c) = volume();
        let p = Vec3::new(0.52, 1.0, 0.47);
        v.deposit_at(c, p, 1e-3);
        let q = Vec3::new(0.55, 1.02, 0.45);
        let before = v.total_kg(c);
        let got = v.take_at(c, q, 1e-4);
        assert!((got - 1e-4).abs() < 1e-15, "{got}");
        assert!((before - v.total_kg(c) - got).abs() < 1e-18);
        let sampled = v.sample(c, q);
        let rest = v.take_at(c, q, 1.0);
        // One take gets at most what was sampled there (the stencil's weighted content).
        assert!(
            rest > 0.0 && rest <= sampled * (1.0 + 1e-12),
            "{rest} > {sampled}"
        );
        assert!(v.channels()[c].stored_kg().iter().all(|&m| m >= 0.0));
        assert!((before - v.total_kg(c) - got - rest).abs() < 1e-18);
        assert_eq!(v.take_at(c, Vec3::splat(f32::NAN), 1.0), 0.0);
    }

    #[test]
    fn bad_layouts_are_refused() {
        assert!(DirtVolume::around_box(Vec3::ZERO, Vec3::ONE, 0.0, 0.0).is_err());
        assert!(DirtVolume::around_box(Vec3::ZERO, Vec3::ONE, 0.0, f32::NAN).is_err());
        assert!(DirtVolume::around_box(Vec3::ZERO, Vec3::ONE, 0.0, 1e-5).is_err());
        assert!(DirtVolume::around_box(Vec3::ONE, Vec3::ZERO, 0.0, 0.1).is_err());
        let empty = rainstain_mesh::TriMesh::default();
        assert!(DirtVolume::around_mesh(&empty, 0.1, 0.1).is_err());
    }
}
