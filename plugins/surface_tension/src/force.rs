//! Forces stage, second pass: Akinci's cohesion and curvature forces (eqs. 1, 3, 4 of Akinci,
//! Akinci & Teschner 2013), as accelerations.

use bevy_ecs::prelude::*;
use glam::Vec3A;
use rainstain_sph::{FluidArrays, NeighbourGrid, SphParams};
use rayon::prelude::*;

use crate::kernel::CohesionKernel;
use crate::normals::SurfaceNormals;
use crate::params::SurfaceTensionParams;

/// a_i += −γ Σ_j K_ij (m C(|x_ij|) x_ij/|x_ij| + n_i − n_j), with K_ij = 2ρ0/(ρ_i + ρ_j).
///
/// The cohesion term pulls neighbours together (repels below ≈ 0.23 h); the curvature term
/// pulls surface particles along their normals, flattening bumps. Both are pairwise
/// antisymmetric, so momentum is conserved. K_ij strengthens the force where the neighbourhood
/// is under-dense (the free surface), Akinci's correction for particle deficiency.
pub fn apply_surface_tension(
    params: Res<SphParams>,
    st: Res<SurfaceTensionParams>,
    grid: Res<NeighbourGrid>,
    normals: Res<SurfaceNormals>,
    mut arrays: ResMut<FluidArrays>,
) {
    let gamma = st.gamma;
    if gamma == 0.0 || !gamma.is_finite() || normals.0.len() != arrays.len() {
        return;
    }
    let cohesion = CohesionKernel::new(params.support_radius_m);
    let mass = params.particle_mass_kg();
    let two_rho0 = 2.0 * params.rest_density_kg_m3;
    let n = &normals.0;
    let a = &mut *arrays;
    let (pos, rho) = (&a.position, &a.density);
    a.acceleration
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, acc)| {
            let (pi, ni, rho_i) = (pos[i], n[i], rho[i]);
            let mut sum = Vec3A::ZERO;
            grid.for_each_neighbour(i, |j| {
                let d = pi - pos[j];
                let r = d.length();
                if r <= 1e-9 {
                    return;
                }
                let k = two_rho0 / (rho_i + rho[j]).max(1e-6);
                sum += (d * (mass * cohesion.value(r) / r) + (ni - n[j])) * k;
            });
            *acc -= sum * gamma;
        });
}
