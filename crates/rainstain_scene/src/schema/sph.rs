//! `sph`: the fluid.

use serde::{Deserialize, Serialize};

use crate::serde_util::vec3;

/// Smoothed-particle hydrodynamics parameters (Müller et al. 2003, as restated in METHOD.md).
///
/// Defaults are tuned for rain on objects about a metre tall: 1 cm particles (1 g of water
/// each), a support radius of two spacings, a soft linear equation of state (c ≈ 14 m/s).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sph {
    /// Rest distance between particles, metres: particles are emitted on this spacing and one
    /// particle stands for a cube of water of this edge. Must be > 0 and < `support_radius_m`.
    /// Default `0.01`.
    pub spacing_m: f32,
    /// Kernel support radius h (the paper's r_e), metres; also the neighbour-grid cell size.
    /// Must be > `spacing_m`. Default `0.02` (= 2 × spacing).
    pub support_radius_m: f32,
    /// Rest density rho_0, kg/m³. Must be > 0. Default `1000.0` (water).
    pub rest_density_kg_m3: f32,
    /// Mass of one particle, kg; `None` (default) = `rest_density_kg_m3 × spacing_m³`
    /// (1e-3 kg with the defaults). Must be > 0 when set.
    pub particle_mass_kg: Option<f32>,
    /// Stiffness k of the equation of state (the gas constant), m²/s²: the speed of sound is
    /// c = sqrt(k). Must be > 0. Default `200.0` (c ≈ 14.1 m/s).
    pub stiffness_k: f32,
    /// Equation of state. Default `Linear`.
    pub eos: Eos,
    /// Dynamic viscosity mu of Müller's viscosity force, Pa·s. This is an SPH (artificial)
    /// viscosity, far above water's 1e-3 Pa·s, that keeps the flow stable. Must be >= 0.
    /// Default `0.5`.
    pub viscosity_mu: f32,
    /// Gravity, m/s². Default `[0.0, -9.81, 0.0]`.
    #[serde(with = "vec3")]
    pub gravity_m_s2: [f32; 3],
    /// Time stepping. Default `Adaptive(cfl: 0.4, max_dt_s: 0.001)`.
    pub time_step: TimeStep,
    /// Particle budget: emitters stop emitting when this many particles are alive. Must be > 0.
    /// Default `200000`.
    pub max_particles: usize,
    /// Cohesion and surface tension: `Off` (default) or `Akinci(gamma: 0.1)`.
    pub surface_tension: super::SurfaceTension,
    /// Pressure solver: `Wcsph()` (default: the equation of state) or `Dfsph(...)` (implicit,
    /// divergence-free SPH; see `PressureSolver`).
    pub pressure_solver: super::PressureSolver,
}

impl Default for Sph {
    fn default() -> Self {
        Self {
            spacing_m: 0.01,
            support_radius_m: 0.02,
            rest_density_kg_m3: 1000.0,
            particle_mass_kg: None,
            stiffness_k: 200.0,
            eos: Eos::default(),
            viscosity_mu: 0.5,
            gravity_m_s2: [0.0, -9.81, 0.0],
            time_step: TimeStep::default(),
            max_particles: 200_000,
            surface_tension: super::SurfaceTension::Off,
            pressure_solver: super::PressureSolver::default(),
        }
    }
}

impl Sph {
    /// The mass of one particle, kg: `particle_mass_kg` or `rest_density × spacing³`.
    pub fn particle_mass(&self) -> f32 {
        self.particle_mass_kg
            .unwrap_or(self.rest_density_kg_m3 * self.spacing_m.powi(3))
    }

    /// The volume of water one particle stands for, m³: mass / rest density.
    pub fn particle_volume_m3(&self) -> f32 {
        self.particle_mass() / self.rest_density_kg_m3
    }

    /// The speed of sound c = sqrt(k), m/s.
    pub fn speed_of_sound_m_s(&self) -> f32 {
        self.stiffness_k.max(0.0).sqrt()
    }

    /// |gravity|, m/s².
    pub fn gravity_magnitude(&self) -> f32 {
        let [x, y, z] = self.gravity_m_s2;
        (x * x + y * y + z * z).sqrt()
    }

    /// The largest stable time step, seconds, from the three bounds validation checks a fixed
    /// step against: CFL `0.4 h / c`, force `0.25 sqrt(h / |g|)` and viscous
    /// `0.125 h² rho_0 / mu` (the last two only where |g| > 0, mu > 0).
    pub fn stable_dt_s(&self) -> f32 {
        let h = self.support_radius_m;
        let mut dt = f32::INFINITY;
        let c = self.speed_of_sound_m_s();
        if c > 0.0 {
            dt = dt.min(0.4 * h / c);
        }
        let g = self.gravity_magnitude();
        if g > 0.0 {
            dt = dt.min(0.25 * (h / g).sqrt());
        }
        if self.viscosity_mu > 0.0 {
            dt = dt.min(0.125 * h * h * self.rest_density_kg_m3 / self.viscosity_mu);
        }
        dt
    }
}

/// Equation of state: pressure from density.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub enum Eos {
    /// `p = k (rho - rho_0)`: the paper's eq. 4.
    #[default]
    Linear,
    /// Tait: `p = B ((rho / rho_0)^gamma - 1)` with `B = rho_0 k / gamma`, so that the speed of
    /// sound is still sqrt(k). `gamma` must be >= 1; default `7.0` (water).
    Tait {
        #[serde(default = "default_gamma")]
        gamma: f32,
    },
}

fn default_gamma() -> f32 {
    7.0
}

/// How the time step is chosen.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum TimeStep {
    /// Each step: `dt = min(cfl · h / (c + v_max), sqrt(h / a_max) / 4, max_dt_s)`.
    Adaptive {
        /// Courant number, 0 < cfl <= 1. Default `0.4`.
        #[serde(default = "default_cfl")]
        cfl: f32,
        /// Upper bound of a step, seconds, > 0. Default `0.001`.
        #[serde(default = "default_max_dt")]
        max_dt_s: f32,
    },
    /// A constant step, seconds. Must satisfy `dt_s <= 0.4 h / c`, `dt_s <= 0.25 sqrt(h / |g|)`
    /// and `dt_s <= 0.125 h² rho_0 / mu`. Default `0.0002`.
    Fixed {
        #[serde(default = "default_fixed_dt")]
        dt_s: f32,
    },
}

impl Default for TimeStep {
    fn default() -> Self {
        TimeStep::Adaptive {
            cfl: default_cfl(),
            max_dt_s: default_max_dt(),
        }
    }
}

fn default_cfl() -> f32 {
    0.4
}

fn default_max_dt() -> f32 {
    0.001
}

fn default_fixed_dt() -> f32 {
    0.0002
}
