//! The simulation clock and particle bookkeeping.

use bevy_ecs::resource::Resource;
use serde::{Deserialize, Serialize};

/// Simulated time. Advanced once per step, as the step's last act ([`SimSet::Clock`](crate::SimSet::Clock)),
/// so every stage of a step, the dirt stage included, sees the time the step started at.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SimClock {
    /// Simulated time at the start of the current step, seconds.
    pub time_s: f64,
    /// Steps completed.
    pub step: u64,
    /// The time step of the current (or last) step, seconds.
    pub dt_s: f32,
}

/// How many particles came and went.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ParticleCounters {
    /// Particles spawned by emitters.
    pub emitted: u64,
    /// Particles removed because they left the domain box.
    pub left_domain: u64,
    /// Particles removed by other systems (evaporation, user systems).
    pub removed_other: u64,
    /// The most particles alive at once.
    pub alive_max: u64,
}

/// A ceiling on live particles: emitters stop emitting (with a warning) when it is reached.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParticleLimit {
    /// The most particles alive at once.
    pub max_particles: usize,
    /// Set once the ceiling has been hit, so the warning is printed once.
    pub reached: bool,
}

impl Default for ParticleLimit {
    fn default() -> Self {
        Self {
            max_particles: 2_000_000,
            reached: false,
        }
    }
}

impl ParticleLimit {
    /// How many more particles may be spawned now that `alive` exist. Prints a warning the first
    /// time the ceiling stops an emitter.
    pub fn allow(&mut self, alive: usize, wanted: usize) -> usize {
        let room = self.max_particles.saturating_sub(alive);
        if wanted > room && !self.reached {
            self.reached = true;
            eprintln!(
                "warning: particle ceiling of {} reached; emission is limited from now on",
                self.max_particles
            );
        }
        wanted.min(room)
    }
}
