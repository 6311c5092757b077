//! OBJ loading (via tobj) with validation, optional merging, transform and fit-into-box.

use std::io::Cursor;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use glam::{Vec2, Vec3};

use crate::{MeshError, MeshTransform, TriMesh};

/// How to load an OBJ file.
#[derive(Clone, Debug, Default)]
pub struct LoadSettings {
    /// Merge all objects (`o`/`g` groups) of the file into one mesh named after the file stem.
    pub merge: bool,
    /// Applied to every vertex first.
    pub transform: Option<MeshTransform>,
    /// Then, if set, the whole file (all objects together, so their relative placement is
    /// kept) is fitted into this `(min, max)` box with [`MeshTransform::fit_into_box`].
    pub fit_into: Option<(Vec3, Vec3)>,
}

/// What loading had to fix or wants to tell, without failing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadReport {
    /// Zero-area triangles dropped (over all objects).
    pub degenerate_dropped: usize,
    /// Human-readable warnings (each names the file).
    pub warnings: Vec<String>,
}

/// A triangle counts as degenerate when its doubled area is below this fraction of its
/// longest squared edge (collinear or repeated corners, in f64).
const DEGENERATE_REL: f64 = 1e-12;

/// Loads an OBJ file into one mesh per object (or one merged mesh), triangulated, with UVs
/// when the file has them for every vertex.
///
/// Never panics: a panic inside tobj is caught and reported as [`MeshError::Parse`].
pub fn load_obj(
    path: impl AsRef<Path>,
    settings: &LoadSettings,
) -> Result<(Vec<TriMesh>, LoadReport), MeshError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|e| MeshError::Missing {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    load_obj_bytes(&bytes, path, settings)
}

/// Like [`load_obj`] but from bytes already in memory; `path` is only used in messages and
/// for the merged mesh's name.
pub fn load_obj_bytes(
    bytes: &[u8],
    path: &Path,
    settings: &LoadSettings,
) -> Result<(Vec<TriMesh>, LoadReport), MeshError> {
    let pb = || path.to_path_buf();
    check_vertex_lines(bytes, path)?;

    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let parsed = catch_unwind(AssertUnwindSafe(|| {
        tobj::load_obj_buf(&mut Cursor::new(bytes), &options, |_| {
            // Materials are irrelevant here; tobj reports this separately and we ignore it.
            Err(tobj::LoadError::OpenFileFailed)
        })
    }));
    let models = match parsed {
        Ok(Ok((models, _materials))) => models,
        Ok(Err(e)) => {
            return Err(MeshError::Parse {
                path: pb(),
                message: e.to_string(),
            });
        }
        Err(_) => {
            return Err(MeshError::Parse {
                path: pb(),
                message: "tobj panicked on this input".into(),
            });
        }
    };

    let mut report = LoadReport::default();
    let mut meshes = Vec::with_capacity(models.len());
    for (k, model) in models.into_iter().enumerate() {
        let name = if model.name.is_empty() || model.name == "unnamed_object" {
            format!("object{k}")
        } else {
            model.name.clone()
        };
        meshes.push(convert_model(model.mesh, name, path, &mut report)?);
    }

    if meshes.iter().all(|m| m.triangles.is_empty()) {
        return Err(MeshError::NoTriangles {
            path: pb(),
            degenerate: 0,
        });
    }

    if settings.merge && meshes.len() > 1 {
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "mesh".into());
        let had_uvs = meshes.iter().filter(|m| m.uvs.is_some()).count();
        if had_uvs > 0 && had_uvs < meshes.len() {
            report.warnings.push(format!(
                "{}: UVs dropped when merging: only {had_uvs} of {} objects have them",
                path.display(),
                meshes.len()
            ));
        }
        meshes = vec![TriMesh::merged(&stem, &meshes)];
    }

    if let Some(t) = settings.transform {
        for m in &mut meshes {
            t.apply(m);
        }
    }
    if let Some((bmin, bmax)) = settings.fit_into {
        let (lo, hi) = bounds_of(&meshes);
        let fit =
            MeshTransform::fit_into_box(lo, hi, bmin, bmax).ok_or_else(|| MeshError::Fit {
                path: pb(),
                reason: format!("mesh bounds {lo}..{hi}, box {bmin}..{bmax}"),
            })?;
        for m in &mut meshes {
            fit.apply(m);
        }
    }

    // Transforms may overflow or collapse triangles, so validate at the end.
    for m in &mut meshes {
        if let Some(v) = m.positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFiniteAfterTransform {
                path: pb(),
                object: m.name.clone(),
                vertex: v + 1,
            });
        }
        report.degenerate_dropped += drop_degenerate(m);
    }
    if report.degenerate_dropped > 0 {
        report.warnings.push(format!(
            "{}: dropped {} degenerate (zero-area) triangles",
            path.display(),
            report.degenerate_dropped
        ));
    }
    let empty: Vec<String> = meshes
        .iter()
        .filter(|m| m.triangles.is_empty())
        .map(|m| m.name.clone())
        .collect();
    meshes.retain(|m| !m.triangles.is_empty());
    if meshes.is_empty() {
        return Err(MeshError::NoTriangles {
            path: pb(),
            degenerate: report.degenerate_dropped,
        });
    }
    if !empty.is_empty() {
        report.warnings.push(format!(
            "{}: objects without triangles skipped: {}",
            path.display(),
            empty.join(", ")
        ));
    }
    Ok((meshes, report))
}

/// Scans `v` records in file order so a bad coordinate can be named by its 1-based index
/// (tobj re-indexes vertices per object and accepts "nan"/"inf").
fn check_vertex_lines(bytes: &[u8], path: &Path) -> Result<(), MeshError> {
    let mut vertex = 0usize;
    for line in bytes.split(|&b| b == b'\n') {
        let line = line.trim_ascii_start();
        if line.len() < 2 || line[0] != b'v' || !line[1].is_ascii_whitespace() {
            continue;
        }
        vertex += 1;
        let Ok(text) = std::str::from_utf8(&line[2..]) else {
            continue; // tobj will report it
        };
        let bad = text
            .split_whitespace()
            .take(3)
            .filter_map(|w| w.parse::<f32>().ok())
            .any(|x| !x.is_finite());
        if bad {
            return Err(MeshError::NonFiniteVertex {
                path: path.to_path_buf(),
                vertex,
            });
        }
    }
    Ok(())
}

fn convert_model(
    mesh: tobj::Mesh,
    name: String,
    path: &Path,
    report: &mut LoadReport,
) -> Result<TriMesh, MeshError> {
    let count = mesh.positions.len() / 3;
    let positions: Vec<Vec3> = mesh
        .positions
        .chunks_exact(3)
        .map(|c| Vec3::new(c[0], c[1], c[2]))
        .collect();
    if let Some(&index) = mesh.indices.iter().find(|&&i| i as usize >= count) {
        return Err(MeshError::IndexOutOfRange {
            path: path.to_path_buf(),
            object: name,
            index: u64::from(index),
            count,
        });
    }
    if !mesh.indices.chunks_exact(3).remainder().is_empty() {
        report.warnings.push(format!(
            "{}: object `{name}` has {} indices, not a multiple of 3; the rest is ignored",
            path.display(),
            mesh.indices.len()
        ));
    }
    let triangles: Vec<[u32; 3]> = mesh
        .indices
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let uvs = if mesh.texcoords.is_empty() {
        None
    } else if mesh.texcoords.len() == count * 2 {
        Some(
            mesh.texcoords
                .chunks_exact(2)
                .map(|c| Vec2::new(c[0], c[1]))
                .collect(),
        )
    } else {
        report.warnings.push(format!(
            "{}: object `{name}` has {} texture coordinates for {count} vertices; UVs dropped",
            path.display(),
            mesh.texcoords.len() / 2
        ));
        None
    };
    Ok(TriMesh {
        name,
        positions,
        triangles,
        uvs,
    })
}

/// Removes zero-area triangles; returns how many.
fn drop_degenerate(m: &mut TriMesh) -> usize {
    let before = m.triangles.len();
    let pos = &m.positions;
    m.triangles.retain(|t| {
        let [a, b, c] = t.map(|i| pos[i as usize].as_dvec3());
        let longest = (b - a)
            .length_squared()
            .max((c - b).length_squared())
            .max((a - c).length_squared());
        let area2 = (b - a).cross(c - a).length();
        // Also rejects NaN (overflowed products) via the negated comparison.
        area2 > DEGENERATE_REL * longest && longest > 0.0
    });
    before - m.triangles.len()
}

fn bounds_of(meshes: &[TriMesh]) -> (Vec3, Vec3) {
    meshes.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), m| {
            let (a, b) = m.bounds();
            (lo.min(a), hi.max(b))
        },
    )
}
