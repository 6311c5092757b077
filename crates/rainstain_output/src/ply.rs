//! PLY exports: meshes with per-vertex colour and raw dirt amounts, and particle point clouds.
//!
//! Binary little-endian PLY 1.0, which Blender, MeshLab and CloudCompare read. Vertex colour is
//! the standard `uchar red, green, blue` (sRGB); each dirt channel becomes a `float` vertex
//! property `dirt_<channel>` holding the surface density (kg/m²), so the amounts can be
//! re-coloured or thresholded in another tool. `float` rather than `double` because more readers
//! accept it and 24 bits of mantissa are plenty for a visual export.

use std::io::Write;
use std::path::Path;

use glam::Vec3;
use rainstain_mesh::TriMesh;

use crate::atomic::{atomic_write, io_at};
use crate::image::srgb_to_u8;
use crate::{OutputError, VertexChannel};

/// Turns a channel name into a PLY property name: `dirt_` plus the name with every character
/// other than ASCII letters, digits and `_` replaced by `_` (PLY names cannot hold spaces).
pub fn ply_property_name(channel: &str) -> String {
    let clean: String = channel
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("dirt_{clean}")
}

/// Writes `mesh` as binary PLY with vertex normals, per-vertex sRGB colours (0..1) and one
/// float property per dirt channel (see the module docs). `colours` and each channel must have
/// one entry per vertex.
pub fn write_mesh_ply(
    path: &Path,
    mesh: &TriMesh,
    colours: &[Vec3],
    channels: &[VertexChannel],
) -> Result<(), OutputError> {
    let n = mesh.positions.len();
    let bad = |reason: String| OutputError::BadInput {
        path: path.to_path_buf(),
        reason,
    };
    if colours.len() != n {
        return Err(bad(format!("{} colours for {n} vertices", colours.len())));
    }
    if let Some(c) = channels.iter().find(|c| c.kg_m2.len() != n) {
        return Err(bad(format!(
            "channel '{}' has {} values for {n} vertices",
            c.name,
            c.kg_m2.len()
        )));
    }
    if mesh.triangles.iter().flatten().any(|&i| i as usize >= n) {
        return Err(bad(format!("a triangle indexes past the {n} vertices")));
    }
    let mut names: Vec<String> = Vec::new();
    for c in channels {
        let mut name = ply_property_name(&c.name);
        // Two channels that sanitise to the same name must stay distinguishable.
        while names.contains(&name) {
            name.push('_');
        }
        names.push(name);
    }
    let normals = mesh.vertex_normals();

    atomic_write(path, |w| {
        let io = io_at(path);
        let mut header = String::from(
            "ply\nformat binary_little_endian 1.0\ncomment written by rainstain_output\n",
        );
        header += &format!("element vertex {n}\n");
        for p in ["x", "y", "z", "nx", "ny", "nz"] {
            header += &format!("property float {p}\n");
        }
        header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
        for name in &names {
            header += &format!("property float {name}\n");
        }
        header += &format!("element face {}\n", mesh.triangles.len());
        header += "property list uchar int vertex_indices\nend_header\n";
        w.write_all(header.as_bytes()).map_err(&io)?;

        let mut rec = Vec::with_capacity(27 + 4 * channels.len());
        for i in 0..n {
            rec.clear();
            for v in [mesh.positions[i], normals[i]] {
                for f in v.to_array() {
                    rec.extend_from_slice(&f.to_le_bytes());
                }
            }
            rec.extend_from_slice(&srgb_to_u8(colours[i]));
            for c in channels {
                rec.extend_from_slice(&(c.kg_m2[i] as f32).to_le_bytes());
            }
            w.write_all(&rec).map_err(&io)?;
        }
        for t in &mesh.triangles {
            let mut f = [0u8; 13];
            f[0] = 3;
            for (k, &i) in t.iter().enumerate() {
                f[1 + 4 * k..5 + 4 * k].copy_from_slice(&(i as i32).to_le_bytes());
            }
            w.write_all(&f).map_err(&io)?;
        }
        Ok(())
    })
}

/// Writes particle positions (metres) as a binary PLY point cloud, optionally with one float
/// property per point (for example `("speed_m_s", &speeds)`).
pub fn write_points_ply(
    path: &Path,
    points: &[Vec3],
    scalar: Option<(&str, &[f32])>,
) -> Result<(), OutputError> {
    if let Some((name, values)) = scalar.filter(|(_, v)| v.len() != points.len()) {
        return Err(OutputError::BadInput {
            path: path.to_path_buf(),
            reason: format!(
                "property '{name}' has {} values for {} points",
                values.len(),
                points.len()
            ),
        });
    }
    let prop = scalar.map(|(name, values)| {
        let clean: String = name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        (
            if clean.is_empty() {
                "value".into()
            } else {
                clean
            },
            values,
        )
    });
    atomic_write(path, |w| {
        let io = io_at(path);
        let mut header = format!(
            "ply\nformat binary_little_endian 1.0\ncomment written by rainstain_output\n\
             element vertex {}\nproperty float x\nproperty float y\nproperty float z\n",
            points.len()
        );
        if let Some((name, _)) = &prop {
            header += &format!("property float {name}\n");
        }
        header += "end_header\n";
        w.write_all(header.as_bytes()).map_err(&io)?;
        for (i, p) in points.iter().enumerate() {
            let mut rec = [0u8; 16];
            for (k, f) in p.to_array().into_iter().enumerate() {
                rec[4 * k..4 * k + 4].copy_from_slice(&f.to_le_bytes());
            }
            let len = match &prop {
                Some((_, values)) => {
                    rec[12..16].copy_from_slice(&values[i].to_le_bytes());
                    16
                }
                None => 12,
            };
            w.write_all(&rec[..len]).map_err(&io)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header_of(bytes: &[u8]) -> String {
        let end = bytes
            .windows(11)
            .position(|w| w == b"end_header\n")
            .unwrap();
        String::from_utf8(bytes[..end + 11].to_vec()).unwrap()
    }

    fn quad() -> TriMesh {
        TriMesh {
            name: "quad".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            uvs: None,
        }
    }

    #[test]
    fn mesh_ply_header_and_size() {
        let m = quad();
        let cols = vec![Vec3::new(1.0, 0.5, 0.0); 4];
        let ch = vec![
            VertexChannel {
                name: "insoluble".into(),
                kg_m2: vec![0.0, 1.0, 2.0, 3.0],
            },
            VertexChannel {
                name: "sol uble".into(),
                kg_m2: vec![0.5; 4],
            },
        ];
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("m.ply");
        write_mesh_ply(&p, &m, &cols, &ch).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        let h = header_of(&bytes);
        assert!(h.starts_with("ply\nformat binary_little_endian 1.0\n"));
        assert!(h.contains("element vertex 4\n"));
        assert!(h.contains("property uchar red\nproperty uchar green\nproperty uchar blue\n"));
        assert!(h.contains("property float dirt_insoluble\n"));
        assert!(h.contains("property float dirt_sol_uble\n"));
        assert!(h.contains("element face 2\nproperty list uchar int vertex_indices\n"));
        let vertex_size = 6 * 4 + 3 + 2 * 4;
        assert_eq!(bytes.len(), h.len() + 4 * vertex_size + 2 * 13);
        // First vertex colour and second vertex's insoluble amount.
        let v0 = h.len();
        assert_eq!(&bytes[v0 + 24..v0 + 27], &[255, 128, 0]);
        let v1 = v0 + vertex_size;
        let a = f32::from_le_bytes(bytes[v1 + 27..v1 + 31].try_into().unwrap());
        assert_eq!(a, 1.0);
    }

    #[test]
    fn mismatched_colours_are_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("m.ply");
        let e = write_mesh_ply(&p, &quad(), &[Vec3::ONE], &[]).unwrap_err();
        assert!(e.to_string().contains("m.ply"));
        assert!(!p.exists());
    }

    #[test]
    fn point_cloud() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("p.ply");
        let pts = vec![Vec3::ONE; 5];
        let sp = vec![2.0f32; 5];
        write_points_ply(&p, &pts, Some(("speed m/s", &sp))).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        let h = header_of(&bytes);
        assert!(h.contains("element vertex 5\n") && h.contains("property float speed_m_s\n"));
        assert_eq!(bytes.len(), h.len() + 5 * 16);
        write_points_ply(&p, &pts, None).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        assert_eq!(bytes.len(), header_of(&bytes).len() + 5 * 12);
    }
}
