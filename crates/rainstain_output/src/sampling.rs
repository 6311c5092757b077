//! Reading a [`DirtVolume`] at surface points: per-vertex dirt amounts.
//!
//! Dirt models deposit at the surface point (the wall contact), with the volume's trilinear
//! stencil. So the amount "on" a vertex is the trilinear sample *at the vertex position itself*,
//! not at a point offset along the normal: sampling elsewhere would blur in dirt from the
//! other side of thin walls and lose it on sharp edges.

use glam::Vec3;
use rainstain_dirt::DirtVolume;
use rainstain_mesh::TriMesh;
use rayon::prelude::*;

use crate::OutputError;

/// One dirt channel sampled at every vertex of a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexChannel {
    /// The channel name, as in the volume (for example `"insoluble"`).
    pub name: String,
    /// Surface density at each vertex, kg/m², one value per entry of `mesh.positions`.
    pub kg_m2: Vec<f64>,
}

/// The dirt on one object's surface, readable as surface density (kg/m²) at surface points.
///
/// The store is the physics' sparse [`DirtVolume`] (kilograms per voxel). A voxel holds the
/// dirt of whatever surface passes through it, so its amount depends on how much surface that
/// is: the density at a point is the dirt sample over the sample of the surface area splatted
/// with the same stencil ([`rainstain_dirt::AREA_CHANNEL`], the one the dirt models read). A
/// volume without that channel (one written by hand or by an older tool) gets it here, from
/// the mesh. Every output reads dirt through [`surface_density_kg_m2`] only.
#[derive(Clone, Debug)]
pub struct DirtField {
    /// The volume the dirt lives in (kilograms per voxel), with its area channel.
    pub volume: DirtVolume,
}

impl DirtField {
    /// The field of `volume` over the surface `mesh` (the object's own surface, the one the
    /// dirt was deposited on).
    pub fn new(mut volume: DirtVolume, mesh: &TriMesh) -> Result<Self, OutputError> {
        validate_volume(&volume).map_err(OutputError::Invalid)?;
        if volume.channel_index(rainstain_dirt::AREA_CHANNEL).is_none() {
            volume.splat_surface_area(area_samples(mesh, 0.5 * volume.voxel_size_m));
        }
        Ok(Self { volume })
    }

    /// The channel index of `name`, if the store has it.
    pub fn channel_index(&self, name: &str) -> Option<usize> {
        self.volume.channel_index(name)
    }

    /// The channel names, in store order (the store's area channel is not dirt: left out).
    pub fn channel_names(&self) -> Vec<String> {
        self.volume
            .channels()
            .iter()
            .filter(|c| c.name != rainstain_dirt::AREA_CHANNEL)
            .map(|c| c.name.clone())
            .collect()
    }
}

/// `(centroid, area m²)` of sub-triangles of `mesh` with edges at most `step_m`, so the splat
/// is smooth at voxel scale (as the deposits along a particle's path are).
fn area_samples(mesh: &TriMesh, step_m: f32) -> Vec<(Vec3, f64)> {
    let mut out = Vec::new();
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.triangle(t);
        let longest = (b - a).length().max((c - b).length()).max((a - c).length());
        if !longest.is_finite() {
            continue;
        }
        let n = ((longest / step_m).ceil() as u32).clamp(1, 4096);
        let share = 0.5 * mesh.double_area(t) / f64::from(n * n);
        let (e1, e2) = ((b - a) / n as f32, (c - a) / n as f32);
        for j in 0..n {
            for i in 0..(n - j) {
                let o = a + e1 * i as f32 + e2 * j as f32;
                out.push((o + (e1 + e2) / 3.0, share));
                if i + j + 1 < n {
                    out.push((o + (e1 + e2) * (2.0 / 3.0), share));
                }
            }
        }
    }
    out
}

/// The surface density of `channel` (kg/m²) at the surface point `point` with outward unit
/// `normal`. This is the one place outputs read dirt from: the physics store's own reading
/// ([`DirtVolume::surface_density_kg_m2`]), what the dirt models wash and deposit by. A
/// non-finite point reads 0.
pub fn surface_density_kg_m2(field: &DirtField, channel: usize, point: Vec3, normal: Vec3) -> f64 {
    if !point.is_finite() {
        return 0.0;
    }
    field.volume.surface_density_kg_m2(channel, point, normal)
}

/// Checks that `volume` can be sampled without panicking: positive finite voxel size, a finite
/// origin and no zero dimension (the channels' lengths are the store's own invariant).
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
    Ok(())
}

/// Samples every channel of `field` at every vertex of `mesh` (surface density, kg/m², with
/// the mesh's vertex normals). One [`VertexChannel`] per channel, in store order.
pub fn sample_vertex_dirt(field: &DirtField, mesh: &TriMesh) -> Vec<VertexChannel> {
    let normals = mesh.vertex_normals();
    let channels = field.volume.channels();
    (0..channels.len())
        .filter(|&c| channels[c].name != rainstain_dirt::AREA_CHANNEL)
        .map(|c| VertexChannel {
            name: channels[c].name.clone(),
            kg_m2: sample_points(field, c, &mesh.positions, &normals),
        })
        .collect()
}

/// Samples channel `channel` at each point (kg/m²); `normals` has one entry per point.
pub(crate) fn sample_points(
    field: &DirtField,
    channel: usize,
    points: &[Vec3],
    normals: &[Vec3],
) -> Vec<f64> {
    points
        .par_iter()
        .zip(normals)
        .map(|(&p, &n)| surface_density_kg_m2(field, channel, p, n))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::UVec3;

    /// A 1 m square in the plane y = 0.3 (facing +y), off the voxel grid's planes.
    fn square() -> TriMesh {
        TriMesh {
            name: "square".into(),
            positions: vec![
                Vec3::new(0.1, 0.3, 0.1),
                Vec3::new(0.1, 0.3, 0.9),
                Vec3::new(0.9, 0.3, 0.9),
                Vec3::new(0.9, 0.3, 0.1),
            ],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            uvs: None,
        }
    }

    #[test]
    fn uniform_dust_reads_back_as_its_surface_density() {
        // 0.05 kg/m² deposited as the dirt models do: amounts at surface points through the
        // trilinear stencil, here on a fine lattice of the square.
        let mesh = square();
        let mut v = DirtVolume::covering(Vec3::ZERO, Vec3::ONE, 0.07);
        let c = v.ensure_channel("insoluble");
        let n = 200;
        let cell = 0.8 / n as f32;
        for i in 0..n {
            for j in 0..n {
                let p = Vec3::new(
                    0.1 + (i as f32 + 0.5) * cell,
                    0.3,
                    0.1 + (j as f32 + 0.5) * cell,
                );
                v.deposit_at(c, p, 0.05 * f64::from(cell * cell));
            }
        }
        let field = DirtField::new(v, &mesh).unwrap();
        for p in [
            Vec3::new(0.5, 0.3, 0.5),
            Vec3::new(0.2, 0.3, 0.73),
            Vec3::new(0.1, 0.3, 0.1),
        ] {
            let d = surface_density_kg_m2(&field, c, p, Vec3::Y);
            assert!((d - 0.05).abs() < 0.05 * 0.02, "{p}: {d} kg/m²");
        }
        // Far from the surface there is nothing.
        assert_eq!(
            surface_density_kg_m2(&field, c, Vec3::new(0.5, 0.95, 0.5), Vec3::Y),
            0.0
        );
        let at_vertices = sample_vertex_dirt(&field, &mesh);
        assert_eq!(at_vertices[0].name, "insoluble");
        assert!(
            at_vertices[0]
                .kg_m2
                .iter()
                .all(|&d| (d - 0.05).abs() < 1e-3)
        );
    }

    #[test]
    fn bad_volumes_are_errors_not_panics() {
        let brick = vec![glam::UVec3::ZERO];
        let short = vec![("a".to_string(), vec![0.0; rainstain_dirt::BRICK_VOXELS - 1])];
        assert!(DirtVolume::from_parts(Vec3::ZERO, 0.5, UVec3::ONE, brick, short).is_err());
        let mut w = DirtVolume::covering(Vec3::ZERO, Vec3::ONE, 0.5);
        w.dims = UVec3::new(0, 1, 1);
        assert!(DirtField::new(w, &square()).is_err());
    }
}
