//! Baking dirt into the mesh's UV layout, in kg/m².
//!
//! Each triangle is rasterised in UV space; for every texel whose centre it covers, the 3-D
//! surface point and normal are interpolated from the triangle's corners and the surface
//! density is read there with [`surface_density_kg_m2`], the same function the per-vertex
//! export uses, so texture and vertex values agree. Texels just outside the islands are then
//! filled from their neighbours for a few rings ("gutter dilation"), so bilinear filtering and
//! mip-mapping at UV seams do not pull in the background; the rest read 0 kg/m².
//! [`UvBake::preview`] colours the bake with a [`DirtPalette`].
//!
//! UV convention: OBJ's, `v = 0` at the *bottom* of the image (texel row `height - 1`).

use std::path::Path;

use glam::{Vec2, Vec3};
use rainstain_mesh::TriMesh;
use rayon::prelude::*;

use crate::image::srgb_to_u8;
use crate::sampling::{DirtField, surface_density_kg_m2};
use crate::{DirtPalette, OutputError, RgbImage, write_png};

/// Calls `f(x, y, weights)` for every texel of a `w` x `h` texture whose centre lies in the
/// triangle `t` (texel units, y down) or on its edges, with the centre's barycentric weights;
/// degenerate triangles cover nothing. The one rasterisation rule of the bake and its checks.
pub(crate) fn texel_centres(
    t: [Vec2; 3],
    w: u32,
    h: u32,
    mut f: impl FnMut(usize, usize, [f32; 3]),
) {
    let area = (t[1] - t[0]).perp_dot(t[2] - t[0]);
    if area == 0.0 || !area.is_finite() {
        return;
    }
    let lo = t[0].min(t[1]).min(t[2]);
    let hi = t[0].max(t[1]).max(t[2]);
    let x0 = (lo.x - 0.5).ceil().max(0.0) as usize;
    let y0 = (lo.y - 0.5).ceil().max(0.0) as usize;
    let x1 = (hi.x - 0.5).floor().min(w as f32 - 1.0);
    let y1 = (hi.y - 0.5).floor().min(h as f32 - 1.0);
    if x1 < 0.0 || y1 < 0.0 {
        return;
    }
    for y in y0..=y1 as usize {
        for x in x0..=x1 as usize {
            let c = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let b0 = (t[2] - t[1]).perp_dot(c - t[1]) / area;
            let b1 = (t[0] - t[2]).perp_dot(c - t[2]) / area;
            let b2 = 1.0 - b0 - b1;
            if b0 >= 0.0 && b1 >= 0.0 && b2 >= 0.0 {
                f(x, y, [b0, b1, b2]);
            }
        }
    }
}

/// Texture size and seam dilation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BakeOptions {
    /// Texture width, texels.
    pub width: u32,
    /// Texture height, texels.
    pub height: u32,
    /// How many texel rings past the island borders are filled.
    pub dilate_texels: u32,
}

impl Default for BakeOptions {
    fn default() -> Self {
        Self {
            width: 2048,
            height: 2048,
            dilate_texels: 8,
        }
    }
}

/// Surface density per texel for every channel, in the mesh's UV layout.
#[derive(Clone, Debug, PartialEq)]
pub struct UvBake {
    /// Texture width, texels.
    pub width: u32,
    /// Texture height, texels.
    pub height: u32,
    /// Per channel (name, kg/m² per texel, rows top to bottom).
    pub channels: Vec<(String, Vec<f32>)>,
    /// Whether each texel lies on the surface (true) or in the gutter or background (false).
    pub covered: Vec<bool>,
}

impl UvBake {
    /// The channel `name`'s texels, if baked.
    pub fn channel(&self, name: &str) -> Option<&[f32]> {
        self.channels
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// The bake coloured with `palette` (saturation percentiles over the covered texels).
    pub fn preview(&self, palette: &DirtPalette) -> RgbImage {
        let mut data = Vec::with_capacity(self.covered.len() * 3);
        for c in self.preview_srgb(palette) {
            data.extend_from_slice(&srgb_to_u8(c));
        }
        RgbImage {
            width: self.width,
            height: self.height,
            data,
        }
    }

    /// The colours of [`UvBake::preview`] before quantisation: sRGB 0..1 per texel, rows top
    /// to bottom.
    pub fn preview_srgb(&self, palette: &DirtPalette) -> Vec<Vec3> {
        let none = vec![0.0f32; self.covered.len()];
        let ins = self.channel(&palette.insoluble_channel).unwrap_or(&none);
        let sol = self.channel(&palette.soluble_channel).unwrap_or(&none);
        let on = |v: &[f32]| -> Vec<f64> {
            v.iter()
                .zip(&self.covered)
                .filter(|(_, c)| **c)
                .map(|(&x, _)| f64::from(x))
                .collect()
        };
        let resolved = palette.resolve(&on(ins), &on(sol));
        ins.par_iter()
            .zip(sol)
            .map(|(a, b)| resolved.colour(f64::from(*a), f64::from(*b)))
            .collect()
    }
}

/// Bakes every channel of `field` into `mesh`'s UV layout (kg/m²).
pub fn bake_uv(
    mesh: &TriMesh,
    field: &DirtField,
    options: &BakeOptions,
) -> Result<UvBake, OutputError> {
    let (w, h) = (options.width, options.height);
    if w == 0 || h == 0 || w > crate::MAX_SIDE_PX || h > crate::MAX_SIDE_PX {
        return Err(OutputError::Invalid(format!(
            "texture size {w}x{h} is not within 1..={} texels",
            crate::MAX_SIDE_PX
        )));
    }
    let n = mesh.positions.len();
    let uvs = match &mesh.uvs {
        Some(uvs) if uvs.len() == n => uvs,
        Some(uvs) => {
            return Err(OutputError::Invalid(format!(
                "mesh '{}' has {} UVs for {n} vertices",
                mesh.name,
                uvs.len()
            )));
        }
        None => {
            return Err(OutputError::Invalid(format!(
                "mesh '{}' has no UVs to bake into",
                mesh.name
            )));
        }
    };
    if mesh.triangles.iter().flatten().any(|&i| i as usize >= n) {
        return Err(OutputError::Invalid(format!(
            "mesh '{}': a triangle indexes past the {n} vertices",
            mesh.name
        )));
    }
    let normals = mesh.vertex_normals();

    // 1. Surface point and normal per covered texel.
    let (wu, hu) = (w as usize, h as usize);
    let mut point: Vec<Option<(Vec3, Vec3)>> = vec![None; wu * hu];
    for tri in &mesh.triangles {
        let idx = tri.map(|i| i as usize);
        let t = idx.map(|i| Vec2::new(uvs[i].x * w as f32, (1.0 - uvs[i].y) * h as f32));
        let p = idx.map(|i| mesh.positions[i]);
        let nn = idx.map(|i| normals[i]);
        texel_centres(t, w, h, |x, y, [b0, b1, b2]| {
            let q = b0 * p[0] + b1 * p[1] + b2 * p[2];
            let m = (b0 * nn[0] + b1 * nn[1] + b2 * nn[2]).normalize_or_zero();
            point[y * wu + x] = Some((q, m));
        });
    }
    let covered: Vec<bool> = point.iter().map(Option::is_some).collect();

    // 2. Sample the covered texels, 3. dilate each channel into the gutter.
    let rings = dilation_rings(&covered, wu, hu, options.dilate_texels);
    let channels = field
        .channel_names()
        .into_iter()
        .filter_map(|name| Some((field.volume.channel_index(&name)?, name)))
        .map(|(c, name)| {
            // `c` indexes the store's channels, which hold the area channel as well.
            let mut v: Vec<f32> = point
                .par_iter()
                .map(|pt| pt.map_or(0.0, |(q, m)| surface_density_kg_m2(field, c, q, m) as f32))
                .collect();
            dilate(&mut v, wu, &rings);
            (name, v)
        })
        .collect();
    Ok(UvBake {
        width: w,
        height: h,
        channels,
        covered,
    })
}

/// The texels each ring of gutter dilation fills, with the neighbours (filled before that ring)
/// each averages: ring by ring, `(texel, neighbour bits)` with bit `3 * dy + dx` for the
/// neighbour at `(x + dx - 1, y + dy - 1)`. It depends on the coverage only, so it is worked
/// out once for every channel, and only round the islands' borders.
fn dilation_rings(covered: &[bool], w: usize, h: usize, rings: u32) -> Vec<Vec<(u32, u16)>> {
    let mut filled = covered.to_vec();
    let neighbour_bits = |filled: &[bool], i: usize| -> u16 {
        let (x, y) = (i % w, i / w);
        let mut bits = 0u16;
        for dy in 0..3 {
            for dx in 0..3 {
                let (nx, ny) = ((x + dx).wrapping_sub(1), (y + dy).wrapping_sub(1));
                if nx < w && ny < h && filled[ny * w + nx] {
                    bits |= 1 << (3 * dy + dx);
                }
            }
        }
        bits
    };
    let mut out: Vec<Vec<(u32, u16)>> = Vec::new();
    // The first ring's candidates: every empty texel (a full scan, once).
    let mut candidates: Vec<usize> = (0..w * h).filter(|&i| !filled[i]).collect();
    for _ in 0..rings {
        let ring: Vec<(u32, u16)> = candidates
            .iter()
            .filter(|&&i| !filled[i])
            .map(|&i| (i as u32, neighbour_bits(&filled, i)))
            .filter(|&(_, bits)| bits != 0)
            .collect();
        if ring.is_empty() {
            break;
        }
        for &(i, _) in &ring {
            filled[i as usize] = true;
        }
        // Next ring: the empty neighbours of this one, in texel order.
        candidates = ring
            .iter()
            .flat_map(|&(i, _)| {
                let (x, y) = (i as usize % w, i as usize / w);
                (0..9).filter_map(move |k| {
                    let (nx, ny) = ((x + k % 3).wrapping_sub(1), (y + k / 3).wrapping_sub(1));
                    (nx < w && ny < h).then(|| ny * w + nx)
                })
            })
            .filter(|&j| !filled[j])
            .collect();
        candidates.sort_unstable();
        candidates.dedup();
        out.push(ring);
    }
    out
}

/// Fills the gutter of one channel by `rings` (see [`dilation_rings`]): each texel of a ring
/// takes the mean of its neighbours filled before it, summed in row order.
fn dilate(values: &mut [f32], w: usize, rings: &[Vec<(u32, u16)>]) {
    for ring in rings {
        for &(i, bits) in ring {
            let (x, y) = (i as usize % w, i as usize / w);
            let (mut sum, mut cnt) = (0.0f32, 0u32);
            for k in 0..9 {
                if bits & (1 << k) != 0 {
                    sum += values[(y + k / 3 - 1) * w + (x + k % 3 - 1)];
                    cnt += 1;
                }
            }
            values[i as usize] = sum / cnt as f32;
        }
    }
}

/// Bakes (see [`bake_uv`]) and writes the colour preview to `path` as PNG.
pub fn write_dirt_texture_png(
    path: &Path,
    mesh: &TriMesh,
    field: &DirtField,
    palette: &DirtPalette,
    options: &BakeOptions,
) -> Result<(), OutputError> {
    let bake = bake_uv(mesh, field, options).map_err(|e| e.at(path))?;
    write_png(path, &bake.preview(palette))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample_vertex_dirt;
    use rainstain_dirt::DirtVolume;

    /// The dust the quad carries, kg/m², at x metres.
    fn dust(x: f32) -> f64 {
        0.05 + 0.1 * f64::from(x)
    }

    /// A unit quad in the z = 0.37 plane whose UVs map it onto the left half of the texture;
    /// dust deposited as the dirt models do (amounts at surface points through the stencil).
    fn setup() -> (TriMesh, DirtField) {
        let z = 0.37;
        let mesh = TriMesh {
            name: "quad".into(),
            positions: vec![
                Vec3::new(0.0, 0.0, z),
                Vec3::new(1.0, 0.0, z),
                Vec3::new(1.0, 1.0, z),
                Vec3::new(0.0, 1.0, z),
            ],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            uvs: Some(vec![
                Vec2::ZERO,
                Vec2::new(0.5, 0.0),
                Vec2::new(0.5, 1.0),
                Vec2::new(0.0, 1.0),
            ]),
        };
        let mut vol =
            DirtVolume::covering(Vec3::new(-0.1, -0.1, 0.2), Vec3::new(1.1, 1.1, 0.5), 0.06);
        let c = vol.ensure_channel("insoluble");
        let n = 300;
        let cell = 1.0 / n as f32;
        for i in 0..n {
            for j in 0..n {
                let p = Vec3::new((i as f32 + 0.5) * cell, (j as f32 + 0.5) * cell, z);
                vol.deposit_at(c, p, dust(p.x) * f64::from(cell * cell));
            }
        }
        let field = DirtField::new(vol, &mesh).unwrap();
        (mesh, field)
    }

    #[test]
    fn the_bake_is_in_kg_per_m2_and_agrees_with_the_vertices() {
        let (mesh, field) = setup();
        let opts = BakeOptions {
            width: 128,
            height: 64,
            dilate_texels: 3,
        };
        let bake = bake_uv(&mesh, &field, &opts).unwrap();
        let ins = bake.channel("insoluble").unwrap();
        // Inside the island the texels hold the deposited surface density.
        for x in [3usize, 20, 40, 60] {
            let metres = (x as f32 + 0.5) / 64.0;
            let got = f64::from(ins[32 * 128 + x]);
            assert!(
                (got - dust(metres)).abs() < 0.05 * dust(metres),
                "x {x}: {got}"
            );
        }
        // Texture and vertex samples agree within 5 %: the texel under each corner.
        let at_vertices = sample_vertex_dirt(&field, &mesh);
        for (v, uv) in mesh.uvs.as_ref().unwrap().iter().enumerate() {
            let x = ((uv.x * 128.0) as usize).min(63);
            let y = (((1.0 - uv.y) * 64.0) as usize).min(63);
            let (t, vtx) = (f64::from(ins[y * 128 + x]), at_vertices[0].kg_m2[v]);
            assert!(
                (t - vtx).abs() < 0.05 * vtx,
                "vertex {v}: texture {t}, vertex {vtx}"
            );
        }
        // The gutter is filled a few texels past the island, the rest reads 0.
        assert!(!bake.covered[32 * 128 + 65]);
        assert!(ins[32 * 128 + 65] > 0.1);
        assert_eq!(ins[32 * 128 + 100], 0.0);
        // The preview is darker where there is more dust.
        let img = bake.preview(&DirtPalette::default());
        let lum = |x| {
            img.get(x, 32)
                .unwrap()
                .iter()
                .map(|&c| c as u32)
                .sum::<u32>()
        };
        assert!(lum(3) > lum(60) + 20, "{} {}", lum(3), lum(60));
    }

    /// Gutter dilation by its definition: every ring scans the whole image and fills each empty
    /// texel with the mean of its neighbours filled before the ring.
    fn dilate_by_full_scans(values: &mut [Option<f32>], w: usize, h: usize, rings: u32) {
        for _ in 0..rings {
            let prev = values.to_vec();
            for y in 0..h {
                for x in 0..w {
                    if prev[y * w + x].is_some() {
                        continue;
                    }
                    let (mut sum, mut cnt) = (0.0f32, 0u32);
                    for ny in y.saturating_sub(1)..(y + 2).min(h) {
                        for nx in x.saturating_sub(1)..(x + 2).min(w) {
                            if let Some(c) = prev[ny * w + nx] {
                                sum += c;
                                cnt += 1;
                            }
                        }
                    }
                    if cnt > 0 {
                        values[y * w + x] = Some(sum / cnt as f32);
                    }
                }
            }
        }
    }

    #[test]
    fn dilation_round_the_borders_equals_full_scans() {
        // Two islands (one touching the image edge) with ragged borders and a hole.
        let (w, h) = (40usize, 30usize);
        let covered: Vec<bool> = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as i32, (i / w) as i32);
                let a = (x - 10).pow(2) + (y - 12).pow(2) < 40 + (x * 7 + y * 3) % 11;
                let b = x > 28 && y < 9 && (x + y) % 5 != 0;
                a || b
            })
            .collect();
        let value = |i: usize| ((i * 37) % 101) as f32 * 0.01;
        let mut reference: Vec<Option<f32>> =
            (0..w * h).map(|i| covered[i].then(|| value(i))).collect();
        dilate_by_full_scans(&mut reference, w, h, 5);
        let mut fast: Vec<f32> = (0..w * h)
            .map(|i| if covered[i] { value(i) } else { 0.0 })
            .collect();
        dilate(&mut fast, w, &dilation_rings(&covered, w, h, 5));
        let want: Vec<f32> = reference.iter().map(|v| v.unwrap_or(0.0)).collect();
        assert_eq!(fast, want);
        assert!(want.iter().filter(|&&v| v == 0.0).count() > 100);
    }

    #[test]
    fn masks_read_their_own_channel_when_the_store_holds_the_area_first() {
        // The physics store lists its area channel before the dirt kinds; each mask must still
        // read its own kind (it once read the area channel, 1 kg/m² everywhere).
        let (mesh, field) = setup();
        let v = &field.volume;
        let mut channels: Vec<(String, Vec<f64>)> = v
            .channels()
            .iter()
            .map(|c| (c.name.clone(), c.stored_kg().to_vec()))
            .collect();
        channels.sort_by_key(|(n, _)| n != rainstain_dirt::AREA_CHANNEL);
        assert_eq!(channels[0].0, rainstain_dirt::AREA_CHANNEL);
        let mut vol = DirtVolume::from_parts(
            v.origin,
            v.voxel_size_m,
            v.dims,
            v.bricks().to_vec(),
            channels,
        )
        .unwrap();
        vol.ensure_channel("soluble");
        let with_area = DirtField::new(vol, &mesh).unwrap();
        let opts = BakeOptions {
            width: 128,
            height: 64,
            dilate_texels: 0,
        };
        let bake = bake_uv(&mesh, &with_area, &opts).unwrap();
        let (ins, sol) = (
            bake.channel("insoluble").unwrap(),
            bake.channel("soluble").unwrap(),
        );
        assert!(bake.channel(rainstain_dirt::AREA_CHANNEL).is_none());
        for x in [3usize, 40] {
            let metres = (x as f32 + 0.5) / 64.0;
            let got = f64::from(ins[32 * 128 + x]);
            assert!(
                (got - dust(metres)).abs() < 0.05 * dust(metres),
                "x {x}: {got}"
            );
            assert_eq!(sol[32 * 128 + x], 0.0, "soluble is clean");
        }
    }

    #[test]
    fn mesh_without_uvs_is_an_error() {
        let (mut mesh, field) = setup();
        mesh.uvs = None;
        assert!(bake_uv(&mesh, &field, &BakeOptions::default()).is_err());
    }
}
