//! A headless, deterministic z-buffered triangle rasteriser.
//!
//! Pipeline: vertices to camera space → clip against the near plane → project → bin triangles
//! into horizontal bands of the (supersampled) image → rasterise each band on its own rayon
//! task → average the supersamples in linear light → sRGB bytes.
//!
//! Every band draws its triangles in mesh order with a strict depth test, and no band shares a
//! pixel with another, so the image does not depend on the thread count.
//!
//! Shading is per sample: the normals of the welded topology interpolated across each triangle
//! (smooth within a smoothing group, crisp across a crease, as the exports write them:
//! [`corner_normals`]), Lambert from a key light above-left of the camera plus a weak fill from
//! the right, plus ambient. The surface colour is either interpolated from per-vertex colours
//! or read from a [`Texture`] at the interpolated UV (bilinear, perspective-correct), so a
//! dirt bake shows at its texture resolution whatever the mesh's triangle size. The lights are fixed relative to the
//! camera, so every view is lit from the same side of the picture. Faces seen from behind are
//! lit as if their normal were flipped (open meshes look solid from either side).

use glam::{Vec2, Vec3};
use rainstain_mesh::TriMesh;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::image::{linear_to_srgb_u8, srgb_to_linear, srgb_to_linear_rgb};
use crate::weld::corner_normals;
use crate::{Camera, DEFAULT_CREASE_DEG, OutputError, RgbImage, Texture};

/// The background behind the objects.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Background {
    /// One sRGB colour (0..1).
    Flat([f32; 3]),
    /// A vertical gradient between two sRGB colours (0..1).
    Gradient {
        /// The colour of the top row.
        top: [f32; 3],
        /// The colour of the bottom row.
        bottom: [f32; 3],
    },
}

/// Renderer settings; the defaults suit the dirt renders.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RenderOptions {
    /// Supersampling factor per axis (1 = none, 3 = 3x3 samples per pixel, the default, so an
    /// edge gets ten levels of coverage); clamped to 1..=4.
    pub supersample: u32,
    /// The background.
    pub background: Background,
    /// Ambient light, fraction of the surface colour.
    pub ambient: f32,
    /// Key light intensity (upper left, from the camera side).
    pub key: f32,
    /// Fill light intensity (right, from the camera side).
    pub fill: f32,
    /// Faces meeting at more than this angle (degrees) are shaded with separate normals (the
    /// export's smoothing groups, [`DEFAULT_CREASE_DEG`]).
    pub crease_angle_deg: f32,
    /// Read textures through their mip pyramids where a texel is smaller than a sample (see
    /// [`Texture`]), so a far texture averages instead of aliasing. Default `true`.
    pub mipmaps: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            supersample: 3,
            background: Background::Gradient {
                top: [0.30, 0.34, 0.40],
                bottom: [0.60, 0.63, 0.68],
            },
            ambient: 0.2,
            key: 0.85,
            fill: 0.25,
            crease_angle_deg: DEFAULT_CREASE_DEG,
            mipmaps: true,
        }
    }
}

/// The largest image side accepted, pixels (after supersampling), to keep a typo in a scene
/// from allocating gigabytes.
pub const MAX_SIDE_PX: u32 = 16384;

/// One object to draw: a mesh and one sRGB colour (0..1) per vertex.
pub type Object<'a> = (&'a TriMesh, &'a [Vec3]);

/// Where a drawn surface takes its colour from.
#[derive(Clone, Copy, Debug)]
pub enum Paint<'a> {
    /// One sRGB colour (0..1) per vertex, interpolated.
    Vertex(&'a [Vec3]),
    /// A texture read at the mesh's UVs (the mesh must have one UV per vertex).
    Texture(&'a Texture),
}

/// One object to draw: a mesh and its paint.
#[derive(Clone, Copy, Debug)]
pub struct Drawable<'a> {
    /// The mesh, drawn with its own triangles.
    pub mesh: &'a TriMesh,
    /// Its colour.
    pub paint: Paint<'a>,
}

/// Renders `objects` as seen by `camera` into a `width` x `height` image with the default
/// [`RenderOptions`].
pub fn render(
    objects: &[Object<'_>],
    camera: &Camera,
    width: u32,
    height: u32,
) -> Result<RgbImage, OutputError> {
    render_with(objects, camera, width, height, &RenderOptions::default())
}

/// Renders vertex-coloured `objects` with explicit options.
pub fn render_with(
    objects: &[Object<'_>],
    camera: &Camera,
    width: u32,
    height: u32,
    options: &RenderOptions,
) -> Result<RgbImage, OutputError> {
    let drawables: Vec<Drawable> = objects
        .iter()
        .map(|&(mesh, colours)| Drawable {
            mesh,
            paint: Paint::Vertex(colours),
        })
        .collect();
    render_drawables(&drawables, camera, width, height, options)
}

/// A vertex after projection: screen position in supersampled pixels (y down), the inverse of
/// its camera depth, and its attributes pre-multiplied by that inverse depth for perspective-
/// correct interpolation.
#[derive(Clone, Copy, Debug)]
struct ScreenVertex {
    p: Vec2,
    inv_d: f32,
    n_over_d: Vec3,
    a_over_d: Vec3,
}

/// A projected triangle and the index of its object's paint.
#[derive(Clone, Copy, Debug)]
struct ScreenTri {
    v: [ScreenVertex; 3],
    object: u32,
}

/// A vertex in camera space before projection (x right, y up, d forward, metres); `a` is its
/// linear colour or, on a textured object, its UV in `a.x, a.y`.
#[derive(Clone, Copy, Debug)]
struct CamVertex {
    x: f32,
    y: f32,
    d: f32,
    n: Vec3,
    a: Vec3,
}

impl CamVertex {
    fn lerp(a: &CamVertex, b: &CamVertex, t: f32) -> CamVertex {
        CamVertex {
            x: a.x + (b.x - a.x) * t,
            y: a.y + (b.y - a.y) * t,
            d: a.d + (b.d - a.d) * t,
            n: a.n.lerp(b.n, t),
            a: a.a.lerp(b.a, t),
        }
    }
}

/// Rows of output pixels per band (each band is one rayon task).
const BAND_ROWS: u32 = 16;

/// Renders `objects` (vertex-coloured or textured) with explicit options.
pub fn render_drawables(
    objects: &[Drawable<'_>],
    camera: &Camera,
    width: u32,
    height: u32,
    options: &RenderOptions,
) -> Result<RgbImage, OutputError> {
    let ss = options.supersample.clamp(1, 4);
    if width == 0 || height == 0 || width * ss > MAX_SIDE_PX || height * ss > MAX_SIDE_PX {
        return Err(OutputError::Invalid(format!(
            "image size {width}x{height} (supersampled x{ss}) is not within 1..={MAX_SIDE_PX} px"
        )));
    }
    for (k, o) in objects.iter().enumerate() {
        validate_object(k, o)?;
    }
    let (right, up, forward) = camera.basis()?;
    let (sw, sh) = (width * ss, height * ss);
    let tan_half = (camera.fov_y_deg * 0.5).to_radians().tan();
    let aspect = width as f32 / height as f32;
    let near = (camera.target - camera.eye).length() * 1e-4;

    let project = |v: &CamVertex| {
        let inv_d = 1.0 / v.d;
        ScreenVertex {
            p: Vec2::new(
                (0.5 + 0.5 * v.x * inv_d / (tan_half * aspect)) * sw as f32,
                (0.5 - 0.5 * v.y * inv_d / tan_half) * sh as f32,
            ),
            inv_d,
            n_over_d: v.n * inv_d,
            a_over_d: v.a * inv_d,
        }
    };

    // Screen-space triangles of all objects, in object then mesh order.
    let mut tris: Vec<ScreenTri> = Vec::new();
    for (object, o) in objects.iter().enumerate() {
        let mesh = o.mesh;
        let normals = corner_normals(mesh, options.crease_angle_deg);
        let attribute: Vec<Vec3> = match o.paint {
            Paint::Vertex(colours) => colours.iter().map(|&c| srgb_to_linear_rgb(c)).collect(),
            Paint::Texture(_) => mesh.uvs.iter().flatten().map(|uv| uv.extend(0.0)).collect(),
        };
        let cam: Vec<Vec3> = mesh
            .positions
            .iter()
            .map(|&p| {
                let v = p - camera.eye;
                Vec3::new(v.dot(right), v.dot(up), v.dot(forward))
            })
            .collect();
        let object_tris: Vec<ScreenTri> = mesh
            .triangles
            .par_iter()
            .zip(&normals)
            .flat_map_iter(|(tri, corner_n)| {
                let idx = tri.map(|i| i as usize);
                let [a, b, c] = idx.map(|i| mesh.positions[i]);
                let face = (b - a).cross(c - a);
                let mut out: Vec<ScreenTri> = Vec::new();
                let Some(face_n) = face.try_normalize() else {
                    return out;
                };
                if !face_n.is_finite() {
                    return out;
                }
                // Light the side the camera sees.
                let sign = if face_n.dot(camera.eye - a) >= 0.0 {
                    1.0
                } else {
                    -1.0
                };
                let corners = [0, 1, 2].map(|k| {
                    let i = idx[k];
                    // A smooth normal facing away from its own face (a fold) shades flat.
                    let vn = corner_n[k];
                    let n = if vn.dot(face_n) > 0.0 { vn } else { face_n };
                    let q = cam[i];
                    CamVertex {
                        x: q.x,
                        y: q.y,
                        d: q.z,
                        n: n * sign,
                        a: attribute[i],
                    }
                });
                let poly = clip_near(&corners, near);
                for k in 1..poly.len().saturating_sub(1) {
                    out.push(ScreenTri {
                        v: [project(&poly[0]), project(&poly[k]), project(&poly[k + 1])],
                        object: object as u32,
                    });
                }
                out
            })
            .collect();
        tris.extend(object_tris);
    }

    // Bin triangles into bands by their vertical extent.
    let band_h = (BAND_ROWS * ss) as f32;
    let n_bands = height.div_ceil(BAND_ROWS) as usize;
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); n_bands];
    for (t, tri) in tris.iter().enumerate() {
        let (lo, hi) = bbox(&tri.v);
        if hi.x < 0.0 || hi.y < 0.0 || lo.x >= sw as f32 || lo.y >= sh as f32 {
            continue;
        }
        let b0 = (lo.y.max(0.0) / band_h) as usize;
        let b1 = ((hi.y / band_h) as usize).min(n_bands - 1);
        for bin in &mut bins[b0..=b1] {
            bin.push(t as u32);
        }
    }

    let lights = Lights::new(options, right, up, forward);
    let textures: Vec<Option<&Texture>> = objects
        .iter()
        .map(|o| match o.paint {
            Paint::Vertex(_) => None,
            Paint::Texture(t) => Some(t),
        })
        .collect();
    let scene = BandScene {
        tris: &tris,
        textures: &textures,
        lights: &lights,
        options,
        width,
        height,
        ss,
    };
    let bands: Vec<Vec<u8>> = bins
        .par_iter()
        .enumerate()
        .map(|(b, bin)| {
            let y0 = b as u32 * BAND_ROWS;
            let rows = BAND_ROWS.min(height - y0);
            render_band(&scene, bin, y0, rows)
        })
        .collect();
    let mut data = Vec::with_capacity(width as usize * height as usize * 3);
    for band in bands {
        data.extend_from_slice(&band);
    }
    Ok(RgbImage {
        width,
        height,
        data,
    })
}

fn validate_object(k: usize, o: &Drawable) -> Result<(), OutputError> {
    let mesh = o.mesh;
    let n = mesh.positions.len();
    let (what, count) = match o.paint {
        Paint::Vertex(colours) => ("colours", colours.len()),
        Paint::Texture(_) => ("UVs", mesh.uvs.as_ref().map_or(0, Vec::len)),
    };
    if count != n {
        return Err(OutputError::Invalid(format!(
            "object {k} ('{}') has {count} {what} for {n} vertices",
            mesh.name
        )));
    }
    if let Some(t) = mesh
        .triangles
        .iter()
        .position(|t| t.iter().any(|&i| i as usize >= n))
    {
        return Err(OutputError::Invalid(format!(
            "object {k} ('{}'): triangle {t} indexes past the {n} vertices",
            mesh.name
        )));
    }
    Ok(())
}

/// Clips a triangle against the plane `d = near` (Sutherland–Hodgman), keeping `d >= near`.
/// Returns 0, 3 or 4 vertices.
fn clip_near(tri: &[CamVertex; 3], near: f32) -> Vec<CamVertex> {
    if tri.iter().all(|v| v.d >= near) {
        return tri.to_vec();
    }
    let mut out = Vec::with_capacity(4);
    for i in 0..3 {
        let (a, b) = (&tri[i], &tri[(i + 1) % 3]);
        let (ia, ib) = (a.d >= near, b.d >= near);
        if ia {
            out.push(*a);
        }
        if ia != ib {
            let t = (near - a.d) / (b.d - a.d);
            out.push(CamVertex::lerp(a, b, t));
        }
    }
    out.retain(|v| v.x.is_finite() && v.y.is_finite() && v.d.is_finite());
    if out.len() < 3 { Vec::new() } else { out }
}

fn bbox(v: &[ScreenVertex; 3]) -> (Vec2, Vec2) {
    (
        v[0].p.min(v[1].p).min(v[2].p),
        v[0].p.max(v[1].p).max(v[2].p),
    )
}

/// Directions towards the lights (world space) and their intensities.
struct Lights {
    key_dir: Vec3,
    fill_dir: Vec3,
    key: f32,
    fill: f32,
    ambient: f32,
}

impl Lights {
    fn new(o: &RenderOptions, right: Vec3, up: Vec3, forward: Vec3) -> Self {
        Self {
            key_dir: (-0.45 * right + 0.75 * up - 0.5 * forward).normalize(),
            fill_dir: (0.7 * right - 0.1 * up - 0.7 * forward).normalize(),
            key: o.key,
            fill: o.fill,
            ambient: o.ambient,
        }
    }

    /// Linear-light shaded colour of a surface with (unnormalised) normal `n` and linear
    /// albedo `c`.
    fn shade(&self, n: Vec3, c: Vec3) -> Vec3 {
        let n = n.normalize_or_zero();
        let k = self.ambient
            + self.key * n.dot(self.key_dir).max(0.0)
            + self.fill * n.dot(self.fill_dir).max(0.0);
        c * k
    }
}

fn background_linear(bg: &Background, y_frac: f32) -> Vec3 {
    let lin = |c: [f32; 3]| {
        Vec3::new(
            srgb_to_linear(c[0]),
            srgb_to_linear(c[1]),
            srgb_to_linear(c[2]),
        )
    };
    match *bg {
        Background::Flat(c) => lin(c),
        // Interpolated in sRGB so the gradient looks even to the eye.
        Background::Gradient { top, bottom } => {
            let t = y_frac.clamp(0.0, 1.0);
            let c = Vec3::from(top).lerp(Vec3::from(bottom), t);
            lin(c.to_array())
        }
    }
}

/// What every band draws from.
struct BandScene<'a> {
    tris: &'a [ScreenTri],
    /// Per object, its texture (`None`: vertex colours).
    textures: &'a [Option<&'a Texture>],
    lights: &'a Lights,
    options: &'a RenderOptions,
    width: u32,
    height: u32,
    ss: u32,
}

/// Rasterises the triangles `bin` into output rows `y0 .. y0 + rows` and returns their bytes.
fn render_band(scene: &BandScene, bin: &[u32], y0: u32, rows: u32) -> Vec<u8> {
    let BandScene {
        tris,
        textures,
        lights,
        options,
        width,
        height,
        ss,
    } = *scene;
    let sw = (width * ss) as usize;
    let sy0 = (y0 * ss) as i64;
    let srows = (rows * ss) as usize;
    let mut depth = vec![0f32; sw * srows]; // inverse depth; 0 = nothing drawn
    let mut colour = vec![Vec3::ZERO; sw * srows];

    for &t in bin {
        let ScreenTri { v, object } = &tris[t as usize];
        let texture = textures[*object as usize];
        let (p0, p1, p2) = (v[0].p, v[1].p, v[2].p);
        let area = (p1 - p0).perp_dot(p2 - p0);
        if area == 0.0 || !area.is_finite() {
            continue;
        }
        let inv_area = 1.0 / area;
        let (lo, hi) = bbox(v);
        // Pixel (x, y) has its centre at (x + 0.5, y + 0.5).
        let x_lo = (lo.x - 0.5).ceil().max(0.0) as i64;
        let x_hi = ((hi.x - 0.5).floor() as i64).min(sw as i64 - 1);
        let y_lo = ((lo.y - 0.5).ceil() as i64).max(sy0);
        let y_hi = ((hi.y - 0.5).floor() as i64).min(sy0 + srows as i64 - 1);
        for y in y_lo..=y_hi {
            let py = y as f32 + 0.5;
            let row = (y - sy0) as usize * sw;
            for x in x_lo..=x_hi {
                let p = Vec2::new(x as f32 + 0.5, py);
                // Barycentric weights; all >= 0 inside whichever way the triangle winds.
                let b0 = (p2 - p1).perp_dot(p - p1) * inv_area;
                let b1 = (p0 - p2).perp_dot(p - p2) * inv_area;
                let b2 = 1.0 - b0 - b1;
                if b0 < 0.0 || b1 < 0.0 || b2 < 0.0 {
                    continue;
                }
                let inv_d = b0 * v[0].inv_d + b1 * v[1].inv_d + b2 * v[2].inv_d;
                let i = row + x as usize;
                if inv_d <= depth[i] {
                    continue;
                }
                let n = b0 * v[0].n_over_d + b1 * v[1].n_over_d + b2 * v[2].n_over_d;
                let a = (b0 * v[0].a_over_d + b1 * v[1].a_over_d + b2 * v[2].a_over_d) / inv_d;
                let c = match texture {
                    Some(tex) if options.mipmaps => {
                        // The UVs one sample to the right and one below: the footprint.
                        let at = |q: Vec2| {
                            let c0 = (p2 - p1).perp_dot(q - p1) * inv_area;
                            let c1 = (p0 - p2).perp_dot(q - p2) * inv_area;
                            let c2 = 1.0 - c0 - c1;
                            let w = c0 * v[0].inv_d + c1 * v[1].inv_d + c2 * v[2].inv_d;
                            ((c0 * v[0].a_over_d + c1 * v[1].a_over_d + c2 * v[2].a_over_d) / w)
                                .truncate()
                        };
                        let uv = a.truncate();
                        let (size_x, size_y) = tex.size();
                        let scale = Vec2::new(size_x as f32, size_y as f32);
                        let dx = (at(p + Vec2::X) - uv) * scale;
                        let dy = (at(p + Vec2::Y) - uv) * scale;
                        tex.sample_footprint(uv, dx.length().max(dy.length()))
                    }
                    Some(tex) => tex.sample(a.truncate()),
                    None => a,
                };
                depth[i] = inv_d;
                colour[i] = lights.shade(n, c);
            }
        }
    }

    // Resolve: average ss x ss samples in linear light, background where nothing was drawn.
    let mut out = Vec::with_capacity((width * rows * 3) as usize);
    let norm = 1.0 / (ss * ss) as f32;
    let bg: Vec<Vec3> = (0..srows)
        .map(|sr| {
            let gy = (sy0 as usize + sr) as f32 + 0.5;
            background_linear(&options.background, gy / (height * ss) as f32)
        })
        .collect();
    for r in 0..rows {
        for x in 0..width {
            let mut sum = Vec3::ZERO;
            for sy in 0..ss {
                let srow = (r * ss + sy) as usize;
                for sx in 0..ss {
                    let i = srow * sw + (x * ss + sx) as usize;
                    sum += if depth[i] > 0.0 { colour[i] } else { bg[srow] };
                }
            }
            let c = sum * norm;
            out.extend_from_slice(&[
                linear_to_srgb_u8(c.x),
                linear_to_srgb_u8(c.y),
                linear_to_srgb_u8(c.z),
            ]);
        }
    }
    out
}
