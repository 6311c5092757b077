//! Colour textures for the renderer, sampled bilinearly in linear light.
//!
//! The renderer draws a dirty surface with its UV bake: [`Texture::from_bake`] colours every
//! texel with the palette exactly as the `_dirt_texture.png` preview does (same resolution,
//! same saturation amounts), so a render shows what the files hold, at texture resolution.
//!
//! UV convention: OBJ's, `v = 0` at the bottom row (as [`UvBake`]); texel `(x, y)` has its
//! centre at `u = (x + 0.5) / width`, `v = 1 - (y + 0.5) / height`; lookups outside `[0, 1]²`
//! clamp to the edge texels.
//!
//! Minification: a texture carries a mip pyramid (each level the 2x2 box mean of the one
//! before, in linear light, down to one texel), and [`Texture::sample_footprint`] reads it
//! trilinearly at the level whose texel matches the sample's footprint, so a texture seen
//! from far away averages out instead of aliasing. Where a texel covers more than a sample
//! (magnification), the lookup is plain bilinear on the full-resolution level.

use glam::{Vec2, Vec3};

use crate::image::{srgb_to_linear, srgb_to_linear_rgb};
use crate::{DirtPalette, OutputError, RgbImage, UvBake};
use rayon::prelude::*;

/// An RGB texture held in linear light, rows top to bottom, with its mip pyramid.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    width: u32,
    height: u32,
    linear: Vec<Vec3>,
    /// Mip levels 1, 2, ...: (width, height, texels), each half the one before (rounded down,
    /// at least 1), down to 1x1.
    mips: Vec<(u32, u32, Vec<Vec3>)>,
}

/// The 2x2 box mean of a `w` x `h` level (an odd last row or column is folded into the one
/// before by clamping).
fn half_level(w: u32, h: u32, texels: &[Vec3]) -> (u32, u32, Vec<Vec3>) {
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let at = |x: u32, y: u32| texels[(y.min(h - 1) * w + x.min(w - 1)) as usize];
    let out = (0..nw * nh)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (2 * (i % nw), 2 * (i / nw));
            (at(x, y) + at(x + 1, y) + at(x, y + 1) + at(x + 1, y + 1)) * 0.25
        })
        .collect();
    (nw, nh, out)
}

fn pyramid(w: u32, h: u32, texels: &[Vec3]) -> Vec<(u32, u32, Vec<Vec3>)> {
    let mut mips: Vec<(u32, u32, Vec<Vec3>)> = Vec::new();
    let (mut cw, mut ch) = (w, h);
    while cw > 1 || ch > 1 {
        let next = match mips.last() {
            Some((_, _, t)) => half_level(cw, ch, t),
            None => half_level(cw, ch, texels),
        };
        (cw, ch) = (next.0, next.1);
        mips.push(next);
    }
    mips
}

/// The bilinearly filtered colour of a `w` x `h` level at `uv` (see the module docs).
fn bilinear(w: u32, h: u32, texels: &[Vec3], uv: Vec2) -> Vec3 {
    let x = uv.x * w as f32 - 0.5;
    let y = (1.0 - uv.y) * h as f32 - 0.5;
    if !(x.is_finite() && y.is_finite()) {
        return texels[0];
    }
    let (w, h) = (w as usize, h as usize);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let clamp = |i: f32, n: usize| (i.max(0.0) as usize).min(n - 1);
    let (xa, xb) = (clamp(x0, w), clamp(x0 + 1.0, w));
    let (ya, yb) = (clamp(y0, h), clamp(y0 + 1.0, h));
    let at = |x: usize, y: usize| texels[y * w + x];
    let top = at(xa, ya).lerp(at(xb, ya), fx);
    let bottom = at(xa, yb).lerp(at(xb, yb), fx);
    top.lerp(bottom, fy)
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
        let linear: Vec<Vec3> = srgb.par_iter().map(|&c| srgb_to_linear_rgb(c)).collect();
        Ok(Self {
            mips: pyramid(width, height, &linear),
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
        let linear: Vec<Vec3> = image
            .data
            .par_chunks_exact(3)
            .map(|p| Vec3::new(lut[p[0] as usize], lut[p[1] as usize], lut[p[2] as usize]))
            .collect();
        Ok(Self {
            mips: pyramid(image.width, image.height, &linear),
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

    /// The bilinearly filtered linear-light colour at `uv` (full resolution).
    pub(crate) fn sample(&self, uv: Vec2) -> Vec3 {
        bilinear(self.width, self.height, &self.linear, uv)
    }

    /// The colour at `uv` for a sample whose footprint spans `footprint_texels` texels of the
    /// full-resolution level (the longer of the sample's steps across the screen, in texels):
    /// bilinear at or below one texel, else trilinear between the two mip levels round
    /// `log2(footprint_texels)`.
    pub(crate) fn sample_footprint(&self, uv: Vec2, footprint_texels: f32) -> Vec3 {
        if !(footprint_texels > 1.0) || self.mips.is_empty() {
            return self.sample(uv);
        }
        let lod = footprint_texels.log2().min(self.mips.len() as f32);
        let (k, t) = (lod.floor() as usize, lod.fract());
        let level = |k: usize| match k {
            0 => self.sample(uv),
            _ => {
                let (w, h, texels) = &self.mips[k.min(self.mips.len()) - 1];
                bilinear(*w, *h, texels, uv)
            }
        };
        let a = level(k);
        if t == 0.0 || k >= self.mips.len() {
            return a;
        }
        a.lerp(level(k + 1), t)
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

    #[test]
    fn the_pyramid_halves_to_one_texel_and_keeps_the_mean() {
        // A 6x3 texture: levels 3x1, 1x1.
        let srgb: Vec<Vec3> = (0..18).map(|i| Vec3::splat(i as f32 / 17.0)).collect();
        let t = Texture::from_srgb(6, 3, &srgb).unwrap();
        let sizes: Vec<(u32, u32)> = t.mips.iter().map(|(w, h, _)| (*w, *h)).collect();
        assert_eq!(sizes, vec![(3, 1), (1, 1)]);
        // A footprint of one texel or less reads full resolution; a huge one, the last level.
        let uv = Vec2::new(0.3, 0.6);
        assert_eq!(t.sample_footprint(uv, 0.5), t.sample(uv));
        assert_eq!(t.sample_footprint(uv, 1e6), t.mips[1].2[0]);
        // A 2x2 checker averages to its mean at level 1.
        let c = Texture::from_srgb(2, 2, &[Vec3::ZERO, Vec3::ONE, Vec3::ONE, Vec3::ZERO]).unwrap();
        assert!((c.sample_footprint(uv, 2.0) - Vec3::splat(0.5)).length() < 1e-6);
    }
}
