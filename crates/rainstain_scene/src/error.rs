//! The one error type of this crate.

use std::path::PathBuf;

/// Everything that can go wrong with a scene: reading, parsing, overriding or validating it.
/// Every message names where: the file and line:column, the override, or the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The scene file could not be read.
    #[error("cannot read scene file `{}`: {message}", path.display())]
    Io {
        /// The path as given.
        path: PathBuf,
        /// The operating system's reason.
        message: String,
    },
    /// The text is not a valid scene: bad syntax, an unknown field, a wrong type.
    #[error("{origin}:{line}:{column}: {message}")]
    Parse {
        /// The file name (or another name for where the text came from).
        origin: String,
        /// 1-based line of the offending text.
        line: usize,
        /// 1-based column of the offending text.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A `--set path=value` (or sweep) could not be applied.
    #[error("--set {spec}: {message}")]
    Override {
        /// The override as given (`path=value`).
        spec: String,
        /// What is wrong: the unknown path or the expected type.
        message: String,
    },
    /// A value breaks a rule (checked by [`Scene::validate`](crate::Scene::validate)).
    #[error("{field}: {message}")]
    Invalid {
        /// The dotted path of the field, as `--set` takes it (`sph.support_radius_m`).
        field: String,
        /// The rule and the value.
        message: String,
    },
}

impl SceneError {
    pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        SceneError::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }

    /// For `Invalid`, the field it names.
    pub fn field(&self) -> Option<&str> {
        match self {
            SceneError::Invalid { field, .. } => Some(field),
            _ => None,
        }
    }
}
