//! Weathering over many rain events (the scene's `weather` section, `rainstain run --events N`).
//!
//! Real facades get their streaks from many showers: the paths water takes every time (under
//! sills, along edges) add up into long streaks, while random splashes average out. A run of
//! `N` events simulates the scene's emitters `N` times for `duration_s` each, on one clock
//! (event `k`, 0-based, spans `k·duration_s ..< (k+1)·duration_s`). Between two events
//! ([`advance`], called by the run loop before every step) comes a dry spell:
//!
//! 1. the event's record is closed ([`EventStats`]: what was washed, deposited, carried out);
//! 2. the water dries ([`dry_all_water`]): water standing on a surface leaves its load over
//!    the footprint evaporation uses; water in the air drains away with its load (booked);
//! 3. dust settles again by the exposure law of the initial layer
//!    ([`rainstain_dirt_insoluble::resettle_dust`]), `weather.settle_fraction()` of it;
//! 4. the emitters are spawned afresh for the next event: times counted from its start, a
//!    random stream of its own from the seed and its index
//!    ([`scene_emitters::event_seed`](crate::scene_emitters::event_seed)).
//!
//! What carries over is the dirt on the surfaces (and the books: ledger, counters, clock).
//! Every piece of this state is in the world ([`WeatherBook`]) and in checkpoints, so a run
//! resumed at or between events ends bit-identical. The first event is the plain run: a run of
//! one event is exactly what it was before events existed. After the last event nothing dries:
//! the outputs show the surfaces with the last event's water as it stands.
//!
//! ```
//! use rainstain::scene::Scene;
//!
//! let mut scene = Scene::from_str(
//!     r#"(duration_s: 0.05, weather: (events: 3),
//!         objects: [(shape: Box(min: [-0.1, 0, -0.1], max: [0.1, 0.1, 0.1]))],
//!         emitters: [Block(min: [-0.04, 0.12, -0.04], max: [0.04, 0.16, 0.04])],
//!         dirt: [Insoluble()],
//!         sph: (spacing_m: 0.02, support_radius_m: 0.04))"#,
//!     "three.ron",
//! )?;
//! let mut app = rainstain::build_app(&scene)?;
//! let world = app.world_mut();
//! let mut first = Vec::new();
//! while world.resource::<rainstain::sph::SimClock>().time_s < scene.total_duration_s() {
//!     rainstain::weather::advance(world, &scene, &first)?;
//!     rainstain::step(world)?;
//!     if first.is_empty() {
//!         first = rainstain::run::object_volumes(world);
//!     }
//! }
//! let book = world.resource::<rainstain::weather::WeatherBook>();
//! assert_eq!(book.event, 2);
//! assert_eq!(book.events.len(), 2, "two events closed, the last one runs to the end");
//! // One block of 4 × 2 × 4 particles per event.
//! assert_eq!(world.resource::<rainstain::sph::ParticleCounters>().emitted, 3 * 32);
//! assert!(book.events[1].settled_before_kg > 0.0, "dust settled before event 2");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod dry;
mod record;

pub use dry::{Dried, dry_all_water};
pub use record::{EventKindDirt, EventStats, event_record};

use std::borrow::Cow;
use std::collections::BTreeMap;

use bevy_ecs::prelude::*;
use bevy_ecs::system::RunSystemOnce;
use rainstain_dirt::{DirtLedger, DirtVolume, update_ledger};
use rainstain_emit::EmitterEntity;
use rainstain_scene::Scene;
use rainstain_sph::{ParticleCounters, SimClock};
use serde::{Deserialize, Serialize};

use crate::build_error::BuildError;
use crate::object_dirt::{ObjectVolume, object_volumes};
use crate::registry::Registry;
use crate::scene_emitters::spawn_event_emitters;

/// Where a run is in its rain events (a resource of every built app; checkpoints save it).
#[derive(Resource, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WeatherBook {
    /// The event now raining, 0-based.
    pub event: u32,
    /// The events already over, in order.
    pub events: Vec<EventStats>,
    /// When the current event started (its first step), seconds.
    pub start_s: f64,
    /// Particles emitted before the current event.
    pub start_emitted: u64,
    /// Per dirt kind: carried out of the domain before the current event, kg.
    pub start_left_domain_kg: BTreeMap<String, f64>,
    /// Dust settled in the dry spell before the current event, kg.
    pub settled_before_kg: f64,
    /// The dirt volumes at the start of the current event (after its dry spell), in
    /// [`object_volumes`] order; empty in the first event (whose start is the state after the
    /// run's first step). Checkpoints write them as `event_start_<k>`.
    #[serde(skip)]
    pub start_volumes: Vec<DirtVolume>,
}

/// A warning for a scene of several events in which some rain lasts to each event's end:
/// the water still running when an event ends dries where it stands (spots) instead of
/// running off first, so the dry spells print drops on the surfaces. `None` when every
/// rain, drip line and tap stops before `duration_s`, or for one event.
pub fn drain_warning(scene: &Scene) -> Option<String> {
    if scene.weather.events <= 1 {
        return None;
    }
    let late: Vec<String> = scene
        .emitters
        .iter()
        .enumerate()
        .filter(|(_, e)| {
            !e.rules().emits_once() && e.stop_s().is_none_or(|stop| stop >= scene.duration_s)
        })
        .map(|(i, _)| format!("emitters.{i}"))
        .collect();
    (!late.is_empty()).then(|| {
        format!(
            "{} emit(s) until the end of each of the {} events (duration_s {} s): the water \
             still on the surfaces when an event ends dries where it stands and leaves spots; \
             set stop_s a second or so before duration_s to let the water run off first",
            late.join(", "),
            scene.weather.events,
            scene.duration_s
        )
    })
}

/// When rain event `event` (0-based) of `scene` ends, seconds.
pub fn event_end_s(scene: &Scene, event: u32) -> f64 {
    f64::from(event + 1) * f64::from(scene.duration_s)
}

/// The volumes the current event started from: `first` (the run's state after its first step)
/// in the first event, borrowed (the default scene's stores are 275 MB a copy); the book's in
/// later ones, with the names and meshes of `now`.
pub fn event_start<'a>(
    book: &WeatherBook,
    first: &'a [ObjectVolume],
    now: &[ObjectVolume],
) -> Cow<'a, [ObjectVolume]> {
    if book.start_volumes.is_empty() {
        return Cow::Borrowed(first);
    }
    Cow::Owned(
        now.iter()
            .zip(&book.start_volumes)
            .map(|((name, mesh, _), v)| (name.clone(), mesh.clone(), v.clone()))
            .collect(),
    )
}

/// Whether the current event of `world` is over and another follows (the run loop then
/// writes the event's last time-lapse frame and calls [`advance`]).
pub fn event_over(world: &World, scene: &Scene) -> bool {
    let Some(book) = world.get_resource::<WeatherBook>() else {
        return false;
    };
    let k = book.event;
    k + 1 < scene.weather.events.max(1)
        && world.resource::<SimClock>().time_s >= event_end_s(scene, k)
}

/// The records of every event so far: the closed ones and the current one up to now (`first`:
/// the state after the run's first step; `end`: the volumes now).
pub fn events_so_far(
    world: &World,
    first: &[ObjectVolume],
    end: &[ObjectVolume],
) -> Vec<EventStats> {
    let Some(book) = world.get_resource::<WeatherBook>() else {
        return Vec::new();
    };
    let start = event_start(book, first, end);
    let mut out = book.events.clone();
    out.push(event_record(world, &start, end));
    out
}

/// Before a step: if the current event is over and another follows, runs the dry spell and
/// starts the next event (see the module docs). `first` is the state after the run's first
/// step (the first event's start, for its record). Returns whether an event ended.
pub fn advance(
    world: &mut World,
    scene: &Scene,
    first: &[ObjectVolume],
) -> Result<bool, BuildError> {
    if !event_over(world, scene) {
        return Ok(false);
    }
    let k = world.resource::<WeatherBook>().event;
    let now = world.resource::<SimClock>().time_s;
    let end = object_volumes(world);
    let start = event_start(world.resource::<WeatherBook>(), first, &end);
    let mut record = event_record(world, &start, &end);

    let dried = dry_all_water(world);
    for (name, kind) in &mut record.dirt {
        kind.dried = dried.left_kg.get(name).copied().unwrap_or(0.0);
        kind.drained = dried.drained_kg.get(name).copied().unwrap_or(0.0);
    }
    record.particles_dried = dried.particles;

    let mut q = world.query_filtered::<Entity, With<EmitterEntity>>();
    let emitters: Vec<Entity> = q.iter(world).collect();
    for e in emitters {
        world.despawn(e);
    }
    let registry = world
        .get_resource::<Registry>()
        .cloned()
        .unwrap_or_else(Registry::standard);
    spawn_event_emitters(world, scene, &registry, k + 1)?;
    let settled = rainstain_dirt_insoluble::resettle_dust(world, scene.weather.settle_fraction());
    // Recount the books now, so that they balance between the spell and the next step.
    let _ = world.run_system_once(update_ledger);

    let start_volumes = object_volumes(world)
        .into_iter()
        .map(|(_, _, v)| v)
        .collect();
    let emitted = world.resource::<ParticleCounters>().emitted;
    let left = left_domain_by_kind(world.resource::<DirtLedger>());
    let mut book = world.resource_mut::<WeatherBook>();
    book.events.push(record);
    book.event = k + 1;
    book.start_s = now;
    book.start_emitted = emitted;
    book.start_left_domain_kg = left;
    book.settled_before_kg = settled;
    book.start_volumes = start_volumes;
    Ok(true)
}

/// Per dirt kind: carried out of the domain so far, kg.
pub fn left_domain_by_kind(ledger: &DirtLedger) -> BTreeMap<String, f64> {
    ledger
        .kinds
        .iter()
        .map(|k| (k.name.clone(), k.left_domain_kg))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(events: u32, stop: &str) -> Scene {
        Scene::from_str(
            &format!(
                "(duration_s: 4.0, weather: (events: {events}),
                  emitters: [Rain({stop}), Block(min: [0, 1, 0], max: [0.1, 1.1, 0.1])])"
            ),
            "drain.ron",
        )
        .unwrap()
    }

    #[test]
    fn rain_to_the_end_of_several_events_is_warned_about() {
        let w = drain_warning(&scene(3, "stop_s: 4.0")).expect("a warning");
        assert!(w.contains("emitters.0") && !w.contains("emitters.1"), "{w}");
        assert!(
            drain_warning(&scene(3, "")).is_some(),
            "no stop_s: rains to the end"
        );
        assert_eq!(
            drain_warning(&scene(3, "stop_s: 3.0")),
            None,
            "a second to run off"
        );
        assert_eq!(
            drain_warning(&scene(1, "")),
            None,
            "one event has no dry spell"
        );
    }
}
