//! Baking dirt into a texture in the mesh's UV layout.
//!
//! Each triangle is rasterised in UV space; for every texel whose centre it covers, the 3-D
//! surface point is interpolated from the triangle's corners and the volume is sampled there
//! (dirt lives at the surface, as for per-vertex sampling), then coloured with the
//! [`DirtPalette`]. Texels just outside the islands are then filled from their neighbours for
//! a few rings ("dilation"), so bilinear filtering and mip-mapping at UV seams do not pull in
//! the background. Remaining texels get the palette's clean colour.
//!
//! UV convention: OBJ's, `v = 0` at the *bottom* of the image (texel row `height - 1`).

use std::path::Path;

use glam::{Vec2, Vec3};
use rainstain_dirt::DirtVolume;
use rainstain_mesh::TriMesh;

use crate::image::srgb_to_u8;
use crate::sampling::{sample_points, validate_volume};
use crate::{DirtPalette, OutputError, RgbImage, write_png};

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
            width: 1024,
            height: 1024,
            dilate_texels: 4,
        }
    }
}

/// Bakes `volume` onto `mesh`'s UV layout, coloured with `palette`.
pub fn bake_dirt_texture(
    mesh: &TriMesh,
    volume: &DirtVolume,
    palette: &DirtPalette,
    options: &BakeOptions,
) -> Result<RgbImage, OutputError> {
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
    validate_volume(volume).map_err(OutputError::Invalid)?;

    // 1. Surface point per covered texel.
    let (wu, hu) = (w as usize, h as usize);
    let mut point: Vec<Option<Vec3>> = vec![None; wu * hu];
    for tri in &mesh.triangles {
        let idx = tri.map(|i| i as usize);
        let t = idx.map(|i| Vec2::new(uvs[i].x * w as f32, (1.0 - uvs[i].y) * h as f32));
        let p = idx.map(|i| mesh.positions[i]);
        let area = (t[1] - t[0]).perp_dot(t[2] - t[0]);
        if area == 0.0 || !area.is_finite() {
            continue;
        }
        let lo = t[0].min(t[1]).min(t[2]);
        let hi = t[0].max(t[1]).max(t[2]);
        let x0 = (lo.x - 0.5).ceil().max(0.0) as usize;
        let y0 = (lo.y - 0.5).ceil().max(0.0) as usize;
        let x1 = ((hi.x - 0.5).floor()).min(w as f32 - 1.0);
        let y1 = ((hi.y - 0.5).floor()).min(h as f32 - 1.0);
        if x1 < 0.0 || y1 < 0.0 {
            continue;
        }
        for y in y0..=y1 as usize {
            for x in x0..=x1 as usize {
                let c = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let b0 = (t[2] - t[1]).perp_dot(c - t[1]) / area;
                let b1 = (t[0] - t[2]).perp_dot(c - t[2]) / area;
                let b2 = 1.0 - b0 - b1;
                if b0 >= 0.0 && b1 >= 0.0 && b2 >= 0.0 {
                    point[y * wu + x] = Some(b0 * p[0] + b1 * p[1] + b2 * p[2]);
                }
            }
        }
    }

    // 2. Sample and colour the covered texels.
    let covered: Vec<usize> = (0..point.len()).filter(|&i| point[i].is_some()).collect();
    let pts: Vec<Vec3> = covered.iter().filter_map(|&i| point[i]).collect();
    let channel = |name: &str| {
        volume
            .channel_index(name)
            .map(|c| sample_points(volume, c, &pts))
            .unwrap_or_else(|| vec![0.0; pts.len()])
    };
    let ins = channel(&palette.insoluble_channel);
    let sol = channel(&palette.soluble_channel);
    let resolved = palette.resolve(&ins, &sol);
    let mut colour: Vec<Option<Vec3>> = vec![None; wu * hu];
    for (k, &i) in covered.iter().enumerate() {
        colour[i] = Some(resolved.colour(ins[k], sol[k]));
    }

    // 3. Dilate: each ring averages the already-filled 8-neighbours (in a fixed order, so
    //    the result is deterministic).
    for _ in 0..options.dilate_texels {
        let prev = colour.clone();
        let mut changed = false;
        for y in 0..hu {
            for x in 0..wu {
                if prev[y * wu + x].is_some() {
                    continue;
                }
                let (mut sum, mut cnt) = (Vec3::ZERO, 0u32);
                for dy in -1i64..=1 {
                    for dx in -1i64..=1 {
                        let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                        if nx < 0 || ny < 0 || nx >= wu as i64 || ny >= hu as i64 {
                            continue;
                        }
                        if let Some(c) = prev[ny as usize * wu + nx as usize] {
                            sum += c;
                            cnt += 1;
                        }
                    }
                }
                if cnt > 0 {
                    colour[y * wu + x] = Some(sum / cnt as f32);
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }

    let clean = Vec3::from(palette.clean);
    let mut data = Vec::with_capacity(wu * hu * 3);
    for c in colour {
        data.extend_from_slice(&srgb_to_u8(c.unwrap_or(clean)));
    }
    Ok(RgbImage {
        width: w,
        height: h,
        data,
    })
}

/// Bakes (see [`bake_dirt_texture`]) and writes the texture to `path` as PNG.
pub fn write_dirt_texture_png(
    path: &Path,
    mesh: &TriMesh,
    volume: &DirtVolume,
    palette: &DirtPalette,
    options: &BakeOptions,
) -> Result<(), OutputError> {
    let img = bake_dirt_texture(mesh, volume, palette, options).map_err(|e| e.at(path))?;
    write_png(path, &img)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Saturation;

    /// A unit quad in the z = 0 plane whose UVs equal its x, y; dirt grows with x.
    fn setup() -> (TriMesh, DirtVolume) {
        let mesh = TriMesh {
            name: "quad".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            uvs: Some(vec![
                Vec2::ZERO,
                Vec2::new(0.5, 0.0),
                Vec2::new(0.5, 1.0),
                Vec2::new(0.0, 1.0),
            ]),
        };
        let mut vol =
            DirtVolume::covering(Vec3::new(0.0, 0.0, -0.1), Vec3::new(1.0, 1.0, 0.1), 0.1);
        let c = vol.ensure_channel("insoluble");
        for k in 0..vol.dims.z {
            for j in 0..vol.dims.y {
                for i in 0..vol.dims.x {
                    let idx = vol.index(i, j, k);
                    vol.channels[c].amount_kg[idx] = vol.voxel_centre(i, j, k).x as f64;
                }
            }
        }
        (mesh, vol)
    }

    #[test]
    fn bakes_a_gradient_into_the_left_half() {
        let (mesh, vol) = setup();
        let palette = DirtPalette {
            insoluble_saturation: Saturation::AmountKg(1.0),
            ..Default::default()
        };
        let opts = BakeOptions {
            width: 64,
            height: 32,
            dilate_texels: 2,
        };
        let img = bake_dirt_texture(&mesh, &vol, &palette, &opts).unwrap();
        assert_eq!((img.width, img.height), (64, 32));
        let lum = |x, y| {
            let p = img.get(x, y).unwrap();
            p[0] as u32 + p[1] as u32 + p[2] as u32
        };
        // The quad occupies u in [0, 0.5]: x = 0 (clean) is lighter than x = 1 (dirty).
        assert!(
            lum(2, 16) > lum(29, 16) + 30,
            "{} {}",
            lum(2, 16),
            lum(29, 16)
        );
        // Dilation fills one or two texels past the island edge with island colours ...
        let clean = srgb_to_u8(Vec3::from(palette.clean));
        assert_ne!(img.get(33, 16).unwrap(), clean);
        assert!(lum(33, 16) < lum(2, 16));
        // ... and far outside is the clean colour.
        assert_eq!(img.get(60, 16).unwrap(), clean);
    }

    #[test]
    fn mesh_without_uvs_is_an_error() {
        let (mut mesh, vol) = setup();
        mesh.uvs = None;
        assert!(
            bake_dirt_texture(
                &mesh,
                &vol,
                &DirtPalette::default(),
                &BakeOptions::default()
            )
            .is_err()
        );
    }
}
