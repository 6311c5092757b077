//! Writing a run's results: renders, meshes with dirt, UV textures, volumes.

use std::path::{Path, PathBuf};

use glam::Vec3;
use rainstain_dirt::DirtVolume;
use rainstain_mesh::TriMesh;
use rainstain_output::{
    BakeOptions, Camera, DirtPalette, GlbObject, OutputError, RgbImage, VertexChannel, render,
    sample_vertex_dirt, write_dirt_texture_png, write_glb, write_mesh_ply, write_png, write_volume,
};
use rainstain_scene::Scene;

use crate::subdivide::subdivide;

/// One object's surface with the dirt on it, ready to render and export.
pub struct DirtySurface {
    /// The object's name (file names are made from it).
    pub name: String,
    /// The mesh, subdivided finely enough to carry the dirt pattern.
    pub mesh: TriMesh,
    /// Dirt per vertex in kg/m² (surface density), one entry per channel.
    pub channels: Vec<VertexChannel>,
    /// The volume it was sampled from.
    pub volume: DirtVolume,
}

/// Most triangles an output mesh may have after subdivision.
const MAX_OUTPUT_TRIANGLES: usize = 1_500_000;

/// Subdivides `mesh` to the volume's voxel size and samples the volume at every vertex, as
/// surface density (kg/m²).
///
/// A voxel holds the dirt of whatever surface passes through it, so its raw amount depends on
/// how much surface that is: sampled as it is, a smooth dust layer shows the voxel grid as
/// contour rings. Dividing by the surface area splatted into the volume with the same stencil
/// gives kilograms per square metre, free of that aliasing.
pub fn dirty_surface(mesh: &TriMesh, volume: DirtVolume) -> Result<DirtySurface, OutputError> {
    let fine = subdivide(mesh, volume.voxel_size_m, MAX_OUTPUT_TRIANGLES);
    let mut channels = sample_vertex_dirt(&volume, &fine)?;
    let mut area = DirtVolume {
        channels: Vec::new(),
        ..volume.clone()
    };
    let a = area.ensure_channel("area_m2");
    for t in 0..fine.triangles.len() {
        let [p, q, r] = fine.triangle(t);
        area.deposit_at(a, (p + q + r) / 3.0, 0.5 * fine.double_area(t));
    }
    let area_at: Vec<f64> = fine.positions.iter().map(|&p| area.sample(a, p)).collect();
    // Below a hundredth of a voxel face the ratio is noise (the vertex is far from the surface).
    let min_area = 0.01 * (volume.voxel_size_m as f64).powi(2);
    for c in &mut channels {
        for (v, &w) in c.amount_kg.iter_mut().zip(&area_at) {
            *v = if w > min_area { *v / w } else { 0.0 };
        }
    }
    Ok(DirtySurface {
        name: mesh.name.clone(),
        mesh: fine,
        channels,
        volume,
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
        .map(|s| palette.vertex_colours(&s.channels, s.mesh.positions.len()))
        .collect();
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for s in surfaces {
        let (a, b) = s.mesh.bounds();
        lo = lo.min(a);
        hi = hi.max(b);
    }
    let objects: Vec<(&TriMesh, &[Vec3])> = surfaces
        .iter()
        .zip(&colours)
        .map(|(s, c)| (&s.mesh, c.as_slice()))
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
            write_png(&path, &img)?;
            written.push(path);
        }
    }
    let colours: Vec<Vec<Vec3>> = surfaces
        .iter()
        .map(|s| palette.vertex_colours(&s.channels, s.mesh.positions.len()))
        .collect();
    for (s, c) in surfaces.iter().zip(&colours) {
        let stem = file_stem(&s.name);
        if o.ply {
            let path = dir.join(format!("{stem}_dirt.ply"));
            write_mesh_ply(&path, &s.mesh, c, &s.channels)?;
            written.push(path);
        }
        if o.uv_texture && s.mesh.uvs.is_some() {
            let path = dir.join(format!("{stem}_dirt_texture.png"));
            let options = BakeOptions {
                width: 1024,
                height: 1024,
                dilate_texels: 4,
            };
            write_dirt_texture_png(&path, &s.mesh, &s.volume, palette, &options)?;
            written.push(path);
        }
        if o.volume {
            written.push(write_volume(dir, &format!("volume_{stem}"), &s.volume)?);
        }
    }
    if o.glb && !surfaces.is_empty() {
        let objects: Vec<GlbObject> = surfaces
            .iter()
            .zip(&colours)
            .map(|(s, c)| GlbObject {
                mesh: &s.mesh,
                colours: c,
                channels: &s.channels,
            })
            .collect();
        let path = dir.join("dirt.glb");
        write_glb(&path, &objects)?;
        written.push(path);
    }
    Ok(written)
}
