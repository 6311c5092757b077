//! The dirt volume on disk: a RON header plus a raw little-endian data file.
//!
//! `<name>.ron` (format version 2: the sparse store) looks like:
//!
//! ```text
//! (
//!     format: "rainstain-dirt-volume",
//!     format_version: 2,
//!     origin: (-0.1, 0.0, -0.1),        // corner of voxel (0, 0, 0), metres
//!     voxel_size_m: 0.0025,
//!     dims: (160, 120, 160),             // voxels along x, y, z
//!     brick_edge: 4,                     // voxels along each edge of a brick
//!     bricks: 2817,                      // bricks stored
//!     channels: ["area_m2", "insoluble", "soluble"],
//!     data_file: "dirt.raw",             // relative to the header's directory
//!     byte_order: "little-endian; u32 brick (x, y, z), then per channel f64 per voxel, brick after brick, x fastest",
//! )
//! ```
//!
//! `<name>.raw` holds first the stored bricks' coordinates, `bricks` triples of u32 (in
//! bricks: brick `(bx, by, bz)` holds voxels `(bx, by, bz) · brick_edge` to one brick further),
//! then the channels one after another in header order; each is `bricks · brick_edge³` f64
//! values, kilograms per voxel, brick after brick in the order of the coordinates, x fastest
//! then y then z inside a brick. Voxels in no stored brick hold 0. No padding, so numpy reads
//! it with `b = np.fromfile(f, "<u4", 3 * n).reshape(n, 3)` and
//! `np.fromfile(f, "<f8", offset=12 * n).reshape(channels, n, e, e, e)` (z, y, x inside a
//! brick); the README's volume-layout section scatters it into a dense array.
//!
//! The data file is written first and the header last, each atomically, so a header on disk
//! always points at complete data.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use glam::{UVec3, Vec3};
use rainstain_dirt::{BRICK, BRICK_VOXELS, DirtVolume};
use serde::{Deserialize, Serialize};

use crate::OutputError;
use crate::atomic::{atomic_write, io_at};
use crate::sampling::validate_volume;

/// The `format` field of every header.
pub const VOLUME_FORMAT: &str = "rainstain-dirt-volume";
/// The header version this crate writes and reads (1 was the dense grid).
pub const VOLUME_FORMAT_VERSION: u32 = 2;
/// The only byte order and layout of version 2.
pub const VOLUME_BYTE_ORDER: &str = "little-endian; u32 brick (x, y, z), then per channel f64 per voxel, brick after brick, x fastest";

/// The `.ron` header of a stored volume (see the module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VolumeHeader {
    /// Always [`VOLUME_FORMAT`].
    pub format: String,
    /// [`VOLUME_FORMAT_VERSION`] for files written by this crate.
    pub format_version: u32,
    /// Corner of voxel (0, 0, 0), metres.
    pub origin: (f32, f32, f32),
    /// Voxel edge length, metres.
    pub voxel_size_m: f32,
    /// Voxels along x, y and z.
    pub dims: (u32, u32, u32),
    /// Voxels along each edge of a brick ([`rainstain_dirt::BRICK`]); absent in version 1.
    #[serde(default)]
    pub brick_edge: u32,
    /// Bricks stored; absent in version 1.
    #[serde(default)]
    pub bricks: u64,
    /// Channel names, in data-file order.
    pub channels: Vec<String>,
    /// The data file's name, relative to the header's directory.
    pub data_file: String,
    /// Always [`VOLUME_BYTE_ORDER`] in version 2.
    pub byte_order: String,
}

/// Why a stored volume could not be read. Every variant names the offending file.
#[derive(Debug, thiserror::Error)]
pub enum VolumeError {
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The header is not valid RON for a [`VolumeHeader`].
    #[error("{}:{line}:{column}: bad volume header: {message}", path.display())]
    BadHeader {
        /// The header file.
        path: PathBuf,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What the parser expected.
        message: String,
    },
    /// The header parses but its contents are unusable.
    #[error("{}: {reason}", path.display())]
    BadField {
        /// The header file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The data file named by the header does not exist.
    #[error("{}: data file {} named by the header is missing", header.display(), path.display())]
    MissingData {
        /// The data file that was looked for.
        path: PathBuf,
        /// The header naming it.
        header: PathBuf,
    },
    /// The data file has the wrong size for the header's dims and channels.
    #[error(
        "{}: has {actual_bytes} bytes but the header's {bricks} brick(s) and {channels} channel(s) need {expected_bytes}",
        path.display()
    )]
    WrongSize {
        /// The data file.
        path: PathBuf,
        /// The header's brick count.
        bricks: u64,
        /// The header's channel count.
        channels: usize,
        /// Bytes the header implies.
        expected_bytes: u128,
        /// Bytes found.
        actual_bytes: u64,
    },
}

/// Writes `volume` as `dir/<name>.ron` and `dir/<name>.raw`; returns the header's path.
/// `name` must be a plain file stem (no path separators).
pub fn write_volume(dir: &Path, name: &str, volume: &DirtVolume) -> Result<PathBuf, OutputError> {
    let ron_path = dir.join(format!("{name}.ron"));
    if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." {
        return Err(OutputError::BadInput {
            path: ron_path,
            reason: format!("'{name}' is not a plain file name"),
        });
    }
    validate_volume(volume).map_err(|reason| OutputError::BadInput {
        path: ron_path.clone(),
        reason,
    })?;
    let data_file = format!("{name}.raw");
    let raw_path = dir.join(&data_file);
    atomic_write(&raw_path, |w| {
        let io = io_at(&raw_path);
        let mut buf = Vec::with_capacity(8 * 4096);
        for block in volume.bricks().chunks(4096) {
            buf.clear();
            for b in block {
                for x in b.to_array() {
                    buf.extend_from_slice(&x.to_le_bytes());
                }
            }
            w.write_all(&buf).map_err(&io)?;
        }
        for c in volume.channels() {
            for block in c.stored_kg().chunks(4096) {
                buf.clear();
                for v in block {
                    buf.extend_from_slice(&v.to_le_bytes());
                }
                w.write_all(&buf).map_err(&io)?;
            }
        }
        Ok(())
    })?;
    let header = VolumeHeader {
        format: VOLUME_FORMAT.into(),
        format_version: VOLUME_FORMAT_VERSION,
        origin: volume.origin.into(),
        voxel_size_m: volume.voxel_size_m,
        dims: volume.dims.into(),
        brick_edge: BRICK,
        bricks: volume.bricks().len() as u64,
        channels: volume.channels().iter().map(|c| c.name.clone()).collect(),
        data_file,
        byte_order: VOLUME_BYTE_ORDER.into(),
    };
    let text =
        ron::ser::to_string_pretty(&header, ron::ser::PrettyConfig::default()).map_err(|e| {
            OutputError::BadInput {
                path: ron_path.clone(),
                reason: format!("cannot serialise header: {e}"),
            }
        })?;
    crate::write_atomically(&ron_path, format!("{text}\n").as_bytes())?;
    Ok(ron_path)
}

/// Reads a volume from its `.ron` header (and the data file it names).
pub fn read_volume(header_path: &Path) -> Result<DirtVolume, VolumeError> {
    let text = fs::read_to_string(header_path).map_err(|source| VolumeError::Io {
        path: header_path.to_path_buf(),
        source,
    })?;
    let header: VolumeHeader = ron::from_str(&text).map_err(|e| VolumeError::BadHeader {
        path: header_path.to_path_buf(),
        line: e.span.start.line,
        column: e.span.start.col,
        message: e.code.to_string(),
    })?;
    let bad = |reason: String| VolumeError::BadField {
        path: header_path.to_path_buf(),
        reason,
    };
    if header.format != VOLUME_FORMAT {
        return Err(bad(format!(
            "format is '{}', expected '{VOLUME_FORMAT}'",
            header.format
        )));
    }
    if header.format_version != VOLUME_FORMAT_VERSION {
        return Err(bad(format!(
            "format_version {} is not supported (this build reads {VOLUME_FORMAT_VERSION})",
            header.format_version
        )));
    }
    if header.byte_order != VOLUME_BYTE_ORDER {
        return Err(bad(format!(
            "byte_order is '{}', expected '{VOLUME_BYTE_ORDER}'",
            header.byte_order
        )));
    }
    let dims = UVec3::from(header.dims);
    if dims.min_element() == 0 {
        return Err(bad(format!("dims {:?} have a zero axis", header.dims)));
    }
    if !(header.voxel_size_m.is_finite() && header.voxel_size_m > 0.0) {
        return Err(bad(format!(
            "voxel_size_m {} is not a positive finite number",
            header.voxel_size_m
        )));
    }
    if header.brick_edge != BRICK {
        return Err(bad(format!(
            "brick_edge {} is not supported (this build stores bricks of {BRICK})",
            header.brick_edge
        )));
    }
    for (i, name) in header.channels.iter().enumerate() {
        if header.channels[..i].contains(name) {
            return Err(bad(format!("channel '{name}' is listed twice")));
        }
    }
    let data_path = header_path
        .parent()
        .unwrap_or(Path::new(""))
        .join(&header.data_file);
    let voxels = header.bricks as u128 * BRICK_VOXELS as u128;
    let expected_bytes = header.bricks as u128 * 12 + voxels * header.channels.len() as u128 * 8;
    let meta = match fs::metadata(&data_path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(VolumeError::MissingData {
                path: data_path,
                header: header_path.to_path_buf(),
            });
        }
        Err(source) => {
            return Err(VolumeError::Io {
                path: data_path,
                source,
            });
        }
    };
    // Compare sizes before reading, so a wrong header never makes us allocate the wrong amount.
    if meta.len() as u128 != expected_bytes {
        return Err(VolumeError::WrongSize {
            path: data_path,
            bricks: header.bricks,
            channels: header.channels.len(),
            expected_bytes,
            actual_bytes: meta.len(),
        });
    }
    let bytes = fs::read(&data_path).map_err(|source| VolumeError::Io {
        path: data_path.clone(),
        source,
    })?;
    if bytes.len() as u128 != expected_bytes {
        return Err(VolumeError::WrongSize {
            path: data_path,
            bricks: header.bricks,
            channels: header.channels.len(),
            expected_bytes,
            actual_bytes: bytes.len() as u64,
        });
    }
    let n = header.bricks as usize;
    let bricks: Vec<UVec3> = bytes[..12 * n]
        .chunks_exact(12)
        .map(|b| {
            let u = |i: usize| u32::from_le_bytes(b[4 * i..4 * i + 4].try_into().expect("4 bytes"));
            UVec3::new(u(0), u(1), u(2))
        })
        .collect();
    let per_channel = voxels as usize * 8;
    let values = &bytes[12 * n..];
    let channels = header
        .channels
        .iter()
        .enumerate()
        .map(|(c, name)| {
            let kg = values[c * per_channel..(c + 1) * per_channel]
                .chunks_exact(8)
                .map(|b| f64::from_le_bytes(b.try_into().expect("chunks of 8")))
                .collect();
            (name.clone(), kg)
        })
        .collect();
    DirtVolume::from_parts(
        Vec3::from(header.origin),
        header.voxel_size_m,
        dims,
        bricks,
        channels,
    )
    .map_err(|reason| VolumeError::BadField {
        path: data_path,
        reason,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn volume() -> DirtVolume {
        let mut v = DirtVolume::covering(Vec3::new(-0.1, 0.0, 0.2), Vec3::new(0.2, 0.1, 0.3), 0.05);
        let a = v.ensure_channel("insoluble");
        let b = v.ensure_channel("soluble");
        // Every other voxel of a sparse pattern, so only some bricks are stored.
        let d = v.dims;
        for (i, x) in (0..d.x)
            .flat_map(|i| (0..d.y).map(move |j| (i, j)))
            .enumerate()
        {
            let at = glam::UVec3::new(x.0, x.1, (x.0 * 3 + x.1) % d.z);
            if x.0 % 5 != 1 {
                v.set_voxel_kg(a, at, i as f64 * 1e-7);
                v.set_voxel_kg(b, at, 1.0 / (i as f64 + 3.0));
            }
        }
        assert!(v.bricks().len() > 1);
        v
    }

    #[test]
    fn round_trip_is_exact() {
        let dir = tempfile::tempdir().unwrap();
        let v = volume();
        let h = write_volume(dir.path(), "dirt", &v).unwrap();
        assert_eq!(h, dir.path().join("dirt.ron"));
        let raw = fs::metadata(dir.path().join("dirt.raw")).unwrap().len();
        assert_eq!(raw as usize, v.bricks().len() * (12 + BRICK_VOXELS * 2 * 8));
        assert_eq!(read_volume(&h).unwrap(), v);
        let text = fs::read_to_string(&h).unwrap();
        assert!(text.contains("brick after brick, x fastest"));
    }

    #[test]
    fn errors_name_the_file_and_problem() {
        let dir = tempfile::tempdir().unwrap();
        let h = write_volume(dir.path(), "v", &volume()).unwrap();
        let raw = dir.path().join("v.raw");

        // Wrong size.
        let mut bytes = fs::read(&raw).unwrap();
        bytes.pop();
        fs::write(&raw, &bytes).unwrap();
        let e = read_volume(&h).unwrap_err();
        assert!(matches!(e, VolumeError::WrongSize { .. }), "{e}");
        assert!(e.to_string().contains("v.raw"), "{e}");

        // Missing data.
        fs::remove_file(&raw).unwrap();
        let e = read_volume(&h).unwrap_err();
        assert!(matches!(e, VolumeError::MissingData { .. }), "{e}");
        assert!(e.to_string().contains("v.raw") && e.to_string().contains("v.ron"));

        // Bad header with a position.
        let bad = dir.path().join("bad.ron");
        fs::write(
            &bad,
            "(\n  format: \"rainstain-dirt-volume\",\n  format_version: \"one\",\n)",
        )
        .unwrap();
        match read_volume(&bad).unwrap_err() {
            VolumeError::BadHeader {
                path, line, column, ..
            } => {
                assert_eq!(path, bad);
                assert_eq!(line, 3);
                assert!(column > 1);
            }
            e => panic!("{e}"),
        }
        let e = read_volume(&bad).unwrap_err().to_string();
        assert!(e.contains("bad.ron:3:"), "{e}");

        // Unsupported version.
        let text = fs::read_to_string(&h)
            .unwrap()
            .replace("format_version: 2", "format_version: 9");
        fs::write(&h, text).unwrap();
        assert!(matches!(
            read_volume(&h).unwrap_err(),
            VolumeError::BadField { .. }
        ));

        // Missing header.
        assert!(matches!(
            read_volume(&dir.path().join("none.ron")).unwrap_err(),
            VolumeError::Io { .. }
        ));
        assert!(write_volume(dir.path(), "../x", &volume()).is_err());
    }
}
