//! Reading a running world into a [`Checkpoint`](super::Checkpoint).

use bevy_ecs::component::ComponentId;
use bevy_ecs::prelude::*;
use rainstain_dirt::{CarriedDirt, DirtLedger, DirtVolume, SurfaceContact};
use rainstain_dirt_insoluble::InsolubleSeeded;
use rainstain_sph::{
    Acceleration, Density, FluidParticle, ParticleCounters, ParticleLimit, Position, Pressure,
    SimClock, Velocity,
};
use rainstain_wall::{Wall, WallStats};

use super::particles::ParticleRecord;
use super::{CheckpointError, SavedComponents, SavedWall};
use crate::registry::Registry;

/// The `Wall` entities sorted by entity. `build_app` spawns the walls first, so a rebuilt app
/// gives them the same entities and the same index
/// names the same wall in a rebuilt app.
pub fn walls_in_order(world: &mut World) -> Vec<Entity> {
    let mut q = world.query_filtered::<Entity, With<Wall>>();
    let mut walls: Vec<Entity> = q.iter(world).collect();
    walls.sort();
    walls
}

/// Per wall (in [`walls_in_order`]): its name, dirt volume and whether its dust was seeded.
pub fn capture_walls(world: &mut World) -> (Vec<SavedWall>, Vec<Option<DirtVolume>>) {
    let mut saved = Vec::new();
    let mut volumes = Vec::new();
    for e in walls_in_order(world) {
        let entity = world.entity(e);
        let volume = entity.get::<DirtVolume>().cloned();
        saved.push(SavedWall {
            name: entity
                .get::<Wall>()
                .map(|w| w.name.clone())
                .unwrap_or_default(),
            volume: volume.is_some(),
            insoluble_seeded: entity.contains::<InsolubleSeeded>(),
        });
        volumes.push(volume);
    }
    (saved, volumes)
}

/// The registry of `world` (the app's, from `build_app_with`), or the built-in kinds.
pub fn registry_of(world: &World) -> Registry {
    world
        .get_resource::<Registry>()
        .cloned()
        .unwrap_or_else(Registry::standard)
}

/// Every registered kind's components, in query iteration order (the order its system visits
/// them in), with their run-time state. Refuses an emitter entity that no registered kind
/// saves: resuming without it would not be the same run.
pub fn capture_emitters(world: &mut World) -> Result<Vec<SavedComponents>, CheckpointError> {
    let registry = registry_of(world);
    let unsaved = registry.unsaved_emitters(world);
    if let Some(&e) = unsaved.first() {
        return Err(CheckpointError::Unsupported(format!(
            "{} emitter entit{} (the first: {e}) of no kind the registry saves, so a resumed \
             run would lose {}; register the emitter's kind with `Registry::emitter` (or its \
             component with `Registry::saved`)",
            unsaved.len(),
            if unsaved.len() == 1 { "y" } else { "ies" },
            if unsaved.len() == 1 { "it" } else { "them" },
        )));
    }
    let mut out = Vec::new();
    for kind in registry.saved_kinds() {
        let components = kind.capture(world).map_err(|e| {
            CheckpointError::Unsupported(format!("`{}` does not serialise: {e}", kind.name))
        })?;
        out.push(SavedComponents {
            kind: kind.name.to_string(),
            components,
        });
    }
    Ok(out)
}

/// The components a checkpoint saves for a particle. A particle with any other component
/// cannot be checkpointed faithfully.
fn particle_component_ids(world: &World) -> Vec<ComponentId> {
    let c = world.components();
    [
        c.component_id::<FluidParticle>(),
        c.component_id::<Position>(),
        c.component_id::<Velocity>(),
        c.component_id::<Density>(),
        c.component_id::<Pressure>(),
        c.component_id::<Acceleration>(),
        c.component_id::<CarriedDirt>(),
        c.component_id::<SurfaceContact>(),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// Refuses particles that carry a component the checkpoint does not know (a plugin's own
/// per-particle state would otherwise be silently lost on resume).
fn check_particle_components(world: &World) -> Result<(), CheckpointError> {
    let known = particle_component_ids(world);
    let Some(fluid) = world.components().component_id::<FluidParticle>() else {
        return Ok(());
    };
    for archetype in world.archetypes().iter() {
        if archetype.is_empty() || !archetype.contains(fluid) {
            continue;
        }
        for &id in archetype.components() {
            if !known.contains(&id) {
                let name = world
                    .components()
                    .get_name(id)
                    .map(|n| n.to_string())
                    .unwrap_or_else(|| format!("{id:?}"));
                return Err(CheckpointError::Unsupported(format!(
                    "fluid particles carry the component `{name}`, which a checkpoint does not \
                     save"
                )));
            }
        }
        if archetype.components().len() != known.len() || known.len() != 8 {
            return Err(CheckpointError::Unsupported(
                "some fluid particles lack their dirt components (CarriedDirt, SurfaceContact)"
                    .into(),
            ));
        }
    }
    Ok(())
}

/// Every particle's state in query iteration order (the order the grid stage gathers them
/// in, which decides the neighbour order and so the float sums), walls as indices into
/// `walls`.
pub fn capture_particles(
    world: &mut World,
    walls: &[Entity],
) -> Result<Vec<ParticleRecord>, CheckpointError> {
    check_particle_components(world)?;
    let mut q = world.query_filtered::<(
        &Position,
        &Velocity,
        &Density,
        &Pressure,
        &Acceleration,
        &CarriedDirt,
        &SurfaceContact,
    ), With<FluidParticle>>();
    let mut out = Vec::new();
    for (p, v, d, pr, a, dirt, c) in q.iter(world) {
        let wall = match c.wall {
            None => None,
            Some(e) => Some(walls.iter().position(|w| *w == e).ok_or_else(|| {
                CheckpointError::Unsupported(format!(
                    "a particle's last wall {e} is not a wall of the scene"
                ))
            })? as u32),
        };
        out.push(ParticleRecord {
            position: p.0,
            velocity: v.0,
            density: d.0,
            pressure: pr.0,
            acceleration: a.0,
            carried_kg: dirt.kg,
            in_contact: c.in_contact,
            wall,
            last_surface_point: c.last_surface_point,
            last_contact_time_s: c.last_contact_time_s,
            contact_time_s: c.contact_time_s,
            resting_time_s: c.resting_time_s,
        });
    }
    Ok(out)
}

/// The resources a checkpoint saves.
pub fn capture_resources(
    world: &World,
) -> (
    SimClock,
    ParticleCounters,
    ParticleLimit,
    DirtLedger,
    WallStats,
) {
    (
        *world.resource::<SimClock>(),
        *world.resource::<ParticleCounters>(),
        *world.resource::<ParticleLimit>(),
        world.resource::<DirtLedger>().clone(),
        world
            .get_resource::<WallStats>()
            .copied()
            .unwrap_or_default(),
    )
}
