//! The SPH fluid core of rainstain (Müller, Charypar & Gross 2003).
//!
//! Particles are entities with [`FluidParticle`], [`Position`], [`Velocity`] and the other
//! state components. Each [`SimStep`] runs the stages of [`SimSet`] in order:
//! Emit → Grid → Density → Forces → Integrate → Dirt → Clock. The grid stage copies the particles into
//! [`FluidArrays`] sorted by cell, so that the neighbour loops of the density and force stages
//! run over contiguous memory with rayon; the integrate stage writes the results back.
//!
//! [`StageTimings`] gathers the wall time of each stage (timer systems between the stages; the
//! simulation never reads it).
//!
//! Results do not depend on the number of threads: every per-particle sum is computed by one
//! thread in a fixed neighbour order, and the schedule runs its systems in a fixed order.
//!
//! **Where things plug in.** A physical term is one file with its system, added to its set
//! ([`DensitySet`], [`ForceSet`]) by a plugin, as [`viscosity`] and [`gravity`] are here and
//! the surface tension and DFSPH plugins are outside. The rest goes into the stages from other
//! crates, each with its example: an **emitter** spawns particles in `SimSet::Emit`
//! (`rainstain_emit`'s `Emitter` trait; example `examples/src/sprinkler.rs`); a **boundary
//! method** adds the wall's density in `DensitySet::Boundary` and its forces in
//! `ForceSet::Boundary` (`rainstain_wall`'s docs; example `plugins/boundary_particles`); a
//! **dirt model** runs in `SimSet::Dirt` (`rainstain_dirt`'s `DirtSet::Transfer`; example
//! `examples/src/moss.rs`); an **output format** reads the end state after the run
//! (`rainstain::Registry::output_format`; example `examples/src/dirt_csv.rs`). The facade's
//! `rainstain::Registry` makes each reachable from scene files in one line.
//!
//! ```
//! use bevy_app::App;
//! use bevy_ecs::prelude::*;
//! use glam::Vec3;
//! use rainstain_sph::prelude::*;
//!
//! let mut app = App::new();
//! app.add_plugins(SphPlugin);
//! app.finish();
//! app.cleanup();
//! let world = app.world_mut();
//! world.spawn((FluidParticle, Position(Vec3::new(0.0, 1.0, 0.0))));
//! for _ in 0..10 {
//!     rainstain_sph::step(world).unwrap();
//! }
//! let clock = world.resource::<SimClock>();
//! assert_eq!(clock.step, 10);
//! let mut q = world.query::<&Velocity>();
//! assert!(q.single(world).unwrap().0.y < 0.0, "it falls");
//! ```

pub mod arrays;
pub mod clock;
pub mod components;
pub mod density;
pub mod domain;
pub mod gravity;
pub mod grid;
pub mod health;
pub mod integrate;
pub mod kernels;
pub mod params;
pub mod plugin;
pub mod pressure;
pub mod schedule;
pub mod stats;
pub mod testing;
pub mod timing;
pub mod viscosity;
pub mod wall_table;

pub use arrays::FluidArrays;
pub use clock::{ParticleCounters, ParticleLimit, SimClock};
pub use components::{Acceleration, Density, FluidParticle, Position, Pressure, Velocity};
pub use domain::{DomainBox, DomainWalls, PendingRemovals};
pub use grid::NeighbourGrid;
pub use health::{SimError, SimHealth};
pub use kernels::Kernels;
pub use params::{EquationOfState, ParamError, SphParams, TimeStepMode};
pub use plugin::{ImplicitPressureSolver, SphPlugin, explicit_pressure, run_sim_step, step};
pub use schedule::{DensitySet, ForceSet, GridSet, IntegrateSet, SimSet, SimStep};
pub use timing::{StageSeconds, StageTimings};

/// The names most users need.
pub mod prelude {
    pub use crate::{
        Acceleration, Density, DensitySet, DomainBox, DomainWalls, EquationOfState, FluidArrays,
        FluidParticle, ForceSet, GridSet, IntegrateSet, NeighbourGrid, ParticleCounters,
        ParticleLimit, Position, Pressure, SimClock, SimHealth, SimSet, SimStep, SphParams,
        SphPlugin, TimeStepMode, Velocity,
    };
}
