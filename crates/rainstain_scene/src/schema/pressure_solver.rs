//! `sph.pressure_solver`: how the pressure follows from the motion.

use serde::{Deserialize, Serialize};

use crate::serde_util::struct_variant_enum;

/// The pressure solver, written `Wcsph()` or `Dfsph(density_tolerance: 0.001, ...)`.
#[derive(Clone, Debug, PartialEq)]
pub enum PressureSolver {
    /// The core's weakly compressible SPH: pressure from the equation of state (`sph.eos`,
    /// `sph.stiffness_k`), the sound-speed time step (`sph.time_step`). The default.
    Wcsph(WcsphSection),
    /// Divergence-free SPH (Bender & Koschier 2015/2017, the `rainstain_pressure_dfsph`
    /// plugin): an implicit solve for the pressure that keeps the density at rho_0 within the
    /// tolerances, with its own velocity time step (`sph.eos`, `sph.stiffness_k` and
    /// `sph.time_step` are then not used).
    Dfsph(DfsphSection),
}

struct_variant_enum!(PressureSolver {
    Wcsph(WcsphSection),
    Dfsph(DfsphSection),
});

impl Default for PressureSolver {
    fn default() -> Self {
        PressureSolver::Wcsph(WcsphSection {})
    }
}

/// `Wcsph()`: no settings of its own (they are `sph.eos`, `sph.stiffness_k`, `sph.time_step`).
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WcsphSection {}

/// `Dfsph(...)`: the solver's settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DfsphSection {
    /// The density solve stops when the mean predicted compression, a fraction of rho_0, is
    /// below this… In (0, 1). Default `0.001` (0.1 %).
    pub density_tolerance: f32,
    /// … and the largest is below this. In (0, 1). Default `0.005`.
    pub max_density_tolerance: f32,
    /// The divergence solve stops when the mean compression rate × dt, a fraction of rho_0, is
    /// below this. In (0, 1). Default `0.001`.
    pub divergence_tolerance: f32,
    /// Fewest density iterations per step, <= `max_iterations`. Default `2`.
    pub min_iterations: u32,
    /// Most density iterations per step, >= 1. Default `100`.
    pub max_iterations: u32,
    /// Most divergence iterations per step; 0 turns the divergence solve off. Default `100`.
    pub max_divergence_iterations: u32,
    /// Jacobi relaxation, in (0, 1]. Default `0.5` (at 1 the iterations diverge).
    pub relaxation: f32,
    /// Courant number of the step dt = cfl × spacing / v_max, in (0, 1]. Default `0.4`.
    pub cfl: f32,
    /// Largest step, seconds, > 0. Default `0.004`.
    pub max_dt_s: f32,
}

impl Default for DfsphSection {
    fn default() -> Self {
        Self {
            density_tolerance: 0.001,
            max_density_tolerance: 0.005,
            divergence_tolerance: 0.001,
            min_iterations: 2,
            max_iterations: 100,
            max_divergence_iterations: 100,
            relaxation: 0.5,
            cfl: 0.4,
            max_dt_s: 0.004,
        }
    }
}
