//! `SphPlugin`: the fluid core's resources, schedule and systems.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::{ApplyDeferred, SingleThreadedExecutor};

use crate::arrays::{FluidArrays, gather_and_sort, write_back};
use crate::clock::{ParticleCounters, ParticleLimit, SimClock};
use crate::density::{apply_equation_of_state, compute_fluid_density};
use crate::domain::{
    DomainWallTable, PendingRemovals, add_domain_wall_density, apply_domain_wall_force,
    constrain_to_domain, remove_pending_particles,
};
use crate::gravity::apply_gravity;
use crate::grid::NeighbourGrid;
use crate::health::{SimError, SimHealth, check_particles_finite};
use crate::integrate::{advance_clock, advance_particles, choose_time_step};
use crate::params::SphParams;
use crate::pressure::apply_pressure_force;
use crate::schedule::{DensitySet, ForceSet, GridSet, IntegrateSet, SimSet, SimStep};
use crate::timing::{StageTimings, end_stage_timer, end_step_timer, start_step_timer};
use crate::viscosity::apply_viscosity_force;

/// The SPH core: Müller 2003 density, pressure, viscosity, gravity, symplectic Euler, the
/// neighbour grid and the [`SimStep`] schedule. Names no emitter, wall or dirt model.
///
/// Inserts default [`SphParams`] unless they are already present.
#[derive(Default)]
pub struct SphPlugin;

impl Plugin for SphPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<SphParams>()
            .init_resource::<NeighbourGrid>()
            .init_resource::<FluidArrays>()
            .init_resource::<SimClock>()
            .init_resource::<ParticleCounters>()
            .init_resource::<ParticleLimit>()
            .init_resource::<PendingRemovals>()
            .init_resource::<DomainWallTable>()
            .init_resource::<SimHealth>()
            .init_resource::<StageTimings>();
        app.init_schedule(SimStep);
        app.edit_schedule(SimStep, |schedule| {
            configure_step_schedule(schedule);
            add_core_systems(schedule);
        });
    }
}

/// Orders the stages and picks the single-threaded executor: systems run one after another in a
/// fixed order (each is parallel inside, with rayon), so results never depend on thread timing.
pub fn configure_step_schedule(schedule: &mut Schedule) {
    schedule.set_executor(SingleThreadedExecutor::new());
    schedule.configure_sets(
        (
            SimSet::Emit,
            SimSet::Grid,
            SimSet::Density,
            SimSet::Forces,
            SimSet::Integrate,
            SimSet::Dirt,
            SimSet::Clock,
        )
            .chain(),
    );
    schedule.configure_sets(
        (GridSet::Sort, GridSet::Boundary)
            .chain()
            .in_set(SimSet::Grid),
    );
    schedule.configure_sets(
        (
            DensitySet::Fluid,
            DensitySet::Boundary,
            DensitySet::EquationOfState,
        )
            .chain()
            .in_set(SimSet::Density),
    );
    schedule.configure_sets(
        (
            ForceSet::Pressure,
            ForceSet::Viscosity,
            ForceSet::Boundary,
            ForceSet::External,
        )
            .chain()
            .in_set(SimSet::Forces),
    );
    schedule.configure_sets(
        (
            IntegrateSet::TimeStep,
            IntegrateSet::Advance,
            IntegrateSet::Constrain,
            IntegrateSet::Check,
            IntegrateSet::WriteBack,
            IntegrateSet::BookRemovals,
            IntegrateSet::Remove,
        )
            .chain()
            .in_set(SimSet::Integrate),
    );
}

/// Adds the core's systems to a step schedule (already configured by [`configure_step_schedule`]),
/// with the stage timers of [`StageTimings`].
pub fn add_core_systems(schedule: &mut Schedule) {
    add_stage_timers(schedule);
    schedule.add_systems((
        gather_and_sort.in_set(GridSet::Sort),
        compute_fluid_density.in_set(DensitySet::Fluid),
        add_domain_wall_density.in_set(DensitySet::Boundary),
        apply_equation_of_state
            .in_set(DensitySet::EquationOfState)
            .run_if(explicit_pressure),
        apply_pressure_force
            .in_set(ForceSet::Pressure)
            .run_if(explicit_pressure),
        apply_viscosity_force.in_set(ForceSet::Viscosity),
        apply_domain_wall_force
            .in_set(ForceSet::Boundary)
            .run_if(explicit_pressure),
        apply_gravity.in_set(ForceSet::External),
        choose_time_step
            .in_set(IntegrateSet::TimeStep)
            .run_if(explicit_pressure),
        advance_particles.in_set(IntegrateSet::Advance),
        constrain_to_domain.in_set(IntegrateSet::Constrain),
        check_particles_finite.in_set(IntegrateSet::Check),
        write_back.in_set(IntegrateSet::WriteBack),
        (remove_pending_particles, ApplyDeferred)
            .chain()
            .in_set(IntegrateSet::Remove),
        advance_clock.in_set(SimSet::Clock),
    ));
}

/// Marks an app whose pressure comes from an implicit solver plugin (such as
/// `rainstain_pressure_dfsph`): insert it and the core's equation of state, pressure force,
/// domain-wall force and sound-speed time step stand aside, so that the plugin can set ρ-derived
/// pressures, the domain walls' pressure and dt itself. Without it (the default) the core runs
/// exactly as before.
#[derive(Resource, Debug, Default, Clone, Copy)]
pub struct ImplicitPressureSolver;

/// Run condition: true unless an [`ImplicitPressureSolver`] is present.
pub fn explicit_pressure(solver: Option<Res<ImplicitPressureSolver>>) -> bool {
    solver.is_none()
}

/// The timers between the chained stages (see [`crate::timing`]). The emit stage's commands are
/// applied before its timer stops, so spawning counts as emitting.
fn add_stage_timers(schedule: &mut Schedule) {
    schedule.add_systems((
        start_step_timer.before(SimSet::Emit),
        (ApplyDeferred, end_stage_timer(SimSet::Emit))
            .chain()
            .after(SimSet::Emit)
            .before(SimSet::Grid),
        end_step_timer.after(SimSet::Clock),
    ));
    let later = [
        SimSet::Grid,
        SimSet::Density,
        SimSet::Forces,
        SimSet::Integrate,
        SimSet::Dirt,
        SimSet::Clock,
    ];
    for pair in later.windows(2) {
        schedule.add_systems(end_stage_timer(pair[0]).after(pair[0]).before(pair[1]));
    }
}

/// Runs one [`SimStep`] on `world` and reports the first error of the run, if any.
pub fn step(world: &mut World) -> Result<(), SimError> {
    world.run_schedule(SimStep);
    // What `App::update` does after each frame: without it the removed-component events of
    // every despawned particle pile up for the whole run (measured: about 5 MiB per 30 s of
    // the default scene's rain at a steady particle count).
    world.clear_trackers();
    match &world.resource::<SimHealth>().error {
        Some(e) => Err(e.clone()),
        None => Ok(()),
    }
}

/// An exclusive system that runs one [`SimStep`]: add it to a host app's `Update` to advance
/// the simulation once per frame.
pub fn run_sim_step(world: &mut World) {
    world.run_schedule(SimStep);
}
