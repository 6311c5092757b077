//! Summary figures of the current state, for benchmarks and reports.

use crate::arrays::FluidArrays;
use crate::params::SphParams;

/// Density error figures over the particles of the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DensityError {
    /// Largest compression (ρ − ρ0)/ρ0 over all particles (0 when none is compressed).
    pub max: f32,
    /// Mean compression over the particles with ρ > ρ0.
    pub mean_compressed: f32,
}

/// The density error of the last step's densities.
pub fn density_error(arrays: &FluidArrays, params: &SphParams) -> DensityError {
    let rho0 = params.rest_density_kg_m3;
    let mut max = 0.0f32;
    let mut sum = 0.0f64;
    let mut n = 0usize;
    for &rho in &arrays.density {
        let e = (rho - rho0) / rho0;
        if e > 0.0 {
            max = max.max(e);
            sum += e as f64;
            n += 1;
        }
    }
    DensityError {
        max,
        mean_compressed: if n == 0 { 0.0 } else { (sum / n as f64) as f32 },
    }
}
