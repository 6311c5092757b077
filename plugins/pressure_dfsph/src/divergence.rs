//! Forces stage, first: the divergence-free solve (Bender & Koschier 2015, §4.2) on the
//! velocities the step starts with, so that Dρ/Dt ≈ 0 before the other forces see them.

use bevy_ecs::prelude::*;
use rainstain_sph::{FluidArrays, NeighbourGrid, SimClock, SphParams};

use crate::params::DfsphParams;
use crate::passes::{Frame, add_into};
use crate::state::{DfsphState, DfsphStats};

/// A particle less dense than this fraction of ρ0 is at a free surface and keeps its velocity
/// divergence: its neighbourhood is too thin for the estimate (SPlisHSPlasH skips particles
/// with under 20 neighbours for the same reason; a density also counts the walls' share, so a
/// particle on the floor, with a third of its neighbours missing, is still corrected).
pub const DIVERGENCE_MIN_DENSITY_RATIO: f32 = 0.9;

/// [`ForceSet::Pressure`](rainstain_sph::ForceSet), after the time step: from the last step's
/// divergence pressure, projected Jacobi iterations of Δκ^v_i = ω·(Dρ_i/Dt)·α_i/dt (κ^v kept
/// ≥ 0) and v_i −= dt Σ_j m (Δκ^v_i/ρ_i + Δκ^v_j/ρ_j)∇W_ij (the walls mirroring κ^v_i), at
/// least one and at most `max_divergence_iterations`, until the mean max(Dρ/Dt, 0)·dt/ρ0 is
/// below `divergence_tolerance`. Writes the corrected velocities back
/// into `FluidArrays::velocity` (the integrator then adds dt·a to them).
#[allow(clippy::too_many_arguments)]
pub fn solve_divergence(
    params: Res<SphParams>,
    dfsph: Res<DfsphParams>,
    grid: Res<NeighbourGrid>,
    clock: Res<SimClock>,
    mut arrays: ResMut<FluidArrays>,
    mut state: ResMut<DfsphState>,
    mut stats: ResMut<DfsphStats>,
) {
    let n = arrays.len();
    let max = dfsph.max_divergence_iterations;
    if n == 0 || max == 0 {
        stats.divergence_iterations = 0;
        stats.divergence_error = 0.0;
        return;
    }
    let dt = clock.dt_s;
    let rho0 = params.rest_density_kg_m3;
    let min_rho = DIVERGENCE_MIN_DENSITY_RATIO * rho0;
    let a = &mut *arrays;
    let s = &mut *state;
    let frame = Frame::new(&params, &grid, &a.position, &s.wall_gradient);
    let (density, inv_d) = (&a.density, &s.inv_denominator);
    // Warm start: the last step's divergence pressure first.
    frame.push(&s.kv_sum, dt, &mut a.velocity);
    let omega = dfsph.relaxation;
    let mut iterations = 0u32;
    let err = loop {
        let kv_sum = &s.kv_sum;
        let (sum, _) = frame.residual(&a.velocity, &mut s.k, |i, rate| {
            if density[i] < min_rho {
                // Free surface: no divergence pressure (and none carried on).
                return (-kv_sum[i], 0.0);
            }
            // Projected Jacobi: the increment may lower the pressure, never below zero.
            let dk = (omega * rate * inv_d[i] / dt).max(-kv_sum[i]);
            // The complementarity residual, as in the density solve.
            let e = if kv_sum[i] > 0.0 {
                rate.abs()
            } else {
                rate.max(0.0)
            };
            (dk, e * dt / rho0)
        });
        let err = sum / n as f64;
        if (err <= f64::from(dfsph.divergence_tolerance) && iterations >= 1) || iterations >= max {
            break err;
        }
        frame.push(&s.k, dt, &mut a.velocity);
        add_into(&mut s.kv_sum, &s.k);
        iterations += 1;
    };
    stats.divergence_iterations = iterations;
    stats.divergence_error = err as f32;
    stats.total_divergence_iterations += u64::from(iterations);
    if err > f64::from(dfsph.divergence_tolerance) {
        stats.unconverged_divergence_steps += 1;
    }
}
