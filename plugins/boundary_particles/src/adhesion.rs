//! Forces stage, boundary: the paper's adhesion over boundary particles,
//! `a_i += (k_w/ρ_i) Σ_b (ψ_b/m) (x_b − x_i)/|x_b − x_i|`.
//!
//! The paper's sum is over wall particles of the fluid's mass and spacing; a boundary particle
//! stands for ψ_b/m of those, so each unit vector is weighted by that ratio. This keeps k_w
//! meaning the same pull as with the wall weights.

use bevy_ecs::prelude::*;
use glam::Vec3A;
use rainstain_sph::{FluidArrays, SphParams};
use rainstain_wall::WallParams;
use rayon::prelude::*;

use crate::particles::{BoundaryNeighbours, BoundaryParticles};

/// Adds the adhesion acceleration towards the boundary particles within h.
pub fn apply_boundary_adhesion(
    params: Res<SphParams>,
    wall_params: Res<WallParams>,
    particles: Res<BoundaryParticles>,
    neighbours: Res<BoundaryNeighbours>,
    mut arrays: ResMut<FluidArrays>,
) {
    let k_w = wall_params.adhesion_k_w;
    if neighbours.len() != arrays.len() || k_w == 0.0 || !k_w.is_finite() {
        return;
    }
    let inv_m = 1.0 / params.particle_mass_kg();
    let a = &mut *arrays;
    let (pos, rho) = (&a.position, &a.density);
    a.acceleration
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, acc)| {
            if rho[i] <= 0.0 {
                return;
            }
            let mut sum = Vec3A::ZERO;
            for &b in neighbours.of(i) {
                let b = b as usize;
                let d = particles.position[b] - pos[i];
                let r = d.length();
                if r > 1e-12 {
                    sum += d * (particles.psi_kg[b] * inv_m / r);
                }
            }
            *acc += sum * (k_w / rho[i]);
        });
}
