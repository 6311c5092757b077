//! The solver's per-particle arrays (in the core's slot order, rebuilt every step) and its
//! figures.

use bevy_ecs::entity::Entity;
use bevy_ecs::resource::Resource;
use glam::Vec3A;

/// Per-slot solver data for the current step (slots as in `FluidArrays`).
#[derive(Resource, Debug, Default, Clone)]
pub struct DfsphState {
    /// 1/D_i (see [`compute_alpha_factors`](crate::compute_alpha_factors)), m⁸/kg²; Bender & Koschier's factor is α_i = ρ_i/D_i. Zero for a
    /// particle with no neighbour and no wall (nothing a pressure could do).
    pub inv_denominator: Vec<f32>,
    /// G_i, the gradient of the domain walls' density at the particle (see
    /// [`WallTerms::gradient`](crate::walls::WallTerms)), kg/m⁴: the walls' Σ m∇W.
    pub wall_gradient: Vec<Vec3A>,
    /// k_i = κ_i/ρ_i of the current iteration, m⁵/(kg·s²) (a pressure over ρ², Pa·m⁶/kg²).
    pub k: Vec<f32>,
    /// Σ k of this step's constant-density solve (warm start included): the pressure is
    /// p_i = k_sum_i·ρ_i², never negative.
    pub k_sum: Vec<f32>,
    /// Σ k of this step's divergence solve (warm start included), never negative.
    pub kv_sum: Vec<f32>,
    /// The last step's `k_sum` and `kv_sum`, by slot of the last step.
    pub previous_k: Vec<(f32, f32)>,
    /// The particle at each slot of the last step.
    pub previous_entity: Vec<Entity>,
    /// The last step's `NeighbourGrid::rank` (slot by query index).
    pub previous_rank: Vec<u32>,
    /// The predicted velocity v* of the constant-density solve, m/s.
    pub v_star: Vec<Vec3A>,
}

impl DfsphState {
    /// Bytes held.
    pub fn heap_bytes(&self) -> usize {
        4 * (self.inv_denominator.capacity()
            + self.k.capacity()
            + self.k_sum.capacity()
            + self.kv_sum.capacity()
            + self.previous_rank.capacity()
            + 2 * self.previous_k.capacity())
            + std::mem::size_of::<Entity>() * self.previous_entity.capacity()
            + 16 * (self.wall_gradient.capacity() + self.v_star.capacity())
    }
}

/// Iteration counts and errors: the last step's and running totals.
#[derive(Resource, Debug, Default, Clone, Copy, PartialEq)]
pub struct DfsphStats {
    /// Steps solved.
    pub steps: u64,
    /// Constant-density iterations of the last step.
    pub density_iterations: u32,
    /// Divergence iterations of the last step.
    pub divergence_iterations: u32,
    /// The last step's mean predicted compression after its last iteration, fraction of ρ0.
    pub density_error: f32,
    /// The last step's largest predicted compression after its last iteration, fraction of ρ0.
    pub max_density_error: f32,
    /// The last step's mean max(Dρ/Dt, 0)·dt/ρ0 after its last iteration.
    pub divergence_error: f32,
    /// Constant-density iterations over all steps.
    pub total_density_iterations: u64,
    /// Divergence iterations over all steps.
    pub total_divergence_iterations: u64,
    /// Steps whose constant-density solve stopped at `max_iterations` above the tolerance.
    pub unconverged_steps: u64,
    /// Steps whose divergence solve stopped at its maximum above the tolerance.
    pub unconverged_divergence_steps: u64,
}

impl DfsphStats {
    /// Mean constant-density iterations per step since `earlier`.
    pub fn mean_density_iterations_since(&self, earlier: &Self) -> f64 {
        let steps = self.steps.saturating_sub(earlier.steps).max(1);
        (self.total_density_iterations - earlier.total_density_iterations) as f64 / steps as f64
    }

    /// Mean divergence iterations per step since `earlier`.
    pub fn mean_divergence_iterations_since(&self, earlier: &Self) -> f64 {
        let steps = self.steps.saturating_sub(earlier.steps).max(1);
        (self.total_divergence_iterations - earlier.total_divergence_iterations) as f64
            / steps as f64
    }
}
