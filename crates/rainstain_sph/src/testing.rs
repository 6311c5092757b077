//! Helpers for unit tests of single systems on a hand-made [`World`], here and in other crates.

use bevy_ecs::prelude::*;
use bevy_ecs::system::{IntoSystem, RunSystemOnce};
use glam::Vec3;

use crate::arrays::{FluidArrays, gather_and_sort};
use crate::clock::{ParticleCounters, ParticleLimit, SimClock};
use crate::components::{FluidParticle, Position, Velocity};
use crate::density::{apply_equation_of_state, compute_fluid_density};
use crate::domain::PendingRemovals;
use crate::grid::NeighbourGrid;
use crate::health::SimHealth;
use crate::params::SphParams;
use crate::plugin::configure_step_schedule;
use crate::schedule::SimStep;

/// A world with the core's resources and one particle at each of `positions`, all moving at
/// `velocity`. It has no schedule; see [`step_world`].
pub fn world_with_particles(params: SphParams, positions: &[Vec3], velocity: Vec3) -> World {
    let mut world = World::new();
    world.insert_resource(params);
    world.init_resource::<NeighbourGrid>();
    world.init_resource::<FluidArrays>();
    world.init_resource::<SimClock>();
    world.init_resource::<ParticleCounters>();
    world.init_resource::<ParticleLimit>();
    world.init_resource::<PendingRemovals>();
    world.init_resource::<SimHealth>();
    world.init_resource::<crate::domain::DomainWallTable>();
    for &p in positions {
        world.spawn((FluidParticle, Position(p), Velocity(velocity)));
    }
    world
}

/// `n × n × n` lattice points from `origin` with `spacing` metres.
pub fn lattice(origin: Vec3, n: usize, spacing: f32) -> Vec<Vec3> {
    let mut out = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                out.push(origin + Vec3::new(i as f32, j as f32, k as f32) * spacing);
            }
        }
    }
    out
}

/// Runs one system once on `world`.
pub fn run_system<M>(world: &mut World, system: impl IntoSystem<(), (), M>) {
    world
        .run_system_once(system)
        .expect("system runs on the test world");
}

/// Runs the grid and density stages (sort, density, equation of state).
pub fn run_until_density(world: &mut World) {
    run_system(world, gather_and_sort);
    run_system(world, compute_fluid_density);
    run_system(world, apply_equation_of_state);
}

/// Runs one full core step (no emitters, walls or dirt) on a world made by
/// [`world_with_particles`], adding the core schedule on first use.
pub fn step_world(world: &mut World) {
    if !world
        .get_resource::<bevy_ecs::schedule::Schedules>()
        .is_some_and(|s| s.contains(SimStep))
    {
        let mut schedule = Schedule::new(SimStep);
        configure_step_schedule(&mut schedule);
        crate::plugin::add_core_systems(&mut schedule);
        world.add_schedule(schedule);
    }
    world.run_schedule(SimStep);
}

/// Positions of all particles, in query order.
pub fn positions(world: &mut World) -> Vec<Vec3> {
    let mut q = world.query_filtered::<&Position, With<FluidParticle>>();
    q.iter(world).map(|p| p.0).collect()
}
