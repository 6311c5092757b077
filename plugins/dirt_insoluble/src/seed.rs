//! The initial dust: by face orientation, distributed into the volume mass-exactly.

use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain_dirt::{
    DirtKinds, DirtLedger, DirtVolume, ExposedSurface, ExposedSurfaces, INSOLUBLE, surface_point,
};
use rainstain_mesh::{SignedDistance, TriMesh};
use rainstain_wall::Wall;

use crate::params::InsolubleParams;

/// Marks a volume whose dust has been seeded (so it is seeded once).
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct InsolubleSeeded;

/// Seeds `channel` of `volume` with the dust of the exposed surface of `mesh`: density
/// [`InsolubleParams::density_kg_m2`] times area, split over sub-triangles no larger than a
/// voxel ([`surface_samples`]) and deposited at their centroids through the trilinear stencil.
/// Returns the kg added (exactly the sum of density × area, up to rounding).
pub fn seed_from_mesh(
    volume: &mut DirtVolume,
    channel: usize,
    mesh: &TriMesh,
    params: &InsolubleParams,
) -> f64 {
    let surface = ExposedSurface::new(mesh, volume.voxel_size_m);
    seed_from_surface(volume, channel, &surface, params)
}

/// [`seed_from_mesh`] on a mesh's exposed surface made beforehand (the one the area channel
/// was splatted from, [`ExposedSurfaces`]).
pub fn seed_from_surface(
    volume: &mut DirtVolume,
    channel: usize,
    surface: &ExposedSurface,
    params: &InsolubleParams,
) -> f64 {
    // The same bytes as depositing the samples one by one, on every thread.
    volume.deposit_stream(channel, &|f: &mut dyn FnMut(Vec3, f64)| {
        surface.for_each_sample(|s| {
            let kg = params.density_kg_m2(s.normal) * s.area_m2;
            if kg > 0.0 && kg.is_finite() {
                f(s.point, kg);
            }
        });
    })
}

/// Seeds a volume whose wall has no mesh (a plane): every voxel whose centre is within half a
/// voxel of the surface gets density × voxel² at its surface point. Returns the kg added.
pub fn seed_from_sdf(
    volume: &mut DirtVolume,
    channel: usize,
    sdf: &(impl SignedDistance + ?Sized),
    params: &InsolubleParams,
) -> f64 {
    let s = volume.voxel_size_m;
    let area = f64::from(s) * f64::from(s);
    let dims = volume.dims;
    let mut total = 0.0;
    for k in 0..dims.z {
        for j in 0..dims.y {
            for i in 0..dims.x {
                let centre = volume.voxel_centre(i, j, k);
                let (p, d, n) = surface_point(sdf, centre);
                if d.abs() <= 0.5 * s {
                    total += volume.deposit_at(channel, p, params.density_kg_m2(n) * area);
                }
            }
        }
    }
    total
}

/// Seeds `channel` of `wall`'s volume (entity `entity`) with `params`' layer: from the
/// mesh's exposed surface (taken from `cache`, made there on first use, where there is one),
/// or from the SDF for a wall without a mesh. Returns the kg added.
pub fn seed_wall(
    volume: &mut DirtVolume,
    channel: usize,
    (entity, wall): (Entity, &Wall),
    cache: Option<&mut ExposedSurfaces>,
    params: &InsolubleParams,
) -> f64 {
    match (&wall.mesh, cache) {
        (Some(mesh), Some(cache)) => {
            let surface = cache.get_or_make(entity, mesh, Some(&*wall.sdf), volume.voxel_size_m);
            seed_from_surface(volume, channel, &surface, params)
        }
        (Some(mesh), None) => seed_from_mesh(volume, channel, mesh, params),
        (None, _) => seed_from_sdf(volume, channel, &*wall.sdf, params),
    }
}

/// Dirt stage, prepare: seeds every not yet seeded volume and books the dust as initial.
pub fn seed_insoluble(
    mut commands: Commands,
    mut volumes: Query<(Entity, &Wall, &mut DirtVolume), Without<InsolubleSeeded>>,
    params: Res<InsolubleParams>,
    kinds: Res<DirtKinds>,
    mut ledger: ResMut<DirtLedger>,
    mut exposed: Option<ResMut<ExposedSurfaces>>,
) {
    let Some(kind) = kinds.get(INSOLUBLE) else {
        return;
    };
    let mut list: Vec<_> = volumes.iter_mut().collect();
    list.sort_by_key(|(e, _, _)| *e);
    for (e, wall, mut volume) in list {
        let channel = volume.ensure_channel(INSOLUBLE);
        let kg = seed_wall(
            &mut volume,
            channel,
            (e, wall),
            exposed.as_deref_mut(),
            &params,
        );
        ledger.add_initial(kind, kg);
        commands.entity(e).insert(InsolubleSeeded);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use rainstain_mesh::box_mesh;

    #[test]
    fn seeding_a_box_is_mass_exact_and_favours_the_top() {
        let cube = box_mesh(Vec3::ZERO, Vec3::ONE);
        let mut v = DirtVolume::around_mesh(&cube, 0.1, 0.05).unwrap();
        let ch = v.ensure_channel(INSOLUBLE);
        let p = InsolubleParams::default();
        let kg = seed_from_mesh(&mut v, ch, &cube, &p);
        // Top: base + floor on 1 m²; the five other faces: floor only.
        let expected = p.base_kg_m2 + 6.0 * p.floor_kg_m2;
        assert!(
            (kg - expected).abs() < 1e-12 * expected,
            "{kg} vs {expected}"
        );
        assert!((v.total_kg(ch) - expected).abs() < 1e-12 * expected);
        let top = v.sample(ch, Vec3::new(0.5, 1.0, 0.5));
        let side = v.sample(ch, Vec3::new(0.0, 0.5, 0.5));
        let bottom = v.sample(ch, Vec3::new(0.5, 0.0, 0.5));
        assert!(top > 5.0 * side, "top {top} side {side}");
        assert!(
            (side - bottom).abs() < 0.2 * side,
            "side {side} bottom {bottom}"
        );
    }

    #[test]
    fn faces_buried_inside_a_merged_solid_get_no_dust() {
        use rainstain_mesh::box_mesh;
        // A block with a chimney through its top: a quarter of the block's top lies inside
        // the chimney. Up-facing area in the open: 0.75 (block) + 0.25 (chimney) = 1 m².
        let block = box_mesh(Vec3::ZERO, Vec3::ONE);
        let chimney = box_mesh(Vec3::new(0.25, 0.5, 0.25), Vec3::new(0.75, 1.5, 0.75));
        let merged = TriMesh::merged("house", &[block, chimney]);
        let mut v = DirtVolume::around_mesh(&merged, 0.1, 0.05).unwrap();
        let ch = v.ensure_channel(INSOLUBLE);
        let p = InsolubleParams {
            base_kg_m2: 1.0,
            floor_kg_m2: 0.0,
            ..Default::default()
        };
        let kg = seed_from_mesh(&mut v, ch, &merged, &p);
        assert!(
            (kg - 1.0).abs() < 0.06,
            "{kg} kg (1.25 if the buried quarter were seeded)"
        );
    }
}
