//! Wavefront OBJ export of the mesh the UV textures belong to: positions, UVs and normals, so
//! the masks fit it in any tool.

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use rainstain_mesh::TriMesh;

use crate::OutputError;
use crate::atomic::{atomic_write, io_at};

/// Writes `mesh` as OBJ (`v`, `vt` when it has UVs, `vn` from its vertex normals, one `f` per
/// triangle, 1-based), atomically. The UVs are OBJ's (`v = 0` at the bottom of the image).
pub fn write_mesh_obj(path: &Path, mesh: &TriMesh) -> Result<(), OutputError> {
    let n = mesh.positions.len();
    if mesh.triangles.iter().flatten().any(|&i| i as usize >= n)
        || mesh.uvs.as_ref().is_some_and(|u| u.len() != n)
    {
        return Err(OutputError::BadInput {
            path: path.to_path_buf(),
            reason: format!("triangles or UVs do not match the {n} vertices"),
        });
    }
    let mut s = String::with_capacity(n * 80);
    let _ = writeln!(s, "# written by rainstain_output\no {}", mesh.name);
    for p in &mesh.positions {
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    if let Some(uvs) = &mesh.uvs {
        for t in uvs {
            let _ = writeln!(s, "vt {} {}", t.x, t.y);
        }
    }
    for v in mesh.vertex_normals() {
        let _ = writeln!(s, "vn {} {} {}", v.x, v.y, v.z);
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| i + 1);
        let _ = if mesh.uvs.is_some() {
            writeln!(s, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}")
        } else {
            writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}")
        };
    }
    atomic_write(path, |w| w.write_all(s.as_bytes()).map_err(io_at(path)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Vec2, Vec3};

    #[test]
    fn reads_back_with_tobj() {
        let m = TriMesh {
            name: "tri".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            triangles: vec![[0, 1, 2]],
            uvs: Some(vec![Vec2::ZERO, Vec2::new(0.5, 0.0), Vec2::new(0.0, 0.25)]),
        };
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.obj");
        write_mesh_obj(&p, &m).unwrap();
        let (models, _) = tobj::load_obj(&p, &tobj::GPU_LOAD_OPTIONS).unwrap();
        let mesh = &models[0].mesh;
        assert_eq!(mesh.indices, vec![0, 1, 2]);
        assert_eq!(mesh.texcoords, vec![0.0, 0.0, 0.5, 0.0, 0.0, 0.25]);
        assert_eq!(&mesh.normals[0..3], &[0.0, 0.0, 1.0]);
    }
}
