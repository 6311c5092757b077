//! Particle emitters for rainstain, one plugin each.
//!
//! An emitter is an entity with an emitter component; its plugin adds the system that spawns
//! particles for every such entity in [`SimSet::Emit`](rainstain_sph::SimSet::Emit). To use
//! your own emitter, disable the plugin in `RainstainPlugins` and add yours.

pub mod block;

pub use block::{BlockEmitter, BlockEmitterPlugin};
