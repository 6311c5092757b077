//! Depositing a long, ordered stream of point amounts (the area splat and the seeding of a
//! mesh's ten million surface samples) on several threads, with the bytes of depositing them
//! one by one.
//!
//! Why it gives the same bytes: the grid is cut into slabs of brick layers along its longest
//! axis, one per thread. Every slab walks the whole stream in order and adds only to the voxels
//! of its own bricks, so each voxel receives its parts in stream order, as in the serial loop.
//! A slab collects the bricks it touches in a buffer of its own; the new ones are then
//! allocated in the order the serial loop would have allocated them (by the first sample and
//! stencil corner touching each), and the buffers are copied into place.

use glam::{UVec3, Vec3};
use rayon::prelude::*;

use crate::bricks::BRICK;
use crate::bricks::BRICK_VOXELS;
use crate::volume::DirtVolume;

/// A stream of `(point m, amount)` pairs: called once per slab, it must hand the same pairs in
/// the same order every time.
pub trait DepositStream: Sync {
    /// Calls `f` with every pair, in order.
    fn each(&self, f: &mut dyn FnMut(Vec3, f64));
}

impl<F: Fn(&mut dyn FnMut(Vec3, f64)) + Sync> DepositStream for F {
    fn each(&self, f: &mut dyn FnMut(Vec3, f64)) {
        self(f)
    }
}

/// Fewer samples than this per thread are deposited serially (the slabs' walks would cost more
/// than they share).
const MIN_PARALLEL_SAMPLES: usize = 20_000;

/// No slab owns this brick (yet).
const NONE: u32 = u32::MAX;

/// What one slab gathered: the bricks it touched, each with its voxels' new values and the
/// first (sample, corner) that touched it when the brick was not stored before.
struct SlabBuffer {
    bricks: Vec<UVec3>,
    /// `Some(sample × 8 + corner)` for a brick to allocate, `None` for a stored one.
    first_touch: Vec<Option<u64>>,
    values: Vec<f64>,
}

impl DirtVolume {
    /// Adds every `(p, kg)` of `stream` to `channel` as [`DirtVolume::deposit_at`] would, one
    /// by one in order (the same bytes, the same bricks in the same order), in parallel over
    /// slabs of the grid. Returns the amount added.
    pub fn deposit_stream(&mut self, channel: usize, stream: &impl DepositStream) -> f64 {
        if channel >= self.channels.len() {
            return 0.0;
        }
        let axis = self.slab_axis();
        let layers = self.bricks.grid()[axis] as usize;
        let threads = rayon::current_num_threads().min(layers);
        let counts = self.samples_per_layer(stream, axis, layers);
        let total_samples: usize = counts.iter().sum();
        if threads < 2 || total_samples < MIN_PARALLEL_SAMPLES * threads {
            let mut total = 0.0;
            stream.each(&mut |p, kg| total += self.deposit_at(channel, p, kg));
            return total;
        }
        let cuts = balanced_cuts(&counts, threads);
        let slabs: Vec<(u32, u32)> = cuts.windows(2).map(|w| (w[0], w[1])).collect();
        let this = &*self;
        let buffers: Vec<(SlabBuffer, f64)> = slabs
            .par_iter()
            .map(|&(lo, hi)| this.deposit_slab(channel, stream, axis, lo, hi))
            .collect();
        // Allocate the new bricks in the serial loop's order, then copy the slabs' values in.
        let mut new: Vec<(u64, UVec3)> = buffers
            .iter()
            .flat_map(|(b, _)| {
                b.bricks
                    .iter()
                    .zip(&b.first_touch)
                    .filter_map(|(&brick, t)| t.map(|t| (t, brick)))
            })
            .collect();
        new.sort_unstable_by_key(|&(t, _)| t);
        for (_, brick) in new {
            self.allocated_slot(brick * BRICK);
        }
        let data = &mut self.channels[channel].amount_kg;
        for (b, _) in &buffers {
            for (k, &brick) in b.bricks.iter().enumerate() {
                let slot = self.bricks.brick_slot(brick).expect("allocated above");
                data[slot * BRICK_VOXELS..(slot + 1) * BRICK_VOXELS]
                    .copy_from_slice(&b.values[k * BRICK_VOXELS..(k + 1) * BRICK_VOXELS]);
            }
        }
        self.sums.mark_all(channel);
        // Slab 0 summed every amount deposit_at would have added, in order.
        buffers[0].1
    }

    /// The axis with the most brick layers.
    fn slab_axis(&self) -> usize {
        let g = self.bricks.grid();
        if g.x >= g.y && g.x >= g.z {
            0
        } else if g.y >= g.z {
            1
        } else {
            2
        }
    }

    /// The brick layer along `axis` of the lower corners of the stencil at `p`.
    fn base_layer(&self, p: Vec3, axis: usize) -> u32 {
        let g = (p[axis] - self.origin[axis]) / self.voxel_size_m - 0.5;
        let max = (self.dims[axis] as f32 - 1.0).max(0.0);
        let base = (g.clamp(0.0, max).floor() as u32).min(self.dims[axis].saturating_sub(1));
        base / BRICK
    }

    /// How many valid samples have their stencil's base in each brick layer along `axis`.
    fn samples_per_layer(
        &self,
        stream: &impl DepositStream,
        axis: usize,
        layers: usize,
    ) -> Vec<usize> {
        let mut counts = vec![0usize; layers.max(1)];
        stream.each(&mut |p, kg| {
            if valid(p, kg) {
                counts[(self.base_layer(p, axis) as usize).min(layers - 1)] += 1;
            }
        });
        counts
    }

    /// Walks `stream` and gathers the parts that fall in brick layers `lo..hi` along `axis`.
    /// Also returns the sum of every amount added (whichever slab it falls in).
    fn deposit_slab(
        &self,
        channel: usize,
        stream: &impl DepositStream,
        axis: usize,
        lo: u32,
        hi: u32,
    ) -> (SlabBuffer, f64) {
        let grid = self.bricks.grid();
        let mut extent = grid;
        extent[axis] = hi - lo;
        let index = |b: UVec3| {
            let mut l = b;
            l[axis] -= lo;
            l.x as usize + extent.x as usize * (l.y as usize + extent.y as usize * l.z as usize)
        };
        let mut local = vec![NONE; extent.x as usize * extent.y as usize * extent.z as usize];
        let mut out = SlabBuffer {
            bricks: Vec::new(),
            first_touch: Vec::new(),
            values: Vec::new(),
        };
        let data = &self.channels[channel].amount_kg;
        let mut total = 0.0;
        let mut sample = 0u64;
        stream.each(&mut |p, kg| {
            let s = sample;
            sample += 1;
            if !valid(p, kg) {
                return;
            }
            // deposit_at adds exactly kg: its weights are non-negative and sum to about 1.
            total += kg;
            let base = self.base_layer(p, axis);
            // One layer of margin: the stencil's corners lie in layers `base` and `base + 1`.
            if base + 1 < lo || base > hi {
                return;
            }
            let corners = self.corners(p);
            let wsum: f64 = corners.iter().filter(|c| c.1 > 0.0).map(|c| c.1).sum();
            if wsum <= 0.0 {
                return;
            }
            for (n, &(v, w)) in corners.iter().enumerate() {
                let b = v / BRICK;
                if w <= 0.0 || b[axis] < lo || b[axis] >= hi {
                    continue;
                }
                let i = index(b);
                if local[i] == NONE {
                    local[i] = out.bricks.len() as u32;
                    out.bricks.push(b);
                    match self.bricks.brick_slot(b) {
                        Some(slot) => {
                            out.first_touch.push(None);
                            out.values.extend_from_slice(
                                &data[slot * BRICK_VOXELS..(slot + 1) * BRICK_VOXELS],
                            );
                        }
                        None => {
                            out.first_touch.push(Some(s * 8 + n as u64));
                            out.values.extend(std::iter::repeat_n(0.0, BRICK_VOXELS));
                        }
                    }
                }
                let at = local[i] as usize * BRICK_VOXELS + crate::bricks::local(v);
                out.values[at] += kg * (w / wsum);
            }
        });
        (out, total)
    }
}

/// What deposit_at accepts.
fn valid(p: Vec3, kg: f64) -> bool {
    kg.is_finite() && kg > 0.0 && p.is_finite()
}

/// Layer indices cutting `counts` into `parts` runs of about equal sums (first 0, last the
/// number of layers; every run at least one layer).
fn balanced_cuts(counts: &[usize], parts: usize) -> Vec<u32> {
    let total: usize = counts.iter().sum();
    let n = counts.len();
    let mut cuts = vec![0u32];
    let mut acc = 0usize;
    for (layer, &c) in counts.iter().enumerate() {
        acc += c;
        let made = cuts.len() - 1;
        let left_layers = n - (layer + 1);
        let left_parts = parts - 1 - made;
        if left_parts > 0
            && left_layers >= left_parts
            && (acc * parts >= total * (made + 1) || left_layers == left_parts)
        {
            cuts.push(layer as u32 + 1);
        }
    }
    cuts.push(n as u32);
    cuts.dedup();
    cuts
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points scattered over a box's faces and round its corners, some outside the grid.
    fn points(n: usize) -> Vec<(Vec3, f64)> {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        (0..n)
            .map(|i| {
                let p = Vec3::new(next(), next(), next()) * 1.2 - 0.1;
                let kg = if i % 97 == 0 {
                    -1.0
                } else {
                    1e-6 * f64::from(next())
                };
                (p, kg)
            })
            .collect()
    }

    fn volume() -> DirtVolume {
        let mut v = DirtVolume::covering(Vec3::ZERO, Vec3::ONE, 0.01);
        v.ensure_channel("dust");
        v.ensure_channel("stain");
        // A brick stored before, with something in it, and one in another channel.
        v.deposit_at(0, Vec3::splat(0.5), 1e-3);
        v.deposit_at(1, Vec3::new(0.1, 0.9, 0.2), 2e-3);
        v
    }

    #[test]
    fn the_parallel_deposit_gives_the_serial_bytes_on_any_thread_count() {
        let samples = points(150_000);
        let mut serial = volume();
        let mut want = 0.0;
        for &(p, kg) in &samples {
            want += serial.deposit_at(0, p, kg);
        }
        let stream = |f: &mut dyn FnMut(Vec3, f64)| {
            for &(p, kg) in &samples {
                f(p, kg);
            }
        };
        for threads in [1, 2, 3, 5] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut v = volume();
            let got = pool.install(|| v.deposit_stream(0, &stream));
            assert_eq!(got, want, "{threads} threads: the amount added");
            assert!(
                v == serial,
                "{threads} threads: the same bricks, order and bytes"
            );
            assert_eq!(v.total_kg(0), serial.total_kg(0));
        }
    }

    #[test]
    fn cuts_are_balanced_and_cover_every_layer() {
        assert_eq!(balanced_cuts(&[5, 5, 5, 5], 2), vec![0, 2, 4]);
        assert_eq!(balanced_cuts(&[0, 0, 100, 0], 2), vec![0, 3, 4]);
        assert_eq!(balanced_cuts(&[1, 1], 2), vec![0, 1, 2]);
        let cuts = balanced_cuts(&[9, 0, 0, 0, 0, 1], 3);
        assert_eq!((cuts[0], *cuts.last().unwrap()), (0, 6));
        assert!(cuts.windows(2).all(|w| w[0] < w[1]), "{cuts:?}");
    }
}
