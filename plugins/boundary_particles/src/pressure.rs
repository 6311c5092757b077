//! Forces stage, boundary: Akinci's symmetric boundary pressure,
//! `a_i += −Σ_b ψ_b (p_i/ρ_i²) ∇W_spiky(x_i − x_b)`, with `max(p_i, 0)` as for the wall weights
//! (the boundary pushes; the adhesion term pulls).

use bevy_ecs::prelude::*;
use glam::Vec3A;
use rainstain_sph::{FluidArrays, SphParams};
use rayon::prelude::*;

use crate::particles::{BoundaryNeighbours, BoundaryParticles};

/// Adds the boundary pressure acceleration.
pub fn apply_boundary_pressure(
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
    let (pos, rho, p) = (&a.position, &a.density, &a.pressure);
    a.acceleration
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, acc)| {
            let pi = p[i].max(0.0);
            if pi == 0.0 || rho[i] <= 0.0 {
                return;
            }
            let mut sum = Vec3A::ZERO;
            for &b in neighbours.of(i) {
                let b = b as usize;
                let d = pos[i] - particles.position[b];
                let r = d.length();
                if r > 1e-12 {
                    sum += d * (particles.psi_kg[b] * kernels.spiky_grad(r) / r);
                }
            }
            *acc += sum * (pi / (rho[i] * rho[i]));
        });
}
