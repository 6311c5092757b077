//! Akinci's cohesion kernel C(r) (Akinci, Akinci & Teschner 2013, eq. 2).

use std::f32::consts::PI;

/// The cohesion spline for support radius h, in 1/m³:
///
/// ```text
///                    ⎧ (h − r)³ r³               h/2 < r ≤ h     (attracts)
/// C(r) = 32/(π h⁹) · ⎨ 2 (h − r)³ r³ − h⁶/64     0 < r ≤ h/2     (repels at short range)
///                    ⎩ 0                          otherwise
/// ```
///
/// It peaks at r = h/2 (1/(2π h³)), is negative below r ≈ 0.23 h so that close particles push
/// apart instead of clustering, and is zero at h.
#[derive(Clone, Copy, Debug)]
pub struct CohesionKernel {
    h: f32,
    scale: f32,
    h6_64: f32,
}

impl CohesionKernel {
    /// The kernel for support radius `h` metres (> 0).
    pub fn new(h: f32) -> Self {
        Self {
            h,
            scale: 32.0 / (PI * h.powi(9)),
            h6_64: h.powi(6) / 64.0,
        }
    }

    /// C(r), 1/m³.
    #[inline]
    pub fn value(&self, r: f32) -> f32 {
        if r <= 0.0 || r > self.h {
            return 0.0;
        }
        let t = (self.h - r) * r;
        let t3 = t * t * t;
        if 2.0 * r > self.h {
            self.scale * t3
        } else {
            self.scale * (2.0 * t3 - self.h6_64)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attracts_at_mid_range_repels_close_and_vanishes_at_h() {
        let h = 0.02;
        let c = CohesionKernel::new(h);
        let peak = c.value(0.5 * h);
        assert!((peak - 1.0 / (2.0 * PI * h * h * h)).abs() < 1e-3 * peak);
        assert!(c.value(0.1 * h) < 0.0);
        assert!(c.value(0.3 * h) > 0.0);
        assert_eq!(c.value(h), 0.0);
        assert_eq!(c.value(1.01 * h), 0.0);
        // Continuous at h/2.
        assert!((c.value(0.5 * h - 1e-6) - c.value(0.5 * h + 1e-6)).abs() < 1e-3 * peak);
    }
}
