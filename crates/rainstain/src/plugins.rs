//! `RainstainPlugins`: every plugin of a standard run, as one swappable group.

use bevy_app::{PluginGroup, PluginGroupBuilder};

/// The SPH core, the emitters, the wall-weight walls with collision, the dirt core and the
/// insoluble and soluble dirt models.
///
/// Swap a piece: `RainstainPlugins.build().disable::<RainEmitterPlugin>().add(MyEmitter)`, or the
/// boundary method: `.disable::<WallWeightsPlugin>().add(BoundaryParticlesPlugin)`.
pub struct RainstainPlugins;

impl PluginGroup for RainstainPlugins {
    fn build(self) -> PluginGroupBuilder {
        PluginGroupBuilder::start::<Self>()
            .add(rainstain_sph::SphPlugin)
            .add_group(rainstain_emit::EmitterPlugins)
            .add_group(rainstain_wall::WallPlugin)
            .add(rainstain_dirt::DirtPlugin)
            .add(rainstain_dirt_insoluble::InsolubleDirtPlugin)
            .add(rainstain_dirt_soluble::SolubleDirtPlugin)
    }
}
