//! Forces stage, boundary: friction with the resting boundary, the wall-weight formula with
//! the sum over boundary particles: `a_i += μ_w (0 − v_i)/(ρ0 ρ_i) Σ_b ψ_b ∇²W_visc`.

use bevy_ecs::prelude::*;
use rainstain_sph::{FluidArrays, SphParams};
use rainstain_wall::WallParams;
use rayon::prelude::*;

use crate::particles::{BoundaryNeighbours, BoundaryParticles};

/// Adds the boundary friction acceleration.
pub fn apply_boundary_friction(
    params: Res<SphParams>,
    wall_params: Res<WallParams>,
    particles: Res<BoundaryParticles>,
    neighbours: Res<BoundaryNeighbours>,
    mut arrays: ResMut<FluidArrays>,
) {
    let mu = wall_params.wall_viscosity_mu;
    if neighbours.len() != arrays.len() || !(mu > 0.0 && mu.is_finite()) {
        return;
    }
    let kernels = params.kernels();
    let rho0 = params.rest_density_kg_m3;
    // Explicit friction may not reverse the velocity within a step.
    let cap = 0.5 / params.max_stable_dt_s().max(1e-9);
    let a = &mut *arrays;
    let (pos, rho, v) = (&a.position, &a.density, &a.velocity);
    a.acceleration
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, acc)| {
            if rho[i] <= 0.0 {
                return;
            }
            let mut z = 0.0;
            for &b in neighbours.of(i) {
                let b = b as usize;
                z += particles.psi_kg[b]
                    * kernels.visc_laplacian((pos[i] - particles.position[b]).length());
            }
            *acc -= v[i] * (mu * z / (rho0 * rho[i])).min(cap);
        });
}
