//! [`BuildError`]: why a scene could not be turned into an app (every variant names the field
//! or file).

/// Why a scene could not be turned into an app.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The scene failed validation (every problem, one per line).
    #[error("{}", .0.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("\n"))]
    Invalid(Vec<rainstain_scene::SceneError>),
    /// A mesh file could not be used.
    #[error("object `{object}`: {source}")]
    Mesh {
        /// The scene object.
        object: String,
        /// What the loader said (it names the file).
        source: rainstain_mesh::MeshError,
    },
    /// Something about one field.
    #[error("{field}: {message}")]
    Field {
        /// The scene field, e.g. `objects.0.shape.object`.
        field: String,
        /// What is wrong.
        message: String,
    },
}

pub(crate) fn field_err(field: impl Into<String>, message: impl Into<String>) -> BuildError {
    BuildError::Field {
        field: field.into(),
        message: message.into(),
    }
}
