//! Output format kinds: a plugin's writer, reached from a scene's `outputs.formats`
//! (`DirtCsv(decimals: 4)`) like a built-in section, registered in one line with
//! [`Registry::output_format`](crate::Registry::output_format). The built-in outputs (renders,
//! PLY, GLB, UV masks, volumes, stats) are the `outputs` flags; a registered format is written
//! after them, at the end of the run (and of a resumed run), from the same dirty surfaces.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use bevy_ecs::world::World;
use rainstain_output::DirtPalette;
use rainstain_scene::{OutputFormat, Scene};

use crate::export::DirtySurface;

/// What an output format's writer gets besides its section: the run's end state.
pub struct OutputContext<'a> {
    /// The scene as run.
    pub scene: &'a Scene,
    /// The output folder: a writer puts its files here, each written atomically
    /// ([`rainstain_output::write_atomically`]) so that a failed run leaves no partial file.
    pub dir: &'a Path,
    /// Every mesh object's surface with its dirt (kg/m² per vertex and channel, and the
    /// field to sample anywhere), as the built-in exports write it.
    pub surfaces: &'a [DirtySurface],
    /// The dirt colours of the renders and exports.
    pub palette: &'a DirtPalette,
    /// The app's world at the end of the run (particles, walls, dirt ledger).
    pub world: &'a World,
}

pub(crate) type WriteFn =
    dyn Fn(&OutputFormat, &OutputContext) -> Result<Vec<PathBuf>, String> + Send + Sync;

/// An output format kind: how its section in `outputs.formats` is written.
#[derive(Clone)]
pub struct OutputFormatKind {
    /// The name in scenes.
    pub name: &'static str,
    /// Its section with every default, as RON.
    pub defaults_ron: String,
    pub(crate) write: Arc<WriteFn>,
}

impl OutputFormatKind {
    /// Writes the files of `section` (a section of this kind) and returns their paths; an
    /// `Err` says what went wrong.
    pub fn write(
        &self,
        section: &OutputFormat,
        ctx: &OutputContext,
    ) -> Result<Vec<PathBuf>, String> {
        (self.write)(section, ctx)
    }
}
