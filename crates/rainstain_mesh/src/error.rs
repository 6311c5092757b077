//! Errors from loading and validating meshes. Every message names the file.

use std::path::PathBuf;

/// Why a mesh file could not be turned into a [`crate::TriMesh`].
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file does not exist (or cannot be opened).
    #[error("{}: cannot open mesh file: {reason}", path.display())]
    Missing {
        /// The file that was asked for.
        path: PathBuf,
        /// The operating system's reason.
        reason: String,
    },
    /// tobj could not read or parse the OBJ text.
    #[error("{}: unreadable or unparseable OBJ: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// tobj's own message (or a note that tobj panicked).
        message: String,
    },
    /// The file parsed but held no usable (non-degenerate) triangle.
    #[error("{}: no triangles (after dropping {degenerate} degenerate ones)", path.display())]
    NoTriangles {
        /// The file.
        path: PathBuf,
        /// How many zero-area triangles were dropped.
        degenerate: usize,
    },
    /// A vertex coordinate is NaN or infinite (`vertex` is 1-based as in the file's `v` lines).
    #[error("{}: vertex {vertex} (1-based `v` line) has a NaN or infinite coordinate", path.display())]
    NonFiniteVertex {
        /// The file.
        path: PathBuf,
        /// 1-based index of the `v` record in the file.
        vertex: usize,
    },
    /// A vertex became NaN or infinite after the transform / fit (e.g. a 1e30 scale).
    #[error("{}: vertex {vertex} of object `{object}` is not finite after transforming", path.display())]
    NonFiniteAfterTransform {
        /// The file.
        path: PathBuf,
        /// The object (model) name.
        object: String,
        /// 1-based index of the vertex within that object.
        vertex: usize,
    },
    /// A face refers to a vertex that does not exist.
    #[error("{}: object `{object}` has a face index {index} out of range (it has {count} vertices)", path.display())]
    IndexOutOfRange {
        /// The file.
        path: PathBuf,
        /// The object (model) name.
        object: String,
        /// The offending 0-based index (into the object's vertices).
        index: u64,
        /// The number of vertices in that object.
        count: usize,
    },
    /// Fitting into a box was asked for but the mesh or the box has no extent.
    #[error("{}: cannot fit into box: {reason}", path.display())]
    Fit {
        /// The file.
        path: PathBuf,
        /// What was wrong.
        reason: String,
    },
}
