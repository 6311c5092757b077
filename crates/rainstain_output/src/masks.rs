//! Linear dirt masks in UV space: 16-bit greyscale PNG, OpenEXR, and the sidecar that says
//! what the values mean.
//!
//! The PNG holds `round(65535 · clamp(kg_m2 / full_scale_kg_m2, 0, 1))` with a gAMA chunk of
//! 1.0 (linear data, not a colour); `full_scale_kg_m2` is the largest density on the surface
//! (so nothing clips), rounded up to two significant digits and stated in the sidecar. The
//! EXR holds the surface density itself, kg/m², as 32-bit floats in its channel `Y`. Rows
//! run top to bottom; the texture's bottom row is UV `v = 0` (OBJ's convention).

use std::io::Cursor;

use serde::Serialize;

use crate::{OutputError, UvBake};

/// What a channel's mask files hold (written as the sidecar JSON).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MaskMapping {
    /// The dirt channel.
    pub channel: String,
    /// The surface density a PNG value of 65535 stands for, kg/m².
    pub full_scale_kg_m2: f64,
    /// How a PNG value maps to kg/m², in words.
    pub png: String,
    /// What the EXR holds, in words.
    pub exr: String,
    /// The largest density on the surface (covered texels), kg/m².
    pub max_kg_m2: f64,
    /// The mean density over the covered texels, kg/m².
    pub mean_kg_m2: f64,
}

/// The full scale for `values`: their maximum rounded up to two significant digits (1 when
/// there is no dirt, so the mapping is always defined).
fn full_scale(max: f64) -> f64 {
    if !(max.is_finite() && max > 0.0) {
        return 1.0;
    }
    let e = 10f64.powf(max.log10().floor() - 1.0);
    (max / e).ceil() * e
}

/// The mapping for `channel` of `bake` (see the module docs).
pub fn mask_mapping(bake: &UvBake, channel: &str) -> Option<MaskMapping> {
    let v = bake.channel(channel)?;
    let covered: Vec<f64> = v
        .iter()
        .zip(&bake.covered)
        .filter(|(_, c)| **c)
        .map(|(&x, _)| f64::from(x))
        .collect();
    let max = covered.iter().copied().fold(0.0, f64::max);
    let mean = covered.iter().sum::<f64>() / covered.len().max(1) as f64;
    let s = full_scale(max);
    Some(MaskMapping {
        channel: channel.to_string(),
        full_scale_kg_m2: s,
        png: format!("kg_m2 = value / 65535 * {s} (16-bit greyscale, linear)"),
        exr: "channel Y = kg_m2 (32-bit float)".into(),
        max_kg_m2: max,
        mean_kg_m2: mean,
    })
}

/// The 16-bit linear greyscale PNG of `channel`, mapped with `mapping`.
pub fn encode_mask_png(bake: &UvBake, mapping: &MaskMapping) -> Result<Vec<u8>, OutputError> {
    let v = bake
        .channel(&mapping.channel)
        .ok_or_else(|| OutputError::Invalid(format!("no channel '{}'", mapping.channel)))?;
    let mut data = Vec::with_capacity(v.len() * 2);
    for &x in v {
        let t = (f64::from(x) / mapping.full_scale_kg_m2).clamp(0.0, 1.0);
        let t = if t.is_finite() { t } else { 0.0 };
        // PNG samples are big-endian.
        data.extend_from_slice(&((t * 65535.0).round() as u16).to_be_bytes());
    }
    let mut out = Vec::new();
    let err = |e: png::EncodingError| OutputError::Invalid(format!("mask PNG: {e}"));
    {
        let mut enc = png::Encoder::new(&mut out, bake.width, bake.height);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Sixteen);
        enc.set_source_gamma(png::ScaledFloat::new(1.0));
        enc.set_compression(png::Compression::High);
        let mut w = enc.write_header().map_err(err)?;
        w.write_image_data(&data).map_err(err)?;
        w.finish().map_err(err)?;
    }
    Ok(out)
}

/// The OpenEXR of `channel` (kg/m² in channel `Y`).
pub fn encode_mask_exr(bake: &UvBake, channel: &str) -> Result<Vec<u8>, OutputError> {
    use exr::prelude::*;
    let v = bake
        .channel(channel)
        .ok_or_else(|| OutputError::Invalid(format!("no channel '{channel}'")))?;
    let w = bake.width as usize;
    let pixels = SpecificChannels::build()
        .with_channel("Y")
        .with_pixel_fn(|p: Vec2<usize>| (v[p.y() * w + p.x()],));
    // ZIP: lossless and several times smaller than the default run-length coding here.
    let image = Image::from_layer(Layer::new(
        (w, bake.height as usize),
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        pixels,
    ));
    let mut out = Cursor::new(Vec::new());
    image
        .write()
        .to_buffered(&mut out)
        .map_err(|e| OutputError::Invalid(format!("mask EXR: {e}")))?;
    Ok(out.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bake() -> UvBake {
        UvBake {
            width: 4,
            height: 2,
            channels: vec![(
                "insoluble".into(),
                vec![0.0, 0.01, 0.02, 0.047, 0.5, 0.0, 0.0, 0.0],
            )],
            covered: vec![true, true, true, true, false, false, false, false],
        }
    }

    #[test]
    fn the_png_is_linear_16_bit_and_the_sidecar_says_how() {
        let b = bake();
        let m = mask_mapping(&b, "insoluble").unwrap();
        assert!(
            (m.full_scale_kg_m2 - 0.047).abs() < 1e-12,
            "{}",
            m.full_scale_kg_m2
        );
        assert!((m.max_kg_m2 - 0.047).abs() < 1e-7);
        let png = encode_mask_png(&b, &m).unwrap();
        let mut dec = png::Decoder::new(Cursor::new(png)).read_info().unwrap();
        let info = dec.info().clone();
        assert_eq!(info.bit_depth, png::BitDepth::Sixteen);
        assert_eq!(info.color_type, png::ColorType::Grayscale);
        let mut buf = vec![0; dec.output_buffer_size().unwrap()];
        dec.next_frame(&mut buf).unwrap();
        let at = |i: usize| u16::from_be_bytes([buf[2 * i], buf[2 * i + 1]]);
        assert_eq!(at(0), 0);
        let back = f64::from(at(1)) / 65535.0 * m.full_scale_kg_m2;
        assert!((back - 0.01).abs() < 1e-6, "{back}");
        assert_eq!(at(3), 65535);
        assert_eq!(at(4), 65535, "the gutter clips, the surface never does");
    }

    #[test]
    fn the_exr_holds_kg_per_m2() {
        let b = bake();
        let bytes = encode_mask_exr(&b, "insoluble").unwrap();
        use exr::prelude::*;
        let img = read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .first_valid_layer()
            .all_attributes()
            .from_buffered(Cursor::new(bytes))
            .unwrap();
        let layer = img.layer_data;
        assert_eq!(layer.size, Vec2(4, 2));
        let y = &layer.channel_data.list[0];
        assert_eq!(y.name, Text::from("Y"));
        let FlatSamples::F32(s) = &y.sample_data else {
            panic!("not f32")
        };
        assert_eq!(s[3], 0.047);
    }
}
