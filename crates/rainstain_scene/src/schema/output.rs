//! `cameras` and `outputs`: what is written after the run.

use serde::{Deserialize, Serialize};

use crate::schema::OutputFormat;
use crate::serde_util::vec3;

/// A render camera (perspective).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Camera {
    /// Used in image file names. Default `"front"`.
    pub name: String,
    /// Eye position, metres. Default `[0.0, 1.0, 3.0]`.
    #[serde(with = "vec3")]
    pub eye: [f32; 3],
    /// Point looked at, metres (≠ `eye`). Default `[0.0, 0.6, 0.0]`.
    #[serde(with = "vec3")]
    pub target: [f32; 3],
    /// Up direction (not parallel to the view direction). Default `[0.0, 1.0, 0.0]`.
    #[serde(with = "vec3")]
    pub up: [f32; 3],
    /// Vertical field of view, degrees, 0 < fov < 180. Default `40.0`.
    pub fov_y_deg: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            name: "front".into(),
            eye: [0.0, 1.0, 3.0],
            target: [0.0, 0.6, 0.0],
            up: [0.0, 1.0, 0.0],
            fov_y_deg: 40.0,
        }
    }
}

/// Which files the run writes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Outputs {
    /// Rendered image size, pixels (square), 16 ..= 16384. Default `1024`.
    pub image_px: u32,
    /// PNG renders of the dirtied objects, one per camera. Default `true`.
    pub png: bool,
    /// The dirtied meshes as PLY with per-vertex dirt colours. Default `true`.
    pub ply: bool,
    /// The dirtied meshes as binary glTF (GLB). Default `true`.
    pub glb: bool,
    /// Dirt in the meshes' UV layout (automatic UVs for meshes without them): per channel a
    /// linear 16-bit PNG mask and an OpenEXR, a colour preview and a sidecar JSON with the
    /// mask mapping; embedded in the GLB. Default `true`.
    pub uv_texture: bool,
    /// Side of the UV textures, texels (square), 512 ..= 8192. Default `2048`.
    pub texture_px: u32,
    /// Export a dense remesh (every edge split down to the dirt voxel size, watertight where
    /// the input is) instead of the input's own topology. Default `false`.
    pub dense_mesh: bool,
    /// Quantize the GLB's geometry (`KHR_mesh_quantization`): positions as 16-bit integers
    /// with the scale in the node, normals and UVs as 16-bit; position, normal and UV take 20
    /// bytes a vertex instead of 32 (the dirt attributes and the textures, most of a file, stay
    /// as they are). Blender and the common engines
    /// read it; a reader without the extension refuses the file. Default `false`.
    pub glb_quantized: bool,
    /// The raw dirt volume (3-D texture). Default `true`.
    pub volume: bool,
    /// `stats.json`: timings, particle counts, dirt conservation. Default `true`.
    pub stats: bool,
    /// Write the particles every this many steps (> 0); `None` (default) = never.
    pub particles_every_steps: Option<u32>,
    /// Render a time-lapse frame every this many simulated seconds (> 0); `None` (default) =
    /// never.
    pub timelapse_every_s: Option<f32>,
    /// Write a checkpoint into `OUT/checkpoint/` every this many simulated seconds (> 0), so a
    /// long run can be resumed with `rainstain run --resume OUT`; `None` (default) = only when
    /// interrupted (Ctrl-C, SIGTERM).
    pub checkpoint_every_s: Option<f32>,
    /// Output formats of registered kinds, written after the built-in outputs above, each by
    /// its kind's writer (a plugin's, named like a built-in section: `DirtCsv(decimals: 4)`;
    /// `rainstain kinds` lists the registered ones). Each kind once. Default `[]`.
    pub formats: Vec<OutputFormat>,
}

impl Default for Outputs {
    fn default() -> Self {
        Self {
            image_px: 1024,
            png: true,
            ply: true,
            glb: true,
            uv_texture: true,
            texture_px: 2048,
            dense_mesh: false,
            glb_quantized: false,
            volume: true,
            stats: true,
            particles_every_steps: None,
            timelapse_every_s: None,
            checkpoint_every_s: None,
            formats: Vec::new(),
        }
    }
}
