//! Reading and writing scene text.

use std::path::Path;

use ron::extensions::Extensions;

use crate::{Scene, SceneError};

/// The built-in default scene: a procedural facade in the rain (`scenes/default.ron`).
pub const DEFAULT_SCENE_RON: &str = include_str!("../../../scenes/default.ron");

/// The RON options scenes are read with: `implicit_some` is on, so an optional field may be
/// written `threads: 4` as well as `threads: Some(4)`.
pub(crate) fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(Extensions::IMPLICIT_SOME)
}

pub(crate) fn parse_error(text: &str, origin: &str, e: ron::error::SpannedError) -> SceneError {
    let (line, column) = skip_whitespace(text, e.span.start.line, e.span.start.col);
    SceneError::Parse {
        origin: origin.to_string(),
        line,
        column,
        message: error_message(&e.code),
    }
}

/// ron's message, reworded where it is misleading for scene files.
pub(crate) fn error_message(code: &ron::Error) -> String {
    match code {
        // ron reads an enum variant name as an identifier; a number there is not a typo for a
        // raw identifier but a missing variant name.
        ron::Error::SuggestRawIdentifier(found) => {
            format!("expected a variant name such as `Name` or `Name(...)`, found `{found}`")
        }
        other => other.to_string(),
    }
}

/// ron reports some errors at the whitespace before the offending value: move such a 1-based
/// (line, column) position forward to the value itself.
fn skip_whitespace(text: &str, line: usize, col: usize) -> (usize, usize) {
    let Some(line_start) = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .try_fold(0usize, |a, n| a.checked_add(n))
    else {
        return (line, col);
    };
    let Some(rest) = text.get(line_start..) else {
        return (line, col);
    };
    let (mut line, mut col) = (line, col);
    for c in rest.chars().skip(col.saturating_sub(1)) {
        match c {
            '\n' => {
                line += 1;
                col = 1;
            }
            c if c.is_whitespace() => col += 1,
            _ => break,
        }
    }
    (line, col)
}

impl Scene {
    /// Parses scene text. `origin` names the text in error messages (usually the file name):
    /// errors read `origin:line:column: message`. Relative paths in the scene are resolved
    /// against the working directory ([`Scene::base_dir`] is `None`).
    #[allow(clippy::should_implement_trait)] // it takes an origin name, unlike `FromStr`
    pub fn from_str(text: &str, origin: &str) -> Result<Scene, SceneError> {
        ron_options()
            .from_str(text)
            .map_err(|e| parse_error(text, origin, e))
    }

    /// Reads and parses a scene file; relative paths in it are resolved against its folder.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let mut scene = Scene::from_str(&text, &path.display().to_string())?;
        scene.base_dir = Some(
            path.parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(Path::new("."))
                .to_path_buf(),
        );
        Ok(scene)
    }

    /// The built-in default scene (the content of `scenes/default.ron`): a procedural facade
    /// with windows and sills, a ground plane and wind-driven rain, with insoluble and soluble
    /// dirt. It needs no file outside the binary.
    pub fn default_scene() -> Scene {
        Scene::from_str(DEFAULT_SCENE_RON, "scenes/default.ron")
            .expect("the built-in scenes/default.ron parses (checked by the tests)")
    }

    /// The scene as pretty RON, every field written out; [`Scene::from_str`] reads it back to
    /// an equal scene (except `base_dir`, which is not part of the file).
    pub fn to_ron_string(&self) -> String {
        let config = ron::ser::PrettyConfig::default()
            .struct_names(false)
            .compact_arrays(true);
        ron::ser::to_string_pretty(self, config)
            .expect("a scene always serializes (no maps with non-string keys, no custom errors)")
    }
}
