//! Each brick's sum per channel, kept between steps: the ledger recounts the store every step,
//! and only the bricks written since need their sums again.

use crate::bricks::BRICK_VOXELS;

/// The sum of up to a brick's values: eight interleaved lanes (one running sum is
/// latency-bound on its additions), then the lanes in a fixed order.
pub fn block_sum(v: &[f64]) -> f64 {
    let mut lanes = [0.0f64; 8];
    let chunks = v.chunks_exact(8);
    let rest: f64 = chunks.remainder().iter().sum();
    for c in chunks {
        for (l, x) in lanes.iter_mut().zip(c) {
            *l += x;
        }
    }
    ((lanes[0] + lanes[4]) + (lanes[1] + lanes[5]))
        + ((lanes[2] + lanes[6]) + (lanes[3] + lanes[7]))
        + rest
}

/// Per channel the sum of each brick, valid for the bricks not marked written since.
#[derive(Clone, Debug, Default)]
pub struct BrickSums {
    /// `sums[channel][brick]`, kg.
    sums: Vec<Vec<f64>>,
    /// Per brick: written since its sums were taken.
    dirty: Vec<bool>,
}

impl BrickSums {
    /// Sums for `channels` channels over `bricks` bricks, all still to be taken.
    pub fn new(channels: usize, bricks: usize) -> Self {
        Self {
            sums: vec![vec![0.0; bricks]; channels],
            dirty: vec![true; bricks],
        }
    }

    /// A brick was allocated (its sums are taken at the next refresh).
    pub fn add_brick(&mut self) {
        self.sums.iter_mut().for_each(|s| s.push(0.0));
        self.dirty.push(true);
    }

    /// A channel was added: every brick's sums are taken again.
    pub fn add_channel(&mut self) {
        self.sums.push(vec![0.0; self.dirty.len()]);
        self.dirty.fill(true);
    }

    /// The brick of storage index `slot` was written.
    #[inline]
    pub fn mark(&mut self, slot: usize) {
        self.dirty[slot / BRICK_VOXELS] = true;
    }

    /// Every brick was written.
    pub fn mark_all(&mut self) {
        self.dirty.fill(true);
    }

    /// Takes the sums of the bricks written since the last refresh.
    pub fn refresh(&mut self, data: &[&[f64]]) {
        for (b, d) in self.dirty.iter_mut().enumerate().filter(|(_, d)| **d) {
            for (s, v) in self.sums.iter_mut().zip(data) {
                s[b] = block_sum(&v[b * BRICK_VOXELS..(b + 1) * BRICK_VOXELS]);
            }
            *d = false;
        }
    }

    /// The sum of channel `c` (values `data`): the bricks' sums (taken now for bricks written
    /// since the last refresh, so the result is the same either way), summed in brick order.
    pub fn total(&self, c: usize, data: &[f64]) -> f64 {
        let per: Vec<f64> = self
            .dirty
            .iter()
            .enumerate()
            .map(|(b, &d)| {
                if d {
                    block_sum(&data[b * BRICK_VOXELS..(b + 1) * BRICK_VOXELS])
                } else {
                    self.sums[c][b]
                }
            })
            .collect();
        crate::volume::sum_kg(&per)
    }
}
