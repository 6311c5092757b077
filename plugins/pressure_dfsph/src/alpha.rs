//! Density stage: the DFSPH factor α_i = ρ_i/D_i (stored as 1/D_i) and the domain walls'
//! terms, once per step (the positions do not change during the solves).

use bevy_ecs::prelude::*;
use glam::Vec3A;
use rainstain_sph::domain::DomainWallTable;
use rainstain_sph::{DomainBox, FluidArrays, NeighbourGrid, SphParams};
use rainstain_wall::WallCornerTable;
use rayon::prelude::*;

use crate::passes::{WALL_MIRROR, grad_factor};
use crate::state::DfsphState;
use crate::walls::domain_wall_terms;

/// [`DensitySet::EquationOfState`](rainstain_sph::DensitySet), in place of the core's equation
/// of state: the domain walls' corner correction of ρ and their push ([`crate::walls`]), the
/// warm start ([`crate::warm_start`]), 1/ρ for the force loops and 1/D_i (see
/// [`DfsphState::inv_denominator`]).
///
/// D_i is the change of ρ_i per unit k_i = κ_i/ρ_i, over dt², when only particle i's own κ
/// acts: its own velocity change along −(Σ_j m∇W_ij + w G_i) (G_i the walls' density
/// gradient; the walls mirror κ_i with weight w = [`WALL_MIRROR`]), seen by the rate along
/// Σ_j m∇W_ij + G_i, and each neighbour j's along m∇W_ij, so
/// D_i = (Σ m∇W + G)·(Σ m∇W + w G) + Σ_j |m∇W_ij|² (∇W_spiky; the paper's
/// |Σ m∇W|² + Σ |m∇W|² with w = 1).
pub fn compute_alpha_factors(
    params: Res<SphParams>,
    grid: Res<NeighbourGrid>,
    domain: Option<Res<DomainBox>>,
    mut tables: ResMut<DomainWallTable>,
    corner: Res<WallCornerTable>,
    mut arrays: ResMut<FluidArrays>,
    mut state: ResMut<DfsphState>,
) {
    let kernels = params.kernels();
    let mass = params.particle_mass_kg();
    let table = tables.get(&params);
    let domain = domain.map(|d| *d);
    let n = arrays.len();
    let a = &mut *arrays;
    let s = &mut *state;
    crate::warm_start::carry_over(a, &grid, s);
    for v in [&mut s.inv_denominator, &mut s.k] {
        v.clear();
        v.resize(n, 0.0);
    }
    s.wall_gradient.clear();
    s.wall_gradient.resize(n, Vec3A::ZERO);
    a.inv_density.resize(n, 0.0);
    let pos = &a.position;
    a.inv_density
        .par_iter_mut()
        .zip(a.density.par_iter_mut())
        .zip(
            s.inv_denominator
                .par_iter_mut()
                .zip(s.wall_gradient.par_iter_mut()),
        )
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, ((inv_rho, rho), (inv_d, wall_g)))| {
            let xi = pos[i];
            if let Some(walls) = &domain {
                let w = domain_wall_terms(walls, xi, &kernels, mass, table, &corner);
                *rho += w.density_correction;
                *wall_g = w.gradient;
            }
            *inv_rho = 1.0 / *rho;
            let (mut grad, mut diag) = (Vec3A::ZERO, 0.0f32);
            grid.for_each_neighbour(i, |j| {
                let d = xi - pos[j];
                let r2 = d.length_squared();
                let g = grad_factor(&kernels, r2);
                grad -= d * g;
                diag += g * g * r2;
            });
            // The rate sees the walls as they are; the push mirrors κ_i ([`WALL_MIRROR`]).
            let rate_dir = grad * mass + *wall_g;
            let push_dir = grad * mass + *wall_g * WALL_MIRROR;
            let denom = rate_dir.dot(push_dir) + mass * mass * diag;
            *inv_d = if denom > 0.0 && denom.is_finite() {
                1.0 / denom
            } else {
                0.0
            };
        });
}
