//! Particle emitters for rainstain, one plugin each.
//!
//! An emitter is an entity with an emitter component; its plugin adds the system that spawns
//! particles for every such entity in [`SimSet::Emit`](rainstain_sph::SimSet::Emit):
//!
//! - [`RainEmitter`] / [`RainEmitterPlugin`]: the paper's uniform random rain over a horizontal
//!   rectangle, in mm/h or drops/s/m², vertical or wind-driven.
//! - [`DripLineEmitter`] / [`DripLineEmitterPlugin`]: drops along a segment (a gutter).
//! - [`PointEmitter`] / [`PointEmitterPlugin`]: drops from a point (a tap).
//! - [`BlockEmitter`] / [`BlockEmitterPlugin`]: a box of particles at rest spacing, once (the
//!   dam break).
//!
//! [`EmitterPlugins`] adds all four. Each is an [`Emitter`] (the trait says how many particles
//! are due in a step and where they start); the one generic system [`emit`] runs the loop they
//! share through [`ParticleSpawner`] (shared particle ceiling, counters, expected time step).
//!
//! **Adding an emitter**: a component, `impl Emitter` for it, and
//! `app.add_plugins(EmitterPlugin::<MyEmitter>::default())`. To reach it from scene files,
//! `--set` and checkpoints, register it in a `rainstain::registry::Registry`
//! (`examples/src/sprinkler.rs` does both, `examples/examples/scene_plugins.rs` runs it from a
//! scene file).
//!
//! Random emitters are reproducible: each keeps its own generator, seeded from its `seed` field,
//! and its rate accumulator in the component, so a serialised component resumes exactly. The
//! accumulator carries the fractional particle count between steps, so that emission is exact on
//! average for any sequence of time steps. Emitters spawn a step's particles at the start of that
//! step (the emit stage runs before the step's dt is chosen, so they use the expected dt).
//!
//! ```
//! use bevy_app::App;
//! use glam::{Vec2, Vec3};
//! use rainstain_emit::{EmitterPlugins, RainEmitter, RainIntensity};
//! use rainstain_sph::prelude::*;
//!
//! let mut app = App::new();
//! app.add_plugins((SphPlugin, EmitterPlugins));
//! app.finish();
//! app.cleanup();
//! let world = app.world_mut();
//! // 1000 drops per second per m² over 0.5 m × 0.5 m, 1 m up, from a fixed seed.
//! world.spawn(RainEmitter::new(
//!     Vec2::splat(-0.25),
//!     Vec2::splat(0.25),
//!     1.0,
//!     RainIntensity::DropsPerSecondPerM2(1000.0),
//!     7,
//! ).with_wind(Vec3::new(1.0, 0.0, 0.0)));
//! for _ in 0..100 {
//!     rainstain_sph::step(world).unwrap();
//! }
//! let t = world.resource::<SimClock>().time_s;
//! let emitted = world.resource::<ParticleCounters>().emitted as f64;
//! // 250 drops/s, spawned for [0, t + dt): about 250 · t of them.
//! assert!((emitted - 250.0 * t).abs() <= 3.0, "{emitted} drops in {t} s");
//! ```

pub mod block;
pub mod drip_line;
pub mod emitter;
pub mod group;
pub mod point;
pub mod rain;
pub mod rate;
pub mod spawn;

pub use block::{BlockEmitter, BlockEmitterPlugin};
pub use drip_line::{DripLineEmitter, DripLineEmitterPlugin};
pub use emitter::{EmitStep, Emitter, EmitterEntity, EmitterPlugin, add_emitter, emit};
pub use group::EmitterPlugins;
pub use point::{PointEmitter, PointEmitterPlugin};
pub use rain::{RainEmitter, RainEmitterPlugin, RainIntensity};
pub use rate::{
    EmissionState, EmitWindow, RateAccumulator, mm_per_hour_to_m_per_s,
    mm_per_hour_to_particles_per_s, particle_volume_m3, particles_per_s_to_mm_per_hour,
};
pub use spawn::{ParticleSpawner, QueuedThisStep};

#[cfg(test)]
mod test_util;
