//! `RainstainPlugins`: every plugin of a standard run, as one swappable group.

use bevy_app::{PluginGroup, PluginGroupBuilder};

/// The SPH core plus the standard emitters.
///
/// Swap a piece with `RainstainPlugins.build().disable::<BlockEmitterPlugin>().add(MyEmitter)`.
pub struct RainstainPlugins;

impl PluginGroup for RainstainPlugins {
    fn build(self) -> PluginGroupBuilder {
        PluginGroupBuilder::start::<Self>()
            .add(rainstain_sph::SphPlugin)
            .add(rainstain_emit::BlockEmitterPlugin)
    }
}
