//! Harada's wall weight functions: the summed effect of a flat wall of particles, as 1-D tables
//! of the distance to the wall.
//!
//! The wall is a cubic lattice of particles of the fluid's mass and spacing `s` filling the
//! half-space behind the plane, in layers at depths `s/2, 3s/2, …`, so that a fluid lattice at
//! heights `s/2, 3s/2, …` above the plane continues it seamlessly (the SDF's zero is the wall
//! surface, half a spacing from the first layer of either side). For a fluid particle at height
//! `d` the sums are averaged over a `LATERAL × LATERAL` grid of lateral offsets of the particle
//! within one lattice cell, so the tables do not depend on where the particle is along the wall
//! (a real wall is not a lattice aligned with the fluid). Sums are in f64.
//!
//! Tables: `n` samples at `d_k = k h / (n − 1)`, linear interpolation between them; `d < 0`
//! (inside the object) reads as `d = 0`, `d ≥ h` as zero.

use crate::kernels::Kernels;
use crate::params::SphParams;
use bevy_ecs::resource::Resource;

/// Lateral offsets per axis averaged over when building the tables.
pub const LATERAL: usize = 16;

/// The four sums of one wall, at one distance (see [`WallTables`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallSample {
    /// Z_rho: Σ m W_poly6, kg/m³.
    pub rho: f32,
    /// Z_press: |Σ m ∇W_spiky|, kg/m⁴.
    pub press: f32,
    /// Z_visc: Σ m ∇²W_visc, kg/m⁵.
    pub visc: f32,
    /// Z_w: the wall-ward normal component of Σ (x_j − x_i)/|x_j − x_i| over wall particles
    /// within h, dimensionless (a count of wall particles, each weighted by its cosine).
    pub adhesion: f32,
}

/// The wall weight tables for one support radius, spacing and particle mass.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct WallTables {
    /// Support radius h the tables were built for, metres.
    pub support_radius_m: f32,
    /// Rest spacing, metres.
    pub spacing_m: f32,
    /// Wall (and fluid) particle mass, kg.
    pub mass_kg: f32,
    /// Z_rho samples, kg/m³.
    pub rho: Vec<f32>,
    /// Z_press samples, kg/m⁴.
    pub press: Vec<f32>,
    /// Z_visc samples, kg/m⁵.
    pub visc: Vec<f32>,
    /// Z_w samples, dimensionless.
    pub adhesion: Vec<f32>,
}

impl WallTables {
    /// Builds the tables for `params` with `samples` samples (at least 2) over [0, h].
    pub fn build(params: &SphParams, samples: usize) -> Self {
        let samples = samples.clamp(2, 1 << 16);
        let h = params.support_radius_m;
        let s = params.spacing_m;
        let mass = params.particle_mass_kg();
        let mut t = Self {
            support_radius_m: h,
            spacing_m: s,
            mass_kg: mass,
            rho: Vec::with_capacity(samples),
            press: Vec::with_capacity(samples),
            visc: Vec::with_capacity(samples),
            adhesion: Vec::with_capacity(samples),
        };
        if !(h > 0.0 && s > 0.0 && h.is_finite() && s.is_finite() && h / s <= 64.0) {
            // Unusable parameters (the core refuses them too): zero tables, no wall terms.
            t.rho.resize(samples, 0.0);
            t.press.resize(samples, 0.0);
            t.visc.resize(samples, 0.0);
            t.adhesion.resize(samples, 0.0);
            return t;
        }
        for k in 0..samples {
            let d = h as f64 * k as f64 / (samples - 1) as f64;
            let z = wall_sums(h, s, mass, d);
            t.rho.push(z.rho);
            t.press.push(z.press);
            t.visc.push(z.visc);
            t.adhesion.push(z.adhesion);
        }
        t
    }

    /// True when these tables were built for `params` (same h, spacing and mass).
    pub fn matches(&self, params: &SphParams) -> bool {
        !self.rho.is_empty()
            && self.support_radius_m == params.support_radius_m
            && self.spacing_m == params.spacing_m
            && self.mass_kg == params.particle_mass_kg()
    }

    /// All four tables at distance `d` metres (one index computation).
    #[inline]
    pub fn sample(&self, d: f32) -> WallSample {
        match self.lerp_at(d) {
            None => WallSample::default(),
            Some((i, f)) => {
                let l = |t: &[f32]| t[i] + (t[i + 1] - t[i]) * f;
                WallSample {
                    rho: l(&self.rho),
                    press: l(&self.press),
                    visc: l(&self.visc),
                    adhesion: l(&self.adhesion),
                }
            }
        }
    }

    /// Z_rho(d), kg/m³.
    #[inline]
    pub fn z_rho(&self, d: f32) -> f32 {
        self.one(&self.rho, d)
    }

    /// Z_press(d), kg/m⁴.
    #[inline]
    pub fn z_press(&self, d: f32) -> f32 {
        self.one(&self.press, d)
    }

    /// Z_visc(d), kg/m⁵.
    #[inline]
    pub fn z_visc(&self, d: f32) -> f32 {
        self.one(&self.visc, d)
    }

    /// Z_w(d), dimensionless.
    #[inline]
    pub fn z_adhesion(&self, d: f32) -> f32 {
        self.one(&self.adhesion, d)
    }

    /// Bytes held by the tables.
    pub fn heap_bytes(&self) -> usize {
        4 * (self.rho.capacity()
            + self.press.capacity()
            + self.visc.capacity()
            + self.adhesion.capacity())
    }

    #[inline]
    fn one(&self, t: &[f32], d: f32) -> f32 {
        match self.lerp_at(d) {
            None => 0.0,
            Some((i, f)) => t[i] + (t[i + 1] - t[i]) * f,
        }
    }

    /// The sample index and fraction for `d`; `None` past h, for NaN, or for empty tables.
    #[inline]
    fn lerp_at(&self, d: f32) -> Option<(usize, f32)> {
        let n = self.rho.len();
        let h = self.support_radius_m;
        if n < 2 || d >= h || d.is_nan() || h <= 0.0 {
            return None;
        }
        let x = d.max(0.0) / h * (n - 1) as f32;
        let i = (x as usize).min(n - 2);
        Some((i, x - i as f32))
    }
}

/// The four sums for a particle at height `d` above a wall lattice (support `h`, spacing `s`,
/// mass `m`), averaged over [`LATERAL`]² lateral offsets. Public so that other boundary methods
/// and tests can evaluate the exact sums at any distance.
pub fn wall_sums(h: f32, s: f32, m: f32, d: f64) -> WallSample {
    let k = Kernels::new(h);
    let (h, s, m) = (h as f64, s as f64, m as f64);
    let n_lat = (h / s).ceil() as i64 + 1;
    let layers = ((h - d.max(0.0)) / s).ceil().max(0.0) as i64 + 1;
    let mut acc = [0.0f64; 4];
    for a in 0..LATERAL {
        for b in 0..LATERAL {
            let ox = (a as f64 + 0.5) / LATERAL as f64 * s;
            let oz = (b as f64 + 0.5) / LATERAL as f64 * s;
            for l in 0..layers {
                // Height of the particle above this wall layer.
                let dy = d.max(0.0) + (l as f64 + 0.5) * s;
                for i in -n_lat..=n_lat {
                    for j in -n_lat..=n_lat {
                        let dx = i as f64 * s - ox;
                        let dz = j as f64 * s - oz;
                        let r2 = dx * dx + dy * dy + dz * dz;
                        if r2 >= h * h {
                            continue;
                        }
                        let r = r2.sqrt();
                        acc[0] += m * k.poly6(r2 as f32) as f64;
                        acc[1] += m * k.spiky_grad(r as f32) as f64 * dy / r;
                        acc[2] += m * k.visc_laplacian(r as f32) as f64;
                        acc[3] += dy / r;
                    }
                }
            }
        }
    }
    let inv = 1.0 / (LATERAL * LATERAL) as f64;
    WallSample {
        rho: (acc[0] * inv) as f32,
        press: (acc[1] * inv) as f32,
        visc: (acc[2] * inv) as f32,
        adhesion: (acc[3] * inv) as f32,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn params() -> SphParams {
        SphParams {
            spacing_m: 0.01,
            support_radius_m: 0.02,
            ..Default::default()
        }
    }

    /// A deterministic generator, so the test needs no RNG crate.
    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Brute force, written independently of `wall_sums`: an explicit list of wall particles
    /// (a slab 6h wide and h + s deep), every offset, every particle, kernels in f64.
    fn brute_force(p: &SphParams, d: f64) -> [f64; 4] {
        let (h, s) = (p.support_radius_m as f64, p.spacing_m as f64);
        let m = p.particle_mass_kg() as f64;
        let pi = std::f64::consts::PI;
        let mut wall = Vec::new();
        let n = (3.0 * h / s) as i64;
        let depth = ((h + s) / s) as i64 + 1;
        for i in -n..=n {
            for j in -n..=n {
                for l in 0..depth {
                    wall.push(DVec3::new(
                        i as f64 * s,
                        -(l as f64 + 0.5) * s,
                        j as f64 * s,
                    ));
                }
            }
        }
        let mut acc = [0.0; 4];
        for a in 0..LATERAL {
            for b in 0..LATERAL {
                let x = DVec3::new(
                    (a as f64 + 0.5) / LATERAL as f64 * s,
                    d.max(0.0),
                    (b as f64 + 0.5) / LATERAL as f64 * s,
                );
                let mut grad = DVec3::ZERO;
                for &w in &wall {
                    let rv = x - w;
                    let r = rv.length();
                    if r >= h {
                        continue;
                    }
                    acc[0] += m * 315.0 / (64.0 * pi * h.powi(9)) * (h * h - r * r).powi(3);
                    grad += m * -45.0 / (pi * h.powi(6)) * (h - r).powi(2) * rv / r;
                    acc[2] += m * 45.0 / (pi * h.powi(6)) * (h - r);
                    acc[3] += (w - x).normalize().dot(-DVec3::Y);
                }
                acc[1] += grad.length();
            }
        }
        acc.map(|v| v / (LATERAL * LATERAL) as f64)
    }

    #[test]
    fn tables_match_brute_force_at_random_distances() {
        let p = params();
        let t = WallTables::build(&p, 128);
        let h = p.support_radius_m as f64;
        let max = |v: &[f32]| v.iter().cloned().fold(0.0f32, f32::max) as f64;
        let maxima = [max(&t.rho), max(&t.press), max(&t.visc), max(&t.adhesion)];
        let mut seed = 3u64;
        for _ in 0..60 {
            let d = lcg(&mut seed) * h;
            let z = t.sample(d as f32);
            let got = [
                z.rho as f64,
                z.press as f64,
                z.visc as f64,
                z.adhesion as f64,
            ];
            let want = brute_force(&p, d);
            for q in 0..4 {
                let err = (got[q] - want[q]).abs();
                // Relative error where the sum is large; near d = h, where it vanishes, the
                // error relative to the table maximum.
                // Z_w sums unit vectors that do not fade at r = h, so it steps each time a
                // wall particle leaves the support: between samples no linear table can follow
                // those steps to 1 % of a small value; its error is measured against its maximum.
                let scale = if q == 3 {
                    maxima[q]
                } else {
                    want[q].abs().max(0.2 * maxima[q])
                };
                assert!(
                    err <= 0.01 * scale,
                    "table {q} at d = {d:.5}: {} vs brute force {} (err {:.3}%)",
                    got[q],
                    want[q],
                    100.0 * err / scale
                );
            }
        }
    }

    #[test]
    fn tables_vanish_past_h_and_clamp_inside() {
        let t = WallTables::build(&params(), 128);
        assert_eq!(t.sample(0.02), WallSample::default());
        assert_eq!(t.sample(1.0), WallSample::default());
        assert_eq!(t.sample(f32::NAN), WallSample::default());
        assert_eq!(t.sample(-0.5), t.sample(0.0));
        assert!(t.z_rho(0.0) > t.z_rho(0.005) && t.z_rho(0.005) > t.z_rho(0.012));
        assert!(
            t.z_adhesion(0.0) > 1.0,
            "a few wall particles pull at contact"
        );
        assert!(WallTables::build(&params(), 0).rho.len() == 2);
    }

    #[test]
    fn resting_particle_sees_rest_density() {
        // A particle at d = s/2 under a fluid half-lattice (heights s/2, 3s/2, …): fluid sum
        // plus Z_rho should be about ρ0, since the wall continues the lattice.
        let p = params();
        let t = WallTables::build(&p, 128);
        let (h, s) = (p.support_radius_m, p.spacing_m);
        let k = p.kernels();
        let n = (h / s).ceil() as i32 + 1;
        let mut fluid = 0.0;
        for i in -n..=n {
            for j in 0..=n {
                for l in -n..=n {
                    let r2 = s * s * (i * i + j * j + l * l) as f32;
                    fluid += k.poly6(r2);
                }
            }
        }
        let rho = p.particle_mass_kg() * fluid + t.z_rho(0.5 * s);
        let rho0 = p.rest_density_kg_m3;
        assert!(((rho - rho0) / rho0).abs() < 0.05, "ρ = {rho}, ρ0 = {rho0}");
    }
}
