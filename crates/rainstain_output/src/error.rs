//! The error type shared by every writer in this crate.

use std::path::{Path, PathBuf};

/// What went wrong while producing an output. Every variant that touches the file system
/// names the file, so that a failed batch run says which output it could not write.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Creating, writing, syncing or renaming a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file being written (the final name, not the temporary one).
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The PNG encoder refused the image.
    #[error("{}: PNG encoding failed: {message}", path.display())]
    Png {
        /// The file being written.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
    /// The data given to a writer cannot be written (for example colours that do not match the
    /// vertex count).
    #[error("{}: {reason}", path.display())]
    BadInput {
        /// The file that was to be written.
        path: PathBuf,
        /// What is wrong with the input.
        reason: String,
    },
    /// The data given to an in-memory operation (rendering, sampling) is unusable.
    #[error("invalid input: {0}")]
    Invalid(String),
}

impl OutputError {
    /// Attaches a file name to an [`OutputError::Invalid`] error (other variants already name
    /// their file).
    pub fn at(self, path: &Path) -> Self {
        match self {
            OutputError::Invalid(reason) => OutputError::BadInput {
                path: path.to_path_buf(),
                reason,
            },
            other => other,
        }
    }
}
