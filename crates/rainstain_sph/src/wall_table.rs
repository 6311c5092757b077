//! Flat-wall density and pressure tables (Harada et al. 2007) for the domain box faces.
//!
//! A wall is imagined as particles of the fluid's mass and spacing filling the half-space behind
//! a plane, in layers half a spacing, one and a half spacings, … behind it, so that a fluid
//! lattice resting on the wall continues the wall lattice. For a fluid particle at distance d
//! from the plane their summed contribution depends on d alone and is tabulated once.

use crate::kernels::Kernels;

/// Samples of each table over d in [0, h].
const SAMPLES: usize = 64;

/// Z_rho(d) and Z_press(d) for one spacing and support radius.
#[derive(Clone, Debug, PartialEq)]
pub struct FlatWallTable {
    h: f32,
    /// Σ_wall m W_poly6, kg/m³.
    density: Vec<f32>,
    /// |Σ_wall m ∇W_spiky| (normal component), kg/m⁴.
    pressure: Vec<f32>,
}

impl FlatWallTable {
    /// Builds the tables by summing over an explicit wall lattice.
    pub fn new(spacing: f32, mass: f32, kernels: &Kernels) -> Self {
        let h = kernels.h;
        let n = (h / spacing).ceil() as i32 + 1;
        let mut density = Vec::with_capacity(SAMPLES);
        let mut pressure = Vec::with_capacity(SAMPLES);
        for s in 0..SAMPLES {
            let d = h * s as f32 / (SAMPLES - 1) as f32;
            let (mut rho, mut press) = (0.0f64, 0.0f64);
            for layer in 0..=n {
                let y = d + (layer as f32 + 0.5) * spacing;
                if y >= h {
                    break;
                }
                for i in -n..=n {
                    for k in -n..=n {
                        let (x, z) = (i as f32 * spacing, k as f32 * spacing);
                        let r2 = x * x + y * y + z * z;
                        let r = r2.sqrt();
                        rho += kernels.poly6(r2) as f64;
                        // Normal component of −∇W(x_i − x_j): spiky_grad(r)·y/r.
                        if r > 0.0 {
                            press += (kernels.spiky_grad(r) * y / r) as f64;
                        }
                    }
                }
            }
            density.push(mass * rho as f32);
            pressure.push(mass * press as f32);
        }
        Self {
            h,
            density,
            pressure,
        }
    }

    #[inline]
    fn lookup(&self, table: &[f32], d: f32) -> f32 {
        if d >= self.h {
            return 0.0;
        }
        let t = (d.max(0.0) / self.h) * (SAMPLES - 1) as f32;
        let i = (t as usize).min(SAMPLES - 2);
        let f = t - i as f32;
        table[i] * (1.0 - f) + table[i + 1] * f
    }

    /// Wall density at distance `d` metres, kg/m³ (0 beyond h; d < 0 is read as 0).
    #[inline]
    pub fn density(&self, d: f32) -> f32 {
        self.lookup(&self.density, d)
    }

    /// Wall pressure-gradient factor at distance `d` metres, kg/m⁴: the wall's pressure force
    /// density on a particle is (p_i/ρ_i)·Z_press(d) along the wall normal.
    #[inline]
    pub fn pressure(&self, d: f32) -> f32 {
        self.lookup(&self.pressure, d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::SphParams;

    #[test]
    fn a_particle_on_the_wall_sees_rest_density() {
        // A half lattice above the wall plus the wall table gives the full lattice density.
        let p = SphParams::default();
        let k = p.kernels();
        let s = p.spacing_m;
        let m = p.particle_mass_kg();
        let table = FlatWallTable::new(s, m, &k);
        let n = 4i32;
        let mut fluid = 0.0f32;
        for i in -n..=n {
            for j in 0..=n {
                for l in -n..=n {
                    let r2 = s * s * (i * i + j * j + l * l) as f32;
                    fluid += m * k.poly6(r2);
                }
            }
        }
        let rho = fluid + table.density(0.5 * s);
        assert!(
            (rho - p.rest_density_kg_m3).abs() / p.rest_density_kg_m3 < 0.01,
            "{rho}"
        );
        assert_eq!(table.density(p.support_radius_m), 0.0);
        assert!(table.pressure(0.0) > table.pressure(0.5 * s));
    }
}
