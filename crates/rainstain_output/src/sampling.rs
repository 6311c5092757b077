//! Reading a [`DirtVolume`] at surface points: per-vertex dirt amounts.
//!
//! Dirt models deposit at the surface point (the wall contact), with the volume's trilinear
//! stencil. So the amount "on" a vertex is the trilinear sample *at the vertex position itself*,
//! not at a point offset along the normal: sampling elsewhere would blur in dirt from the
//! other side of thin walls and lose it on sharp edges.

use rainstain_dirt::DirtVolume;
use rainstain_mesh::TriMesh;
use rayon::prelude::*;

use crate::OutputError;

/// One dirt channel sampled at every vertex of a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexChannel {
    /// The channel name, as in the volume (for example `"insoluble"`).
    pub name: String,
    /// The trilinear sample at each vertex, kilograms per voxel (the volume's unit), one value
    /// per entry of `mesh.positions`.
    pub amount_kg: Vec<f64>,
}

/// Checks that `volume` can be sampled without panicking: positive finite voxel size, no zero
/// dimension, and every channel holding exactly `dims.x * dims.y * dims.z` values.
pub fn validate_volume(volume: &DirtVolume) -> Result<(), String> {
    if !(volume.voxel_size_m.is_finite() && volume.voxel_size_m > 0.0) {
        return Err(format!(
            "voxel size {} m is not a positive finite number",
            volume.voxel_size_m
        ));
    }
    if !volume.origin.is_finite() {
        return Err(format!("origin {} is not finite", volume.origin));
    }
    if volume.dims.min_element() == 0 {
        return Err(format!("dims {} have a zero axis", volume.dims));
    }
    let expected = (volume.dims.x as u128) * (volume.dims.y as u128) * (volume.dims.z as u128);
    for c in &volume.channels {
        if c.amount_kg.len() as u128 != expected {
            return Err(format!(
                "channel '{}' has {} values but dims {} need {}",
                c.name,
                c.amount_kg.len(),
                volume.dims,
                expected
            ));
        }
    }
    Ok(())
}

/// Samples every channel of `volume` at every vertex of `mesh` (at the vertex position, see the
/// module docs). The result has one [`VertexChannel`] per volume channel, in volume order.
pub fn sample_vertex_dirt(
    volume: &DirtVolume,
    mesh: &TriMesh,
) -> Result<Vec<VertexChannel>, OutputError> {
    validate_volume(volume).map_err(OutputError::Invalid)?;
    Ok(volume
        .channels
        .iter()
        .enumerate()
        .map(|(c, ch)| VertexChannel {
            name: ch.name.clone(),
            amount_kg: sample_points(volume, c, &mesh.positions),
        })
        .collect())
}

/// Samples channel `channel` at each point. The caller has validated the volume and the index.
pub(crate) fn sample_points(
    volume: &DirtVolume,
    channel: usize,
    points: &[glam::Vec3],
) -> Vec<f64> {
    points
        .par_iter()
        .map(|&p| {
            if p.is_finite() {
                volume.sample(channel, p)
            } else {
                0.0
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{UVec3, Vec3};

    #[test]
    fn samples_at_the_vertex_itself() {
        let mut v = DirtVolume::covering(Vec3::ZERO, Vec3::splat(1.0), 0.25);
        let c = v.ensure_channel("insoluble");
        // Put dirt in the voxel whose centre is (0.125, 0.125, 0.125).
        let i = v.index(0, 0, 0);
        v.channels[c].amount_kg[i] = 2.0;
        let mesh = TriMesh {
            positions: vec![Vec3::splat(0.125), Vec3::splat(0.875)],
            ..Default::default()
        };
        let d = sample_vertex_dirt(&v, &mesh).unwrap();
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].name, "insoluble");
        assert!((d[0].amount_kg[0] - 2.0).abs() < 1e-9);
        assert_eq!(d[0].amount_kg[1], 0.0);
    }

    #[test]
    fn bad_volumes_are_errors_not_panics() {
        let mut v = DirtVolume::covering(Vec3::ZERO, Vec3::ONE, 0.5);
        v.ensure_channel("a");
        v.channels[0].amount_kg.pop();
        let mesh = TriMesh {
            positions: vec![Vec3::ZERO],
            ..Default::default()
        };
        assert!(sample_vertex_dirt(&v, &mesh).is_err());
        let mut w = DirtVolume::covering(Vec3::ZERO, Vec3::ONE, 0.5);
        w.dims = UVec3::new(0, 1, 1);
        assert!(sample_vertex_dirt(&w, &mesh).is_err());
    }
}
