//! Writing a run's results: renders, meshes with dirt, UV textures, volumes.

use std::path::{Path, PathBuf};

use glam::Vec3;
use rainstain_dirt::DirtVolume;
use rainstain_mesh::TriMesh;
use rainstain_output::{
    BakeOptions, DEFAULT_CREASE_DEG, DirtField, DirtPalette, Drawable, GlbImage, GlbObject,
    GlbOptions, OutputError, Paint, RenderOptions, RgbImage, Texture, UvBake, VertexChannel,
    auto_uvs, bake_uv, encode_mask_exr, encode_mask_png, encode_png, mask_mapping,
    render_drawables, sample_vertex_dirt, uv_overlap, weld_for_export, write_atomically,
    write_glb_with, write_mesh_obj, write_mesh_ply, write_volume,
};
use rainstain_scene::Scene;

pub use crate::export_plan::{ExportPlan, PlannedObject};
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
    let mesh = if dense {
        refine(&welded, voxel, MAX_REFINED_TRIANGLES)
    } else {
        welded
    };
    let channels = sample_vertex_dirt(&field, &mesh);
    Ok(DirtySurface {
        name: mesh.name.clone(),
        mesh,
        channels,
        field,
    })
}

/// A surface in UV space: the mesh its textures fit (its own UVs, or automatic ones) and its
/// dirt baked there at `outputs.texture_px`. The renderer draws this, so the pictures show the
/// dirt at the resolution of the files.
pub struct PaintedSurface {
    /// The mesh with UVs.
    pub mesh: TriMesh,
    /// Whether `mesh` has automatic UVs (the input had none, or its own overlap).
    pub automatic_uvs: bool,
    /// What is wrong with the input's own UVs for a bake, if anything (for a warning that
    /// names the file): texels claimed twice (then `automatic_uvs`), or UVs outside `[0, 1]²`.
    pub uv_note: Option<String>,
    /// Its dirt per texel, kg/m².
    pub bake: UvBake,
    /// The bake coloured with the run's palette: the `_dirt_texture.png` preview.
    pub preview: RgbImage,
}

/// The mesh `s` is baked on and whether its UVs are automatic, with a note on the input's own
/// UVs: kept when no texel at `texture_px`² is claimed by two triangles, else replaced by
/// automatic ones (a bake holds one value per texel, so overlapping UVs, e.g. mirrored halves,
/// would show one side's dirt on the other).
fn uvs_for_bake(
    s: &DirtySurface,
    texture_px: u32,
) -> Result<(TriMesh, bool, Option<String>), OutputError> {
    if s.mesh.uvs.is_none() {
        return Ok((auto_uvs(&s.mesh, texture_px, GUTTER_TEXELS)?, true, None));
    }
    let overlap = uv_overlap(&s.mesh, texture_px);
    let triangles = s.mesh.triangles.len();
    if overlap.is_clean() {
        let note = (overlap.outside_unit_square > 0).then(|| {
            format!(
                "{} of {triangles} triangles have UVs outside [0, 1]²; the textures are clamped \
                 there (the part outside shows the edge texels' dirt)",
                overlap.outside_unit_square
            )
        });
        return Ok((s.mesh.clone(), false, note));
    }
    let shared = overlap.triangles.iter().filter(|&&b| b).count();
    let note = format!(
        "its UVs overlap: {shared} of {triangles} triangles share {} texels of the {texture_px}² \
         textures with another, so the masks could not tell them apart; the textures, `_uv.obj` \
         and `dirt.glb` use automatic UVs instead",
        overlap.texels
    );
    let mut bare = s.mesh.clone();
    bare.uvs = None;
    let bare = weld_for_export(&bare, DEFAULT_CREASE_DEG);
    Ok((
        auto_uvs(&bare, texture_px, GUTTER_TEXELS)?,
        true,
        Some(note),
    ))
}

/// `s` on the UVs it is baked with (`uvs_for_bake`: its own, or automatic ones when it has
/// none or they overlap), baked at `texture_px`² texels and coloured with `palette`.
pub fn paint_surface(
    s: &DirtySurface,
    texture_px: u32,
    palette: &DirtPalette,
) -> Result<PaintedSurface, OutputError> {
    let (mesh, automatic_uvs, uv_note) = uvs_for_bake(s, texture_px)?;
    bake_painted(s, mesh, automatic_uvs, uv_note, texture_px, palette)
}

/// `s` baked on `mesh` (which has UVs) at `texture_px`² texels and coloured with `palette`.
fn bake_painted(
    s: &DirtySurface,
    mesh: TriMesh,
    automatic_uvs: bool,
    uv_note: Option<String>,
    texture_px: u32,
    palette: &DirtPalette,
) -> Result<PaintedSurface, OutputError> {
    let options = BakeOptions {
        width: texture_px,
        height: texture_px,
        dilate_texels: GUTTER_TEXELS,
    };
    let bake = bake_uv(&mesh, &s.field, &options)?;
    let preview = bake.preview(palette);
    Ok(PaintedSurface {
        mesh,
        automatic_uvs,
        uv_note,
        bake,
        preview,
    })
}

/// How many times the dust of a fully up-facing face the insoluble colour saturates at: the
/// dust water leaves at a foot or under a sill piles above the starting layer, and a dusty up
/// face (the ground, a cornice top) must still read as dust, not black.
pub const INSOLUBLE_SATURATION_OVER_FULL_DUST: f64 = 3.0;

/// The insoluble colour's visibility amount, as a share of the dust a fully up-facing face
/// starts with: the response is logarithmic from there ([`DirtPalette`]'s
/// `insoluble_visible_kg_m2`), so streaks of a few g/m² under sills read clearly next to the
/// sills' 50 g/m², and the nearly clean walls stay light.
pub const INSOLUBLE_VISIBLE_OVER_FULL_DUST: f64 = 0.01;

/// The palette for a scene. Insoluble dirt saturates at [`INSOLUBLE_SATURATION_OVER_FULL_DUST`]
/// times the dust a fully up-facing face starts with (`base_kg_m2 + floor_kg_m2`), so the
/// colour scale is physical and the same for every variant of a sweep, with a logarithmic
/// response from [`INSOLUBLE_VISIBLE_OVER_FULL_DUST`] of it; soluble stain has no such scale
/// and saturates at its 99th percentile.
pub fn palette_for(scene: &Scene) -> DirtPalette {
    let mut palette = DirtPalette::default();
    for model in &scene.dirt {
        if let Some(d) = model.get::<rainstain_scene::InsolubleDirt>() {
            let full = (d.base_kg_m2 + d.floor_kg_m2) as f64;
            if full.is_finite() && full > 0.0 {
                palette.insoluble_saturation = rainstain_output::Saturation::AmountKg(
                    INSOLUBLE_SATURATION_OVER_FULL_DUST * full,
                );
                palette.insoluble_visible_kg_m2 = Some(INSOLUBLE_VISIBLE_OVER_FULL_DUST * full);
            }
        }
    }
    palette
}

/// The stem of an object's output files: its name, or, for a mesh object the scene leaves
/// unnamed (the default name `object`), the mesh file's stem, so a copied scene pointed at
/// another file does not write under the old name.
pub fn output_stem(scene: &Scene, object: &str) -> String {
    let default_name = rainstain_scene::Object::default().name;
    let from_file = scene.objects.iter().find_map(|o| match &o.shape {
        rainstain_scene::Shape::Mesh(m) if o.name == object && o.name == default_name => {
            Path::new(&m.path)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
        }
        _ => None,
    });
    file_stem(from_file.as_deref().unwrap_or(object))
}

/// What a warning about `object` names: its mesh file (as the scene resolves it), or the
/// object itself when it is not read from a file.
pub fn object_source(scene: &Scene, object: &str) -> String {
    scene
        .objects
        .iter()
        .find_map(|o| match &o.shape {
            rainstain_scene::Shape::Mesh(m) if o.name == object => {
                Some(scene.resolve_path(&m.path).display().to_string())
            }
            _ => None,
        })
        .unwrap_or_else(|| format!("object `{object}`"))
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

/// Renders every camera; returns (camera name, image). Each drawn surface is unwrapped and
/// baked at `outputs.texture_px` first (see [`render_painted`]).
pub fn render_views(
    plan: &ExportPlan,
    surfaces: &[DirtySurface],
    palette: &DirtPalette,
) -> Result<Vec<(String, RgbImage)>, OutputError> {
    let painted = surfaces
        .iter()
        .filter(|s| plan.is_drawn(&s.name))
        .map(|s| paint_surface(s, plan.outputs.texture_px, palette))
        .collect::<Result<Vec<_>, _>>()?;
    let all = usize::MAX;
    render_painted(
        plan,
        &painted.iter().collect::<Vec<_>>(),
        all,
        &RenderOptions::default(),
    )
}

/// Side of the textures a time-lapse frame is painted with, texels (or `outputs.texture_px`
/// when smaller): a quarter of the default's texels, so a frame costs a fraction of a run's
/// steps (see [`FramePainter`]).
pub const FRAME_TEXTURE_PX: u32 = 1024;

/// Supersampling of a time-lapse frame per axis (the end renders take 3).
pub const FRAME_SUPERSAMPLE: u32 = 2;

/// Paints time-lapse frames: the first camera only, textures at [`FRAME_TEXTURE_PX`], 2x2
/// supersampling ([`FRAME_SUPERSAMPLE`]), and each object's UVs worked out once for the run
/// (the meshes do not change, only their dirt). On the default scene a frame went from 3.36 s
/// to 0.91 s (medians of 3 one-second runs with 4 frames each, back to back, loaded machine).
#[derive(Default)]
pub struct FramePainter {
    /// Per object: the mesh with its UVs, and whether they are automatic.
    uvs: std::sync::Mutex<std::collections::HashMap<String, (TriMesh, bool)>>,
}

impl FramePainter {
    /// The first camera's view of `surfaces` now, or `None` without drawn objects.
    pub fn first_view(
        &self,
        plan: &ExportPlan,
        surfaces: &[DirtySurface],
        palette: &DirtPalette,
    ) -> Result<Option<(String, RgbImage)>, OutputError> {
        let px = plan.outputs.texture_px.min(FRAME_TEXTURE_PX);
        let mut cache = self.uvs.lock().unwrap_or_else(|e| e.into_inner());
        let mut painted = Vec::new();
        for s in surfaces.iter().filter(|s| plan.is_drawn(&s.name)) {
            let (mesh, automatic_uvs) = match cache.get(&s.name) {
                Some(m) => m.clone(),
                None => {
                    let (mesh, automatic, _) = uvs_for_bake(s, px)?;
                    cache.insert(s.name.clone(), (mesh.clone(), automatic));
                    (mesh, automatic)
                }
            };
            painted.push(bake_painted(s, mesh, automatic_uvs, None, px, palette)?);
        }
        let options = RenderOptions {
            supersample: FRAME_SUPERSAMPLE,
            ..RenderOptions::default()
        };
        Ok(
            render_painted(plan, &painted.iter().collect::<Vec<_>>(), 1, &options)?
                .into_iter()
                .next(),
        )
    }
}

/// Renders the first `views` cameras of `plan` over the painted surfaces, each textured with
/// its `_dirt_texture.png` preview, with `options`; returns (camera name, image).
pub fn render_painted(
    plan: &ExportPlan,
    painted: &[&PaintedSurface],
    views: usize,
    options: &RenderOptions,
) -> Result<Vec<(String, RgbImage)>, OutputError> {
    if painted.is_empty() {
        return Ok(Vec::new());
    }
    let textures = painted
        .iter()
        .map(|p| Texture::from_image(&p.preview))
        .collect::<Result<Vec<_>, _>>()?;
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for p in painted {
        let (a, b) = p.mesh.bounds();
        lo = lo.min(a);
        hi = hi.max(b);
    }
    let objects: Vec<Drawable> = painted
        .iter()
        .zip(&textures)
        .map(|(p, t)| Drawable {
            mesh: &p.mesh,
            paint: Paint::Texture(t),
        })
        .collect();
    let px = plan.outputs.image_px;
    let mut out = Vec::new();
    for (name, camera) in plan.cameras((lo, hi)).into_iter().take(views) {
        out.push((name, render_drawables(&objects, &camera, px, px, options)?));
    }
    Ok(out)
}

/// One surface as written: mesh, per-vertex dirt (kg/m²), colours and textures.
type Exported = (TriMesh, Vec<VertexChannel>, Vec<Vec3>, Option<Textures>);

/// Gutter between UV charts and dilation past them, texels.
const GUTTER_TEXELS: u32 = 8;

/// One surface's UV textures, PNG/EXR-encoded, ready to write and embed.
struct Textures {
    /// The colour preview (sRGB PNG).
    preview: Vec<u8>,
    /// Per channel: (name, 16-bit PNG mask).
    masks: Vec<(String, Vec<u8>)>,
    /// Per channel: (name, kg/m² a mask value of 1 stands for).
    full_scale_kg_m2: Vec<(String, f64)>,
}

/// Writes the bake of `painted`: the preview, per channel the 16-bit PNG mask, the EXR and the
/// sidecar JSON (`<stem>_masks.json`), and the mesh itself as OBJ.
fn write_textures(
    dir: &Path,
    stem: &str,
    painted: &PaintedSurface,
    texture_px: u32,
    written: &mut Vec<PathBuf>,
) -> Result<Textures, OutputError> {
    let (mesh, bake) = (&painted.mesh, &painted.bake);
    let preview_path = dir.join(format!("{stem}_dirt_texture.png"));
    let preview = encode_png(&painted.preview).map_err(|e| e.at(&preview_path))?;
    write_atomically(&preview_path, &preview)?;
    written.push(preview_path);
    let mut masks = Vec::new();
    let mut full_scale_kg_m2 = Vec::new();
    let mut sidecar = serde_json::Map::new();
    for (name, _) in &bake.channels {
        let Some(mapping) = mask_mapping(bake, name) else {
            continue;
        };
        let clean = file_stem(name);
        let png_path = dir.join(format!("{stem}_mask_{clean}.png"));
        let png = encode_mask_png(bake, &mapping).map_err(|e| e.at(&png_path))?;
        write_atomically(&png_path, &png)?;
        written.push(png_path.clone());
        let exr_path = dir.join(format!("{stem}_mask_{clean}.exr"));
        let exr = encode_mask_exr(bake, name).map_err(|e| e.at(&exr_path))?;
        write_atomically(&exr_path, &exr)?;
        written.push(exr_path.clone());
        let mut entry = serde_json::to_value(&mapping).unwrap_or_default();
        entry["png_file"] = file_name(&png_path).into();
        entry["exr_file"] = file_name(&exr_path).into();
        sidecar.insert(name.clone(), entry);
        masks.push((name.clone(), png));
        full_scale_kg_m2.push((name.clone(), mapping.full_scale_kg_m2));
    }
    let obj_path = dir.join(format!("{stem}_uv.obj"));
    write_mesh_obj(&obj_path, mesh)?;
    written.push(obj_path.clone());
    let json_path = dir.join(format!("{stem}_masks.json"));
    let doc = serde_json::json!({
        "mesh": file_name(&obj_path),
        "texture_px": texture_px,
        "uv_origin": "v = 0 is the bottom row of the images (OBJ); the GLB flips v to glTF's top-left origin",
        "gutter_texels": GUTTER_TEXELS,
        "unit": "kg/m2 (surface density)",
        "channels": sidecar,
    });
    let text = serde_json::to_string_pretty(&doc).unwrap_or_default();
    write_atomically(&json_path, text.as_bytes())?;
    written.push(json_path);
    Ok(Textures {
        preview,
        masks,
        full_scale_kg_m2,
    })
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Writes everything the scene's `outputs` ask for into `dir` ([`write_planned_outputs`] with
/// the scene's plan); returns the files written.
pub fn write_outputs(
    scene: &Scene,
    dir: &Path,
    surfaces: &[DirtySurface],
    palette: &DirtPalette,
) -> Result<Vec<PathBuf>, OutputError> {
    write_planned_outputs(&ExportPlan::new(scene), dir, surfaces, palette)
}

/// Writes everything `plan.outputs` asks for into `dir`; returns the files written.
pub fn write_planned_outputs(
    plan: &ExportPlan,
    dir: &Path,
    surfaces: &[DirtySurface],
    palette: &DirtPalette,
) -> Result<Vec<PathBuf>, OutputError> {
    let mut written = Vec::new();
    let o = &plan.outputs;
    // The UV bakes, once: the renders draw them and the textures are written from them.
    let painted: Vec<Option<PaintedSurface>> = surfaces
        .iter()
        .map(|s| {
            let at = dir.join(format!("{}_dirt_texture.png", plan.stem(&s.name)));
            (o.uv_texture || (o.png && plan.is_drawn(&s.name)))
                .then(|| paint_surface(s, o.texture_px, palette).map_err(|e| e.at(&at)))
                .transpose()
        })
        .collect::<Result<_, _>>()?;
    for (s, p) in surfaces.iter().zip(&painted) {
        if let Some(note) = p.as_ref().and_then(|p| p.uv_note.as_ref()) {
            eprintln!("warning: {}: {note}", plan.source(&s.name));
        }
    }
    if o.png {
        let drawn: Vec<&PaintedSurface> = surfaces
            .iter()
            .zip(&painted)
            .filter(|(s, _)| plan.is_drawn(&s.name))
            .filter_map(|(_, p)| p.as_ref())
            .collect();
        for (name, img) in render_painted(plan, &drawn, usize::MAX, &RenderOptions::default())? {
            let path = dir.join(format!("render_{}.png", file_stem(&name)));
            rainstain_output::write_png(&path, &img)?;
            written.push(path);
        }
    }
    // Per surface: the mesh as exported (with automatic UVs when textures are asked for and
    // it has none), its per-vertex dirt and colours, and its textures.
    let mut exported: Vec<Exported> = Vec::new();
    for (s, p) in surfaces.iter().zip(&painted) {
        let stem = plan.stem(&s.name);
        let (mut mesh, channels) = match p {
            Some(p) if o.uv_texture && p.automatic_uvs => {
                (p.mesh.clone(), sample_vertex_dirt(&s.field, &p.mesh))
            }
            _ => (s.mesh.clone(), s.channels.clone()),
        };
        // The mesh, node and material inside the files carry the files' own name.
        mesh.name = stem.clone();
        let colours = palette.vertex_colours(&channels, mesh.positions.len());
        if o.ply {
            let path = dir.join(format!("{stem}_dirt.ply"));
            write_mesh_ply(&path, &mesh, &colours, &channels)?;
            written.push(path);
        }
        let textures = match p {
            Some(p) if o.uv_texture => {
                Some(write_textures(dir, &stem, p, o.texture_px, &mut written)?)
            }
            _ => None,
        };
        if o.volume {
            let header = write_volume(dir, &format!("volume_{stem}"), &s.field.volume)?;
            written.push(header.with_extension("raw"));
            written.push(header);
        }
        exported.push((mesh, channels, colours, textures));
    }
    if o.glb && !surfaces.is_empty() {
        let names: Vec<(String, Vec<String>)> = exported
            .iter()
            .map(|(m, _, _, t)| {
                let masks = t.as_ref().map_or(Vec::new(), |t| {
                    t.masks
                        .iter()
                        .map(|(c, _)| format!("{} {c} mask", m.name))
                        .collect()
                });
                (format!("{} dirt preview", m.name), masks)
            })
            .collect();
        let masks: Vec<Vec<(String, GlbImage)>> = exported
            .iter()
            .zip(&names)
            .map(|((_, _, _, t), (_, mask_names))| {
                t.as_ref().map_or(Vec::new(), |t| {
                    t.masks
                        .iter()
                        .zip(mask_names)
                        .map(|((c, png), name)| (c.clone(), GlbImage { name, png }))
                        .collect()
                })
            })
            .collect();
        let objects: Vec<GlbObject> = exported
            .iter()
            .zip(names.iter().zip(&masks))
            .map(
                |((m, channels, colours, t), ((preview_name, _), masks))| GlbObject {
                    mesh: m,
                    colours,
                    channels,
                    preview: t.as_ref().map(|t| GlbImage {
                        name: preview_name,
                        png: &t.preview,
                    }),
                    masks,
                    mask_full_scale_kg_m2: t.as_ref().map_or(&[], |t| &t.full_scale_kg_m2),
                },
            )
            .collect();
        let path = dir.join("dirt.glb");
        let options = GlbOptions {
            quantized: o.glb_quantized,
        };
        write_glb_with(&path, &objects, &options)?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dirty_surface_reads_the_dust_where_it_lies() {
        // A 10 cm cube in 1 cm voxels, 0.05 kg/m² of dust on its top face only.
        let cube = rainstain_mesh::box_mesh(Vec3::ZERO, Vec3::splat(0.1));
        let mut v = DirtVolume::around_mesh(&cube, 0.02, 0.01).unwrap();
        let dust = v.ensure_channel(rainstain_dirt::INSOLUBLE);
        let samples = rainstain_dirt::surface_samples(&cube, 0.01);
        v.splat_surface_area(samples.iter().map(|s| (s.point, s.area_m2)));
        for s in samples.iter().filter(|s| s.normal.y > 0.9) {
            v.deposit_at(dust, s.point, 0.05 * s.area_m2);
        }
        let surface = dirty_surface(&cube, v.clone(), true).unwrap();
        let ch = |channels: &[VertexChannel]| {
            channels
                .iter()
                .find(|c| c.name == rainstain_dirt::INSOLUBLE)
                .unwrap()
                .kg_m2
                .clone()
        };
        // The dense remesh is refined to the voxel and sees 0.05 kg/m² inside the top face.
        let (m, d) = (&surface.mesh, ch(&surface.channels));
        assert!(m.positions.len() > cube.positions.len());
        let inner_top: Vec<f64> = m
            .positions
            .iter()
            .zip(&d)
            .filter(|(p, _)| p.y > 0.099 && p.x > 0.03 && p.x < 0.07 && p.z > 0.03 && p.z < 0.07)
            .map(|(_, &k)| k)
            .collect();
        assert!(!inner_top.is_empty());
        assert!(
            inner_top.iter().all(|&k| (k - 0.05).abs() < 0.01),
            "{inner_top:?}"
        );
        // The bottom reads clean; every channel has one value per vertex, no area channel.
        assert!(
            m.positions
                .iter()
                .zip(&d)
                .filter(|(p, _)| p.y < 1e-3)
                .all(|(_, &k)| k < 1e-9)
        );
        // On the input topology: one value per welded vertex, no area channel.
        let surface = dirty_surface(&cube, v, false).unwrap();
        assert_eq!(surface.mesh.positions.len(), 24);
        assert_eq!(surface.mesh.positions.len(), ch(&surface.channels).len());
        assert!(
            surface
                .channels
                .iter()
                .all(|c| c.name != rainstain_dirt::AREA_CHANNEL)
        );
    }

    #[test]
    fn a_time_lapse_frame_is_the_first_view_of_the_dirt_now() {
        let mut scene = Scene::default_scene();
        scene.outputs.image_px = 96;
        let mesh = crate::scene_build::object_meshes(&scene).unwrap().remove(0);
        let dusty = |kg_m2: f64| {
            let mut v = DirtVolume::around_mesh(&mesh, 0.04, 0.02).unwrap();
            let dust = v.ensure_channel(rainstain_dirt::INSOLUBLE);
            let samples = rainstain_dirt::surface_samples(&mesh, 0.02);
            v.splat_surface_area(samples.iter().map(|s| (s.point, s.area_m2)));
            for s in samples.iter().filter(|s| s.point.x < 0.0) {
                v.deposit_at(dust, s.point, kg_m2 * s.area_m2);
            }
            dirty_surface(&mesh, v, false).unwrap()
        };
        let palette = palette_for(&scene);
        let frames = FramePainter::default();
        let frame = |kg_m2: f64| {
            frames
                .first_view(&ExportPlan::new(&scene), &[dusty(kg_m2)], &palette)
                .unwrap()
        };
        let (camera, clean) = frame(0.0).unwrap();
        assert_eq!(camera, scene.cameras[0].name);
        assert_eq!((clean.width, clean.height), (96, 96));
        // The UVs are kept between frames, the dirt is not: dust on the left half shows.
        let (_, dirty) = frame(0.05).unwrap();
        let lum = |img: &RgbImage, left: bool| -> u64 {
            (0..96u32)
                .flat_map(|y| (0..48u32).map(move |x| (x, y)))
                .map(|(x, y)| {
                    let x = if left { x } else { x + 48 };
                    img.get(x, y)
                        .unwrap()
                        .iter()
                        .map(|&c| u64::from(c))
                        .sum::<u64>()
                })
                .sum()
        };
        let change = |left: bool| 1.0 - lum(&dirty, left) as f64 / lum(&clean, left) as f64;
        // (The right half holds a strip of the dusty half: the camera looks a little from the
        // side.)
        assert!(change(true) > 0.05, "{}", change(true));
        assert!(
            change(false).abs() < 0.3 * change(true),
            "{}",
            change(false)
        );
        // Nothing drawn, no frame.
        assert!(
            frames
                .first_view(&ExportPlan::new(&scene), &[], &palette)
                .unwrap()
                .is_none()
        );
    }

    #[test]
    fn a_fully_dusty_up_face_reads_as_dust_not_black() {
        let scene = Scene::default_scene();
        let palette = palette_for(&scene);
        let Some(d) = scene.dirt[0].get::<rainstain_scene::InsolubleDirt>() else {
            panic!("the default scene's first dirt is insoluble")
        };
        let full = f64::from(d.base_kg_m2 + d.floor_kg_m2);
        let r = palette.resolve(&[], &[]);
        let lum = |c: Vec3| c.x + c.y + c.z;
        let (clean, dusty, piled) = (
            r.colour(0.0, 0.0),
            r.colour(full, 0.0),
            r.colour(3.0 * full, 0.0),
        );
        // Full dust is clearly darker than clean, and deposits above it still darken further.
        assert!(lum(dusty) < 0.8 * lum(clean), "{dusty} vs {clean}");
        assert!(lum(piled) < 0.85 * lum(dusty), "{piled} vs {dusty}");
        assert!(lum(dusty) > 0.3 * lum(clean), "{dusty} is near black");
    }

    #[test]
    fn an_unnamed_mesh_object_is_named_after_its_file() {
        let mut scene = Scene::default_scene();
        let o = rainstain_scene::Object {
            shape: rainstain_scene::Shape::Mesh(rainstain_scene::MeshShape {
                path: "models/spot.obj".into(),
                ..Default::default()
            }),
            ..Default::default()
        };
        scene.objects = vec![o];
        assert_eq!(output_stem(&scene, "object"), "spot");
        scene.objects[0].name = "cow".into();
        assert_eq!(output_stem(&scene, "cow"), "cow");
        assert_eq!(output_stem(&scene, "ground"), "ground");
    }
}
