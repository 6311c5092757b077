//! The example kinds, registered: the sprinkler emitter and the moss dirt model, reachable
//! from a scene file (`examples/scenes/moss_sprinkler.ron`), `--set` and checkpoints.

use bevy_app::App;
use rainstain::Registry;

use crate::moss::{MossParams, MossPlugin};
use crate::sprinkler::{SpiralSprinkler, SprinklerSection};

/// The standard kinds plus `Sprinkler` and `Moss`: one line per kind. Scenes read with it
/// (`example_registry().read_scene(path)`) name them as `Sprinkler(...)` and `Moss(...)`.
pub fn example_registry() -> Registry {
    Registry::standard()
        .emitter::<SprinklerSection, SpiralSprinkler>("Sprinkler", SprinklerSection::build)
        .dirt_model::<MossParams>("Moss", add_moss)
}

fn add_moss(app: &mut App, params: MossParams) {
    app.insert_resource(params);
    app.add_plugins(MossPlugin);
}
