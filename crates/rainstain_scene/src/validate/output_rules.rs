//! The rules of an output format's section. The built-in formats are the `outputs` flags
//! (`png`, `ply`, `glb`, ...), checked with the rest of `outputs`; a registered format's
//! section struct (an entry of `outputs.formats`) implements [`OutputRules`] beside itself.

use super::Checker;
use crate::schema::SectionValue;

/// What [`Scene::validate`](crate::Scene::validate) needs of an output format's section
/// struct: its own rules (`impl OutputRules for CsvSection {}` for a format whose writer
/// checks everything itself).
pub trait OutputRules: SectionValue {
    /// Adds the broken rules of the section at `at` (`outputs.formats.0`) to `c`. Default:
    /// none.
    fn check(&self, at: &str, c: &mut Checker) {
        let _ = (at, c);
    }
}
