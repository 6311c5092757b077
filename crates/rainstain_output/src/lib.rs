//! Outputs for rainstain: what a finished run leaves on disk.
//!
//! - [`surface_density_kg_m2`]: the one function outputs read dirt with (kg/m² at a surface
//!   point, from a [`DirtField`]); [`sample_vertex_dirt`] applies it at every vertex, and
//!   [`DirtPalette`] turns densities into colours.
//! - [`weld_for_export`]: the input topology welded, with smooth normals below a crease angle.
//! - [`render`]: a headless, deterministic software rasteriser (perspective [`Camera`],
//!   per-sample Lambert shading with the export's smooth normals ([`corner_normals`]), 3x3
//!   supersampling) producing an [`RgbImage`]; [`render_drawables`] also draws [`Texture`]d
//!   meshes, such as a dirt bake ([`Texture::from_bake`]) read bilinearly at its UVs;
//!   [`write_png`] and [`comparison_sheet`] (tiles side by side with captions) to save it.
//! - [`write_mesh_ply`], [`write_points_ply`] and [`write_glb`]: mesh and particle exports for
//!   Blender, MeshLab and glTF viewers.
//! - [`auto_uvs`]: UVs for meshes without them (our own charting and packing, checked for
//!   overlap with [`uv_overlap`]); [`bake_uv`]: dirt baked into the
//!   mesh's UV layout (kg/m² per texel), with a colour preview; [`encode_mask_png`] (16-bit
//!   linear), [`encode_mask_exr`] (kg/m²) and [`mask_mapping`] (the sidecar).
//! - [`write_volume`] / [`read_volume`]: the dirt volume as a RON header plus raw f64 data.
//!
//! # Where to add an output format
//!
//! A plugin's format (its own crate, reached from a scene's `outputs.formats`) is registered
//! with `rainstain::Registry::output_format` and writes from
//! `rainstain::output_format::OutputContext` (example: `examples/src/dirt_csv.rs`); it may use
//! the encoders here. A built-in format is a writer here, in its own file, that encodes in memory and writes through
//! [`write_atomically`] (or [`atomic_write`]) so a failed run leaves no partial file, and whose
//! errors name the file ([`OutputError::at`]); it reads dirt only through [`DirtField`] /
//! [`surface_density_kg_m2`] (kg/m²), as the renderer and the bakes do. It is called from the
//! facade's `rainstain::export::write_outputs` (end outputs; each path it writes goes into
//! stats.json's `files`) or `rainstain::run::OutputPlan` (outputs during the run), with its
//! switch in the scene's `outputs` section (`rainstain_scene::Outputs`, documented in
//! `scenes/reference.ron`). Example: [`write_glb_with`] and `outputs.glb_quantized`.
//!
//! Every file is written through [`atomic_write`]: a temporary file in the same directory,
//! synced and renamed, so an interrupted run never leaves a truncated output. Errors name the
//! file ([`OutputError`], [`VolumeError`]); bad input is an error, never a panic.
//!
//! # Example
//!
//! ```
//! use glam::Vec3;
//! use rainstain_dirt::DirtVolume;
//! use rainstain_mesh::TriMesh;
//! use rainstain_output::{Camera, DirtField, DirtPalette, render, sample_vertex_dirt, write_png};
//!
//! // A triangle facing the camera, with dirt increasing towards +x.
//! let mesh = TriMesh {
//!     name: "tri".into(),
//!     positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)],
//!     triangles: vec![[0, 1, 2]],
//!     uvs: None,
//! };
//! let mut volume = DirtVolume::covering(Vec3::splat(-1.0), Vec3::splat(1.0), 0.5);
//! let c = volume.ensure_channel("insoluble");
//! for k in 0..volume.dims.z { for j in 0..volume.dims.y { for i in 0..volume.dims.x {
//!     let x = volume.voxel_centre(i, j, k).x;
//!     volume.set_voxel_kg(c, glam::UVec3::new(i, j, k), (x + 1.0) as f64);
//! }}}
//!
//! let field = DirtField::new(volume, &mesh)?;
//! let dirt = sample_vertex_dirt(&field, &mesh);
//! let colours = DirtPalette::default().vertex_colours(&dirt, mesh.positions.len());
//! let (lo, hi) = mesh.bounds();
//! let image = render(&[(&mesh, &colours)], &Camera::front(lo, hi), 64, 48)?;
//! assert_eq!((image.width, image.height), (64, 48));
//!
//! let dir = tempfile::tempdir()?;
//! write_png(&dir.path().join("tri.png"), &image)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod atomic;
mod camera;
mod error;
mod font;
mod gltf;
mod gltf_quantize;
mod image;
mod masks;
mod obj;
mod palette;
mod particles;
mod ply;
mod png_out;
mod raster;
mod sampling;
mod texture;
mod unwrap;
mod uv_bake;
mod uv_overlap;
mod volume_io;
mod weld;

pub use atomic::{atomic_write, write_atomically};
pub use camera::{Camera, DEFAULT_FOV_Y_DEG};
pub use error::OutputError;
pub use font::{GLYPH_PX, draw_text, text_size};
pub use gltf::{
    GlbImage, GlbObject, GlbOptions, encode_glb, encode_glb_with, gltf_attribute_name, write_glb,
    write_glb_with,
};
pub use image::RgbImage;
pub use masks::{MaskMapping, encode_mask_exr, encode_mask_png, mask_mapping};
pub use obj::write_mesh_obj;
pub use palette::{DirtPalette, ResolvedPalette, Saturation};
pub use particles::{ParticleFrame, write_particle_frame_ply};
pub use ply::{ply_property_name, write_mesh_ply, write_points_ply};
pub use png_out::{
    SheetStyle, comparison_sheet, encode_png, write_comparison_png, write_png, write_png_to,
};
pub use raster::{
    Background, Drawable, MAX_SIDE_PX, Object, Paint, RenderOptions, render, render_drawables,
    render_with,
};
pub use sampling::{
    DirtField, VertexChannel, sample_vertex_dirt, surface_density_kg_m2, validate_volume,
};
pub use texture::Texture;
pub use unwrap::{CHART_CONE_DEG, MIN_CONE_DEG, auto_uvs};
pub use uv_bake::{BakeOptions, UvBake, bake_uv, write_dirt_texture_png};
pub use uv_overlap::{UvOverlap, uv_overlap};
pub use volume_io::{
    VOLUME_BYTE_ORDER, VOLUME_FORMAT, VOLUME_FORMAT_VERSION, VolumeError, VolumeHeader,
    read_volume, write_volume,
};
pub use weld::{
    DEFAULT_CREASE_DEG, corner_normals, open_edge_count, seamless_vertex_normals, weld_for_export,
};
