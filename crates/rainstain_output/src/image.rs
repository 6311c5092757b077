//! A plain 8-bit RGB image, the renderer's output and the PNG writer's input.

/// An 8-bit sRGB image, rows top to bottom, 3 bytes per pixel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbImage {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// `width * height * 3` bytes: row-major, top row first, R G B.
    pub data: Vec<u8>,
}

impl RgbImage {
    /// An image filled with one colour.
    pub fn filled(width: u32, height: u32, rgb: [u8; 3]) -> Self {
        let n = width as usize * height as usize;
        let mut data = Vec::with_capacity(n * 3);
        for _ in 0..n {
            data.extend_from_slice(&rgb);
        }
        Self {
            width,
            height,
            data,
        }
    }

    /// The pixel at `(x, y)` (y down), or `None` outside the image.
    pub fn get(&self, x: u32, y: u32) -> Option<[u8; 3]> {
        let i = self.offset(x, y)?;
        Some([self.data[i], self.data[i + 1], self.data[i + 2]])
    }

    /// Sets the pixel at `(x, y)`; ignored outside the image (so that text and tiles may be
    /// clipped at the edges without checks at every call site).
    pub fn put(&mut self, x: u32, y: u32, rgb: [u8; 3]) {
        if let Some(i) = self.offset(x, y) {
            self.data[i..i + 3].copy_from_slice(&rgb);
        }
    }

    /// Copies `src` with its top-left corner at `(x, y)`, clipped to this image.
    pub fn blit(&mut self, src: &RgbImage, x: u32, y: u32) {
        if x >= self.width || y >= self.height {
            return;
        }
        let w = src.width.min(self.width - x) as usize;
        for row in 0..src.height.min(self.height - y) {
            let s = (row as usize * src.width as usize) * 3;
            let d = (((y + row) as usize) * self.width as usize + x as usize) * 3;
            self.data[d..d + w * 3].copy_from_slice(&src.data[s..s + w * 3]);
        }
    }

    /// True if `data` has exactly `width * height * 3` bytes.
    pub fn is_consistent(&self) -> bool {
        self.data.len() as u128 == self.width as u128 * self.height as u128 * 3
    }

    fn offset(&self, x: u32, y: u32) -> Option<usize> {
        (x < self.width && y < self.height && self.is_consistent())
            .then(|| (y as usize * self.width as usize + x as usize) * 3)
    }
}

/// sRGB-encoded 0..1 to linear light (the exact piecewise sRGB curve).
pub(crate) fn srgb_to_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// An sRGB-encoded 0..1 colour to linear light, per channel.
pub(crate) fn srgb_to_linear_rgb(c: glam::Vec3) -> glam::Vec3 {
    glam::Vec3::new(
        srgb_to_linear(c.x),
        srgb_to_linear(c.y),
        srgb_to_linear(c.z),
    )
}

/// Linear light to an sRGB-encoded byte.
pub(crate) fn linear_to_srgb_u8(c: f32) -> u8 {
    let c = if c.is_finite() {
        c.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

/// An sRGB 0..1 colour to bytes.
pub(crate) fn srgb_to_u8(c: glam::Vec3) -> [u8; 3] {
    let q = |v: f32| {
        if v.is_finite() {
            (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
        } else {
            0
        }
    };
    [q(c.x), q(c.y), q(c.z)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trip() {
        for b in [0u8, 1, 10, 100, 128, 200, 255] {
            let l = srgb_to_linear(b as f32 / 255.0);
            assert_eq!(linear_to_srgb_u8(l), b);
        }
    }

    #[test]
    fn blit_clips() {
        let mut a = RgbImage::filled(4, 4, [0; 3]);
        let b = RgbImage::filled(3, 3, [9; 3]);
        a.blit(&b, 2, 2);
        assert_eq!(a.get(3, 3), Some([9; 3]));
        assert_eq!(a.get(1, 1), Some([0; 3]));
        a.put(10, 10, [1; 3]);
    }
}
