//! The water of a finished rain event dries: what it carries stays where it stands.

use std::collections::BTreeMap;

use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain_dirt::{
    CarriedDirt, DRYING_FOOTPRINT_SPACINGS, DirtKinds, DirtLedger, DirtVolume, Footprint,
    surface_point,
};
use rainstain_sph::{FluidParticle, ParticleCounters, Position, SphParams};
use rainstain_wall::Wall;

/// What the drying did, per dirt kind, kg.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dried {
    /// Particles that dried (all of them).
    pub particles: u64,
    /// Left on the surfaces by water standing on them.
    pub left_kg: BTreeMap<String, f64>,
    /// Carried off by water in the air (farther than h from every surface), booked as
    /// removed.
    pub drained_kg: BTreeMap<String, f64>,
}

/// Dries every particle, in query order (the order a resumed run has too). Water within the
/// support radius h of a dirty wall (the film on it) leaves its load over the footprint the
/// core's evaporation uses ([`DRYING_FOOTPRINT_SPACINGS`] spacings wide, at its surface point on the nearest such wall,
/// walls in entity order); water farther out, falling or dripping, drains away with its load
/// (booked as `removed_other_kg`). Every particle is despawned and counted as removed.
pub fn dry_all_water(world: &mut World) -> Dried {
    let (reach, width) = {
        let sph = world.resource::<SphParams>();
        (
            sph.support_radius_m,
            DRYING_FOOTPRINT_SPACINGS * sph.spacing_m,
        )
    };
    let names: Vec<(rainstain_dirt::DirtKind, String)> = world
        .get_resource::<DirtKinds>()
        .map(|k| k.iter().map(|(kind, n)| (kind, n.to_string())).collect())
        .unwrap_or_default();
    let mut q = world.query_filtered::<(Entity, &Position, &CarriedDirt), With<FluidParticle>>();
    let water: Vec<(Entity, Vec3, CarriedDirt)> =
        q.iter(world).map(|(e, p, c)| (e, p.0, *c)).collect();
    let mut walls_q = world.query_filtered::<(Entity, &Wall), With<DirtVolume>>();
    let mut walls: Vec<(Entity, Wall)> = walls_q.iter(world).map(|(e, w)| (e, w.clone())).collect();
    walls.sort_by_key(|(e, _)| *e);

    let mut out = Dried {
        particles: water.len() as u64,
        ..Default::default()
    };
    for (entity, x, carried) in water {
        let nearest = walls
            .iter()
            .map(|(e, w)| (*e, surface_point(&*w.sdf, x)))
            .filter(|(_, (_, d, _))| d.abs() <= reach)
            .min_by(|a, b| a.1.1.abs().total_cmp(&b.1.1.abs()));
        for (kind, name) in &names {
            let kg = carried.kg[kind.index()];
            if kg == 0.0 {
                continue;
            }
            let mut put = 0.0;
            if let Some((wall, (point, _, normal))) = nearest
                && let Some(mut volume) = world.get_mut::<DirtVolume>(wall)
            {
                let footprint = Footprint::at(point, normal, width);
                let channel = volume.ensure_channel(name);
                put = volume.deposit_over(channel, &footprint, kg);
            }
            if put > 0.0 {
                *out.left_kg.entry(name.clone()).or_default() += put;
                world
                    .resource_mut::<DirtLedger>()
                    .entry(*kind)
                    .evaporated_deposit_kg += put;
            }
            // What was not left on a surface goes with the water; the books stay whole.
            let rest = kg - put;
            if rest != 0.0 {
                *out.drained_kg.entry(name.clone()).or_default() += rest;
                world
                    .resource_mut::<DirtLedger>()
                    .entry(*kind)
                    .removed_other_kg += rest;
            }
        }
        world.despawn(entity);
    }
    world.resource_mut::<ParticleCounters>().removed_other += out.particles;
    out
}
