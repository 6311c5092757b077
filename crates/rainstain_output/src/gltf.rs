//! Binary glTF 2.0 (`.glb`) export of meshes with per-vertex colour.
//!
//! One buffer; per object one mesh with `POSITION`, `NORMAL`, `COLOR_0` (float vec3) and
//! `u32` indices, plus each dirt channel as an application-specific attribute `_DIRT_<NAME>`
//! (float scalar; glTF reserves the leading underscore for such attributes). `COLOR_0` is
//! *linear* in glTF, so the sRGB colours are converted. The material is white, non-metallic
//! and rough, so viewers show the vertex colours as they are.

use std::io::Write;
use std::path::Path;

use glam::Vec3;
use rainstain_mesh::TriMesh;
use serde_json::{Value, json};

use crate::atomic::{atomic_write, io_at};
use crate::image::srgb_to_linear;
use crate::{OutputError, VertexChannel};

/// One object of a glTF export.
#[derive(Clone, Copy, Debug)]
pub struct GlbObject<'a> {
    /// The mesh (its `name` becomes the node and mesh name).
    pub mesh: &'a TriMesh,
    /// One sRGB colour (0..1) per vertex.
    pub colours: &'a [Vec3],
    /// Raw dirt amounts per vertex, exported as `_DIRT_<NAME>` attributes (may be empty).
    pub channels: &'a [VertexChannel],
}

const GLB_MAGIC: u32 = 0x4654_6C67; // "glTF"
const CHUNK_JSON: u32 = 0x4E4F_534A; // "JSON"
const CHUNK_BIN: u32 = 0x004E_4942; // "BIN\0"
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// Writes `objects` as one binary glTF 2.0 file, atomically.
pub fn write_glb(path: &Path, objects: &[GlbObject<'_>]) -> Result<(), OutputError> {
    let bytes = encode_glb(objects).map_err(|e| e.at(path))?;
    atomic_write(path, |w| w.write_all(&bytes).map_err(io_at(path)))
}

/// Encodes `objects` as binary glTF 2.0 in memory.
pub fn encode_glb(objects: &[GlbObject<'_>]) -> Result<Vec<u8>, OutputError> {
    if objects.is_empty() {
        return Err(OutputError::Invalid("no objects to export".into()));
    }
    let mut bin: Vec<u8> = Vec::new();
    let mut views: Vec<Value> = Vec::new();
    let mut accessors: Vec<Value> = Vec::new();
    let mut meshes: Vec<Value> = Vec::new();
    let mut nodes: Vec<Value> = Vec::new();

    // Appends a buffer view (4-byte aligned, as every component here is 4 bytes) and an
    // accessor over it; returns the accessor index.
    let mut add = |bytes: Vec<u8>, count: usize, ty: &str, comp: u32, target: u32, extra: Value| {
        let offset = bin.len();
        let len = bytes.len();
        bin.extend_from_slice(&bytes);
        views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": len, "target": target}));
        let mut acc = json!({
            "bufferView": views.len() - 1, "componentType": comp, "count": count, "type": ty
        });
        if let (Value::Object(a), Value::Object(e)) = (&mut acc, extra) {
            a.extend(e);
        }
        accessors.push(acc);
        accessors.len() - 1
    };

    for (k, o) in objects.iter().enumerate() {
        let m = o.mesh;
        let n = m.positions.len();
        let what = |s: String| OutputError::Invalid(format!("object {k} ('{}'): {s}", m.name));
        if n == 0 || m.triangles.is_empty() {
            return Err(what(
                "glTF needs at least one vertex and one triangle".into(),
            ));
        }
        if o.colours.len() != n {
            return Err(what(format!(
                "{} colours for {n} vertices",
                o.colours.len()
            )));
        }
        if let Some(c) = o.channels.iter().find(|c| c.amount_kg.len() != n) {
            return Err(what(format!(
                "channel '{}' has {} values",
                c.name,
                c.amount_kg.len()
            )));
        }
        if m.triangles.iter().flatten().any(|&i| i as usize >= n) {
            return Err(what(format!("a triangle indexes past the {n} vertices")));
        }
        if !m.positions.iter().all(|p| p.is_finite()) {
            return Err(what("non-finite vertex position".into()));
        }
        let (lo, hi) = m
            .positions
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(l, h), &p| {
                (l.min(p), h.max(p))
            });
        // glTF requires unit normals; unused vertices have none, give them +y.
        let normals: Vec<Vec3> = m
            .vertex_normals()
            .into_iter()
            .map(|v| if v == Vec3::ZERO { Vec3::Y } else { v })
            .collect();
        let linear: Vec<Vec3> = o
            .colours
            .iter()
            .map(|c| {
                Vec3::new(
                    srgb_to_linear(c.x),
                    srgb_to_linear(c.y),
                    srgb_to_linear(c.z),
                )
            })
            .collect();
        let pos = add(
            vec3_bytes(&m.positions),
            n,
            "VEC3",
            FLOAT,
            ARRAY_BUFFER,
            json!({"min": lo.to_array(), "max": hi.to_array()}),
        );
        let nor = add(
            vec3_bytes(&normals),
            n,
            "VEC3",
            FLOAT,
            ARRAY_BUFFER,
            json!({}),
        );
        let col = add(
            vec3_bytes(&linear),
            n,
            "VEC3",
            FLOAT,
            ARRAY_BUFFER,
            json!({}),
        );
        let mut attributes = json!({"POSITION": pos, "NORMAL": nor, "COLOR_0": col});
        for c in o.channels {
            let bytes: Vec<u8> = c
                .amount_kg
                .iter()
                .flat_map(|&a| (a as f32).to_le_bytes())
                .collect();
            let acc = add(bytes, n, "SCALAR", FLOAT, ARRAY_BUFFER, json!({}));
            attributes[gltf_attribute_name(&c.name)] = json!(acc);
        }
        let idx: Vec<u8> = m
            .triangles
            .iter()
            .flatten()
            .flat_map(|i| i.to_le_bytes())
            .collect();
        let ind = add(
            idx,
            m.triangles.len() * 3,
            "SCALAR",
            UNSIGNED_INT,
            ELEMENT_ARRAY_BUFFER,
            json!({}),
        );
        let name = if m.name.is_empty() {
            format!("object{k}")
        } else {
            m.name.clone()
        };
        meshes.push(json!({
            "name": name,
            "primitives": [{"attributes": attributes, "indices": ind, "material": 0, "mode": 4}]
        }));
        nodes.push(json!({"name": name, "mesh": k}));
    }

    let doc = json!({
        "asset": {"version": "2.0", "generator": "rainstain_output"},
        "scene": 0,
        "scenes": [{"nodes": (0..nodes.len()).collect::<Vec<_>>()}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": [{
            "name": "vertex colour",
            "pbrMetallicRoughness": {
                "baseColorFactor": [1.0, 1.0, 1.0, 1.0],
                "metallicFactor": 0.0,
                "roughnessFactor": 0.9
            }
        }],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": views,
        "accessors": accessors,
    });
    let mut json_bytes =
        serde_json::to_vec(&doc).map_err(|e| OutputError::Invalid(format!("glTF JSON: {e}")))?;
    // Chunks must be 4-byte aligned: JSON is padded with spaces, BIN with zeros.
    json_bytes.resize(json_bytes.len().next_multiple_of(4), b' ');
    bin.resize(bin.len().next_multiple_of(4), 0);
    let total = 12 + 8 + json_bytes.len() + 8 + bin.len();
    let total32 = u32::try_from(total)
        .map_err(|_| OutputError::Invalid(format!("glTF of {total} bytes exceeds 4 GiB")))?;
    let mut out = Vec::with_capacity(total);
    for v in [GLB_MAGIC, 2, total32, json_bytes.len() as u32, CHUNK_JSON] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&json_bytes);
    for v in [bin.len() as u32, CHUNK_BIN] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&bin);
    Ok(out)
}

/// `_DIRT_` plus the channel name upper-cased, other characters than letters and digits as `_`.
pub fn gltf_attribute_name(channel: &str) -> String {
    let clean: String = channel
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_uppercase()
            } else {
                '_'
            }
        })
        .collect();
    format!("_DIRT_{clean}")
}

fn vec3_bytes(v: &[Vec3]) -> Vec<u8> {
    v.iter()
        .flat_map(|p| p.to_array())
        .flat_map(f32::to_le_bytes)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn u32_at(b: &[u8], i: usize) -> u32 {
        u32::from_le_bytes(b[i..i + 4].try_into().unwrap())
    }

    #[test]
    fn glb_structure() {
        let m = TriMesh {
            name: "tri".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(0.0, 2.0, -1.0)],
            triangles: vec![[0, 1, 2]],
            uvs: None,
        };
        let cols = vec![Vec3::new(1.0, 0.5, 0.25); 3];
        let ch = vec![VertexChannel {
            name: "insoluble".into(),
            amount_kg: vec![1.0, 2.0, 3.0],
        }];
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.glb");
        let obj = GlbObject {
            mesh: &m,
            colours: &cols,
            channels: &ch,
        };
        write_glb(&p, &[obj, obj]).unwrap();
        let b = std::fs::read(&p).unwrap();
        assert_eq!(&b[0..4], b"glTF");
        assert_eq!(u32_at(&b, 4), 2);
        assert_eq!(u32_at(&b, 8) as usize, b.len());
        let jlen = u32_at(&b, 12) as usize;
        assert_eq!(jlen % 4, 0);
        assert_eq!(&b[16..20], b"JSON");
        let doc: Value = serde_json::from_slice(&b[20..20 + jlen]).unwrap();
        let blen = u32_at(&b, 20 + jlen) as usize;
        assert_eq!(&b[24 + jlen..28 + jlen], b"BIN\0");
        assert_eq!(28 + jlen + blen, b.len());
        assert_eq!(
            doc["buffers"][0]["byteLength"].as_u64().unwrap() as usize,
            blen
        );

        let prim = &doc["meshes"][1]["primitives"][0];
        let acc =
            |name: &str| &doc["accessors"][prim["attributes"][name].as_u64().unwrap() as usize];
        assert_eq!(acc("POSITION")["count"], 3);
        assert_eq!(acc("POSITION")["min"], json!([0.0, 0.0, -1.0]));
        assert_eq!(acc("POSITION")["max"], json!([1.0, 2.0, 0.0]));
        assert_eq!(acc("NORMAL")["count"], 3);
        assert_eq!(acc("COLOR_0")["type"], "VEC3");
        assert_eq!(acc("_DIRT_INSOLUBLE")["count"], 3);
        let ind = &doc["accessors"][prim["indices"].as_u64().unwrap() as usize];
        assert_eq!(ind["count"], 3);
        assert_eq!(ind["componentType"], UNSIGNED_INT);
        // Every buffer view lies inside the buffer.
        for v in doc["bufferViews"].as_array().unwrap() {
            let end = v["byteOffset"].as_u64().unwrap() + v["byteLength"].as_u64().unwrap();
            assert!(end as usize <= blen);
        }
    }

    #[test]
    fn empty_mesh_is_an_error() {
        let m = TriMesh::default();
        let e = encode_glb(&[GlbObject {
            mesh: &m,
            colours: &[],
            channels: &[],
        }]);
        assert!(e.is_err());
    }
}
