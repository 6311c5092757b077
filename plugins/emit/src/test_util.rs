//! Helpers shared by the tests of this crate.

use bevy_app::{App, Plugins};
use bevy_ecs::prelude::*;
use bevy_ecs::system::RunSystemOnce;
use glam::Vec3;
use rainstain_sph::prelude::*;

/// The fixed dt of the tests, seconds (under the default parameters' CFL bound of 5.06e-4 s).
pub const DT_S: f32 = 5e-4;

/// Default parameters with a fixed dt of [`DT_S`].
pub fn fixed_params() -> SphParams {
    SphParams {
        time_step: TimeStepMode::Fixed { dt_s: DT_S },
        ..Default::default()
    }
}

/// An app with the core, `params`, an open domain box that removes fallen drops, and `plugins`.
pub fn app<M>(params: SphParams, plugins: impl Plugins<M>) -> App {
    let mut app = App::new();
    app.insert_resource(params);
    app.insert_resource(DomainBox::open(
        Vec3::new(-2.0, -0.5, -2.0),
        Vec3::new(2.0, 2.0, 2.0),
    ));
    app.add_plugins(SphPlugin).add_plugins(plugins);
    app.finish();
    app.cleanup();
    app
}

/// Steps until the clock reaches `t_s`; returns the number of steps.
pub fn run_until(world: &mut World, t_s: f64) -> usize {
    let mut n = 0;
    while world.resource::<SimClock>().time_s < t_s - 1e-9 {
        rainstain_sph::step(world).unwrap();
        n += 1;
    }
    n
}

/// Runs one emitter system once, outside the step, and returns the particles' positions and
/// velocities as spawned.
pub fn spawn_once<M>(world: &mut World, system: impl IntoSystem<(), (), M>) -> Vec<(Vec3, Vec3)> {
    world.run_system_once(system).unwrap();
    world.flush();
    particles(world)
}

/// Positions and velocities of every particle.
pub fn particles(world: &mut World) -> Vec<(Vec3, Vec3)> {
    world
        .query_filtered::<(&Position, &Velocity), With<FluidParticle>>()
        .iter(world)
        .map(|(p, v)| (p.0, v.0))
        .collect()
}

/// Emitted so far.
pub fn emitted(world: &World) -> u64 {
    world.resource::<ParticleCounters>().emitted
}

/// Asserts that `got` is within `tol` (relative) of `want`.
pub fn assert_close(got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol * want,
        "got {got}, expected {want} ± {:.1}%",
        tol * 100.0
    );
}
