//! Binary glTF 2.0 (`.glb`) export of dirty meshes, compact and validator-clean.
//!
//! One buffer; per object one mesh, one node and one material. The primitive has `POSITION`,
//! `NORMAL` (the welded mesh's smooth normals, equal on both sides of a UV seam),
//! `TEXCOORD_0` when the mesh has UVs (flipped to
//! glTF's top-left origin), `COLOR_0` as normalized unsigned shorts (linear RGBA) when no
//! colour texture is given, each dirt channel as an application-specific float attribute
//! `_DIRT_<NAME>` (kg/m², glTF reserves the leading underscore for such attributes), and
//! indices as unsigned shorts when the mesh has fewer than 65,536 vertices.
//!
//! With a colour preview texture, the material's `baseColorTexture` is that preview and
//! `COLOR_0` is left out (every glTF viewer multiplies the two, which would darken the dirt
//! twice). The linear masks are embedded too and named from the material's `extras`:
//! `{"rainstain_masks": {"<channel>": <texture index>}}`, with what a mask value of 1 stands
//! for in `"rainstain_mask_full_scale_kg_m2": {"<channel>": kg/m²}` (as in the sidecar
//! `<object>_masks.json`, so the file is read alone), as glTF has no material slot for
//! them. The material is non-metallic and rough.
//!
//! With [`GlbOptions::quantized`] the geometry is written in `KHR_mesh_quantization`'s integer
//! forms (listed as required): positions as 16-bit integers whose step and origin the node's
//! uniform `scale` and `translation` carry, normals as normalized 16-bit, UVs in 0..1 as
//! normalized 16-bit.

use std::io::Write;
use std::path::Path;

use glam::{Vec2, Vec3};
use rainstain_mesh::TriMesh;
use serde_json::{Value, json};

use crate::atomic::{atomic_write, io_at};
use crate::gltf_quantize as quantize;
use crate::image::srgb_to_linear;
use crate::weld::{DEFAULT_CREASE_DEG, seamless_vertex_normals};
use crate::{OutputError, VertexChannel};

/// A PNG image to embed, with the name it gets in the file.
#[derive(Clone, Copy, Debug)]
pub struct GlbImage<'a> {
    /// The image and texture name.
    pub name: &'a str,
    /// The encoded PNG file.
    pub png: &'a [u8],
}

/// One object of a glTF export.
#[derive(Clone, Copy, Debug)]
pub struct GlbObject<'a> {
    /// The mesh (its `name` becomes the node and mesh name). Its UVs, if any, become
    /// `TEXCOORD_0`.
    pub mesh: &'a TriMesh,
    /// One sRGB colour (0..1) per vertex, written as `COLOR_0` unless `preview` is given.
    pub colours: &'a [Vec3],
    /// Dirt per vertex (kg/m²), exported as `_DIRT_<NAME>` attributes (may be empty).
    pub channels: &'a [VertexChannel],
    /// The colour preview in the mesh's UV layout: the material's base colour texture.
    pub preview: Option<GlbImage<'a>>,
    /// Linear masks per channel (channel name, image), embedded and named in the material's
    /// extras.
    pub masks: &'a [(String, GlbImage<'a>)],
    /// Per channel (name, kg/m² a mask value of 1 stands for), written beside the masks in the
    /// material's extras.
    pub mask_full_scale_kg_m2: &'a [(String, f64)],
}

const GLB_MAGIC: u32 = 0x4654_6C67; // "glTF"
const CHUNK_JSON: u32 = 0x4E4F_534A; // "JSON"
const CHUNK_BIN: u32 = 0x004E_4942; // "BIN\0"
const FLOAT: u32 = 5126;
const SHORT: u32 = 5122;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const LINEAR: u32 = 9729;
const LINEAR_MIPMAP_LINEAR: u32 = 9987;
const CLAMP_TO_EDGE: u32 = 33071;

/// How a GLB is written.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GlbOptions {
    /// Geometry in `KHR_mesh_quantization`'s integer forms (see the module docs): position,
    /// normal and UV in 20 bytes a vertex instead of 32. Readers without the extension refuse such a file (it is required).
    pub quantized: bool,
}

/// Writes `objects` as one binary glTF 2.0 file, atomically.
pub fn write_glb(path: &Path, objects: &[GlbObject<'_>]) -> Result<(), OutputError> {
    write_glb_with(path, objects, &GlbOptions::default())
}

/// [`write_glb`] with options.
pub fn write_glb_with(
    path: &Path,
    objects: &[GlbObject<'_>],
    options: &GlbOptions,
) -> Result<(), OutputError> {
    let bytes = encode_glb_with(objects, options).map_err(|e| e.at(path))?;
    atomic_write(path, |w| w.write_all(&bytes).map_err(io_at(path)))
}

/// The growing binary chunk and the JSON arrays that point into it.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
    images: Vec<Value>,
    textures: Vec<Value>,
}

impl Builder {
    /// Appends a buffer view (4-byte aligned); returns its index.
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        let mut v = json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()});
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    /// Appends a buffer view and an accessor over it; returns the accessor index.
    fn accessor(&mut self, bytes: &[u8], count: usize, ty: &str, comp: u32, target: u32) -> usize {
        let view = self.view(bytes, Some(target));
        self.accessors
            .push(json!({"bufferView": view, "componentType": comp, "count": count, "type": ty}));
        self.accessors.len() - 1
    }

    /// A vertex accessor over padded elements `stride` bytes apart (quantized data).
    fn strided(&mut self, bytes: &[u8], count: usize, ty: &str, comp: u32, stride: usize) -> usize {
        let a = self.accessor(bytes, count, ty, comp, ARRAY_BUFFER);
        let view = self.accessors[a]["bufferView"].as_u64().unwrap_or(0) as usize;
        self.views[view]["byteStride"] = json!(stride);
        a
    }

    /// Embeds a PNG as image and texture (sampler 0); returns the texture index.
    fn texture(&mut self, image: &GlbImage<'_>) -> usize {
        let view = self.view(image.png, None);
        self.images
            .push(json!({"name": image.name, "bufferView": view, "mimeType": "image/png"}));
        self.textures
            .push(json!({"name": image.name, "source": self.images.len() - 1, "sampler": 0}));
        self.textures.len() - 1
    }
}

fn check(k: usize, o: &GlbObject<'_>) -> Result<(), OutputError> {
    let m = o.mesh;
    let n = m.positions.len();
    let what = |s: String| OutputError::Invalid(format!("object {k} ('{}'): {s}", m.name));
    if n == 0 || m.triangles.is_empty() {
        return Err(what(
            "glTF needs at least one vertex and one triangle".into(),
        ));
    }
    if o.preview.is_none() && o.colours.len() != n {
        return Err(what(format!(
            "{} colours for {n} vertices",
            o.colours.len()
        )));
    }
    if let Some(c) = o.channels.iter().find(|c| c.kg_m2.len() != n) {
        return Err(what(format!(
            "channel '{}' has {} values",
            c.name,
            c.kg_m2.len()
        )));
    }
    if m.uvs.as_ref().is_some_and(|u| u.len() != n) {
        return Err(what(format!("UVs do not match the {n} vertices")));
    }
    if m.triangles.iter().flatten().any(|&i| i as usize >= n) {
        return Err(what(format!("a triangle indexes past the {n} vertices")));
    }
    if !m.positions.iter().all(|p| p.is_finite()) {
        return Err(what("non-finite vertex position".into()));
    }
    Ok(())
}

/// Encodes `objects` as binary glTF 2.0 in memory.
pub fn encode_glb(objects: &[GlbObject<'_>]) -> Result<Vec<u8>, OutputError> {
    encode_glb_with(objects, &GlbOptions::default())
}

/// [`encode_glb`] with options.
pub fn encode_glb_with(
    objects: &[GlbObject<'_>],
    options: &GlbOptions,
) -> Result<Vec<u8>, OutputError> {
    if objects.is_empty() {
        return Err(OutputError::Invalid("no objects to export".into()));
    }
    let mut b = Builder::default();
    let mut meshes: Vec<Value> = Vec::new();
    let mut nodes: Vec<Value> = Vec::new();
    let mut materials: Vec<Value> = Vec::new();

    for (k, o) in objects.iter().enumerate() {
        check(k, o)?;
        let m = o.mesh;
        let n = m.positions.len();
        let (lo, hi) = m
            .positions
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(l, h), &p| {
                (l.min(p), h.max(p))
            });
        // The normals of the welded topology, the same on both sides of a UV seam.
        let normals = seamless_vertex_normals(m, DEFAULT_CREASE_DEG);
        let mut node = json!({});
        let (pos, nor) = if options.quantized {
            let q = quantize::positions(&m.positions, lo, hi);
            let pos = b.strided(&q.bytes, n, "VEC3", UNSIGNED_SHORT, quantize::STRIDE_3X16);
            b.accessors[pos]["min"] = json!(q.min);
            b.accessors[pos]["max"] = json!(q.max);
            node["translation"] = json!(q.translation.to_array());
            node["scale"] = json!([q.scale, q.scale, q.scale]);
            let nor = b.strided(
                &quantize::normals(&normals),
                n,
                "VEC3",
                SHORT,
                quantize::STRIDE_3X16,
            );
            b.accessors[nor]["normalized"] = json!(true);
            (pos, nor)
        } else {
            let pos = b.accessor(&vec3_bytes(&m.positions), n, "VEC3", FLOAT, ARRAY_BUFFER);
            b.accessors[pos]["min"] = json!(lo.to_array());
            b.accessors[pos]["max"] = json!(hi.to_array());
            let nor = b.accessor(&vec3_bytes(&normals), n, "VEC3", FLOAT, ARRAY_BUFFER);
            (pos, nor)
        };
        let mut attributes = json!({"POSITION": pos, "NORMAL": nor});
        if let Some(uvs) = &m.uvs {
            // OBJ's v = 0 is the bottom of the image, glTF's the top.
            let flipped: Vec<Vec2> = uvs.iter().map(|uv| Vec2::new(uv.x, 1.0 - uv.y)).collect();
            let quantized = options.quantized.then(|| quantize::uvs(&flipped)).flatten();
            attributes["TEXCOORD_0"] = json!(match quantized {
                Some(bytes) => {
                    let a = b.accessor(&bytes, n, "VEC2", UNSIGNED_SHORT, ARRAY_BUFFER);
                    b.accessors[a]["normalized"] = json!(true);
                    a
                }
                None => {
                    let bytes: Vec<u8> = flipped
                        .iter()
                        .flat_map(|t| [t.x, t.y])
                        .flat_map(f32::to_le_bytes)
                        .collect();
                    b.accessor(&bytes, n, "VEC2", FLOAT, ARRAY_BUFFER)
                }
            });
        }
        if o.preview.is_none() {
            let rgba: Vec<u8> = o
                .colours
                .iter()
                .flat_map(|c| {
                    let l = c.to_array().map(srgb_to_linear);
                    [l[0], l[1], l[2], 1.0]
                })
                .flat_map(|x| ((x.clamp(0.0, 1.0) * 65535.0).round() as u16).to_le_bytes())
                .collect();
            let col = b.accessor(&rgba, n, "VEC4", UNSIGNED_SHORT, ARRAY_BUFFER);
            b.accessors[col]["normalized"] = json!(true);
            attributes["COLOR_0"] = json!(col);
        }
        for c in o.channels {
            let bytes: Vec<u8> = c
                .kg_m2
                .iter()
                .flat_map(|&a| (a as f32).to_le_bytes())
                .collect();
            let acc = b.accessor(&bytes, n, "SCALAR", FLOAT, ARRAY_BUFFER);
            attributes[gltf_attribute_name(&c.name)] = json!(acc);
        }
        let ind = if n <= u16::MAX as usize {
            let idx: Vec<u8> = m
                .triangles
                .iter()
                .flatten()
                .flat_map(|&i| (i as u16).to_le_bytes())
                .collect();
            b.accessor(
                &idx,
                m.triangles.len() * 3,
                "SCALAR",
                UNSIGNED_SHORT,
                ELEMENT_ARRAY_BUFFER,
            )
        } else {
            let idx: Vec<u8> = m
                .triangles
                .iter()
                .flatten()
                .flat_map(|i| i.to_le_bytes())
                .collect();
            b.accessor(
                &idx,
                m.triangles.len() * 3,
                "SCALAR",
                UNSIGNED_INT,
                ELEMENT_ARRAY_BUFFER,
            )
        };
        let name = if m.name.is_empty() {
            format!("object{k}")
        } else {
            m.name.clone()
        };
        let mut pbr = json!({
            "baseColorFactor": [1.0, 1.0, 1.0, 1.0],
            "metallicFactor": 0.0,
            "roughnessFactor": 0.9
        });
        if let Some(p) = &o.preview {
            pbr["baseColorTexture"] = json!({"index": b.texture(p)});
        }
        let mut material = json!({"name": format!("{name} dirt"), "pbrMetallicRoughness": pbr});
        if !o.masks.is_empty() {
            let mut masks = serde_json::Map::new();
            for (channel, image) in o.masks {
                masks.insert(channel.clone(), json!(b.texture(image)));
            }
            let scales: serde_json::Map<String, Value> = o
                .mask_full_scale_kg_m2
                .iter()
                .map(|(c, s)| (c.clone(), json!(s)))
                .collect();
            material["extras"] = json!({
                "rainstain_masks": masks,
                "rainstain_mask_full_scale_kg_m2": scales,
            });
        }
        materials.push(material);
        meshes.push(json!({
            "name": name,
            "primitives": [{"attributes": attributes, "indices": ind, "material": k, "mode": 4}]
        }));
        node["name"] = json!(name);
        node["mesh"] = json!(k);
        nodes.push(node);
    }

    let mut doc = json!({
        "asset": {"version": "2.0", "generator": "rainstain_output"},
        "scene": 0,
        "scenes": [{"nodes": (0..nodes.len()).collect::<Vec<_>>()}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "buffers": [{"byteLength": b.bin.len().next_multiple_of(4)}],
        "bufferViews": b.views,
        "accessors": b.accessors,
    });
    if options.quantized {
        doc["extensionsUsed"] = json!(["KHR_mesh_quantization"]);
        doc["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
    }
    if !b.textures.is_empty() {
        doc["images"] = json!(b.images);
        doc["textures"] = json!(b.textures);
        doc["samplers"] = json!([{
            "magFilter": LINEAR, "minFilter": LINEAR_MIPMAP_LINEAR,
            "wrapS": CLAMP_TO_EDGE, "wrapT": CLAMP_TO_EDGE
        }]);
    }
    let mut bin = b.bin;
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
    use glam::Vec2;

    fn tri(uvs: bool) -> TriMesh {
        TriMesh {
            name: "tri".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(0.0, 2.0, -1.0)],
            triangles: vec![[0, 1, 2]],
            uvs: uvs.then(|| vec![Vec2::ZERO, Vec2::X, Vec2::Y]),
        }
    }

    #[test]
    fn reads_back_with_the_gltf_crate() {
        let m = tri(true);
        let cols = vec![Vec3::new(1.0, 0.5, 0.25); 3];
        let ch = vec![VertexChannel {
            name: "insoluble".into(),
            kg_m2: vec![1.0, 2.0, 3.0],
        }];
        let obj = GlbObject {
            mesh: &m,
            colours: &cols,
            channels: &ch,
            preview: None,
            masks: &[],
            mask_full_scale_kg_m2: &[],
        };
        let bytes = encode_glb(&[obj, obj]).unwrap();
        let (doc, buffers, _) = ::gltf::import_slice(&bytes).unwrap();
        assert_eq!(doc.meshes().count(), 2);
        let prim = doc.meshes().nth(1).unwrap().primitives().next().unwrap();
        let r = prim.reader(|b| Some(&buffers[b.index()]));
        let pos: Vec<[f32; 3]> = r.read_positions().unwrap().collect();
        assert_eq!(pos[2], [0.0, 2.0, -1.0]);
        let uv: Vec<[f32; 2]> = r.read_tex_coords(0).unwrap().into_f32().collect();
        assert_eq!(uv[2], [0.0, 0.0], "v is flipped to glTF's top-left origin");
        let col = prim.get(&::gltf::Semantic::Colors(0)).unwrap();
        assert_eq!(col.data_type(), ::gltf::accessor::DataType::U16);
        assert!(col.normalized());
        let c: Vec<[f32; 4]> = r.read_colors(0).unwrap().into_rgba_f32().collect();
        assert!((c[0][1] - srgb_to_linear(0.5)).abs() < 1e-4);
        let ind: Vec<u32> = r.read_indices().unwrap().into_u32().collect();
        assert_eq!(ind, vec![0, 1, 2]);
        let dirt = prim
            .attributes()
            .find(|(s, _)| *s == ::gltf::Semantic::Extras("DIRT_INSOLUBLE".into()))
            .expect("the _DIRT_INSOLUBLE attribute");
        assert_eq!(dirt.1.count(), 3);
    }

    #[test]
    fn a_preview_becomes_the_base_colour_texture_and_replaces_colour_0() {
        let m = tri(true);
        let png = crate::encode_png(&crate::RgbImage {
            width: 2,
            height: 2,
            data: vec![200; 12],
        })
        .unwrap();
        let masks = [(
            "insoluble".to_string(),
            GlbImage {
                name: "tri insoluble mask",
                png: &png,
            },
        )];
        let bytes = encode_glb(&[GlbObject {
            mesh: &m,
            colours: &[],
            channels: &[],
            preview: Some(GlbImage {
                name: "tri preview",
                png: &png,
            }),
            masks: &masks,
            mask_full_scale_kg_m2: &[("insoluble".to_string(), 0.19)],
        }])
        .unwrap();
        let (doc, _, images) = ::gltf::import_slice(&bytes).unwrap();
        assert_eq!(images.len(), 2);
        let mat = doc.materials().next().unwrap();
        let base = mat.pbr_metallic_roughness().base_color_texture().unwrap();
        assert_eq!(base.texture().name(), Some("tri preview"));
        let prim = doc.meshes().next().unwrap().primitives().next().unwrap();
        assert!(prim.get(&::gltf::Semantic::Colors(0)).is_none());
        let extras: Value = serde_json::from_str(mat.extras().as_ref().unwrap().get()).unwrap();
        assert_eq!(extras["rainstain_masks"]["insoluble"], 1);
        assert_eq!(extras["rainstain_mask_full_scale_kg_m2"]["insoluble"], 0.19);
    }

    #[test]
    fn quantized_geometry_comes_back_within_half_a_step() {
        let m = tri(true);
        let cols = vec![Vec3::new(1.0, 0.5, 0.25); 3];
        let o = GlbObject {
            mesh: &m,
            colours: &cols,
            channels: &[],
            preview: None,
            masks: &[],
            mask_full_scale_kg_m2: &[],
        };
        let plain = encode_glb(&[o]).unwrap();
        let bytes = encode_glb_with(&[o], &GlbOptions { quantized: true }).unwrap();
        // The gltf crate (1.4) does not know KHR_mesh_quantization: read it unvalidated.
        let g = gltf::Gltf::from_slice_without_validation(&bytes).unwrap();
        let full = gltf::Gltf::from_slice(&plain).unwrap();
        // Vertex data 60 bytes instead of 96 (the colours and indices stay).
        assert_eq!(
            full.blob.as_ref().unwrap().len() - g.blob.as_ref().unwrap().len(),
            36
        );
        assert_eq!(
            g.extensions_required().collect::<Vec<_>>(),
            ["KHR_mesh_quantization"]
        );
        let node = g.nodes().next().unwrap();
        let (t, _, scale) = node.transform().decomposed();
        let blob = g.blob.as_deref().unwrap();
        let prim = g.meshes().next().unwrap().primitives().next().unwrap();
        let read =
            |sem: gltf::Semantic, k: usize| -> (gltf::accessor::DataType, bool, Vec<[u8; 2]>) {
                let a = prim.get(&sem).unwrap();
                let v = a.view().unwrap();
                let stride = v.stride().unwrap_or(a.size());
                let at = v.offset() + a.offset() + k * stride;
                let e = (0..a.dimensions().multiplicity())
                    .map(|c| [blob[at + 2 * c], blob[at + 2 * c + 1]])
                    .collect();
                (a.data_type(), a.normalized(), e)
            };
        for (k, p) in m.positions.iter().enumerate() {
            let (ty, normalized, e) = read(gltf::Semantic::Positions, k);
            assert_eq!((ty, normalized), (gltf::accessor::DataType::U16, false));
            let back = Vec3::from_array(
                [0, 1, 2].map(|c| u16::from_le_bytes(e[c]) as f32 * scale[c] + t[c]),
            );
            assert!(
                (back - *p).abs().max_element() <= 0.51 * scale[0],
                "{back} vs {p}"
            );
            let (ty, normalized, e) = read(gltf::Semantic::Normals, k);
            assert_eq!((ty, normalized), (gltf::accessor::DataType::I16, true));
            let n = Vec3::from_array([0, 1, 2].map(|c| i16::from_le_bytes(e[c]) as f32 / 32767.0));
            assert!((n.length() - 1.0).abs() < 1e-4, "{n}");
            let (ty, normalized, e) = read(gltf::Semantic::TexCoords(0), k);
            assert_eq!((ty, normalized), (gltf::accessor::DataType::U16, true));
            let uv = m.uvs.as_ref().unwrap()[k];
            let v = u16::from_le_bytes(e[1]) as f32 / 65535.0;
            assert!((v - (1.0 - uv.y)).abs() < 1e-4);
        }
    }

    #[test]
    fn empty_mesh_is_an_error() {
        let m = TriMesh::default();
        let e = encode_glb(&[GlbObject {
            mesh: &m,
            colours: &[],
            channels: &[],
            preview: None,
            masks: &[],
            mask_full_scale_kg_m2: &[],
        }]);
        assert!(e.is_err());
    }
}
