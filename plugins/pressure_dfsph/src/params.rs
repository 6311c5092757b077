//! [`DfsphParams`]: tolerances, iteration bounds and the velocity CFL step.

use bevy_ecs::resource::Resource;
use rainstain_sph::ParamError;
use serde::{Deserialize, Serialize};

/// The solver's settings (a resource; [`DfsphPlugin`](crate::DfsphPlugin) inserts the defaults
/// unless present).
#[derive(Resource, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DfsphParams {
    /// The constant-density solve stops when the mean predicted compression
    /// max(ρ* − ρ0, 0)/ρ0 over all particles is below this (a fraction: 0.001 = 0.1 %).
    pub density_tolerance: f32,
    /// … and the largest predicted compression is below this (a fraction): the mean alone lets
    /// a deep column sink, its compression all in the bottom layer (measured: a 20-layer
    /// column at rest fell at g·dt per step at a mean tolerance of 0.01 %).
    pub max_density_tolerance: f32,
    /// The divergence solve stops when the mean max(Dρ/Dt, 0)·dt/ρ0 is below this (a fraction).
    pub divergence_tolerance: f32,
    /// Fewest constant-density iterations per step (Bender & Koschier use 2).
    pub min_iterations: u32,
    /// Most constant-density iterations per step; a step that reaches it goes on unconverged
    /// (counted in [`DfsphStats::unconverged_steps`](crate::DfsphStats)).
    pub max_iterations: u32,
    /// Most divergence iterations per step (0 turns the divergence solve off).
    pub max_divergence_iterations: u32,
    /// Jacobi relaxation ω in (0, 1]: each iteration applies ω times the κ that would remove a
    /// particle's own predicted error were its neighbours still. 1 is Bender & Koschier's; the
    /// solves' ∇W_spiky is not the gradient of the core's poly6 density (see `passes.rs`), and
    /// the iteration overshoots at 1 (measured: see the crate's tests).
    pub relaxation: f32,
    /// Courant number of the velocity CFL step dt = cfl · spacing / v_max, in (0, 1].
    pub cfl: f32,
    /// Upper bound on dt, seconds (the step a fluid at rest takes).
    pub max_dt_s: f32,
}

impl Default for DfsphParams {
    fn default() -> Self {
        Self {
            density_tolerance: 0.001,
            max_density_tolerance: 0.005,
            divergence_tolerance: 0.01,
            min_iterations: 2,
            max_iterations: 100,
            max_divergence_iterations: 100,
            relaxation: 0.5,
            cfl: 0.4,
            max_dt_s: 0.004,
        }
    }
}

impl DfsphParams {
    /// Checks every setting; the first problem names the field (as under `sph.pressure_solver`
    /// in a scene) and what was expected.
    pub fn validate(&self) -> Result<(), ParamError> {
        let err = |field: &'static str, value: String, expected: &str| {
            Err(ParamError {
                field,
                value,
                expected: expected.into(),
            })
        };
        let tol = "a finite fraction in (0, 1), e.g. 0.001 for 0.1 %";
        if !(self.density_tolerance > 0.0 && self.density_tolerance < 1.0) {
            return err("density_tolerance", self.density_tolerance.to_string(), tol);
        }
        if !(self.max_density_tolerance > 0.0 && self.max_density_tolerance < 1.0) {
            return err(
                "max_density_tolerance",
                self.max_density_tolerance.to_string(),
                tol,
            );
        }
        if !(self.divergence_tolerance > 0.0 && self.divergence_tolerance < 1.0) {
            return err(
                "divergence_tolerance",
                self.divergence_tolerance.to_string(),
                tol,
            );
        }
        if self.max_iterations == 0 {
            return err("max_iterations", "0".into(), "at least 1");
        }
        if self.min_iterations > self.max_iterations {
            return err(
                "min_iterations",
                self.min_iterations.to_string(),
                "at most max_iterations",
            );
        }
        if !(self.relaxation > 0.0 && self.relaxation <= 1.0) {
            return err(
                "relaxation",
                self.relaxation.to_string(),
                "a factor in (0, 1]",
            );
        }
        if !(self.cfl > 0.0 && self.cfl <= 1.0) {
            return err("cfl", self.cfl.to_string(), "a Courant number in (0, 1]");
        }
        if !(self.max_dt_s.is_finite() && self.max_dt_s > 0.0) {
            return err("max_dt_s", self.max_dt_s.to_string(), "a finite number > 0");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_name_their_field() {
        DfsphParams::default().validate().unwrap();
        let cases = [
            (
                DfsphParams {
                    density_tolerance: 0.0,
                    ..Default::default()
                },
                "density_tolerance",
            ),
            (
                DfsphParams {
                    divergence_tolerance: f32::NAN,
                    ..Default::default()
                },
                "divergence_tolerance",
            ),
            (
                DfsphParams {
                    min_iterations: 5,
                    max_iterations: 3,
                    ..Default::default()
                },
                "min_iterations",
            ),
            (
                DfsphParams {
                    cfl: 1.5,
                    ..Default::default()
                },
                "cfl",
            ),
            (
                DfsphParams {
                    max_dt_s: -1.0,
                    ..Default::default()
                },
                "max_dt_s",
            ),
        ];
        for (p, field) in cases {
            let e = p.validate().unwrap_err();
            assert_eq!(e.field, field, "{e}");
        }
    }
}
