//! Colour textures for the renderer, sampled bilinearly in linear light.
//!
//! The renderer draws a dirty surface with its UV bake: [`Texture::from_bake`] colours every
//! texel with the palette exactly as the `_dirt_texture.png` preview does (same resolution,
//! same saturation amounts), so a render shows what the files hold, at texture resolution.
//!
//! UV convention: OBJ's, `v = 0` at the bottom row (as [`UvBake`]); texel `(x, y)` has its
//! centre at `u = (x + 0.5) / width`, `v = 1 - (y + 0.5) / height`; lookups outside `[0, 1]²`
//! clamp to the edge texels.

use glam::{Vec2, Vec3};

use crate::image::{srgb_to_linear, srgb_to_linear_rgb};
use crate::{DirtPalette, OutputError, RgbImage, UvBake};
use rayon::prelude::*;

/// An RGB texture held in linear light, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    width: u32,
    height: u32,
    linear: Vec<Vec3>,
}

impl Texture {
    /// A texture from `width * height` sRGB colours (0..1), rows top to bottom.
    pub fn from_srgb(width: u32, height: u32, srgb: &[Vec3]) -> Result<Self, OutputError> {
        if width == 0 || height == 0 || srgb.len() as u64 != u64::from(width) * u64::from(height) {
            return Err(OutputError::Invalid(format!(
                "texture {width}x{height} given {} texels",
                srgb.len()
            )));
        }
        let linear = srgb.par_iter().map(|&c| srgb_to_linear_rgb(c)).collect();
        Ok(Self {
            width,
            height,
            linear,
        })
    }

    /// A texture from an 8-bit sRGB image (such as a [`UvBake::preview`], texel for texel what
    /// its PNG holds).
    pub fn from_image(image: &RgbImage) -> Result<Self, OutputError> {
        if !image.is_consistent() || image.width == 0 || image.height == 0 {
            return Err(OutputError::Invalid(format!(
                "texture image {}x{} holds {} bytes",
                image.width,
                image.height,
                image.data.len()
            )));
        }
        let lut: Vec<f32> = (0..=255u8)
            .map(|b| srgb_to_linear(f32::from(b) / 255.0))
            .collect();
        let linear = image
            .data
            .par_chunks_exact(3)
            .map(|p| Vec3::new(lut[p[0] as usize], lut[p[1] as usize], lut[p[2] as usize]))
            .collect();
        Ok(Self {
            width: image.width,
            height: image.height,
            linear,
        })
    }

    /// The bake coloured with `palette`, texel for texel as [`UvBake::preview`].
    pub fn from_bake(bake: &UvBake, palette: &DirtPalette) -> Result<Self, OutputError> {
        Self::from_srgb(bake.width, bake.height, &bake.preview_srgb(palette))
    }

    /// Width and height, texels.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The bilinearly filtered linear-light colour at `uv`.
    pub(crate) fn sample(&self, uv: Vec2) -> Vec3 {
        let (w, h) = (self.width as usize, self.height as usize);
        let x = uv.x * self.width as f32 - 0.5;
        let y = (1.0 - uv.y) * self.height as f32 - 0.5;
        if !(x.is_finite() && y.is_finite()) {
            return self.linear[0];
        }
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let clamp = |i: f32, n: usize| (i.max(0.0) as usize).min(n - 1);
        let (xa, xb) = (clamp(x0, w), clamp(x0 + 1.0, w));
        let (ya, yb) = (clamp(y0, h), clamp(y0 + 1.0, h));
        let at = |x: usize, y: usize| self.linear[y * w + x];
        let top = at(xa, ya).lerp(at(xb, ya), fx);
        let bottom = at(xa, yb).lerp(at(xb, yb), fx);
        top.lerp(bottom, fy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texel_centres_read_back_and_between_them_is_the_mean() {
        let srgb = [Vec3::ZERO, Vec3::ONE, Vec3::ONE, Vec3::ZERO];
        let t = Texture::from_srgb(2, 2, &srgb).unwrap();
        // Top-left texel (row 0) is at v = 0.75.
        assert_eq!(t.sample(Vec2::new(0.25, 0.75)), Vec3::ZERO);
        assert_eq!(t.sample(Vec2::new(0.75, 0.75)), Vec3::ONE);
        assert!((t.sample(Vec2::new(0.5, 0.5)) - Vec3::splat(0.5)).length() < 1e-6);
        // Outside clamps to the edge.
        assert_eq!(t.sample(Vec2::new(-3.0, 9.0)), Vec3::ZERO);
        assert!(Texture::from_srgb(2, 3, &srgb).is_err());
        // From bytes: the same texture.
        let bytes = RgbImage {
            width: 2,
            height: 2,
            data: vec![0, 0, 0, 255, 255, 255, 255, 255, 255, 0, 0, 0],
        };
        assert_eq!(Texture::from_image(&bytes).unwrap(), t);
    }
}
