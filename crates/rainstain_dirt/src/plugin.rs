//! `DirtPlugin`: the shared dirt machinery (volumes, contacts, evaporation, accounting).

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::ApplyDeferred;
use rainstain_sph::domain::remove_pending_particles;
use rainstain_sph::{FluidParticle, IntegrateSet, SimSet, SimStep, SphParams};
use rainstain_wall::Wall;
use serde::{Deserialize, Serialize};

use crate::carried::CarriedDirt;
use crate::contact::{
    ContactParams, DirtContacts, SurfaceContact, dirt_exchange_due, update_contacts,
};
use crate::contact_footprints::{ContactFootprints, resolve_contact_footprints};
use crate::contact_tiles::{ContactTiles, group_contact_tiles};
use crate::evaporation::{Evaporation, evaporate_resting};
use crate::kinds::{DirtKind, DirtKinds};
use crate::ledger::{DirtLedger, update_ledger};
use crate::mesh_samples::ExposedSurfaces;
use crate::removal::book_removed_particles;
use crate::set_timings::{DirtSetTimings, end_dirt_timer, start_dirt_timer};
use crate::surface::surface_point;
use crate::volume::DirtVolume;

/// Order inside [`SimSet::Dirt`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DirtSet {
    /// Volumes are attached to walls and given every kind's channel; models seed surfaces and
    /// fill newborn particles (book what they add with `DirtLedger::add_initial`).
    Prepare,
    /// [`DirtContacts`] and [`SurfaceContact`] are updated.
    Contact,
    /// Models wash, carry, stain and deposit: through [`DirtExchange::run`](crate::DirtExchange::run),
    /// tiles of disjoint footprints in parallel, each in contact (slot) order.
    Transfer,
    /// Resting particles evaporate.
    Evaporate,
    /// The ledger is recounted.
    Account,
}

/// How the volumes that [`DirtPlugin`] attaches to mesh walls are laid out.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DirtVolumeSettings {
    /// Voxel edge, metres. `None`: half the SPH support radius. Use at most the SDF cell size.
    pub voxel_size_m: Option<f32>,
    /// Margin around the mesh bounds, metres. `None`: the SPH support radius.
    pub margin_m: Option<f32>,
}

/// The core dirt plugin: [`DirtKinds`], [`DirtLedger`], [`DirtContacts`], evaporation and the
/// booking of dirt that leaves the domain. Names no dirt model: add one (or several) of those
/// plugins next to it. Needs `SphPlugin` first.
///
/// Every mesh [`Wall`] without a [`DirtVolume`] gets one (see [`DirtVolumeSettings`]); walls
/// without a mesh (planes) only collect dirt if you insert a volume yourself.
#[derive(Default)]
pub struct DirtPlugin;

impl Plugin for DirtPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<DirtKinds>()
            .init_resource::<DirtLedger>()
            .init_resource::<DirtContacts>()
            .init_resource::<ContactFootprints>()
            .init_resource::<ContactTiles>()
            .init_resource::<DirtSetTimings>()
            .init_resource::<ExposedSurfaces>()
            .init_resource::<ContactParams>()
            .init_resource::<Evaporation>()
            .init_resource::<DirtVolumeSettings>();
        // Fails harmlessly if particles already exist; `insert_missing_components` covers that.
        let world = app.world_mut();
        let _ = world.try_register_required_components::<FluidParticle, CarriedDirt>();
        let _ = world.try_register_required_components::<FluidParticle, SurfaceContact>();
        app.init_schedule(SimStep);
        app.edit_schedule(SimStep, |s| {
            s.configure_sets(
                (
                    DirtSet::Prepare,
                    DirtSet::Contact,
                    DirtSet::Transfer,
                    DirtSet::Evaporate,
                    DirtSet::Account,
                )
                    .chain()
                    .in_set(SimSet::Dirt),
            );
            // A scene without dirt kinds or evaporation skips the per-particle work (the
            // contact SDF lookups of every particle, every step); preparing stays on,
            // so volumes exist for the outputs.
            for set in [
                DirtSet::Contact,
                DirtSet::Transfer,
                DirtSet::Evaporate,
                DirtSet::Account,
            ] {
                s.configure_sets(set.run_if(dirt_stage_needed));
            }
            for set in [DirtSet::Contact, DirtSet::Transfer, DirtSet::Evaporate] {
                s.configure_sets(set.run_if(dirt_exchange_due));
            }
            s.add_systems((
                book_removed_particles.in_set(IntegrateSet::BookRemovals),
                (
                    attach_volumes,
                    insert_missing_components,
                    ApplyDeferred,
                    splat_surface_areas,
                )
                    .chain()
                    .before(sync_channels)
                    .in_set(DirtSet::Prepare),
                sync_channels.in_set(DirtSet::Prepare),
                (
                    update_contacts,
                    resolve_contact_footprints,
                    group_contact_tiles,
                )
                    .chain()
                    .in_set(DirtSet::Contact),
                // Evaporated particles leave the way the core removes particles.
                (
                    evaporate_resting,
                    book_removed_particles,
                    remove_pending_particles,
                    ApplyDeferred,
                )
                    .chain()
                    .in_set(DirtSet::Evaporate),
                update_ledger.in_set(DirtSet::Account),
            ));
            // Timers between the sets (outside them: they run on every step).
            s.add_systems(
                (
                    start_dirt_timer.before(DirtSet::Prepare),
                    end_dirt_timer(DirtSet::Prepare)
                        .after(DirtSet::Prepare)
                        .before(DirtSet::Contact),
                    end_dirt_timer(DirtSet::Contact)
                        .after(DirtSet::Contact)
                        .before(DirtSet::Transfer),
                    end_dirt_timer(DirtSet::Transfer)
                        .after(DirtSet::Transfer)
                        .before(DirtSet::Evaporate),
                    end_dirt_timer(DirtSet::Evaporate)
                        .after(DirtSet::Evaporate)
                        .before(DirtSet::Account),
                    end_dirt_timer(DirtSet::Account).after(DirtSet::Account),
                )
                    .in_set(SimSet::Dirt),
            );
        });
    }
}

/// Run condition of the dirt stage's contact, transfer, evaporation and accounting sets: some
/// dirt kind is registered, or resting water evaporates (which removes particles, dirt or not).
pub fn dirt_stage_needed(kinds: Res<DirtKinds>, evaporation: Res<Evaporation>) -> bool {
    !kinds.is_empty() || evaporation.enabled
}

/// Registers dirt kind `name` for a model plugin (creating [`DirtKinds`] if needed). Returns
/// `None` when all kinds are taken.
pub fn register_kind(app: &mut App, name: &str) -> Option<DirtKind> {
    let world = app.world_mut();
    world.init_resource::<DirtKinds>();
    world.init_resource::<DirtLedger>();
    let kind = world.resource_mut::<DirtKinds>().register(name)?;
    world.resource_mut::<DirtLedger>().entry(kind).name = name.to_string();
    Some(kind)
}

/// Dirt stage, prepare: gives every mesh wall without a volume one around its mesh.
pub fn attach_volumes(
    mut commands: Commands,
    walls: Query<(Entity, &Wall), Without<DirtVolume>>,
    settings: Res<DirtVolumeSettings>,
    sph: Res<SphParams>,
) {
    let h = sph.support_radius_m;
    let voxel = settings.voxel_size_m.unwrap_or(0.5 * h);
    let margin = settings.margin_m.unwrap_or(h);
    for (e, wall) in &walls {
        let Some(mesh) = &wall.mesh else { continue };
        match DirtVolume::around_mesh(mesh, margin, voxel) {
            Ok(v) => {
                commands.entity(e).insert(v);
            }
            Err(err) => eprintln!("warning: wall `{}` gets no dirt volume: {err}", wall.name),
        }
    }
}

/// Dirt stage, prepare: particles spawned before the plugin was built get their dirt components.
pub fn insert_missing_components(
    mut commands: Commands,
    no_dirt: Query<Entity, (With<FluidParticle>, Without<CarriedDirt>)>,
    no_contact: Query<Entity, (With<FluidParticle>, Without<SurfaceContact>)>,
) {
    for e in &no_dirt {
        commands.entity(e).insert(CarriedDirt::default());
    }
    for e in &no_contact {
        commands.entity(e).insert(SurfaceContact::default());
    }
}

/// Dirt stage, prepare: every volume gets a channel for every registered kind.
pub fn sync_channels(kinds: Res<DirtKinds>, mut volumes: Query<&mut DirtVolume>) {
    for mut v in &mut volumes {
        let missing = kinds.iter().any(|(_, n)| v.channel_index(n).is_none());
        if missing {
            for (_, name) in kinds.iter() {
                v.ensure_channel(name);
            }
        }
    }
}

/// Marks a volume whose [`AREA_CHANNEL`](crate::AREA_CHANNEL) has been filled.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct SurfaceAreaSplatted;

/// Dirt stage, prepare: fills the area channel of every new volume from its wall (the exposed
/// mesh surface, or for a wall without a mesh every voxel within half a voxel of its SDF's
/// zero level, one voxel face each). Recomputed the same way after a resume.
pub fn splat_surface_areas(
    mut commands: Commands,
    mut volumes: Query<(Entity, &Wall, &mut DirtVolume), Without<SurfaceAreaSplatted>>,
    mut exposed: ResMut<ExposedSurfaces>,
) {
    for (e, wall, mut volume) in &mut volumes {
        match &wall.mesh {
            Some(mesh) => {
                let surface = exposed.get_or_make(e, mesh, Some(&*wall.sdf), volume.voxel_size_m);
                volume.splat_exposed_surface(&surface);
            }
            None => {
                let s = volume.voxel_size_m;
                let face = f64::from(s) * f64::from(s);
                let dims = volume.dims;
                let mut points = Vec::new();
                for k in 0..dims.z {
                    for j in 0..dims.y {
                        for i in 0..dims.x {
                            let (p, d, _) = surface_point(&*wall.sdf, volume.voxel_centre(i, j, k));
                            if d.abs() <= 0.5 * s {
                                points.push((p, face));
                            }
                        }
                    }
                }
                volume.splat_surface_area(points);
            }
        }
        commands.entity(e).insert(SurfaceAreaSplatted);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy_app::App;
    use glam::Vec3;
    use rainstain_sph::{Position, SphPlugin};

    /// An app with the dirt core only: no model registers a kind.
    fn app(evaporation: bool) -> App {
        let mut app = App::new();
        app.add_plugins((SphPlugin, DirtPlugin));
        app.insert_resource(Evaporation {
            enabled: evaporation,
            ..Default::default()
        });
        app.finish();
        app.cleanup();
        app.world_mut()
            .spawn((FluidParticle, Position(Vec3::new(0.0, 1.0, 0.0))));
        app
    }

    /// Runs one step and says whether the contact system ran (it writes the step's dt).
    fn contacts_ran(app: &mut App) -> bool {
        let world = app.world_mut();
        world.resource_mut::<DirtContacts>().dt_s = -1.0;
        rainstain_sph::step(world).unwrap();
        world.resource::<DirtContacts>().dt_s != -1.0
    }

    #[test]
    fn the_dirt_stage_runs_only_with_dirt_kinds_or_evaporation() {
        let mut no_dirt = app(false);
        assert!(!contacts_ran(&mut no_dirt));
        assert!(
            contacts_ran(&mut app(true)),
            "evaporation needs the contacts"
        );
        no_dirt
            .world_mut()
            .resource_mut::<DirtKinds>()
            .register("dust")
            .unwrap();
        assert!(
            contacts_ran(&mut no_dirt),
            "a kind registered later turns it on"
        );
    }
}
