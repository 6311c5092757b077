//! Stopping a run that went wrong: NaN, infinity, blow-up.

use bevy_ecs::prelude::*;
use glam::Vec3A;
use rayon::prelude::*;

use crate::arrays::FluidArrays;
use crate::clock::SimClock;
use crate::params::SphParams;

/// What went wrong, where and when.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "simulation stopped at step {step} (t = {time_s:.4} s): particle {particle} has {quantity} = {value}"
)]
pub struct SimError {
    /// The step in which it happened.
    pub step: u64,
    /// Simulated time, seconds.
    pub time_s: f64,
    /// The particle (entity) that showed it.
    pub particle: Entity,
    /// Which quantity: "position", "velocity", "density", "pressure", "acceleration" or "speed".
    pub quantity: &'static str,
    /// The offending value, printed.
    pub value: String,
}

/// The first error of the run, if any. The runner checks it after every step.
#[derive(Resource, Debug, Default, Clone)]
pub struct SimHealth {
    /// Set by [`check_particles_finite`]; never cleared by the core.
    pub error: Option<SimError>,
}

/// Integrate stage: finds the first particle (by slot) with a non-finite value or a speed past
/// [`SphParams::blow_up_speed_m_s`], and records it in [`SimHealth`].
pub fn check_particles_finite(
    params: Res<SphParams>,
    clock: Res<SimClock>,
    arrays: Res<FluidArrays>,
    mut health: ResMut<SimHealth>,
) {
    if health.error.is_some() {
        return;
    }
    let limit2 = params.blow_up_speed_m_s * params.blow_up_speed_m_s;
    let a = &*arrays;
    let bad = (0..a.len()).into_par_iter().find_first(|&i| {
        !(a.position[i].is_finite()
            && a.velocity[i].is_finite()
            && a.density[i].is_finite()
            && a.pressure[i].is_finite()
            && a.acceleration[i].is_finite())
            || a.velocity[i].length_squared() > limit2
    });
    if let Some(i) = bad {
        let v3 = |v: Vec3A| format!("[{}, {}, {}]", v.x, v.y, v.z);
        let (quantity, value) = if !a.position[i].is_finite() {
            ("position", v3(a.position[i]))
        } else if !a.velocity[i].is_finite() {
            ("velocity", v3(a.velocity[i]))
        } else if !a.density[i].is_finite() {
            ("density", a.density[i].to_string())
        } else if !a.pressure[i].is_finite() {
            ("pressure", a.pressure[i].to_string())
        } else if !a.acceleration[i].is_finite() {
            ("acceleration", v3(a.acceleration[i]))
        } else {
            (
                "speed",
                format!(
                    "{} m/s, past the blow-up limit of {} m/s",
                    a.velocity[i].length(),
                    params.blow_up_speed_m_s
                ),
            )
        };
        health.error = Some(SimError {
            step: clock.step,
            time_s: clock.time_s,
            particle: a.entity[i],
            quantity,
            value,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::components::{FluidParticle, Position, Velocity};
    use crate::testing::{step_world, world_with_particles};
    use glam::Vec3;

    #[test]
    fn a_nan_stops_the_run_naming_step_particle_and_quantity() {
        let mut world = world_with_particles(SphParams::default(), &[Vec3::ZERO], Vec3::ZERO);
        step_world(&mut world);
        assert!(world.resource::<SimHealth>().error.is_none());
        let bad = world
            .spawn((
                FluidParticle,
                Position(Vec3::new(1.0, 0.0, 0.0)),
                Velocity(Vec3::new(f32::NAN, 0.0, 0.0)),
            ))
            .id();
        step_world(&mut world);
        let e = world
            .resource::<SimHealth>()
            .error
            .clone()
            .expect("detected");
        assert_eq!(e.particle, bad);
        assert!(e.quantity == "velocity" || e.quantity == "position", "{e}");
        assert_eq!(e.step, 1);
        let text = e.to_string();
        assert!(
            text.contains("step 1") && text.contains(&format!("{bad}")),
            "{text}"
        );
    }

    #[test]
    fn a_blow_up_speed_stops_the_run() {
        let mut world = world_with_particles(
            SphParams::default(),
            &[Vec3::ZERO],
            Vec3::new(0.0, 1000.0, 0.0),
        );
        step_world(&mut world);
        let e = world
            .resource::<SimHealth>()
            .error
            .clone()
            .expect("detected");
        assert_eq!(e.quantity, "speed");
    }
}
