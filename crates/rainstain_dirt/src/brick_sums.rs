//! Each brick's sum per channel, kept between steps: the ledger recounts the store every step,
//! and only the bricks written since need their sums again.

use rayon::prelude::*;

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

/// Bricks per group of the second level: the total of a channel is the sum of its groups'
/// sums, so a step that wrote a few bricks re-adds a few groups, not every brick.
const GROUP: usize = 256;

/// Written bricks from which their sums are taken in parallel.
const PARALLEL_BRICKS: usize = 512;

/// One channel's sums: per brick and per group of [`GROUP`] bricks, valid for the bricks
/// (groups) not marked written since.
#[derive(Clone, Debug, Default)]
struct ChannelSums {
    /// Per brick, kg.
    bricks: Vec<f64>,
    /// Per group, kg.
    groups: Vec<f64>,
    /// Per brick: written since its sum was taken.
    dirty: Vec<bool>,
    /// The bricks marked since the last refresh, each once.
    written: Vec<u32>,
    /// Per group: one of its bricks was written since its sum was taken.
    group_dirty: Vec<bool>,
    /// The written bricks' new sums, kept to reuse its storage.
    scratch: Vec<f64>,
}

impl ChannelSums {
    fn new(bricks: usize) -> Self {
        let mut c = Self::default();
        (0..bricks).for_each(|_| c.add_brick());
        c
    }

    fn add_brick(&mut self) {
        let b = self.bricks.len();
        self.bricks.push(0.0);
        self.dirty.push(true);
        self.written.push(b as u32);
        if b / GROUP >= self.groups.len() {
            self.groups.push(0.0);
            self.group_dirty.push(true);
        }
        self.group_dirty[b / GROUP] = true;
    }

    #[inline]
    fn mark(&mut self, b: usize) {
        if !self.dirty[b] {
            self.dirty[b] = true;
            self.written.push(b as u32);
            self.group_dirty[b / GROUP] = true;
        }
    }

    fn mark_all(&mut self) {
        self.dirty.fill(true);
        self.written = (0..self.dirty.len() as u32).collect();
        self.group_dirty.fill(true);
    }

    fn refresh(&mut self, data: &[f64]) {
        // A step writes thousands of scattered bricks (5,300 of the facade's 110,000 at each
        // exchange): summing them is memory-bound, so the sums are taken in parallel (each
        // brick's sum alone, the same bits whatever the threads) and stored after.
        let brick_sum = |&b: &u32| {
            let b = b as usize;
            block_sum(&data[b * BRICK_VOXELS..(b + 1) * BRICK_VOXELS])
        };
        let mut sums = std::mem::take(&mut self.scratch);
        sums.clear();
        if self.written.len() >= PARALLEL_BRICKS {
            self.written
                .par_iter()
                .with_min_len(PARALLEL_BRICKS / 2)
                .map(brick_sum)
                .collect_into_vec(&mut sums);
        } else {
            sums.extend(self.written.iter().map(brick_sum));
        }
        for (&b, &sum) in self.written.iter().zip(&sums) {
            self.bricks[b as usize] = sum;
            self.dirty[b as usize] = false;
        }
        self.scratch = sums;
        for &b in &self.written {
            let g = b as usize / GROUP;
            if self.group_dirty[g] {
                let range = g * GROUP..((g + 1) * GROUP).min(self.bricks.len());
                self.groups[g] = block_sum(&self.bricks[range]);
                self.group_dirty[g] = false;
            }
        }
        self.written.clear();
    }

    fn total(&self, data: &[f64]) -> f64 {
        let n = self.bricks.len();
        let per_group: Vec<f64> = (0..self.groups.len())
            .map(|g| {
                if !self.group_dirty[g] {
                    return self.groups[g];
                }
                let bricks: Vec<f64> = (g * GROUP..((g + 1) * GROUP).min(n))
                    .map(|b| {
                        if self.dirty[b] {
                            block_sum(&data[b * BRICK_VOXELS..(b + 1) * BRICK_VOXELS])
                        } else {
                            self.bricks[b]
                        }
                    })
                    .collect();
                block_sum(&bricks)
            })
            .collect();
        block_sum(&per_group)
    }
}

/// Per channel the sum of each brick and of each group of bricks, kept between steps (a
/// channel's total is the sum of its groups' sums, so a step that wrote a few bricks of one
/// channel re-adds those bricks and groups only).
#[derive(Clone, Debug, Default)]
pub struct BrickSums {
    channels: Vec<ChannelSums>,
    bricks: usize,
}

impl BrickSums {
    /// Sums for `channels` channels over `bricks` bricks, all still to be taken.
    pub fn new(channels: usize, bricks: usize) -> Self {
        Self {
            channels: (0..channels).map(|_| ChannelSums::new(bricks)).collect(),
            bricks,
        }
    }

    /// A brick was allocated (its sums are taken at the next refresh).
    pub fn add_brick(&mut self) {
        self.bricks += 1;
        self.channels.iter_mut().for_each(ChannelSums::add_brick);
    }

    /// A channel was added (its sums are taken at the next refresh).
    pub fn add_channel(&mut self) {
        self.channels.push(ChannelSums::new(self.bricks));
    }

    /// The brick of storage index `slot` of `channel` was written.
    #[inline]
    pub fn mark(&mut self, channel: usize, slot: usize) {
        self.channels[channel].mark(slot / BRICK_VOXELS);
    }

    /// Every brick of `channel` was written.
    pub fn mark_all(&mut self, channel: usize) {
        self.channels[channel].mark_all();
    }

    /// Takes the sums of the bricks (and groups) written since the last refresh; `data` holds
    /// every channel's values.
    pub fn refresh(&mut self, data: &[&[f64]]) {
        for (c, d) in self.channels.iter_mut().zip(data) {
            c.refresh(d);
        }
    }

    /// The sum of channel `c` (values `data`): its groups' sums of its bricks' sums (taken now
    /// where written since the last refresh, so the result is the same either way), in order.
    pub fn total(&self, c: usize, data: &[f64]) -> f64 {
        self.channels[c].total(data)
    }
}
