//! Writing a run's results: renders, meshes with dirt, UV textures, volumes.

use std::path::{Path, PathBuf};

use glam::Vec3;
use rainstain_dirt::DirtVolume;
use rainstain_mesh::TriMesh;
use rainstain_output::{
    BakeOptions, Camera, DEFAULT_CREASE_DEG, DirtField, DirtPalette, GlbImage, GlbObject,
    OutputError, RgbImage, VertexChannel, bake_uv, encode_png, render, sample_vertex_dirt,
    weld_for_export, write_glb, write_mesh_ply, write_volume,
};
use rainstain_scene::Scene;

use crate::subdivide::refine;

/// One object's surface with the dirt on it, ready to render and export.
pub struct DirtySurface {
    /// The object's name (file names are made from it).
    pub name: String,
    /// The mesh as exported: the input's own triangles with welded vertices (shared where
    /// position, UV and smoothing group agree), or the dense remesh when the scene asks.
    pub mesh: TriMesh,
    /// Dirt per vertex of `mesh` in kg/m², one entry per channel.
    pub channels: Vec<VertexChannel>,
    /// A fine, crack-free refinement of `mesh` (edges at most one dirt voxel) that the built-in
    /// renderer draws, so per-vertex colours resolve the dirt pattern.
    pub render_mesh: TriMesh,
    /// Dirt per vertex of `render_mesh`, kg/m².
    pub render_channels: Vec<VertexChannel>,
    /// The dirt, readable at any surface point.
    pub field: DirtField,
}

/// Most triangles a refined mesh may have.
const MAX_REFINED_TRIANGLES: usize = 1_500_000;

/// The dirty surface of `mesh` (the object's own surface) from its dirt `volume`: the mesh
/// welded for export (or densely remeshed when `dense`), and dirt sampled at its vertices as
/// surface density (kg/m², see [`DirtField`]).
pub fn dirty_surface(
    mesh: &TriMesh,
    volume: DirtVolume,
    dense: bool,
) -> Result<DirtySurface, OutputError> {
    let voxel = volume.voxel_size_m;
    let field = DirtField::new(volume, mesh)?;
    let welded = weld_for_export(mesh, DEFAULT_CREASE_DEG);
    let render_mesh = refine(&welded, voxel, MAX_REFINED_TRIANGLES);
    let render_channels = sample_vertex_dirt(&field, &render_mesh);
    let (mesh, channels) = if dense {
        (render_mesh.clone(), render_channels.clone())
    } else {
        let c = sample_vertex_dirt(&field, &welded);
        (welded, c)
    };
    Ok(DirtySurface {
        name: mesh.name.clone(),
        mesh,
        channels,
        render_mesh,
        render_channels,
        field,
    })
}

/// The palette for a scene. Insoluble dirt saturates at the dust a fully up-facing face starts
/// with (`base_kg_m2 + floor_kg_m2`), so the colour scale is physical and the same for every
/// variant of a sweep; soluble stain has no such scale and saturates at its 99th percentile.
pub fn palette_for(scene: &Scene) -> DirtPalette {
    let mut palette = DirtPalette::default();
    for model in &scene.dirt {
        if let rainstain_scene::DirtModel::Insoluble(d) = model {
            let full = (d.base_kg_m2 + d.floor_kg_m2) as f64;
            if full.is_finite() && full > 0.0 {
                palette.insoluble_saturation = rainstain_output::Saturation::AmountKg(full);
            }
        }
    }
    palette
}

/// The cameras to render: the scene's, or a front and a three-quarter view of `bounds`.
pub fn cameras(scene: &Scene, bounds: (Vec3, Vec3)) -> Vec<(String, Camera)> {
    if scene.cameras.is_empty() {
        return vec![
            ("front".into(), Camera::front(bounds.0, bounds.1)),
            (
                "three_quarter".into(),
                Camera::three_quarter(bounds.0, bounds.1),
            ),
        ];
    }
    scene
        .cameras
        .iter()
        .map(|c| {
            (
                c.name.clone(),
                Camera {
                    eye: Vec3::from(c.eye),
                    target: Vec3::from(c.target),
                    up: Vec3::from(c.up),
                    fov_y_deg: c.fov_y_deg,
                },
            )
        })
        .collect()
}

/// A file-name-safe version of an object name.
pub fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "object".into() } else { s }
}

/// Renders every camera; returns (camera name, image). Only the scene's objects are drawn: the
/// ground slab has a dirt volume (water dries on it) and is exported, but is not in the picture.
pub fn render_views(
    scene: &Scene,
    surfaces: &[DirtySurface],
    palette: &DirtPalette,
) -> Result<Vec<(String, RgbImage)>, OutputError> {
    let drawn: Vec<&DirtySurface> = surfaces
        .iter()
        .filter(|s| scene.objects.iter().any(|o| o.name == s.name))
        .collect();
    let surfaces = drawn.as_slice();
    let colours: Vec<Vec<Vec3>> = surfaces
        .iter()
        .map(|s| palette.vertex_colours(&s.render_channels, s.render_mesh.positions.len()))
        .collect();
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for s in surfaces {
        let (a, b) = s.render_mesh.bounds();
        lo = lo.min(a);
        hi = hi.max(b);
    }
    let objects: Vec<(&TriMesh, &[Vec3])> = surfaces
        .iter()
        .zip(&colours)
        .map(|(s, c)| (&s.render_mesh, c.as_slice()))
        .collect();
    if objects.is_empty() {
        return Ok(Vec::new());
    }
    let px = scene.outputs.image_px;
    let mut out = Vec::new();
    for (name, camera) in cameras(scene, (lo, hi)) {
        out.push((name, render(&objects, &camera, px, px)?));
    }
    Ok(out)
}

/// Writes everything the scene's `outputs` ask for into `dir`; returns the files written.
pub fn write_outputs(
    scene: &Scene,
    dir: &Path,
    surfaces: &[DirtySurface],
    palette: &DirtPalette,
) -> Result<Vec<PathBuf>, OutputError> {
    let mut written = Vec::new();
    let o = &scene.outputs;
    if o.png && !surfaces.is_empty() {
        for (name, img) in render_views(scene, surfaces, palette)? {
            let path = dir.join(format!("render_{}.png", file_stem(&name)));
            rainstain_output::write_png(&path, &img)?;
            written.push(path);
        }
    }
    let colours: Vec<Vec<Vec3>> = surfaces
        .iter()
        .map(|s| palette.vertex_colours(&s.channels, s.mesh.positions.len()))
        .collect();
    // The colour preview per surface, PNG-encoded, when it has UVs.
    let mut previews: Vec<Option<Vec<u8>>> = Vec::new();
    for (s, c) in surfaces.iter().zip(&colours) {
        let stem = file_stem(&s.name);
        if o.ply {
            let path = dir.join(format!("{stem}_dirt.ply"));
            write_mesh_ply(&path, &s.mesh, c, &s.channels)?;
            written.push(path);
        }
        let mut preview = None;
        if o.uv_texture && s.mesh.uvs.is_some() {
            let path = dir.join(format!("{stem}_dirt_texture.png"));
            let options = BakeOptions {
                width: o.texture_px,
                height: o.texture_px,
                dilate_texels: 8,
            };
            let bake = bake_uv(&s.mesh, &s.field, &options).map_err(|e| e.at(&path))?;
            let png = encode_png(&bake.preview(palette)).map_err(|e| e.at(&path))?;
            rainstain_output::write_atomically(&path, &png)?;
            written.push(path);
            preview = Some(png);
        }
        previews.push(preview);
        if o.volume {
            written.push(write_volume(dir, &format!("volume_{stem}"), &s.field.volume)?);
        }
    }
    if o.glb && !surfaces.is_empty() {
        let names: Vec<String> = surfaces
            .iter()
            .map(|s| format!("{} dirt preview", s.name))
            .collect();
        let objects: Vec<GlbObject> = surfaces
            .iter()
            .zip(&colours)
            .zip(previews.iter().zip(&names))
            .map(|((s, c), (p, name))| GlbObject {
                mesh: &s.mesh,
                colours: c,
                channels: &s.channels,
                preview: p.as_deref().map(|png| GlbImage { name, png }),
                masks: &[],
            })
            .collect();
        let path = dir.join("dirt.glb");
        write_glb(&path, &objects)?;
        written.push(path);
    }
    Ok(written)
}
