//! Atomic file replacement: readers never see a half-written output.
//!
//! A long simulation writes its renders and exports at the end; if the process is killed or a
//! disk fills up mid-write, the old file (or no file) must remain rather than a truncated one
//! that a viewer would half-load. So every writer in this crate writes to a temporary file in
//! the *same directory* (rename is only atomic within one file system), syncs it to disk, and
//! renames it over the destination.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::OutputError;

/// Distinguishes temporary files of concurrent writers within one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `path` atomically: `write` fills a buffered writer onto a temporary file next to
/// `path`; only if it returns `Ok` is the file synced and renamed onto `path`. On any error the
/// temporary file is removed and `path` is untouched.
///
/// The error returned by `write` is passed through unchanged, so it can be any
/// [`OutputError`]; plain I/O errors should be mapped with the final `path` in them.
pub fn atomic_write<F>(path: &Path, write: F) -> Result<(), OutputError>
where
    F: FnOnce(&mut BufWriter<File>) -> Result<(), OutputError>,
{
    let io_err = |source: io::Error| OutputError::Io {
        path: path.to_path_buf(),
        source,
    };
    let tmp = temp_path(path).map_err(io_err)?;
    let file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)
        .map_err(io_err)?;
    // From here on, any failure must remove `tmp`.
    let result = (|| {
        let mut w = BufWriter::new(file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| io_err(e.into_error()))?;
        file.sync_all().map_err(io_err)?;
        drop(file);
        fs::rename(&tmp, path).map_err(io_err)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    } else {
        // Syncing the directory makes the rename itself durable; not all platforms allow
        // opening a directory, so a failure here is not an error.
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
        if let Some(d) = dir.and_then(|dir| File::open(dir).ok()) {
            let _ = d.sync_all();
        }
    }
    result
}

/// Writes `bytes` to `path` atomically (see [`atomic_write`]).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    atomic_write(path, |w| {
        w.write_all(bytes).map_err(|source| OutputError::Io {
            path: path.to_path_buf(),
            source,
        })
    })
}

/// A temporary name in the same directory as `path`: `.<name>.<pid>.<n>.tmp`. Hidden and with
/// a `.tmp` suffix so that a crash leftover is recognisable and ignored by git.
fn temp_path(path: &Path) -> io::Result<PathBuf> {
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the path has no file name"))?;
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp_name = format!(
        ".{}.{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id(),
        n
    );
    Ok(path.with_file_name(tmp_name))
}

/// Maps an I/O error while writing `path` into an [`OutputError`].
pub(crate) fn io_at(path: &Path) -> impl Fn(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn writes_and_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write_atomically(&p, b"one").unwrap();
        write_atomically(&p, b"two").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"two");
        assert_eq!(entries(dir.path()), vec!["a.txt"]);
    }

    #[test]
    fn error_leaves_no_temp_file_and_keeps_old_content() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.bin");
        write_atomically(&p, b"old").unwrap();
        let r = atomic_write(&p, |w| {
            w.write_all(b"partial").unwrap();
            Err(OutputError::Invalid("boom".into()))
        });
        assert!(r.is_err());
        assert_eq!(fs::read(&p).unwrap(), b"old");
        assert_eq!(entries(dir.path()), vec!["b.bin"]);

        // A failure before the destination exists leaves nothing at all.
        let q = dir.path().join("c.bin");
        let r = atomic_write(&q, |_| Err(OutputError::Invalid("boom".into())));
        assert!(r.is_err());
        assert_eq!(entries(dir.path()), vec!["b.bin"]);
    }

    #[test]
    fn missing_directory_names_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("no/such/dir/x.png");
        let e = write_atomically(&p, b"x").unwrap_err();
        assert!(e.to_string().contains("x.png"), "{e}");
    }
}
