//! Density stage, boundary: ρ_i += Σ_b ψ_b W_poly6(x_i − x_b) (Akinci 2012, eq. 6).

use bevy_ecs::prelude::*;
use rainstain_sph::{FluidArrays, SphParams};
use rayon::prelude::*;

use crate::particles::{BoundaryNeighbours, BoundaryParticles};

/// Adds the boundary particles' share of the density.
pub fn add_boundary_density(
    params: Res<SphParams>,
    particles: Res<BoundaryParticles>,
    neighbours: Res<BoundaryNeighbours>,
    mut arrays: ResMut<FluidArrays>,
) {
    if neighbours.len() != arrays.len() {
        return;
    }
    let kernels = params.kernels();
    let a = &mut *arrays;
    let pos = &a.position;
    a.density
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, rho)| {
            for &b in neighbours.of(i) {
                let b = b as usize;
                *rho += particles.psi_kg[b]
                    * kernels.poly6((pos[i] - particles.position[b]).length_squared());
            }
        });
}
