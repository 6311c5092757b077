//! Reading and writing scene text.

use std::path::Path;

use ron::extensions::Extensions;

use crate::kinds::reading_with;
use crate::{Scene, SceneError, SceneKinds};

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
        ron::Error::SuggestRawIdentifier(found) => not_a_variant_name(found),
        // The same error from inside a kind's section, which reaches us as its text only
        // (the section struct is read through `erased_serde`).
        ron::Error::Message(text) => match suggested_raw_identifier(text) {
            Some(found) => not_a_variant_name(found),
            None => text.clone(),
        },
        other => other.to_string(),
    }
}

fn not_a_variant_name(found: &str) -> String {
    format!("expected a variant name such as `Name` or `Name(...)`, found `{found}`")
}

/// The identifier in the text of ron's `SuggestRawIdentifier` error (`Found invalid std
/// identifier "50", try the raw identifier ...`).
fn suggested_raw_identifier(text: &str) -> Option<&str> {
    let rest = text.strip_prefix("Found invalid std identifier ")?;
    let open = rest.chars().next()?;
    let rest = &rest[open.len_utf8()..];
    rest.find(open).map(|end| &rest[..end])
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
    /// Parses scene text naming the built-in kinds. `origin` names the text in error
    /// messages (usually the file name): errors read `origin:line:column: message`. Relative
    /// paths in the scene are resolved against the working directory ([`Scene::base_dir`] is
    /// `None`).
    #[allow(clippy::should_implement_trait)] // it takes an origin name, unlike `FromStr`
    pub fn from_str(text: &str, origin: &str) -> Result<Scene, SceneError> {
        Scene::from_str_with(text, origin, &SceneKinds::built_in())
    }

    /// Parses scene text whose `emitters` and `dirt` name the kinds of `kinds` (see
    /// [`SceneKinds`]); the scene keeps the table for its overrides.
    pub fn from_str_with(
        text: &str,
        origin: &str,
        kinds: &SceneKinds,
    ) -> Result<Scene, SceneError> {
        let mut scene: Scene = reading_with(kinds, || ron_options().from_str(text))
            .map_err(|e| parse_error(text, origin, e))?;
        scene.kinds = kinds.clone();
        Ok(scene)
    }

    /// Reads and parses a scene file naming the built-in kinds; relative paths in it are
    /// resolved against its folder.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        Scene::from_path_with(path, &SceneKinds::built_in())
    }

    /// Reads and parses a scene file naming the kinds of `kinds`; relative paths in it are
    /// resolved against its folder.
    pub fn from_path_with(path: impl AsRef<Path>, kinds: &SceneKinds) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let mut scene = Scene::from_str_with(&text, &path.display().to_string(), kinds)?;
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
