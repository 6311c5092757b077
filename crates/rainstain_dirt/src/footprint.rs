//! The footprint of one particle's step on a surface: where its pickup and deposit go.
//!
//! A particle in contact touches a patch about one spacing wide. During a step it slides from
//! its last surface point to its current one, so what it exchanges with the surface is spread
//! over the swept strip: the segment lengthened by the footprint width, weighted smoothly (a
//! (1 − 4u²)² bump across, smoothstep ramps over the two end caps, a tent one dirt cell thick
//! through the tangent plane), so trails are continuous and have no hard edges whatever the time step.
//!
//! A [`Footprint`] is that strip's geometry; [`DirtVolume::resolve_footprint`] evaluates the
//! profile at the centres of the store's voxels once, giving a [`VoxelFootprint`] (each stored
//! voxel under the strip once, with its weight) that the density, the take and the deposit
//! all read. The profile is widened by one dirt cell (across and along) so that it spans at
//! least two voxel centres on every axis: sampled at the voxels, a narrower bump would jump
//! from voxel to voxel as the particle moves.
//!
//! (Until 2026-12-17 the strip was sampled at points a cell apart, each point splatted
//! through its own trilinear stencil, three to four times per contact and model: 90 % of the
//! default scene's steps at the quarter-spacing store. Evaluating the profile at the voxels
//! reads each voxel once.)

use glam::{UVec3, Vec3};

use crate::cells::ChannelCells;
use crate::volume::{BRICK_VOXELS, DirtVolume};

/// Longest path one footprint covers, in dirt cells (a particle that jumped farther in one
/// step exchanges over the last part of its path; it bounds the cost of one contact).
const MAX_PATH_CELLS: f32 = 32.0;

/// The strip a particle swept on a surface in one step (metres).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Footprint {
    /// Where the path on the surface starts.
    pub from: Vec3,
    /// Where it ends (the particle's surface point now).
    pub to: Vec3,
    /// The surface's outward unit normal.
    pub normal: Vec3,
    /// The contact patch's width (the particle spacing), metres.
    pub width_m: f32,
}

impl Footprint {
    /// The strip swept from `from` to `to` (metres) on a surface with unit normal `normal`,
    /// `width_m` wide.
    pub fn swept(from: Vec3, to: Vec3, normal: Vec3, width_m: f32) -> Self {
        Self {
            from,
            to,
            normal,
            width_m,
        }
    }

    /// A resting patch `width_m` wide at `point`.
    pub fn at(point: Vec3, normal: Vec3, width_m: f32) -> Self {
        Self::swept(point, point, normal, width_m)
    }
}

/// A [`Footprint`] evaluated on one store's voxels.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VoxelFootprint {
    /// `(storage index, weight)` of the stored voxels under the footprint, in a fixed order,
    /// weights > 0.
    pub(crate) voxels: Vec<(usize, f64)>,
    /// The sum of the weights of every voxel under the footprint, stored or not.
    pub(crate) total_weight: f64,
    /// The largest weight (the footprint's centre line).
    pub(crate) peak: f64,
    /// The surface area under the listed voxels, read once when the footprint is resolved
    /// (the area channel does not change during the exchange, and every model reads it).
    pub(crate) area: Option<FootprintArea>,
    /// The voxel index box `[lo, hi]` the profile was evaluated over (every listed voxel lies
    /// in it); `None` when nothing was.
    pub(crate) range: Option<(UVec3, UVec3)>,
    /// The bricks of the listed voxels, each once (for the ledger's marks: a few per
    /// footprint against its dozens of voxels).
    pub(crate) bricks: Vec<u32>,
}

/// The surface area a [`VoxelFootprint`] covers, per listed voxel and in all.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct FootprintArea {
    /// Per listed voxel (same order), its weight times its surface area, m².
    pub(crate) weighted_m2: Vec<f64>,
    /// Their sum, in list order, m².
    pub(crate) sum_m2: f64,
    /// The listed voxel with the largest weighted area (the first of equals).
    pub(crate) largest: usize,
}

/// Index of the largest of `values` (the first of equals; 0 when empty).
pub(crate) fn index_of_largest(values: impl Iterator<Item = f64>) -> usize {
    values
        .enumerate()
        .fold((0, f64::MIN), |b, (j, q)| if q > b.1 { (j, q) } else { b })
        .0
}

impl VoxelFootprint {
    /// No voxel listed.
    pub fn is_empty(&self) -> bool {
        self.voxels.is_empty()
    }

    /// Number of stored voxels listed.
    pub fn len(&self) -> usize {
        self.voxels.len()
    }

    /// The listed voxels' weights over all the footprint's weight (1 when every voxel under
    /// it is stored).
    pub fn stored_fraction(&self) -> f64 {
        if self.total_weight > 0.0 {
            self.voxels.iter().map(|v| v.1).sum::<f64>() / self.total_weight
        } else {
            0.0
        }
    }

    pub(crate) fn clear(&mut self) {
        self.voxels.clear();
        self.total_weight = 0.0;
        self.peak = 0.0;
        self.range = None;
        self.bricks.clear();
        if let Some(a) = &mut self.area {
            a.weighted_m2.clear();
            a.sum_m2 = 0.0;
            a.largest = 0;
        }
    }

    /// Reads the surface area under the listed voxels (`area`: the store's area channel).
    fn read_area(&mut self, area: Option<&[f64]>) {
        let Some(area) = area else {
            self.area = None;
            return;
        };
        let mut a = self.area.take().unwrap_or_default();
        a.weighted_m2.clear();
        a.weighted_m2
            .extend(self.voxels.iter().map(|&(s, w)| w * area[s]));
        a.sum_m2 = a.weighted_m2.iter().sum();
        a.largest = index_of_largest(a.weighted_m2.iter().copied());
        self.area = Some(a);
    }

    fn push(&mut self, slot: Option<usize>, w: f64) {
        self.total_weight += w;
        if let Some(s) = slot {
            self.voxels.push((s, w));
            self.peak = self.peak.max(w);
            let b = (s / BRICK_VOXELS) as u32;
            if !self.bricks.contains(&b) {
                self.bricks.push(b);
            }
        }
    }
}

/// A footprint's profile in a store of cells `cell` metres wide.
struct Profile {
    start: Vec3,
    along: Vec3,
    across: Vec3,
    normal: Vec3,
    /// Length of the strip along the path, metres.
    total: f32,
    /// Width of the profile across (the patch widened by a cell), metres.
    wide: f32,
    cell: f32,
    inv_wide: f32,
    inv_cell: f32,
}

impl Profile {
    fn new(fp: &Footprint, cell: f32) -> Option<Self> {
        if !(cell.is_finite() && cell > 0.0 && fp.to.is_finite()) {
            return None;
        }
        let from = if fp.from.is_finite() { fp.from } else { fp.to };
        let normal = fp.normal.normalize_or(Vec3::Y);
        let seg = fp.to - from;
        let in_plane = seg - seg.dot(normal) * normal;
        let mut len = in_plane.length();
        let along = if len > 1e-9 {
            in_plane / len
        } else {
            normal.any_orthonormal_vector()
        };
        len = len.min(MAX_PATH_CELLS * cell);
        let w = if fp.width_m.is_finite() {
            fp.width_m.max(0.0)
        } else {
            0.0
        };
        let wide = w + cell;
        let total = len + wide;
        Some(Self {
            start: fp.to - along * (len + 0.5 * wide),
            along,
            across: normal.cross(along),
            normal,
            total,
            wide,
            cell,
            inv_wide: 1.0 / wide,
            inv_cell: 1.0 / cell,
        })
    }

    /// The weight at a point `dn` from the tangent plane, `s` along the strip from its start
    /// and `across` to the side of its centre line, metres (≥ 0, 0 outside the strip).
    #[inline]
    fn weight_at(&self, dn: f32, s: f32, across: f32) -> f64 {
        let tn = 1.0 - dn.abs() * self.inv_cell;
        if tn <= 0.0 || s <= 0.0 || s >= self.total {
            return 0.0;
        }
        let u = across * self.inv_wide; // −0.5 .. 0.5 inside
        if u.abs() >= 0.5 {
            return 0.0;
        }
        // (1 − 4u²)²: a smooth bump, zero with its slope at the edges (cos²'s shape, no cos).
        let gc = (1.0 - 4.0 * u * u).powi(2);
        f64::from(tn * gc * cap_weight(s, self.total, self.wide))
    }

    /// The voxel index range `[lo, hi]` covering the strip (and a cell through the plane).
    fn voxel_range(&self, origin: Vec3, dims: UVec3) -> Option<(UVec3, UVec3)> {
        let half_across = self.across * (0.5 * self.wide);
        let through = self.normal * self.cell;
        let end = self.start + self.along * self.total;
        let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
        for p in [self.start, end] {
            for a in [-half_across, half_across] {
                for n in [-through, through] {
                    lo = lo.min(p + a + n);
                    hi = hi.max(p + a + n);
                }
            }
        }
        let g_lo = ((lo - origin) / self.cell - 0.5).floor();
        let g_hi = ((hi - origin) / self.cell - 0.5).ceil();
        let top = dims.as_vec3() - 1.0;
        if g_hi.cmplt(Vec3::ZERO).any() || g_lo.cmpgt(top).any() || dims.cmpeq(UVec3::ZERO).any() {
            return None;
        }
        Some((
            g_lo.clamp(Vec3::ZERO, top).as_uvec3(),
            g_hi.clamp(Vec3::ZERO, top).as_uvec3(),
        ))
    }
}

/// Calls `visit(voxel, weight)` for every voxel of a grid (`origin`, `dims`) under `profile`
/// with a weight > 0, in a fixed order: columns along the normal's dominant axis, and in each
/// column only the voxels within a cell of the tangent plane (two to four of them).
fn for_each_weight(
    profile: &Profile,
    origin: Vec3,
    dims: UVec3,
    mut visit: impl FnMut(UVec3, f64),
) -> Option<(UVec3, UVec3)> {
    let range = profile.voxel_range(origin, dims)?;
    let (lo, hi) = range;
    let c = profile.cell;
    let n = profile.normal;
    let abs = n.abs();
    let axis = if abs.x >= abs.y && abs.x >= abs.z {
        0
    } else if abs.y >= abs.z {
        1
    } else {
        2
    };
    let (pa, qa) = ((axis + 1) % 3, (axis + 2) % 3);
    let (lo, hi) = (lo.to_array(), hi.to_array());
    // Each coordinate of the profile (through the plane, along, across) is linear in the voxel
    // indices: value(v) = at0 + Σ v_i · per[i] (one add per step instead of a dot product).
    let frame = |e: Vec3| {
        let at0 = (origin + Vec3::splat(0.5 * c) - profile.start).dot(e);
        (at0, (e * c).to_array())
    };
    let (n0, nper) = frame(n);
    let (s0, sper) = frame(profile.along);
    let (u0, uper) = frame(profile.across);
    let na = nper[axis];
    // Along the column, |d·n| < c spans this many cells either side of the plane.
    let reach = c / na.abs();
    let top = hi[axis] as i32;
    let mut idx = [0u32; 3];
    for q in lo[qa]..=hi[qa] {
        idx[qa] = q;
        let qf = q as f32;
        let (nq, sq, uq) = (n0 + qf * nper[qa], s0 + qf * sper[qa], u0 + qf * uper[qa]);
        for p in lo[pa]..=hi[pa] {
            idx[pa] = p;
            let pf = p as f32;
            let (np, sp, up) = (nq + pf * nper[pa], sq + pf * sper[pa], uq + pf * uper[pa]);
            // The column's voxels with |d·n| < c: index k where np + k · na crosses ±c.
            let t = -np / na;
            let k_lo = ceil_i32(t - reach).max(lo[axis] as i32);
            let k_hi = floor_i32(t + reach).min(top);
            for k in k_lo..=k_hi {
                let kf = k as f32;
                let w = profile.weight_at(np + kf * na, sp + kf * sper[axis], up + kf * uper[axis]);
                if w > 0.0 {
                    idx[axis] = k as u32;
                    visit(UVec3::from_array(idx), w);
                }
            }
        }
    }
    Some(range)
}

/// `x.floor()` for |x| < 2³¹ without a libm call (the baseline x86-64 has no rounding
/// instruction; this runs a hundred times per contact).
#[inline]
fn floor_i32(x: f32) -> i32 {
    let i = x as i32;
    if (i as f32) > x { i - 1 } else { i }
}

/// `x.ceil()` for |x| < 2³¹, as [`floor_i32`].
#[inline]
fn ceil_i32(x: f32) -> i32 {
    let i = x as i32;
    if (i as f32) < x { i + 1 } else { i }
}

impl DirtVolume {
    /// Evaluates `footprint` on this store's stored voxels into `out` (voxels whose brick is
    /// not allocated hold nothing and are left out; their weight still counts in the total).
    pub fn resolve_footprint(&self, footprint: &Footprint, out: &mut VoxelFootprint) {
        out.clear();
        let Some(profile) = Profile::new(footprint, self.voxel_size_m) else {
            return;
        };
        out.range = for_each_weight(&profile, self.origin, self.dims, |v, w| {
            out.push(self.stored_slot(v), w)
        });
        out.read_area(self.area_kg());
    }

    /// The area channel's values, m² per stored voxel, if the store has one.
    fn area_kg(&self) -> Option<&[f64]> {
        let a = self.channel_index(crate::AREA_CHANNEL)?;
        Some(&self.channels[a].amount_kg)
    }

    /// As [`DirtVolume::resolve_footprint`], allocating the bricks of every voxel under the
    /// footprint (for a deposit where no stored voxel sees any surface area).
    pub fn resolve_footprint_allocating(
        &mut self,
        footprint: &Footprint,
        out: &mut VoxelFootprint,
    ) {
        out.clear();
        let Some(profile) = Profile::new(footprint, self.voxel_size_m) else {
            return;
        };
        let (origin, dims) = (self.origin, self.dims);
        out.range = for_each_weight(&profile, origin, dims, |v, w| {
            let slot = self.allocated_slot(v);
            out.push(slot, w)
        });
        out.read_area(self.area_kg());
    }

    /// The surface area under each listed voxel, m² (`None` without an area channel).
    fn footprint_areas<'a>(
        &'a self,
        fp: &'a VoxelFootprint,
    ) -> Option<impl Iterator<Item = f64> + 'a> {
        let a = self.channel_index(crate::AREA_CHANNEL)?;
        let area = &self.channels[a].amount_kg;
        Some(fp.voxels.iter().map(move |&(s, _)| area[s]))
    }

    /// The cells of `channel` for an exchange over resolved footprints (`None` for a bad
    /// channel). Written bricks are not marked for the ledger: see [`DirtVolume::mark_written`].
    pub(crate) fn cells(&mut self, channel: usize) -> Option<ChannelCells<'_>> {
        let has_area = self.channel_index(crate::AREA_CHANNEL).is_some();
        let size = self.voxel_size_m;
        let data = &mut self.channels.get_mut(channel)?.amount_kg;
        Some(ChannelCells::new(data, size, has_area))
    }

    /// Marks the bricks of every voxel listed in `fp` as written in `channel`, for the ledger.
    pub(crate) fn mark_written(&mut self, channel: usize, fp: &VoxelFootprint) {
        for &b in &fp.bricks {
            self.sums.mark(channel, b as usize * BRICK_VOXELS);
        }
    }

    /// `fp` with its surface area read now if it was resolved without (on a store that had
    /// no area channel then); `None` when it has its area or the store has none.
    fn with_area_now(&self, fp: &VoxelFootprint) -> Option<VoxelFootprint> {
        if fp.area.is_some() {
            return None;
        }
        let area = self.area_kg()?;
        let mut f = fp.clone();
        f.read_area(Some(area));
        Some(f)
    }

    /// Surface density of `channel` under `fp`, kg/m²: its
    /// weighted dirt over its weighted surface area ([`crate::AREA_CHANNEL`]); without an area
    /// channel, over voxel faces. 0 where the footprint sees less than a hundredth of a voxel
    /// face on average (no surface).
    pub fn density_over_voxels(&self, channel: usize, fp: &VoxelFootprint) -> f64 {
        if channel >= self.channels.len() || fp.total_weight <= 0.0 {
            return 0.0;
        }
        let read_now = self.with_area_now(fp);
        let fp = read_now.as_ref().unwrap_or(fp);
        let m: f64 = {
            let dirt = &self.channels[channel].amount_kg;
            fp.voxels.iter().map(|&(s, w)| w * dirt[s]).sum()
        };
        let face = f64::from(self.voxel_size_m).powi(2);
        match self
            .area_kg()
            .map(|_| fp.area.as_ref().map_or(0.0, |a| a.sum_m2))
        {
            Some(a) => {
                if a > 0.01 * face * fp.total_weight {
                    m / a
                } else {
                    0.0
                }
            }
            None => m / (face * fp.total_weight),
        }
    }

    /// Takes up to `want_kg` of `channel` from under `fp`: every
    /// voxel gives the same fraction of its dust times its weight over the peak weight (so
    /// the dust goes evenly, never more than a voxel holds, and at most what lies under the
    /// footprint's centre line is taken in one step). Returns exactly what left the voxels, kg.
    pub fn take_over_voxels(&mut self, channel: usize, fp: &VoxelFootprint, want_kg: f64) -> f64 {
        let Some(mut cells) = self.cells(channel) else {
            return 0.0;
        };
        let taken = cells.take(fp, want_kg);
        if taken > 0.0 {
            self.mark_written(channel, fp);
        }
        taken
    }

    /// Deposits `kg` of `channel` under `fp`, each voxel in
    /// proportion to its weight times its surface area (an even layer in kg/m², shaped by the
    /// profile); by the weights alone where no listed voxel sees any area. Returns what was
    /// added, kg: 0 for a bad amount or channel or when no voxel is listed (then see
    /// [`DirtVolume::deposit_over`]).
    pub fn deposit_over_voxels(&mut self, channel: usize, fp: &VoxelFootprint, kg: f64) -> f64 {
        let read_now = self.with_area_now(fp);
        let fp = read_now.as_ref().unwrap_or(fp);
        // The area is the share's weight unless the deposit is into the area itself.
        let area = self
            .channel_index(crate::AREA_CHANNEL)
            .filter(|&a| a != channel)
            .and(fp.area.as_ref());
        let Some(mut cells) = self.cells(channel) else {
            return 0.0;
        };
        let put = cells.deposit_shared(fp, area, kg);
        if put > 0.0 {
            self.mark_written(channel, fp);
        }
        put
    }

    /// Deposits `kg` of `channel` over the resolved `fp` of `footprint`, and what that could
    /// not place (no stored voxel under it) as [`DirtVolume::deposit_over`] does. Returns the
    /// amount added, kg.
    pub fn deposit_over_resolved(
        &mut self,
        channel: usize,
        fp: &VoxelFootprint,
        footprint: &Footprint,
        kg: f64,
    ) -> f64 {
        let put = self.deposit_over_voxels(channel, fp, kg);
        if put >= kg || !(kg.is_finite() && kg > 0.0) {
            return put;
        }
        put + self.deposit_over(channel, footprint, kg - put)
    }

    /// Surface density of `channel` under `footprint`, kg/m² (see
    /// [`DirtVolume::density_over_voxels`]).
    pub fn footprint_density_kg_m2(&self, channel: usize, footprint: &Footprint) -> f64 {
        let mut fp = VoxelFootprint::default();
        self.resolve_footprint(footprint, &mut fp);
        self.density_over_voxels(channel, &fp)
    }

    /// Takes up to `want_kg` of `channel` from under `footprint` (see
    /// [`DirtVolume::take_over_voxels`]). Returns exactly what left the voxels, kg.
    pub fn take_over(&mut self, channel: usize, footprint: &Footprint, want_kg: f64) -> f64 {
        let mut fp = VoxelFootprint::default();
        self.resolve_footprint(footprint, &mut fp);
        self.take_over_voxels(channel, &fp, want_kg)
    }

    /// Deposits `kg` of `channel` under `footprint` (see [`DirtVolume::deposit_over_voxels`]);
    /// where no stored voxel under it sees any surface area, by the profile's weights into
    /// voxels allocated for it, so a deposit inside the grid always lands whole. Returns the
    /// amount added, kg.
    pub fn deposit_over(&mut self, channel: usize, footprint: &Footprint, kg: f64) -> f64 {
        let mut fp = VoxelFootprint::default();
        self.resolve_footprint(footprint, &mut fp);
        let sees_area = self
            .footprint_areas(&fp)
            .is_some_and(|mut a| a.any(|a| a > 0.0));
        if !sees_area {
            self.resolve_footprint_allocating(footprint, &mut fp);
        }
        self.deposit_over_voxels(channel, &fp, kg)
    }
}

/// The lengthwise weight at `s` along a strip of `total` (a segment lengthened by a footprint
/// `w` wide): a smoothstep ramp over each half-width cap, 1 in between.
#[inline]
fn cap_weight(s: f32, total: f32, w: f32) -> f32 {
    let half = 0.5 * w;
    let edge = s.min(total - s);
    if edge >= half || half <= 0.0 {
        return 1.0;
    }
    let x = (edge / half).clamp(0.0, 1.0); // 0 at the end, 1 where the flat part starts
    x * x * (3.0 - 2.0 * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 10 cm box of 2.5 mm voxels with its floor y = 0 area-splatted (voxels of the floor
    /// band allocated).
    fn floor() -> DirtVolume {
        let mut v =
            DirtVolume::around_box(Vec3::splat(-0.05), Vec3::splat(0.05), 0.0, 0.0025).unwrap();
        let area = (0..80).flat_map(|i| {
            (0..80).map(move |k| {
                let p = Vec3::new(
                    -0.05 + (i as f32 + 0.5) * 0.00125,
                    0.0,
                    -0.05 + (k as f32 + 0.5) * 0.00125,
                );
                (p, 0.00125f64 * 0.00125)
            })
        });
        v.splat_surface_area(area);
        v
    }

    fn centre_of(v: &DirtVolume, fp: &VoxelFootprint) -> (Vec3, Vec3, Vec3) {
        let (mut c, mut lo, mut hi) = (Vec3::ZERO, Vec3::MAX, Vec3::MIN);
        let sum: f64 = fp.voxels.iter().map(|x| x.1).sum();
        for &(s, w) in &fp.voxels {
            let p = v.voxel_centre_of_slot(s);
            c += p * (w / sum) as f32;
            lo = lo.min(p);
            hi = hi.max(p);
        }
        (c, lo, hi)
    }

    #[test]
    fn a_swept_strip_covers_its_path_and_its_width_in_the_tangent_plane() {
        let v = floor();
        let mut fp = VoxelFootprint::default();
        let f = Footprint::swept(Vec3::ZERO, Vec3::new(0.02, 0.0, 0.0), Vec3::Y, 0.01);
        v.resolve_footprint(&f, &mut fp);
        assert!(!fp.is_empty() && fp.stored_fraction() > 0.999);
        let (c, lo, hi) = centre_of(&v, &fp);
        // Centred on the segment's middle, on the plane, lengthened by half a widened patch.
        assert!((c - Vec3::new(0.01, 0.0, 0.0)).length() < 1e-3, "{c}");
        // Voxel centres lie at ±1.25 mm + k · 2.5 mm: the widened patch (12.5 mm) reaches
        // 6.25 mm past each end and either side, where its weight is 0 (a centre exactly on
        // the edge may round to a weight of ~1e-14).
        let e = 1e-6;
        assert!(
            lo.x < -0.0037 && lo.x > -0.00625 - e && hi.x > 0.0237 && hi.x < 0.02625 + e,
            "{lo} {hi}"
        );
        assert!(
            lo.z > -0.00625 && lo.z < -0.0037 && hi.z < 0.00625 && hi.z > 0.0037,
            "{lo} {hi}"
        );
        assert!(lo.y.abs() < 0.0025 && hi.y.abs() < 0.0025);
    }

    #[test]
    fn a_resting_patch_is_centred_and_a_bad_one_is_empty() {
        let v = floor();
        let mut fp = VoxelFootprint::default();
        let p = Vec3::new(0.0011, 0.0, -0.0007);
        v.resolve_footprint(&Footprint::at(p, Vec3::Y, 0.01), &mut fp);
        assert!(fp.len() >= 9);
        assert!((centre_of(&v, &fp).0 - p).length() < 3e-4);
        v.resolve_footprint(&Footprint::at(Vec3::NAN, Vec3::Y, 0.01), &mut fp);
        assert!(fp.is_empty());
        v.resolve_footprint(&Footprint::at(Vec3::splat(5.0), Vec3::Y, 0.01), &mut fp);
        assert!(fp.is_empty());
    }

    #[test]
    fn deposit_take_and_density_agree_and_conserve() {
        let mut v = floor();
        let dust = v.ensure_channel("dust");
        let path = Footprint::swept(Vec3::ZERO, Vec3::new(0.0, 0.0, 0.01), Vec3::Y, 0.01);
        let put = v.deposit_over(dust, &path, 1e-6);
        assert!((put - 1e-6).abs() < 1e-21, "{put}");
        assert!((v.total_kg(dust) - 1e-6).abs() < 1e-20);
        // An even layer under the strip: the density at the centre over the mean density.
        let d = v.footprint_density_kg_m2(
            dust,
            &Footprint::at(Vec3::new(0.0, 0.0, 0.005), Vec3::Y, 0.002),
        );
        assert!(d > 1e-3 && d < 2e-2, "{d}");
        let got = v.take_over(dust, &path, 2e-7);
        assert!((got - 2e-7).abs() < 1e-20);
        assert!((v.total_kg(dust) - 8e-7).abs() < 1e-20);
        let all = v.take_over(dust, &path, 1.0);
        assert!(all > 0.0 && all < 8e-7 + 1e-20);
        assert!(v.channels()[dust].stored_kg().iter().all(|&m| m >= 0.0));
    }

    #[test]
    fn the_area_read_at_resolution_gives_the_same_bits_as_reading_it_now() {
        let mut v = floor();
        let dust = v.ensure_channel("dust");
        // Uneven area: one voxel of the strip sees three times the others'.
        let mut fp = VoxelFootprint::default();
        let f = Footprint::swept(Vec3::ZERO, Vec3::new(0.013, 0.0, 0.004), Vec3::Y, 0.01);
        v.resolve_footprint(&f, &mut fp);
        let a = v.channel_index(crate::AREA_CHANNEL).unwrap();
        let s = fp.voxels[fp.len() / 2].0;
        v.channels[a].amount_kg[s] *= 3.0;
        v.resolve_footprint(&f, &mut fp);
        assert!(fp.area.as_ref().is_some_and(|a| a.sum_m2 > 0.0));
        let mut unread = fp.clone();
        unread.area = None;
        let (mut x, mut y) = (v.clone(), v.clone());
        let (px, py) = (
            x.deposit_over_voxels(dust, &fp, 1e-6),
            y.deposit_over_voxels(dust, &unread, 1e-6),
        );
        assert_eq!(px.to_bits(), py.to_bits());
        assert_eq!(x.channels[dust], y.channels[dust]);
        assert_eq!(
            x.density_over_voxels(dust, &fp).to_bits(),
            y.density_over_voxels(dust, &unread).to_bits()
        );
        // Every voxel got its weight times its area's share (the tripled one included).
        let area = &v.channels[a].amount_kg;
        let sum: f64 = fp.voxels.iter().map(|&(s, w)| w * area[s]).sum();
        for &(s, w) in &fp.voxels {
            let want = 1e-6 * w * area[s] / sum;
            assert!((x.channels[dust].amount_kg[s] - want).abs() <= 1e-12 * 1e-6);
        }
    }

    #[test]
    fn a_deposit_where_no_area_is_stored_allocates_and_lands_whole() {
        let mut v =
            DirtVolume::around_box(Vec3::splat(-0.05), Vec3::splat(0.05), 0.0, 0.0025).unwrap();
        let c = v.ensure_channel("dust");
        let put = v.deposit_over(c, &Footprint::at(Vec3::ZERO, Vec3::Y, 0.01), 3e-6);
        assert!((put - 3e-6).abs() < 1e-20, "{put}");
        assert!((v.total_kg(c) - 3e-6).abs() < 1e-20);
    }
}
