//! Forces stage: Müller's symmetric pressure force.

use bevy_ecs::prelude::*;
use glam::Vec3A;
use rayon::prelude::*;

use crate::arrays::FluidArrays;
use crate::grid::NeighbourGrid;
use crate::params::SphParams;

/// a_i += −(1/ρ_i) Σ_j m (p_i + p_j)/(2 ρ_j) ∇W_spiky(x_i − x_j).
///
/// The symmetric form (not the paper's printed one) makes the pair forces m·a equal and
/// opposite, so momentum is conserved.
pub fn apply_pressure_force(
    params: Res<SphParams>,
    grid: Res<NeighbourGrid>,
    mut arrays: ResMut<FluidArrays>,
) {
    let kernels = params.kernels();
    let half_mass = 0.5 * params.particle_mass_kg();
    let a = &mut *arrays;
    let (pos, p, inv_rho) = (&a.position, &a.pressure, &a.inv_density);
    a.acceleration
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, acc)| {
            let pi = pos[i];
            let mut sum = Vec3A::ZERO;
            grid.for_each_neighbour(i, |j| {
                let d = pi - pos[j];
                let r2 = d.length_squared();
                if r2 <= 1e-24 {
                    return;
                }
                let inv_r = r2.sqrt().recip();
                // ∇W_spiky(d) = −spiky_grad(r) d/r, so the minus signs cancel.
                let coeff = (p[i] + p[j]) * inv_rho[j] * kernels.spiky_grad(r2 * inv_r) * inv_r;
                sum += d * coeff;
            });
            *acc += sum * (half_mass * inv_rho[i]);
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{lattice, run_system, run_until_density, world_with_particles};
    use glam::Vec3;

    #[test]
    fn pressure_forces_cancel_in_sum_and_push_apart() {
        let params = SphParams {
            clamp_negative_pressure: false,
            ..Default::default()
        };
        // A compressed, slightly jittered block: strong pressure everywhere.
        let mut pts = lattice(Vec3::ZERO, 6, params.spacing_m * 0.8);
        for (n, p) in pts.iter_mut().enumerate() {
            *p += Vec3::new(
                ((n * 7) % 5) as f32,
                ((n * 3) % 7) as f32,
                ((n * 11) % 3) as f32,
            ) * 1e-4;
        }
        let mut world = world_with_particles(params.clone(), &pts, Vec3::ZERO);
        run_until_density(&mut world);
        run_system(&mut world, apply_pressure_force);
        let a = world.resource::<FluidArrays>();
        let mass = params.particle_mass_kg();
        let total: Vec3A = a.acceleration.iter().map(|acc| *acc * mass).sum();
        let scale: f32 = a.acceleration.iter().map(|acc| acc.length() * mass).sum();
        assert!(scale > 0.0);
        assert!(
            total.length() / scale < 1e-4,
            "net {total:?}, scale {scale}"
        );
        // A particle on the -x face is pushed outwards (towards -x).
        let slot = (0..a.len())
            .find(|&i| {
                let p = Vec3::from(a.position[i]);
                p.x < 1e-3 && (p.y - 2.5 * 0.8 * 0.02).abs() < 0.01 && (p.z - 0.04).abs() < 0.01
            })
            .unwrap();
        assert!(a.acceleration[slot].x < 0.0);
    }

    #[test]
    fn a_pair_feels_equal_and_opposite_forces() {
        let params = SphParams::default();
        let pts = [Vec3::ZERO, Vec3::new(0.01, 0.004, -0.002)];
        let mut world = world_with_particles(params, &pts, Vec3::ZERO);
        run_until_density(&mut world);
        // Force pressure so the pair repels.
        world.resource_mut::<FluidArrays>().pressure.fill(500.0);
        run_system(&mut world, apply_pressure_force);
        let a = world.resource::<FluidArrays>();
        let sum = a.acceleration[0] + a.acceleration[1];
        assert!(a.acceleration[0].length() > 0.0);
        assert!(sum.length() < 1e-4 * a.acceleration[0].length());
        let d = a.position[0] - a.position[1];
        assert!(a.acceleration[0].dot(d) > 0.0, "repulsive");
    }
}
