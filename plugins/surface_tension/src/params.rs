//! The surface tension's parameter (a resource).

use bevy_ecs::resource::Resource;

/// Akinci's surface tension coefficient γ. Insert before the first step to change it; the
/// systems read it every step.
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct SurfaceTensionParams {
    /// γ, the strength of both the cohesion and the curvature term: the acceleration is
    /// `−γ Σ_j K_ij (m C(r) x̂_ij + n_i − n_j)` (m/s² for γ = 1 per unit of `m C`, kg/m³, and of
    /// the dimensionless normals; Akinci's γ has no consistent SI unit). What it means as a
    /// surface tension σ (N/m) depends on the resolution; at spacing 1 cm and h = 2 cm the
    /// default stands for the σ measured in the crate's zero-gravity test (see the crate docs).
    /// 0 switches the force off.
    pub gamma: f32,
}

/// The default γ: cohesive enough that water on a wall gathers into drops and rivulets at the
/// shipped resolution (1 cm spacing), weak enough that the fluid stays stable at its CFL step.
pub const DEFAULT_GAMMA: f32 = 0.1;

impl Default for SurfaceTensionParams {
    fn default() -> Self {
        Self {
            gamma: DEFAULT_GAMMA,
        }
    }
}
