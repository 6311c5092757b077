//! Captions: an 8x8 bitmap font (the public-domain font8x8 glyphs) drawn at integer scales.

use crate::RgbImage;

/// Glyph cell size, pixels at scale 1.
pub const GLYPH_PX: u32 = 8;

/// The 8x8 glyph of `ch`: 8 rows top to bottom, bit 0 the leftmost pixel. Characters outside
/// printable ASCII (32..=126) are drawn as `?`.
fn glyph(ch: char) -> [u8; 8] {
    let code = ch as u32;
    let code = if (32..=126).contains(&code) {
        code
    } else {
        '?' as u32
    };
    font8x8::legacy::BASIC_LEGACY[code as usize]
}

/// The width and height of `text` drawn at `scale`, pixels (one line).
pub fn text_size(text: &str, scale: u32) -> (u32, u32) {
    let s = scale.max(1);
    (text.chars().count() as u32 * GLYPH_PX * s, GLYPH_PX * s)
}

/// Draws `text` with its top-left corner at `(x, y)`, each font pixel a `scale` x `scale`
/// block; parts outside the image are clipped.
pub fn draw_text(img: &mut RgbImage, x: u32, y: u32, text: &str, scale: u32, rgb: [u8; 3]) {
    let s = scale.max(1);
    for (k, ch) in text.chars().enumerate() {
        let gx = x.saturating_add(k as u32 * GLYPH_PX * s);
        for (row, bits) in glyph(ch).iter().enumerate() {
            for col in 0..8u32 {
                if bits & (1 << col) == 0 {
                    continue;
                }
                for dy in 0..s {
                    for dx in 0..s {
                        img.put(
                            gx.saturating_add(col * s + dx),
                            y.saturating_add(row as u32 * s + dy),
                            rgb,
                        );
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_an_upright_letter() {
        let mut img = RgbImage::filled(8, 8, [255; 3]);
        draw_text(&mut img, 0, 0, "L", 1, [0; 3]);
        // 'L' has a vertical stroke on the left and a bar at the bottom.
        let dark = |x, y| img.get(x, y) == Some([0; 3]);
        assert!((0..6).all(|y| (0..8).any(|x| dark(x, y))));
        let bottom_count = (0..8).filter(|&x| dark(x, 6)).count();
        let top_count = (0..8).filter(|&x| dark(x, 0)).count();
        assert!(bottom_count > top_count);
        assert_eq!(text_size("ab", 2), (32, 16));
        draw_text(&mut img, 7, 7, "\u{e9}x", 3, [0; 3]); // clipped, non-ASCII: no panic
    }
}
