//! The walls' parameters (a resource).

use bevy_ecs::resource::Resource;
use serde::{Deserialize, Serialize};

/// Parameters of the wall terms and the collision. Insert before the first step to change them;
/// the systems read them every step.
#[derive(Resource, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WallParams {
    /// The paper's adhesion coefficient k_w (its "interfacial tension coefficient"), N/m³ per
    /// unit of Z_w: the adhesion force density is `−k_w Z_w(d) n`, divided by ρ_i into an
    /// acceleration. The paper compares 100 (weak, well under g) with 10000 (strong, several g).
    pub adhesion_k_w: f32,
    /// Viscosity μ between fluid and wall (wall friction), Pa·s: `μ (0 − v_i)/ρ0 Z_visc(d)`.
    pub wall_viscosity_mu: f32,
    /// A particle closer to a wall than this fraction of the rest spacing at the end of a step is
    /// put back to that distance (0 = exactly on the surface).
    pub collision_skin_spacing: f32,
    /// Tangential drag of the wall c, 1/s: within h of a wall the velocity along it is divided
    /// by `1 + c w(d) dt` every step (implicit, see [`crate::drag`]; w = 1 in the first layer),
    /// so a particle there slides under an acceleration a at `a/c`, whatever dt. 0 = none.
    pub wall_drag_per_s: f32,
    /// Fraction of the tangential velocity removed by a real impact: when the collision puts a
    /// particle back that came in faster than [`impact_speed_m_s`](Self::impact_speed_m_s)
    /// (0 = frictionless, 1 = it sticks). Slower contacts (a film pulled back in every step)
    /// only lose their inward velocity.
    pub impact_friction: f32,
    /// The inward speed above which a collision counts as an impact, m/s. It must stay above
    /// what adhesion or gravity give a resting particle in one step (`a dt`, ≤ 0.3 m/s in the
    /// shipped scenes), or the cut acts every step and depends on dt again.
    pub impact_speed_m_s: f32,
    /// Stiffness of the film contact ([`crate::film`]) as a multiple of the fluid's
    /// `stiffness_k`: within [`film_rest_spacing`](Self::film_rest_spacing) of a wall the wall
    /// pushes with at least `r k (Z_rho(d) − Z_rho(d0))`, however under-dense the particle.
    /// 0 = off (the collision projection alone holds films): the default, because with the
    /// contact on the water running off a sill drips clear of the wall below instead of
    /// wrapping round under the sill (`scenes/sill_wall.ron`'s streak figure 0.44 against 13.2;
    /// `tests/tests/water_film.rs` measures the contact at 1).
    #[serde(default = "default_film_stiffness_ratio")]
    pub film_stiffness_ratio: f32,
    /// The film contact's rest distance d0 from the wall, in spacings: where a particle of a
    /// rest lattice sits (0.5). Must exceed [`collision_skin_spacing`](Self::collision_skin_spacing).
    #[serde(default = "default_film_rest_spacing")]
    pub film_rest_spacing: f32,
    /// Damping of the velocity normal to the wall within d0, as a fraction of the contact's
    /// critical damping (1 = critical: rain stops on the wall instead of bouncing off).
    #[serde(default = "default_film_damping_ratio")]
    pub film_damping_ratio: f32,
    /// Coulomb friction coefficient of the wall, dimensionless, loaded by the adhesion pull
    /// (see [`crate::pinning`]): a particle within h loses up to `μ k_w Z_w(d)/ρ dt` of its
    /// tangential speed per step, so water pulled along the wall by less than that stays put.
    /// 0 = none.
    pub pinning_mu: f32,
    /// How many times the collision re-samples the SDF and pushes out (corners need several).
    pub collision_iterations: u32,
    /// Samples of each wall-weight table over [0, h] (at least 2).
    pub table_samples: usize,
}

impl Default for WallParams {
    fn default() -> Self {
        Self {
            adhesion_k_w: 1000.0,
            wall_viscosity_mu: 0.5,
            collision_skin_spacing: 0.25,
            wall_drag_per_s: 30.0,
            impact_friction: 0.1,
            impact_speed_m_s: 0.5,
            film_stiffness_ratio: default_film_stiffness_ratio(),
            film_rest_spacing: default_film_rest_spacing(),
            film_damping_ratio: default_film_damping_ratio(),
            pinning_mu: 0.005,
            collision_iterations: 4,
            table_samples: 128,
        }
    }
}

fn default_film_stiffness_ratio() -> f32 {
    0.0
}

fn default_film_rest_spacing() -> f32 {
    0.5
}

fn default_film_damping_ratio() -> f32 {
    1.0
}

/// A wall parameter that cannot work.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid wall parameter `{field}` = {value}: {expected}")]
pub struct WallParamError {
    /// The parameter's name, as in the scene file (`walls.<field>`).
    pub field: &'static str,
    /// The value given.
    pub value: String,
    /// What was expected instead.
    pub expected: &'static str,
}

impl WallParams {
    /// Checks every parameter. The systems never panic on bad values (they clamp them), but a
    /// scene loader should refuse them with this message.
    pub fn validate(&self) -> Result<(), WallParamError> {
        let err = |field, value: f32, expected| {
            Err(WallParamError {
                field,
                value: value.to_string(),
                expected,
            })
        };
        if !self.adhesion_k_w.is_finite() {
            return err("adhesion_k_w", self.adhesion_k_w, "a finite number");
        }
        if !(self.wall_viscosity_mu.is_finite() && self.wall_viscosity_mu >= 0.0) {
            return err(
                "wall_viscosity_mu",
                self.wall_viscosity_mu,
                "a finite number ≥ 0",
            );
        }
        if !(self.collision_skin_spacing >= 0.0 && self.collision_skin_spacing <= 1.0) {
            return err(
                "collision_skin_spacing",
                self.collision_skin_spacing,
                "in [0, 1]",
            );
        }
        if !(self.wall_drag_per_s.is_finite() && self.wall_drag_per_s >= 0.0) {
            return err(
                "wall_drag_per_s",
                self.wall_drag_per_s,
                "a finite number ≥ 0",
            );
        }
        if !(self.impact_friction >= 0.0 && self.impact_friction <= 1.0) {
            return err("impact_friction", self.impact_friction, "in [0, 1]");
        }
        if !(self.impact_speed_m_s.is_finite() && self.impact_speed_m_s >= 0.0) {
            return err(
                "impact_speed_m_s",
                self.impact_speed_m_s,
                "a finite number ≥ 0",
            );
        }
        if !(self.pinning_mu.is_finite() && self.pinning_mu >= 0.0) {
            return err("pinning_mu", self.pinning_mu, "a finite number ≥ 0");
        }
        if !(self.film_stiffness_ratio.is_finite() && self.film_stiffness_ratio >= 0.0) {
            return err(
                "film_stiffness_ratio",
                self.film_stiffness_ratio,
                "a finite number ≥ 0",
            );
        }
        if !(self.film_rest_spacing > self.collision_skin_spacing && self.film_rest_spacing <= 1.0)
        {
            return err(
                "film_rest_spacing",
                self.film_rest_spacing,
                "above collision_skin_spacing and at most 1",
            );
        }
        if !(self.film_damping_ratio.is_finite() && self.film_damping_ratio >= 0.0) {
            return err(
                "film_damping_ratio",
                self.film_damping_ratio,
                "a finite number ≥ 0",
            );
        }
        if self.collision_iterations == 0 || self.collision_iterations > 64 {
            return err(
                "collision_iterations",
                self.collision_iterations as f32,
                "in 1..=64",
            );
        }
        if self.table_samples < 2 || self.table_samples > 1 << 16 {
            return err("table_samples", self.table_samples as f32, "in 2..=65536");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        WallParams::default().validate().unwrap();
        let bad = WallParams {
            impact_friction: 2.0,
            ..Default::default()
        };
        assert_eq!(bad.validate().unwrap_err().field, "impact_friction");
        let bad = WallParams {
            wall_drag_per_s: -1.0,
            ..Default::default()
        };
        assert_eq!(bad.validate().unwrap_err().field, "wall_drag_per_s");
        let bad = WallParams {
            adhesion_k_w: f32::NAN,
            ..Default::default()
        };
        assert_eq!(bad.validate().unwrap_err().field, "adhesion_k_w");
        let bad = WallParams {
            film_rest_spacing: 0.2,
            ..Default::default()
        };
        assert_eq!(bad.validate().unwrap_err().field, "film_rest_spacing");
    }
}
