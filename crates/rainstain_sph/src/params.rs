//! SPH parameters (a resource) and their validation.

use bevy_ecs::resource::Resource;
use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::kernels::Kernels;

/// How pressure follows from density.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum EquationOfState {
    /// The paper's eq. 4: p = k (ρ − ρ0).
    Linear,
    /// Tait: p = B ((ρ/ρ0)^γ − 1) with B = k ρ0 / γ, so that the speed of sound is √k too.
    Tait {
        /// The exponent γ (7 for water).
        gamma: f32,
    },
}

/// How the time step is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TimeStepMode {
    /// dt = min(max_dt, cfl·h/(c + v_max), cfl·√(h/a_max)), recomputed every step.
    Adaptive {
        /// The Courant number, in (0, 1].
        cfl: f32,
        /// Upper bound on dt, seconds.
        max_dt_s: f32,
    },
    /// The same dt every step, seconds. Refused if it breaks the CFL bound for the speed of sound.
    Fixed {
        /// The time step, seconds.
        dt_s: f32,
    },
}

/// The fluid's parameters. Insert before the first step; the core reads them every step.
#[derive(Resource, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SphParams {
    /// Rest spacing between particles, metres. Sets the particle mass.
    pub spacing_m: f32,
    /// Kernel support radius h (the paper's r_e), metres. Must exceed the spacing.
    pub support_radius_m: f32,
    /// Rest density ρ0, kg/m³.
    pub rest_density_kg_m3: f32,
    /// Stiffness k of the equation of state, m²/s²; the speed of sound is √k m/s.
    pub stiffness_k: f32,
    /// Pressure law.
    pub equation_of_state: EquationOfState,
    /// Negative pressures (tension) are clamped to zero when true: avoids clumping at free surfaces.
    pub clamp_negative_pressure: bool,
    /// Viscosity coefficient μ of Müller's viscosity force, Pa·s.
    pub viscosity_mu: f32,
    /// Gravity, m/s².
    pub gravity_m_s2: Vec3,
    /// Time stepping.
    pub time_step: TimeStepMode,
    /// A particle faster than this is a blow-up and stops the run, m/s.
    pub blow_up_speed_m_s: f32,
}

impl Default for SphParams {
    fn default() -> Self {
        Self {
            spacing_m: 0.02,
            support_radius_m: 0.04,
            rest_density_kg_m3: 1000.0,
            stiffness_k: 1000.0,
            equation_of_state: EquationOfState::Linear,
            clamp_negative_pressure: true,
            viscosity_mu: 0.5,
            gravity_m_s2: Vec3::new(0.0, -9.81, 0.0),
            time_step: TimeStepMode::Adaptive {
                cfl: 0.4,
                max_dt_s: 0.002,
            },
            blow_up_speed_m_s: 500.0,
        }
    }
}

/// A parameter that cannot work, refused before the run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid SPH parameter `{field}` = {value}: {expected}")]
pub struct ParamError {
    /// The parameter's name, as in the scene file (`sph.<field>`).
    pub field: &'static str,
    /// The value given.
    pub value: String,
    /// What was expected instead.
    pub expected: String,
}

impl SphParams {
    /// The speed of sound √k, m/s.
    pub fn speed_of_sound_m_s(&self) -> f32 {
        self.stiffness_k.max(0.0).sqrt()
    }

    /// The kernels for this support radius.
    pub fn kernels(&self) -> Kernels {
        Kernels::new(self.support_radius_m)
    }

    /// Particle mass, kg: chosen so that an infinite cubic lattice at the rest spacing has
    /// density ρ0 exactly (m = ρ0 / Σ_lattice W_poly6), rather than ρ0·spacing³, which is off by
    /// several per cent for h = 2·spacing.
    pub fn particle_mass_kg(&self) -> f32 {
        self.rest_density_kg_m3 / lattice_kernel_sum(self.spacing_m, &self.kernels())
    }

    /// The largest time step the speed of sound allows (CFL 0.4), seconds.
    pub fn max_stable_dt_s(&self) -> f32 {
        0.4 * self.support_radius_m / self.speed_of_sound_m_s()
    }

    /// Checks every parameter; the first problem is returned with the parameter and its limit.
    pub fn validate(&self) -> Result<(), ParamError> {
        let err = |field: &'static str, value: f32, expected: String| {
            Err(ParamError {
                field,
                value: value.to_string(),
                expected,
            })
        };
        let finite_positive = [
            ("support_radius_m", self.support_radius_m),
            ("spacing_m", self.spacing_m),
            ("rest_density_kg_m3", self.rest_density_kg_m3),
            ("stiffness_k", self.stiffness_k),
            ("blow_up_speed_m_s", self.blow_up_speed_m_s),
        ];
        for (field, value) in finite_positive {
            if !(value.is_finite() && value > 0.0) {
                return err(field, value, "a finite number > 0".into());
            }
        }
        if self.spacing_m >= self.support_radius_m {
            return err(
                "spacing_m",
                self.spacing_m,
                format!(
                    "less than support_radius_m = {} (h/spacing of about 2 is usual)",
                    self.support_radius_m
                ),
            );
        }
        if self.support_radius_m > 4.0 * self.spacing_m {
            return err(
                "support_radius_m",
                self.support_radius_m,
                format!(
                    "at most 4 × spacing_m = {} (more neighbours than the grid is built for)",
                    4.0 * self.spacing_m
                ),
            );
        }
        if !(self.viscosity_mu.is_finite() && self.viscosity_mu >= 0.0) {
            return err(
                "viscosity_mu",
                self.viscosity_mu,
                "a finite number ≥ 0".into(),
            );
        }
        if !self.gravity_m_s2.is_finite() {
            return Err(ParamError {
                field: "gravity_m_s2",
                value: format!("{:?}", self.gravity_m_s2),
                expected: "finite components".into(),
            });
        }
        if let EquationOfState::Tait { gamma } = self.equation_of_state
            && !(gamma.is_finite() && gamma >= 1.0)
        {
            return err(
                "equation_of_state.gamma",
                gamma,
                "a finite number ≥ 1".into(),
            );
        }
        let mass = self.particle_mass_kg();
        if !(mass.is_finite() && mass > 0.0) {
            return err(
                "spacing_m",
                self.spacing_m,
                format!("a spacing that gives a positive finite particle mass (got {mass} kg)"),
            );
        }
        match self.time_step {
            TimeStepMode::Adaptive { cfl, max_dt_s } => {
                if !(cfl > 0.0 && cfl <= 1.0) {
                    return err("time_step.cfl", cfl, "a Courant number in (0, 1]".into());
                }
                if !(max_dt_s.is_finite() && max_dt_s > 0.0) {
                    return err("time_step.max_dt_s", max_dt_s, "a finite number > 0".into());
                }
            }
            TimeStepMode::Fixed { dt_s } => {
                let limit = self.max_stable_dt_s();
                if !(dt_s.is_finite() && dt_s > 0.0) {
                    return err("time_step.dt_s", dt_s, "a finite number > 0".into());
                }
                if dt_s > limit {
                    return err(
                        "time_step.dt_s",
                        dt_s,
                        format!(
                            "at most {limit:.3e} s, the CFL bound 0.4·h/c with c = √k = {:.2} m/s",
                            self.speed_of_sound_m_s()
                        ),
                    );
                }
            }
        }
        Ok(())
    }
}

/// Σ W_poly6 over an infinite cubic lattice of `spacing` around a lattice point (itself included).
pub fn lattice_kernel_sum(spacing: f32, kernels: &Kernels) -> f32 {
    let n = (kernels.h / spacing).ceil() as i32 + 1;
    let mut sum = 0.0f64;
    for i in -n..=n {
        for j in -n..=n {
            for k in -n..=n {
                let r2 = spacing * spacing * (i * i + j * j + k * k) as f32;
                sum += kernels.poly6(r2) as f64;
            }
        }
    }
    sum as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        SphParams::default().validate().unwrap();
    }

    #[test]
    fn refuses_bad_values_naming_the_field() {
        let cases: Vec<(SphParams, &str)> = vec![
            (
                SphParams {
                    support_radius_m: 0.0,
                    ..Default::default()
                },
                "support_radius_m",
            ),
            (
                SphParams {
                    spacing_m: 0.05,
                    ..Default::default()
                },
                "spacing_m",
            ),
            (
                SphParams {
                    rest_density_kg_m3: -1.0,
                    ..Default::default()
                },
                "rest_density_kg_m3",
            ),
            (
                SphParams {
                    time_step: TimeStepMode::Fixed { dt_s: 0.01 },
                    ..Default::default()
                },
                "time_step.dt_s",
            ),
            (
                SphParams {
                    stiffness_k: f32::NAN,
                    ..Default::default()
                },
                "stiffness_k",
            ),
        ];
        for (p, field) in cases {
            let e = p.validate().unwrap_err();
            assert_eq!(e.field, field, "{e}");
            assert!(e.to_string().contains(field));
        }
    }

    #[test]
    fn fixed_dt_within_cfl_is_accepted() {
        let p = SphParams {
            time_step: TimeStepMode::Fixed { dt_s: 0.0004 },
            ..Default::default()
        };
        p.validate().unwrap();
    }
}
