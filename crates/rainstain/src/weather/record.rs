//! One rain event in `stats.json`: what moved while it rained.

use std::collections::BTreeMap;

use bevy_ecs::prelude::*;
use rainstain_dirt::DirtLedger;
use rainstain_sph::{ParticleCounters, SimClock};
use serde::{Deserialize, Serialize};

use super::WeatherBook;
use crate::object_dirt::{ObjectDirt, ObjectVolume, object_dirt};

/// One dirt kind in one event, kg.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EventKindDirt {
    /// Washed off the surfaces: Σ over the objects' voxels of what they lost since the event
    /// started (net per voxel).
    pub washed: f64,
    /// Deposited: Σ over voxels of what they gained.
    pub deposited: f64,
    /// Carried out of the domain while it rained.
    pub left_domain: f64,
    /// On the surfaces when the event ended (before its water dried).
    pub on_surface_end: f64,
    /// Carried by the water when the event ended.
    pub carried_end: f64,
    /// Left on the surfaces by that water as it dried in the dry spell after the event
    /// (0 after the last event: nothing dries then).
    pub dried: f64,
    /// Drained away with the water in the air when the event ended (booked as removed).
    pub drained: f64,
}

/// One rain event: when, how much rain, what moved.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EventStats {
    /// The event, from 1.
    pub event: u32,
    /// Its first step, simulated seconds.
    pub start_s: f64,
    /// Its end (the start of the dry spell after it, or of the run's end), simulated seconds.
    pub end_s: f64,
    /// Dust settled in the dry spell before it, kg (0 for the first event).
    pub settled_before_kg: f64,
    /// Particles emitted while it rained.
    pub particles_emitted: u64,
    /// Particles that dried in the dry spell after it (0 after the last event).
    pub particles_dried: u64,
    /// Per dirt kind.
    pub dirt: BTreeMap<String, EventKindDirt>,
    /// Per object and kind: start, end, washed (removed) and deposited (added) over the event.
    pub objects: Vec<ObjectDirt>,
}

/// The record of the current event of `world`, from its start volumes to `end` (the volumes
/// now), before anything dries.
pub fn event_record(world: &World, start: &[ObjectVolume], end: &[ObjectVolume]) -> EventStats {
    let book = world.resource::<WeatherBook>();
    let ledger = world.resource::<DirtLedger>();
    let objects = object_dirt(start, end);
    let mut dirt = BTreeMap::new();
    for k in &ledger.kinds {
        let (mut washed, mut deposited) = (0.0, 0.0);
        for o in &objects {
            if let Some(x) = o.kinds.get(&k.name) {
                washed += x.removed;
                deposited += x.added;
            }
        }
        let left_before = book
            .start_left_domain_kg
            .get(&k.name)
            .copied()
            .unwrap_or(0.0);
        dirt.insert(
            k.name.clone(),
            EventKindDirt {
                washed,
                deposited,
                left_domain: k.left_domain_kg - left_before,
                on_surface_end: k.on_surface_kg,
                carried_end: k.carried_kg,
                dried: 0.0,
                drained: 0.0,
            },
        );
    }
    EventStats {
        event: book.event + 1,
        start_s: book.start_s,
        end_s: world.resource::<SimClock>().time_s,
        settled_before_kg: book.settled_before_kg,
        particles_emitted: world.resource::<ParticleCounters>().emitted - book.start_emitted,
        particles_dried: 0,
        dirt,
        objects,
    }
}
