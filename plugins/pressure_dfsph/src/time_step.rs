//! The step of an incompressible solver: a velocity CFL, not the speed of sound.

use bevy_ecs::prelude::*;
use rainstain_sph::integrate::MIN_DT_S;
use rainstain_sph::{FluidArrays, SimClock, SphParams};
use rayon::prelude::*;

use crate::params::DfsphParams;

/// dt = min(max_dt, cfl·spacing/v_max), at least the core's smallest step: no particle moves
/// more than `cfl` spacings in a step (Bender & Koschier's rule with the particle diameter =
/// the spacing). Chosen from the velocities at the start of the step, before the solves, which
/// need it.
pub fn dfsph_dt(params: &DfsphParams, spacing_m: f32, v_max_m_s: f32) -> f32 {
    let mut dt = params.max_dt_s;
    if v_max_m_s > 0.0 {
        dt = dt.min(params.cfl * spacing_m / v_max_m_s);
    }
    dt.max(MIN_DT_S)
}

/// [`ForceSet::Pressure`](rainstain_sph::ForceSet), first: writes this step's dt to the clock
/// (the core's sound-speed step stands aside while the solver is in).
pub fn choose_dfsph_time_step(
    params: Res<SphParams>,
    dfsph: Res<DfsphParams>,
    arrays: Res<FluidArrays>,
    mut clock: ResMut<SimClock>,
) {
    // A maximum is exact in any order: the same for any thread count.
    let v2 = arrays
        .velocity
        .par_iter()
        .with_min_len(4096)
        .map(|v| v.length_squared())
        .reduce(|| 0.0, f32::max);
    clock.dt_s = dfsph_dt(&dfsph, params.spacing_m, v2.sqrt());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_follows_the_fastest_particle_up_to_the_cap() {
        let p = DfsphParams::default();
        assert_eq!(dfsph_dt(&p, 0.02, 0.0), p.max_dt_s);
        assert_eq!(dfsph_dt(&p, 0.02, 1.0), p.max_dt_s);
        assert!((dfsph_dt(&p, 0.02, 4.0) - 0.4 * 0.02 / 4.0).abs() < 1e-9);
        assert_eq!(dfsph_dt(&p, 0.02, 1e12), MIN_DT_S);
    }
}
