//! A scene's emitters, spawned through their registered kinds, once per rain event, each with
//! a seed of its own.

use bevy_ecs::world::World;
use rainstain_scene::Scene;

use crate::build_error::{BuildError, field_err};
use crate::registry::{EmitterContext, Registry};

/// A seed per emitter, mixed from the scene seed (splitmix64), so emitters are independent.
fn emitter_seed(scene_seed: u64, index: usize) -> u64 {
    let mut z = scene_seed.wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(index as u64 + 1));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of rain event `event` (0-based): the scene's own for the first, so that a run of
/// one event is the plain run; mixed from it and the index (splitmix64) for the others.
pub fn event_seed(scene_seed: u64, event: u32) -> u64 {
    if event == 0 {
        scene_seed
    } else {
        emitter_seed(scene_seed ^ 0x5EED_0F_E4E7_u64, event as usize)
    }
}

/// Spawns one emitter entity per scene emitter for the first rain event.
pub(crate) fn spawn_emitters(
    world: &mut World,
    scene: &Scene,
    registry: &Registry,
) -> Result<(), BuildError> {
    spawn_event_emitters(world, scene, registry, 0)
}

/// Spawns one emitter entity per scene emitter for rain event `event` (0-based) through its
/// registered kind, each with its own seed from [`event_seed`] and the event's start,
/// `event × duration_s` (the built-in emitters' times count from it; a plugin kind reads its
/// own parameters as it likes).
pub fn spawn_event_emitters(
    world: &mut World,
    scene: &Scene,
    registry: &Registry,
    event: u32,
) -> Result<(), BuildError> {
    let event_start_s = f64::from(event) * f64::from(scene.duration_s);
    let scene_seed = event_seed(scene.seed, event);
    for (i, e) in scene.emitters.iter().enumerate() {
        let ctx = EmitterContext {
            seed: emitter_seed(scene_seed, i),
            event_start_s,
        };
        let kind = registry
            .need_emitter(e.kind())
            .map_err(|m| field_err(format!("emitters.{i}"), m))?;
        kind.spawn(world, e, &ctx)
            .map_err(|m| field_err(format!("emitters.{i}"), m))?;
    }
    Ok(())
}
