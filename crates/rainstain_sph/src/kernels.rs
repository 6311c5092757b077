//! The three smoothing kernels of Müller et al. 2003, with support radius `h` (metres).
//!
//! Written in the normalised distance `q = r / h` so that `h^9` never appears in f32.

use std::f32::consts::PI;

/// Precomputed kernel coefficients for one support radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kernels {
    /// Support radius h, metres.
    pub h: f32,
    /// h², m².
    pub h2: f32,
    inv_h: f32,
    inv_h2: f32,
    poly6: f32,
    spiky_grad: f32,
    visc_lap: f32,
}

impl Kernels {
    /// Kernels with support radius `h` metres (must be positive).
    pub fn new(h: f32) -> Self {
        Self {
            h,
            h2: h * h,
            inv_h: 1.0 / h,
            inv_h2: 1.0 / (h * h),
            poly6: 315.0 / (64.0 * PI * h.powi(3)),
            spiky_grad: 45.0 / (PI * h.powi(4)),
            visc_lap: 45.0 / (PI * h.powi(5)),
        }
    }

    /// W_poly6 for squared distance `r2` (m²): 315/(64 π h⁹) (h² − r²)³, in 1/m³.
    #[inline]
    pub fn poly6(&self, r2: f32) -> f32 {
        if r2 >= self.h2 {
            return 0.0;
        }
        let t = 1.0 - r2 * self.inv_h2;
        self.poly6 * t * t * t
    }

    /// Magnitude factor of ∇W_spiky at distance `r` (m): the gradient is
    /// `-spiky_grad(r) * (x_i - x_j) / r`, i.e. 45/(π h⁶) (h − r)², in 1/m⁴.
    #[inline]
    pub fn spiky_grad(&self, r: f32) -> f32 {
        if r >= self.h {
            return 0.0;
        }
        let t = 1.0 - r * self.inv_h;
        self.spiky_grad * t * t
    }

    /// ∇²W_visc at distance `r` (m): 45/(π h⁶) (h − r), in 1/m⁵.
    #[inline]
    pub fn visc_laplacian(&self, r: f32) -> f32 {
        if r >= self.h {
            return 0.0;
        }
        self.visc_lap * (1.0 - r * self.inv_h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates a radial function over the ball of radius h by the midpoint rule.
    fn integrate_radial(h: f32, f: impl Fn(f32) -> f64) -> f64 {
        let n = 20_000;
        let dr = h as f64 / n as f64;
        (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                4.0 * std::f64::consts::PI * r * r * f(r as f32) * dr
            })
            .sum()
    }

    #[test]
    fn poly6_is_normalised() {
        let k = Kernels::new(0.04);
        let total = integrate_radial(k.h, |r| k.poly6(r * r) as f64);
        assert!((total - 1.0).abs() < 1e-3, "∫W = {total}");
    }

    #[test]
    fn spiky_gradient_matches_spiky_derivative() {
        // W_spiky = 15/(π h⁶)(h − r)³, so |dW/dr| = 45/(π h⁶)(h − r)².
        let h = 0.04f32;
        let k = Kernels::new(h);
        let r = 0.013f32;
        let expected = 45.0 / (PI * h.powi(6)) * (h - r).powi(2);
        assert!((k.spiky_grad(r) - expected).abs() / expected < 1e-5);
        assert_eq!(k.spiky_grad(h), 0.0);
    }

    /// W_spiky(r) = 15/(π h⁶)(h − r)³ (Müller 2003), the kernel whose gradient the code uses.
    fn spiky(h: f64, r: f64) -> f64 {
        if r >= h {
            return 0.0;
        }
        15.0 / (std::f64::consts::PI * h.powi(6)) * (h - r).powi(3)
    }

    /// W_visc(r) = 15/(2π h³)(−r³/(2h³) + r²/h² + h/(2r) − 1), the kernel whose Laplacian the
    /// code uses.
    fn visc(h: f64, r: f64) -> f64 {
        if r >= h {
            return 0.0;
        }
        15.0 / (2.0 * std::f64::consts::PI * h.powi(3))
            * (-r.powi(3) / (2.0 * h.powi(3)) + r * r / (h * h) + h / (2.0 * r) - 1.0)
    }

    #[test]
    fn spiky_and_viscosity_kernels_are_normalised() {
        let h = 0.04f32;
        let spiky_total = integrate_radial(h, |r| spiky(h as f64, r as f64));
        assert!((spiky_total - 1.0).abs() < 1e-3, "∫W_spiky = {spiky_total}");
        let visc_total = integrate_radial(h, |r| visc(h as f64, r as f64));
        assert!((visc_total - 1.0).abs() < 1e-3, "∫W_visc = {visc_total}");
    }

    #[test]
    fn the_coded_spiky_gradient_integrates_to_a_normalised_kernel() {
        // Integrating by parts (W(h) = 0): ∫_ball W dV = ∫_0^h (4π r³ / 3) |dW/dr| dr, so the
        // coded gradient's coefficient alone must give 1.
        let k = Kernels::new(0.04);
        let n = 20_000;
        let dr = k.h as f64 / n as f64;
        let total: f64 = (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * k.spiky_grad(r as f32) as f64 * dr
            })
            .sum();
        assert!(
            (total - 1.0).abs() < 1e-3,
            "∫W_spiky from its gradient = {total}"
        );
    }

    #[test]
    fn spiky_gradient_matches_finite_differences() {
        let h = 0.04f64;
        let k = Kernels::new(h as f32);
        for r in [0.002, 0.01, 0.02, 0.03, 0.039] {
            let e = 1e-6;
            let fd = -(spiky(h, r + e) - spiky(h, r - e)) / (2.0 * e);
            let coded = k.spiky_grad(r as f32) as f64;
            assert!(
                (coded - fd).abs() <= 1e-4 * fd.abs().max(1.0),
                "r = {r}: {coded} vs {fd}"
            );
        }
    }

    #[test]
    fn viscosity_laplacian_matches_finite_differences() {
        // ∇²W = W'' + 2 W' / r for a radial function.
        let h = 0.04f64;
        let k = Kernels::new(h as f32);
        for r in [0.008, 0.015, 0.02, 0.03, 0.038] {
            let e = 1e-5;
            let d1 = (visc(h, r + e) - visc(h, r - e)) / (2.0 * e);
            let d2 = (visc(h, r + e) - 2.0 * visc(h, r) + visc(h, r - e)) / (e * e);
            let fd = d2 + 2.0 * d1 / r;
            let coded = k.visc_laplacian(r as f32) as f64;
            assert!(
                (coded - fd).abs() <= 1e-3 * coded.abs(),
                "r = {r}: {coded} vs {fd}"
            );
        }
    }

    #[test]
    fn viscosity_laplacian_is_positive_inside_support() {
        let k = Kernels::new(0.04);
        assert!(k.visc_laplacian(0.01) > 0.0);
        assert_eq!(k.visc_laplacian(0.05), 0.0);
    }
}
