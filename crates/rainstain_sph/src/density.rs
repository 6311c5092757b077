//! Density stage: the poly6 density sum and the equation of state.

use bevy_ecs::prelude::*;
use rayon::prelude::*;

use crate::arrays::FluidArrays;
use crate::grid::NeighbourGrid;
use crate::params::{EquationOfState, SphParams};

/// ρ_i = Σ_j m W_poly6(x_i − x_j), the particle itself included (wall terms are added after).
pub fn compute_fluid_density(
    params: Res<SphParams>,
    grid: Res<NeighbourGrid>,
    mut arrays: ResMut<FluidArrays>,
) {
    let kernels = params.kernels();
    let mass = params.particle_mass_kg();
    let self_term = kernels.poly6(0.0);
    let a = &mut *arrays;
    let positions = &a.position;
    a.density
        .par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, rho)| {
            let pi = positions[i];
            let mut sum = self_term;
            grid.for_each_neighbour(i, |j| {
                sum += kernels.poly6((positions[j] - pi).length_squared());
            });
            *rho = mass * sum;
        });
}

/// Pressure from density: the paper's linear law or Tait (see [`EquationOfState`]); also the
/// reciprocal density the force loops use.
pub fn apply_equation_of_state(params: Res<SphParams>, mut arrays: ResMut<FluidArrays>) {
    let rho0 = params.rest_density_kg_m3;
    let k = params.stiffness_k;
    let eos = params.equation_of_state;
    let clamp = params.clamp_negative_pressure;
    let a = &mut *arrays;
    a.inv_density.resize(a.density.len(), 0.0);
    a.pressure
        .par_iter_mut()
        .zip(a.inv_density.par_iter_mut())
        .zip(a.density.par_iter())
        .with_min_len(4096)
        .for_each(|((p, inv), &rho)| {
            let raw = pressure_from_density(eos, k, rho0, rho);
            *p = if clamp { raw.max(0.0) } else { raw };
            *inv = 1.0 / rho;
        });
}

/// The equation of state alone, Pa. `k` is the stiffness (m²/s²), `rho0` the rest density.
#[inline]
pub fn pressure_from_density(eos: EquationOfState, k: f32, rho0: f32, rho: f32) -> f32 {
    match eos {
        EquationOfState::Linear => k * (rho - rho0),
        EquationOfState::Tait { gamma } => k * rho0 / gamma * ((rho / rho0).powf(gamma) - 1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{lattice, world_with_particles};
    use glam::Vec3;

    #[test]
    fn rest_lattice_has_rest_density_within_one_percent() {
        let params = SphParams::default();
        let s = params.spacing_m;
        let mut world =
            world_with_particles(params.clone(), &lattice(Vec3::ZERO, 9, s), Vec3::ZERO);
        crate::testing::run_until_density(&mut world);
        let a = world.resource::<FluidArrays>();
        // The centre particle has a full neighbourhood.
        let centre = Vec3::splat(4.0 * s);
        let slot = (0..a.len())
            .min_by(|&i, &j| {
                let di = (Vec3::from(a.position[i]) - centre).length();
                let dj = (Vec3::from(a.position[j]) - centre).length();
                di.total_cmp(&dj)
            })
            .unwrap();
        let rho = a.density[slot];
        let err = (rho - params.rest_density_kg_m3).abs() / params.rest_density_kg_m3;
        assert!(err < 0.01, "centre density {rho} kg/m³, error {err}");
        // A corner particle sees about one eighth of the neighbourhood: clearly less.
        let corner = (0..a.len())
            .min_by(|&i, &j| a.position[i].length().total_cmp(&a.position[j].length()))
            .unwrap();
        assert!(
            a.density[corner] < 0.8 * params.rest_density_kg_m3,
            "corner {}",
            a.density[corner]
        );
    }

    #[test]
    fn linear_and_tait_agree_near_rest() {
        let k = 900.0;
        let lin = pressure_from_density(EquationOfState::Linear, k, 1000.0, 1001.0);
        let tait = pressure_from_density(EquationOfState::Tait { gamma: 7.0 }, k, 1000.0, 1001.0);
        assert!((lin - 900.0).abs() < 1e-3);
        assert!((tait - lin).abs() / lin < 0.01, "{tait} vs {lin}");
    }

    #[test]
    fn equation_of_state_clamps_tension_when_asked() {
        let params = SphParams {
            clamp_negative_pressure: true,
            ..Default::default()
        };
        let mut world = world_with_particles(params, &[Vec3::ZERO], Vec3::ZERO);
        crate::testing::run_until_density(&mut world);
        let a = world.resource::<FluidArrays>();
        assert!(a.density[0] < 1000.0);
        assert_eq!(a.pressure[0], 0.0);
    }
}
