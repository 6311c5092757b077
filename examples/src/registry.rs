//! The example kinds, registered: the sprinkler emitter, the moss dirt model and the CSV
//! output format, reachable from a scene file (`examples/scenes/moss_sprinkler.ron`), `--set`
//! and checkpoints.

use bevy_app::App;
use rainstain::Registry;

use crate::dirt_csv::DirtCsv;
use crate::moss::{MossParams, MossPlugin};
use crate::sprinkler::{SpiralSprinkler, SprinklerSection};

/// The standard kinds plus `Sprinkler`, `Moss` and `DirtCsv`: one line per kind. Scenes read
/// with it (`example_registry().read_scene(path)`) name them as `Sprinkler(...)`,
/// `Moss(...)` and, in `outputs.formats`, `DirtCsv(...)`.
pub fn example_registry() -> Registry {
    Registry::standard()
        .emitter::<SprinklerSection, SpiralSprinkler>("Sprinkler", SprinklerSection::build)
        .dirt_model::<MossParams>("Moss", add_moss)
        .output_format::<DirtCsv>("DirtCsv", DirtCsv::write)
}

fn add_moss(app: &mut App, params: MossParams) {
    app.insert_resource(params);
    app.add_plugins(MossPlugin);
}
