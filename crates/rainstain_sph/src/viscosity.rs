//! Forces stage: Müller's viscosity force (the diffusive sign).

use bevy_ecs::prelude::*;
use glam::Vec3A;
use rayon::prelude::*;

use crate::arrays::FluidArrays;
use crate::grid::NeighbourGrid;
use crate::params::SphParams;

/// a_i += (μ/ρ_i) Σ_j m (v_j − v_i)/ρ_j ∇²W_visc(x_i − x_j).
///
/// The paper prints a minus sign here, which would make viscosity anti-diffusive.
pub fn apply_viscosity_force(
    params: Res<SphParams>,
    grid: Res<NeighbourGrid>,
    mut arrays: ResMut<FluidArrays>,
) {
    let mu = params.viscosity_mu;
    if mu == 0.0 {
        return;
    }
    let kernels = params.kernels();
    let mass = params.particle_mass_kg();
    let a = &mut *arrays;
    let (pos, vel, inv_rho) = (&a.position, &a.velocity, &a.inv_density);
    a.acceleration
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, acc)| {
            let (pi, vi) = (pos[i], vel[i]);
            let mut sum = Vec3A::ZERO;
            grid.for_each_neighbour(i, |j| {
                let r = (pi - pos[j]).length();
                sum += (vel[j] - vi) * (inv_rho[j] * kernels.visc_laplacian(r));
            });
            *acc += sum * (mu * mass * inv_rho[i]);
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{run_system, run_until_density, world_with_particles};
    use glam::Vec3;

    #[test]
    fn viscosity_shrinks_a_velocity_difference_and_conserves_momentum() {
        let params = SphParams::default();
        let pts = [Vec3::ZERO, Vec3::new(0.015, 0.0, 0.0)];
        let mut world = world_with_particles(params.clone(), &pts, Vec3::ZERO);
        run_until_density(&mut world);
        {
            let mut a = world.resource_mut::<FluidArrays>();
            a.velocity[0] = Vec3A::new(0.0, 1.0, 0.0);
            a.velocity[1] = Vec3A::new(0.0, -1.0, 0.0);
        }
        run_system(&mut world, apply_viscosity_force);
        let a = world.resource::<FluidArrays>();
        // Each is pulled towards the other's velocity.
        assert!(a.acceleration[0].y < 0.0);
        assert!(a.acceleration[1].y > 0.0);
        // Equal densities and masses: equal and opposite accelerations.
        assert!(
            (a.acceleration[0] + a.acceleration[1]).length() < 1e-5 * a.acceleration[0].length()
        );
        // One small explicit step reduces the difference without overshooting.
        let dt = 1e-4;
        let dv_before = (a.velocity[0] - a.velocity[1]).length();
        let dv_after = ((a.velocity[0] + a.acceleration[0] * dt)
            - (a.velocity[1] + a.acceleration[1] * dt))
            .length();
        assert!(
            dv_after < dv_before && dv_after > 0.0,
            "{dv_before} -> {dv_after}"
        );
    }
}
