//! Rain weathering for 3-D models: SPH rain with adhesion that washes, carries and deposits dirt.
//!
//! This facade crate gathers the standard plugins into [`RainstainPlugins`] and re-exports the
//! pieces. A host app adds the group and runs [`SimStep`](rainstain_sph::SimStep) from its own
//! loop:
//!
//! ```
//! use bevy_app::App;
//! use glam::Vec3;
//! use rainstain::prelude::*;
//!
//! let mut app = App::new();
//! app.add_plugins(RainstainPlugins);
//! app.finish();
//! app.cleanup();
//! app.world_mut().spawn(BlockEmitter::new(Vec3::ZERO, Vec3::splat(0.1)));
//! rainstain::step(app.world_mut()).unwrap();
//! assert_eq!(app.world().resource::<ParticleCounters>().emitted, 125);
//! ```

pub mod bench;
pub mod checkpoint;
pub mod export;
pub mod memory;
mod plugins;
pub mod registry;
pub mod run;
pub mod saved_scene;
pub mod scene_build;
pub mod subdivide;

pub use plugins::RainstainPlugins;
pub use rainstain_dirt as dirt;
pub use rainstain_emit as emit;
pub use rainstain_mesh as mesh;
pub use rainstain_output as output;
pub use rainstain_scene as scene;
pub use rainstain_sph as sph;
pub use rainstain_sph::{run_sim_step, step};
pub use rainstain_wall as wall;
pub use registry::Registry;
pub use scene_build::{BuildError, build_app, build_app_with};

/// The names most users need.
pub mod prelude {
    pub use crate::RainstainPlugins;
    pub use rainstain_dirt::{DirtLedger, DirtPlugin, DirtVolume};
    pub use rainstain_emit::{
        BlockEmitter, BlockEmitterPlugin, DripLineEmitter, EmitterPlugins, PointEmitter,
        RainEmitter, RainEmitterPlugin,
    };
    pub use rainstain_sph::prelude::*;
    pub use rainstain_wall::{Wall, WallParams, WallPlugin};
}
