//! The `DirtVolume`: a voxel grid of dirt amounts around one object's surface.

use bevy_ecs::component::Component;
use glam::{UVec3, Vec3};
use serde::{Deserialize, Serialize};

/// One named dirt kind stored in a volume (for example `"insoluble"` or `"soluble"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DirtChannel {
    /// The dirt kind's name, unique within a volume.
    pub name: String,
    /// Amount of dirt per voxel, kilograms, `dims.x * dims.y * dims.z` values, x fastest.
    pub amount_kg: Vec<f64>,
}

/// A 3-D grid of dirt amounts around an object's surface, one channel per dirt kind.
///
/// Voxel `(i, j, k)` has its centre at `origin + (i + 0.5, j + 0.5, k + 0.5) * voxel_size_m`.
/// Amounts are stored in f64 so that conservation accounting holds to 1e-6 over long runs.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DirtVolume {
    /// The corner of voxel (0, 0, 0), metres.
    pub origin: Vec3,
    /// The edge length of one cubic voxel, metres.
    pub voxel_size_m: f32,
    /// Voxels along x, y and z.
    pub dims: UVec3,
    /// One entry per dirt kind.
    pub channels: Vec<DirtChannel>,
}

impl DirtVolume {
    /// An empty volume (no channels) covering `[min, max]` with cubic voxels of `voxel_size_m`.
    pub fn covering(min: Vec3, max: Vec3, voxel_size_m: f32) -> Self {
        let extent = (max - min).max(Vec3::splat(voxel_size_m));
        let dims = (extent / voxel_size_m).ceil().as_uvec3().max(UVec3::ONE);
        Self {
            origin: min,
            voxel_size_m,
            dims,
            channels: Vec::new(),
        }
    }

    /// Number of voxels.
    pub fn voxel_count(&self) -> usize {
        (self.dims.x as usize) * (self.dims.y as usize) * (self.dims.z as usize)
    }

    /// Linear index of voxel `(i, j, k)` (x fastest).
    pub fn index(&self, i: u32, j: u32, k: u32) -> usize {
        (i as usize) + (self.dims.x as usize) * ((j as usize) + (self.dims.y as usize) * (k as usize))
    }

    /// The centre of voxel `(i, j, k)`, metres.
    pub fn voxel_centre(&self, i: u32, j: u32, k: u32) -> Vec3 {
        self.origin + (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * self.voxel_size_m
    }

    /// The channel index of dirt kind `name`, adding a zeroed channel if it is new.
    pub fn ensure_channel(&mut self, name: &str) -> usize {
        if let Some(c) = self.channel_index(name) {
            return c;
        }
        self.channels.push(DirtChannel {
            name: name.to_string(),
            amount_kg: vec![0.0; self.voxel_count()],
        });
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

    /// Total amount in a channel, kilograms.
    pub fn total_kg(&self, channel: usize) -> f64 {
        self.channels[channel].amount_kg.iter().sum()
    }

    /// The eight voxels around point `p` and their trilinear weights (summing to 1), clamped
    /// to the grid. Used both to sample and to deposit, so that deposits are conservative.
    pub fn trilinear_stencil(&self, p: Vec3) -> [(usize, f64); 8] {
        let g = (p - self.origin) / self.voxel_size_m - 0.5;
        let max = (self.dims.as_vec3() - 1.0).max(Vec3::ZERO);
        let g = g.clamp(Vec3::ZERO, max);
        let base = g.floor().as_uvec3().min(self.dims.saturating_sub(UVec3::ONE));
        let f = g - base.as_vec3();
        let mut out = [(0usize, 0f64); 8];
        for (n, slot) in out.iter_mut().enumerate() {
            let o = UVec3::new((n & 1) as u32, ((n >> 1) & 1) as u32, ((n >> 2) & 1) as u32);
            let c = (base + o).min(self.dims - 1);
            let w = (if o.x == 1 { f.x } else { 1.0 - f.x })
                * (if o.y == 1 { f.y } else { 1.0 - f.y })
                * (if o.z == 1 { f.z } else { 1.0 - f.z });
            *slot = (self.index(c.x, c.y, c.z), w as f64);
        }
        out
    }

    /// Trilinearly interpolated amount of `channel` at point `p`, kilograms per voxel.
    pub fn sample(&self, channel: usize, p: Vec3) -> f64 {
        let data = &self.channels[channel].amount_kg;
        self.trilinear_stencil(p)
            .iter()
            .map(|&(i, w)| data[i] * w)
            .sum()
    }
}
