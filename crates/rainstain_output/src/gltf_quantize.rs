//! Vertex data in `KHR_mesh_quantization`'s integer forms, for [`GlbOptions::quantized`].
//!
//! Positions become unsigned 16-bit integers on a uniform grid over the mesh's box (the node
//! carries the grid's origin and step, uniform so that normals need no correction), normals
//! signed 16-bit normalized, UVs in 0..1 unsigned 16-bit normalized. Each element is padded to
//! a multiple of 4 bytes, as glTF requires of vertex attributes. The rounding is a line each,
//! so it is written here rather than taken from meshoptimizer's C++ through FFI.
//!
//! [`GlbOptions::quantized`]: crate::GlbOptions::quantized

use glam::{Vec2, Vec3};

/// Positions as 16-bit integers: the bytes (8 per vertex: x, y, z, padding), the accessor's
/// integer `min` and `max`, and the node's translation and uniform scale (metres per step).
pub(crate) struct QuantizedPositions {
    pub bytes: Vec<u8>,
    pub min: [u16; 3],
    pub max: [u16; 3],
    pub translation: Vec3,
    pub scale: f32,
}

/// Bytes per quantized position or normal element (three 16-bit values and 2 bytes padding).
pub(crate) const STRIDE_3X16: usize = 8;

/// The positions on a 16-bit grid over `[lo, hi]`; the error is at most half a step,
/// `(hi - lo).max_element() / 65535 / 2` (0.013 mm on a 1.7 m facade).
pub(crate) fn positions(p: &[Vec3], lo: Vec3, hi: Vec3) -> QuantizedPositions {
    let extent = (hi - lo).max_element();
    let scale = if extent > 0.0 { extent / 65535.0 } else { 1.0 };
    let mut out = QuantizedPositions {
        bytes: Vec::with_capacity(p.len() * STRIDE_3X16),
        min: [u16::MAX; 3],
        max: [0; 3],
        translation: lo,
        scale,
    };
    for v in p {
        let q = ((*v - lo) / scale)
            .round()
            .clamp(Vec3::ZERO, Vec3::splat(65535.0))
            .to_array()
            .map(|x| x as u16);
        for k in 0..3 {
            out.min[k] = out.min[k].min(q[k]);
            out.max[k] = out.max[k].max(q[k]);
            out.bytes.extend_from_slice(&q[k].to_le_bytes());
        }
        out.bytes.extend_from_slice(&[0, 0]);
    }
    out
}

/// Unit normals as signed 16-bit normalized values (8 bytes each, padded).
pub(crate) fn normals(n: &[Vec3]) -> Vec<u8> {
    let mut out = Vec::with_capacity(n.len() * STRIDE_3X16);
    for v in n {
        for x in v.to_array() {
            out.extend_from_slice(&((x.clamp(-1.0, 1.0) * 32767.0).round() as i16).to_le_bytes());
        }
        out.extend_from_slice(&[0, 0]);
    }
    out
}

/// glTF UVs (top-left origin) as unsigned 16-bit normalized values, or `None` when one lies
/// outside 0..1 (a tiling UV layout keeps floats).
pub(crate) fn uvs(uv: &[Vec2]) -> Option<Vec<u8>> {
    if !uv
        .iter()
        .all(|t| (0.0..=1.0).contains(&t.x) && (0.0..=1.0).contains(&t.y))
    {
        return None;
    }
    Some(
        uv.iter()
            .flat_map(|t| [t.x, t.y])
            .flat_map(|x| ((x * 65535.0).round() as u16).to_le_bytes())
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_come_back_within_half_a_step() {
        let p = [
            Vec3::new(-0.67, 0.0, 0.1),
            Vec3::new(0.67, 1.7, -0.2),
            Vec3::new(0.1, 0.3, 0.0),
        ];
        let (lo, hi) = (Vec3::new(-0.67, 0.0, -0.2), Vec3::new(0.67, 1.7, 0.1));
        let q = positions(&p, lo, hi);
        assert_eq!(q.bytes.len(), 3 * STRIDE_3X16);
        for (i, v) in p.iter().enumerate() {
            let e = &q.bytes[i * 8..i * 8 + 6];
            let back = Vec3::new(
                u16::from_le_bytes([e[0], e[1]]) as f32,
                u16::from_le_bytes([e[2], e[3]]) as f32,
                u16::from_le_bytes([e[4], e[5]]) as f32,
            ) * q.scale
                + q.translation;
            assert!(
                (back - *v).abs().max_element() <= 0.51 * q.scale,
                "{back} vs {v}"
            );
        }
        assert_eq!(q.max[1], 65535);
        assert_eq!(q.min, [0, 0, 0]);
    }

    #[test]
    fn normals_and_uvs_round_trip_and_tiling_uvs_stay_float() {
        let n = normals(&[Vec3::new(0.6, -0.8, 0.0)]);
        let x = i16::from_le_bytes([n[0], n[1]]) as f32 / 32767.0;
        let y = i16::from_le_bytes([n[2], n[3]]) as f32 / 32767.0;
        assert!((x - 0.6).abs() < 2e-5 && (y + 0.8).abs() < 2e-5);
        let u = uvs(&[Vec2::new(0.25, 1.0)]).unwrap();
        assert_eq!(u16::from_le_bytes([u[2], u[3]]), 65535);
        assert!(uvs(&[Vec2::new(1.5, 0.0)]).is_none());
    }
}
