//! PNG files (RGB8) and side-by-side comparison sheets with captions.

use std::io::Write;
use std::path::Path;

use crate::font::{draw_text, text_size};
use crate::{OutputError, RgbImage};

/// Encodes `img` as an 8-bit RGB PNG in memory.
pub fn encode_png(img: &RgbImage) -> Result<Vec<u8>, OutputError> {
    let mut bytes = Vec::new();
    encode_into(img, &mut bytes).map_err(OutputError::Invalid)?;
    Ok(bytes)
}

/// Writes `img` to `path` as an 8-bit RGB PNG, atomically.
pub fn write_png(path: &Path, img: &RgbImage) -> Result<(), OutputError> {
    // Encode first: an encoding error then never touches the file system.
    let bytes = encode_png(img).map_err(|e| match e {
        OutputError::Invalid(message) => OutputError::Png {
            path: path.to_path_buf(),
            message,
        },
        other => other,
    })?;
    crate::write_atomically(path, &bytes)
}

fn encode_into<W: Write>(img: &RgbImage, w: W) -> Result<(), String> {
    if img.width == 0 || img.height == 0 || !img.is_consistent() {
        return Err(format!(
            "image {}x{} with {} bytes is not a valid RGB8 image",
            img.width,
            img.height,
            img.data.len()
        ));
    }
    let mut enc = png::Encoder::new(w, img.width, img.height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    // The renderer's bytes are sRGB-encoded; say so, so that viewers do not guess.
    enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    enc.set_compression(png::Compression::High);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer
        .write_image_data(&img.data)
        .map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())
}

/// Layout of a comparison sheet.
#[derive(Clone, Debug, PartialEq)]
pub struct SheetStyle {
    /// Space around and between tiles, pixels.
    pub padding_px: u32,
    /// Font scale (each font pixel becomes `scale` x `scale` pixels; 0 picks 1 or 2 by tile
    /// width).
    pub font_scale: u32,
    /// Sheet background.
    pub background: [u8; 3],
    /// Caption colour.
    pub text: [u8; 3],
}

impl Default for SheetStyle {
    fn default() -> Self {
        Self {
            padding_px: 8,
            font_scale: 0,
            background: [255, 255, 255],
            text: [20, 20, 20],
        }
    }
}

/// Puts `tiles` side by side in one row, each with its caption centred under it (for example
/// `"k_w = 100"`). Tiles of different sizes are top-aligned in cells of the largest size.
/// Captions wider than their cell are clipped.
pub fn comparison_sheet(tiles: &[(&RgbImage, &str)], style: &SheetStyle) -> RgbImage {
    let cell_w = tiles.iter().map(|(t, _)| t.width).max().unwrap_or(0);
    let cell_h = tiles.iter().map(|(t, _)| t.height).max().unwrap_or(0);
    let scale = match style.font_scale {
        0 if cell_w >= 384 => 2,
        0 => 1,
        s => s,
    };
    let (_, text_h) = text_size("", scale);
    let pad = style.padding_px;
    let n = tiles.len() as u32;
    let width = (pad + n * (cell_w + pad)).max(1);
    let height = pad + cell_h + pad + text_h + pad;
    let mut sheet = RgbImage::filled(width, height, style.background);
    for (k, (tile, caption)) in tiles.iter().enumerate() {
        let x = pad + k as u32 * (cell_w + pad);
        if tile.is_consistent() {
            sheet.blit(tile, x + (cell_w - tile.width) / 2, pad);
        }
        let (tw, _) = text_size(caption, scale);
        let tx = x + cell_w.saturating_sub(tw) / 2;
        draw_text(
            &mut sheet,
            tx,
            pad + cell_h + pad,
            caption,
            scale,
            style.text,
        );
    }
    sheet
}

/// Builds a [`comparison_sheet`] and writes it to `path` as PNG.
pub fn write_comparison_png(
    path: &Path,
    tiles: &[(&RgbImage, &str)],
    style: &SheetStyle,
) -> Result<(), OutputError> {
    write_png(path, &comparison_sheet(tiles, style))
}

/// Writes `img` through an already open writer (for callers composing their own
/// [`atomic_write`](crate::atomic_write)).
pub fn write_png_to<W: Write>(path: &Path, img: &RgbImage, w: W) -> Result<(), OutputError> {
    encode_into(img, w).map_err(|message| OutputError::Png {
        path: path.to_path_buf(),
        message,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode(bytes: &[u8]) -> (png::OutputInfo, Vec<u8>) {
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        (info, buf)
    }

    #[test]
    fn png_decodes_with_right_size_and_pixels() {
        let mut img = RgbImage::filled(5, 3, [10, 20, 30]);
        img.put(4, 2, [200, 100, 50]);
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.png");
        write_png(&p, &img).unwrap();
        let (info, buf) = decode(&std::fs::read(&p).unwrap());
        assert_eq!((info.width, info.height), (5, 3));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(buf, img.data);
    }

    #[test]
    fn bad_image_is_an_error_naming_the_file() {
        let img = RgbImage {
            width: 4,
            height: 4,
            data: vec![0; 5],
        };
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bad.png");
        let e = write_png(&p, &img).unwrap_err();
        assert!(e.to_string().contains("bad.png"));
        assert!(!p.exists());
    }

    #[test]
    fn sheet_layout() {
        let a = RgbImage::filled(40, 30, [255, 0, 0]);
        let b = RgbImage::filled(40, 30, [0, 0, 255]);
        let style = SheetStyle::default();
        let s = comparison_sheet(&[(&a, "k_w = 1"), (&b, "k_w = 100")], &style);
        assert_eq!(s.width, 8 + 2 * 48);
        assert_eq!(s.height, 8 + 30 + 8 + 8 + 8);
        assert_eq!(s.get(8, 8), Some([255, 0, 0]));
        assert_eq!(s.get(56, 8), Some([0, 0, 255]));
        // Some caption pixels under each tile.
        let dark_under =
            |x0: u32| (x0..x0 + 40).any(|x| (46..54).any(|y| s.get(x, y) == Some(style.text)));
        assert!(dark_under(8) && dark_under(56));
        let (info, _) = decode(&encode_png(&s).unwrap());
        assert_eq!((info.width, info.height), (s.width, s.height));
    }
}
