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
//!
//! [`build_app`] builds the same app from a scene file; [`run::run_scene`] runs it and writes
//! the outputs; [`checkpoint`] saves and resumes it.
//!
//! # Where to add a kind
//!
//! * **An emitter**: a component implementing [`rainstain_emit::Emitter`] (how many particles
//!   a step wants, and where they start) in its own crate, added with
//!   `EmitterPlugin::<MyEmitter>` (the one generic emit system runs it). To reach it from scene
//!   files (`MyEmitter(...)`, read with [`Registry::read_scene`]), `--set` and checkpoints,
//!   add one line to a [`Registry`] (`.emitter::<MySection, MyEmitter>("MyEmitter",
//!   MySection::build)`, where `MySection` is its serde section implementing
//!   `rainstain_scene::EmitterRules` (its checks and timing) and `build(section,
//!   &EmitterContext)` makes the component from it, the seed and the event start) and build with [`build_app_with`] / [`run::run_scene_with`]. Example:
//!   `examples/src/sprinkler.rs`, registered in `examples/src/registry.rs`, run from
//!   `examples/scenes/moss_sprinkler.ron` by `examples/examples/scene_plugins.rs`. The built-in
//!   kinds are registered the same way, in [`kinds`] ([`Registry::standard`]).
//! * **A dirt model**: a plugin that registers its kind (`rainstain_dirt::register_kind`) and
//!   adds systems to `DirtSet::Transfer`, reading `DirtContacts` and booking what it adds in
//!   the `DirtLedger`; register it with `Registry::dirt_model` (a function that inserts its
//!   parameters and adds its plugin). Example: `examples/src/moss.rs` (the built-in ones:
//!   `plugins/dirt_insoluble`, `plugins/dirt_soluble`, registered in [`kinds`]).
//! * **A boundary method**: a plugin that adds the wall's density in `DensitySet::Boundary` and
//!   its forces in `ForceSet::Boundary`, used in place of `rainstain_wall::WallWeightsPlugin`
//!   (the collision stays `WallCollisionPlugin`'s). Register it with one line,
//!   `Registry::boundary_method("MyWalls", add_my_walls)` (a function that adds its plugins;
//!   the built-in `WallWeights` and `BoundaryParticles` are registered so in [`kinds`], their
//!   functions public for a registry started from nothing), and a scene read with that
//!   registry chooses it as `wall: (boundary: MyWalls)`. Example: `plugins/boundary_particles`
//!   (`kinds::add_boundary_particles`).
//! * **An output format**: a writer in its own crate, `fn(&MySection, &OutputContext) ->
//!   Result<Vec<PathBuf>, String>`, that writes its files from the run's end state
//!   ([`output_format::OutputContext`]: the scene, the output folder, every object's dirty
//!   surface, the palette, the world) through `rainstain_output::write_atomically`, and
//!   returns their paths (listed in `stats.json`). One line in a [`Registry`],
//!   `.output_format::<MySection>("MyFormat", MySection::write)` (`MySection` its serde
//!   section implementing `rainstain_scene::OutputRules`), and a scene read with that
//!   registry asks for it in `outputs: (formats: [MyFormat(...)])`; `--set
//!   outputs.formats.0.field=...`, sweeps and resumed runs reach it. Example:
//!   `examples/src/dirt_csv.rs` (per-vertex dirt as CSV), registered in
//!   `examples/src/registry.rs`, asked for by `examples/scenes/moss_sprinkler.ron`, tested in
//!   `examples/tests/output_format.rs`. The built-in outputs (renders, PLY, GLB, UV masks,
//!   volumes, stats) are the `outputs` flags, written by `export::write_planned_outputs`
//!   (end outputs) and [`run::OutputPlan`] (time-lapse and particle frames during the run), their
//!   encoders in `rainstain_output`; a new built-in one goes there, with its flag in
//!   `rainstain_scene::Outputs` (documented in `scenes/reference.ron`).
//!
//! The run loop's pieces: [`run`] (the loop, stop conditions), `run::Cadences` (when
//! checkpoints, time-lapse and particle frames are due), [`run::OutputPlan`] (what is written,
//! fixed once from the scene; the renders and exports take its [`export::ExportPlan`], the
//! outputs section, cameras and object names, not the whole scene) and `run::RunStats`
//! (`stats.json`).

pub mod bench;
mod build_error;
pub mod checkpoint;
pub mod export;
mod export_plan;
pub mod kinds;
pub mod memory;
pub mod object_dirt;
pub mod output_format;
mod plugins;
pub mod registry;
pub mod run;
pub mod saved_scene;
pub mod scene_build;
pub mod scene_emitters;
pub mod subdivide;
pub mod wall_sdf;
pub mod weather;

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
