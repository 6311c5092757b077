//! Integrate stage: the time step and symplectic Euler.

use bevy_ecs::prelude::*;
use rayon::prelude::*;

use crate::arrays::FluidArrays;
use crate::clock::SimClock;
use crate::params::{SphParams, TimeStepMode};

/// The smallest adaptive step before the run is declared blown up, seconds.
pub const MIN_DT_S: f32 = 1e-7;

/// Chooses this step's dt: fixed, or the CFL bound on the speed of sound, the fastest particle
/// and the largest acceleration.
pub fn choose_time_step(
    params: Res<SphParams>,
    arrays: Res<FluidArrays>,
    mut clock: ResMut<SimClock>,
) {
    clock.dt_s = match params.time_step {
        TimeStepMode::Fixed { dt_s } => dt_s,
        TimeStepMode::Adaptive { cfl, max_dt_s } => {
            let (v2, a2) = arrays
                .velocity
                .par_iter()
                .zip(arrays.acceleration.par_iter())
                .with_min_len(4096)
                .map(|(v, a)| (v.length_squared(), a.length_squared()))
                .reduce(|| (0.0, 0.0), |x, y| (x.0.max(y.0), x.1.max(y.1)));
            adaptive_dt(&params, cfl, max_dt_s, v2.sqrt(), a2.sqrt())
        }
    };
}

/// dt = min(max_dt, cfl·h/(c + v_max), cfl·√(h/a_max)), at least [`MIN_DT_S`].
pub fn adaptive_dt(params: &SphParams, cfl: f32, max_dt_s: f32, v_max: f32, a_max: f32) -> f32 {
    let h = params.support_radius_m;
    let c = params.speed_of_sound_m_s();
    let mut dt = max_dt_s.min(cfl * h / (c + v_max));
    if a_max > 0.0 {
        dt = dt.min(cfl * (h / a_max).sqrt());
    }
    dt.max(MIN_DT_S)
}

/// Symplectic Euler: v ← v + a·dt, then x ← x + v·dt.
pub fn advance_particles(clock: Res<SimClock>, mut arrays: ResMut<FluidArrays>) {
    let dt = clock.dt_s;
    let a = &mut *arrays;
    a.position
        .par_iter_mut()
        .zip(a.velocity.par_iter_mut())
        .zip(a.acceleration.par_iter())
        .with_min_len(4096)
        .for_each(|((x, v), acc)| {
            *v += *acc * dt;
            *x += *v * dt;
        });
}

/// [`SimSet::Clock`](crate::SimSet::Clock), the last system of a step: advances the clock.
pub fn advance_clock(mut clock: ResMut<SimClock>) {
    clock.time_s += clock.dt_s as f64;
    clock.step += 1;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::TimeStepMode;
    use crate::testing::world_with_particles;
    use glam::Vec3;

    #[test]
    fn free_fall_matches_the_closed_form() {
        // A lone particle under gravity, fixed dt: symplectic Euler gives
        // y_n = y0 + v0 t + g dt² n(n+1)/2 exactly, which tends to y0 + v0 t + g t²/2.
        let dt = 1e-3f32;
        let params = SphParams {
            time_step: TimeStepMode::Fixed { dt_s: dt },
            viscosity_mu: 0.0,
            ..Default::default()
        };
        let v0 = Vec3::new(0.5, 2.0, 0.0);
        let mut world = world_with_particles(params, &[Vec3::new(0.0, 10.0, 0.0)], v0);
        let n = 500;
        for _ in 0..n {
            crate::testing::step_world(&mut world);
        }
        let t = n as f32 * dt;
        let g = -9.81f32;
        let p = crate::testing::positions(&mut world)[0];
        let exact_discrete = 10.0 + v0.y * t + g * dt * dt * (n * (n + 1)) as f32 / 2.0;
        let closed = 10.0 + v0.y * t + 0.5 * g * t * t;
        assert!(
            (p.y - exact_discrete).abs() < 1e-4,
            "{} vs {exact_discrete}",
            p.y
        );
        assert!((p.y - closed).abs() < 0.5 * g.abs() * dt * t + 1e-4);
        assert!((p.x - v0.x * t).abs() < 1e-4);
        let clock = world.resource::<SimClock>();
        assert_eq!(clock.step, n as u64);
        assert!((clock.time_s - t as f64).abs() < 1e-6);
    }

    #[test]
    fn adaptive_dt_respects_each_bound() {
        let p = SphParams::default();
        let c = p.speed_of_sound_m_s();
        let h = p.support_radius_m;
        assert_eq!(adaptive_dt(&p, 0.4, 1.0, 0.0, 0.0), 0.4 * h / c);
        assert_eq!(adaptive_dt(&p, 0.4, 1e-5, 0.0, 0.0), 1e-5);
        let fast = adaptive_dt(&p, 0.4, 1.0, 10.0 * c, 0.0);
        assert!((fast - 0.4 * h / (11.0 * c)).abs() < 1e-9);
        let acc = adaptive_dt(&p, 0.4, 1.0, 0.0, 1e9);
        assert!((acc - 0.4 * (h / 1e9f32).sqrt()).abs() < 1e-9);
    }
}
