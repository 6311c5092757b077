//! [`EmitterPlugins`]: every emitter of this crate, as one plugin group.

use bevy_app::{PluginGroup, PluginGroupBuilder};

use crate::{BlockEmitterPlugin, DripLineEmitterPlugin, PointEmitterPlugin, RainEmitterPlugin};

/// The four standard emitters: rain, drip lines, point sources and blocks. Each plugin only acts
/// on entities with its component, so an unused one costs a near-empty query per step.
///
/// Swap one with `EmitterPlugins.build().disable::<RainEmitterPlugin>().add(MyRain)`.
pub struct EmitterPlugins;

impl PluginGroup for EmitterPlugins {
    fn build(self) -> PluginGroupBuilder {
        PluginGroupBuilder::start::<Self>()
            .add(RainEmitterPlugin)
            .add(DripLineEmitterPlugin)
            .add(PointEmitterPlugin)
            .add(BlockEmitterPlugin)
    }
}
