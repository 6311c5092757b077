//! Forces stage, last: the constant-density solve (Bender & Koschier 2015, §4.1) on the
//! velocities predicted from the other forces, handed to the integrator as an acceleration.

use bevy_ecs::prelude::*;
use rainstain_sph::{FluidArrays, NeighbourGrid, SimClock, SphParams};
use rayon::prelude::*;

use crate::params::DfsphParams;
use crate::passes::{Frame, add_into};
use crate::state::{DfsphState, DfsphStats};

/// After [`ForceSet::External`](rainstain_sph::ForceSet), the last force system: predicts
/// v* = v + dt·a (a = every non-pressure force: viscosity, walls, gravity, plugins), then
/// applies the last step's pressure (warm start) and iterates ρ*_i = ρ_i + dt·Dρ_i/Dt(v*),
/// Δκ_i = ω·(ρ*_i − ρ0)·α_i/dt² (projected: κ_i stays ≥ 0) and
/// v*_i −= dt Σ_j m (Δκ_i/ρ_i + Δκ_j/ρ_j)∇W_ij (the walls mirroring κ_i) until the mean
/// max(ρ* − ρ0, 0)/ρ0 is below `density_tolerance` and the largest below
/// `max_density_tolerance` (at least `min_iterations`, at most `max_iterations`). The acceleration becomes (v* − v)/dt, so the core's integrator, the one
/// place that moves particles, ends the step at v* (to rounding); the pressure written for the
/// outputs is p_i = ρ_i² Σ κ_i/ρ_i, Pa.
#[allow(clippy::too_many_arguments)]
pub fn solve_density(
    params: Res<SphParams>,
    dfsph: Res<DfsphParams>,
    grid: Res<NeighbourGrid>,
    clock: Res<SimClock>,
    mut arrays: ResMut<FluidArrays>,
    mut state: ResMut<DfsphState>,
    mut stats: ResMut<DfsphStats>,
) {
    stats.steps += 1;
    let n = arrays.len();
    if n == 0 {
        stats.density_iterations = 0;
        stats.density_error = 0.0;
        return;
    }
    let dt = clock.dt_s;
    let rho0 = params.rest_density_kg_m3;
    let a = &mut *arrays;
    let s = &mut *state;
    s.v_star.clear();
    s.v_star.extend(
        a.velocity
            .iter()
            .zip(&a.acceleration)
            .map(|(v, acc)| *v + *acc * dt),
    );
    let frame = Frame::new(&params, &grid, &a.position, &s.wall_gradient);
    let (density, inv_d) = (&a.density, &s.inv_denominator);
    let inv_dt2 = 1.0 / (dt * dt);
    // Warm start: the last step's pressure first.
    frame.push(&s.k_sum, dt, &mut s.v_star);
    let omega = dfsph.relaxation;
    let mut iterations = 0u32;
    let (err, max_err) = loop {
        let k_sum = &s.k_sum;
        let (sum, max_err) = frame.residual(&s.v_star, &mut s.k, |i, rate| {
            let excess = density[i] + dt * rate - rho0;
            // Projected Jacobi: the increment may lower the pressure, never below zero.
            let dk = (omega * excess * inv_d[i] * inv_dt2).max(-k_sum[i]);
            // The complementarity residual: a particle under pressure must sit at ρ0 (an
            // expansion there means too much pressure, which the one-sided error of the paper
            // misses after a warm start: measured, a column at rest bounced off its floor).
            let e = if k_sum[i] > 0.0 {
                excess.abs()
            } else {
                excess.max(0.0)
            };
            (dk, e / rho0)
        });
        let err = sum / n as f64;
        let done = err <= f64::from(dfsph.density_tolerance)
            && max_err <= dfsph.max_density_tolerance
            && iterations >= dfsph.min_iterations;
        if done || iterations >= dfsph.max_iterations {
            break (err, max_err);
        }
        frame.push(&s.k, dt, &mut s.v_star);
        add_into(&mut s.k_sum, &s.k);
        iterations += 1;
    };
    let inv_dt = 1.0 / dt;
    a.acceleration
        .par_iter_mut()
        .zip(a.velocity.par_iter().zip(s.v_star.par_iter()))
        .zip(a.pressure.par_iter_mut())
        .zip(a.density.par_iter().zip(s.k_sum.par_iter()))
        .with_min_len(4096)
        .for_each(|(((acc, (v, vs)), p), (rho, ks))| {
            *acc = (*vs - *v) * inv_dt;
            *p = ks * rho * rho;
        });
    crate::warm_start::keep(a, &grid, s);
    stats.density_iterations = iterations;
    stats.density_error = err as f32;
    stats.max_density_error = max_err;
    stats.total_density_iterations += u64::from(iterations);
    if err > f64::from(dfsph.density_tolerance) || max_err > dfsph.max_density_tolerance {
        stats.unconverged_steps += 1;
    }
}
