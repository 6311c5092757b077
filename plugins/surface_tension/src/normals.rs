//! Forces stage, first pass: Akinci's surface normals (the scaled colour-field gradient).

use bevy_ecs::prelude::*;
use glam::Vec3A;
use rainstain_sph::{FluidArrays, NeighbourGrid, SphParams};
use rayon::prelude::*;

/// Per sorted slot of [`FluidArrays`]: `n_i = h Σ_j (m/ρ_j) ∇W(x_i − x_j)` (dimensionless;
/// about 0 inside the fluid, about unit length at a free surface, pointing into the fluid).
/// Rebuilt every step before [`apply_surface_tension`](crate::apply_surface_tension).
#[derive(Resource, Debug, Default, Clone)]
pub struct SurfaceNormals(pub Vec<Vec3A>);

/// Fills [`SurfaceNormals`] (spiky kernel gradient, the core's neighbour lists).
pub fn compute_surface_normals(
    params: Res<SphParams>,
    grid: Res<NeighbourGrid>,
    arrays: Res<FluidArrays>,
    mut normals: ResMut<SurfaceNormals>,
) {
    let kernels = params.kernels();
    let scale = params.support_radius_m * params.particle_mass_kg();
    let (pos, inv_rho) = (&arrays.position, &arrays.inv_density);
    normals.0.clear();
    normals.0.resize(arrays.len(), Vec3A::ZERO);
    normals
        .0
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, n)| {
            let pi = pos[i];
            let mut sum = Vec3A::ZERO;
            grid.for_each_neighbour(i, |j| {
                let d = pi - pos[j];
                let r = d.length();
                if r > 1e-9 {
                    // ∇W_spiky(x_i − x_j) = −spiky_grad(r) (x_i − x_j)/r
                    sum -= d * (kernels.spiky_grad(r) * inv_rho[j] / r);
                }
            });
            *n = sum * scale;
        });
}
