//! The step schedule and its stages.

use bevy_ecs::schedule::{ScheduleLabel, SystemSet};

/// One simulation step. The standalone runner and host apps run it with
/// `world.run_schedule(SimStep)` (or the [`run_sim_step`](crate::run_sim_step) system).
#[derive(ScheduleLabel, Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct SimStep;

/// The stages of a step, in this order.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SimSet {
    /// Emitters spawn particles.
    Emit,
    /// Particles are sorted into the neighbour grid and copied into the hot arrays.
    Grid,
    /// Density (fluid and walls) and pressure.
    Density,
    /// Pressure, viscosity, adhesion, gravity and other forces, summed into accelerations.
    Forces,
    /// Time step, motion, collisions, checks, write-back to the components.
    Integrate,
    /// Dirt models wash, carry and deposit dirt.
    Dirt,
    /// The clock advances to the end of the step: every stage before sees the step's start
    /// time in [`SimClock::time_s`](crate::SimClock) and its length in `dt_s`.
    Clock,
}

/// Order inside [`SimSet::Grid`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GridSet {
    /// Sorting and neighbour lists.
    Sort,
    /// Per-particle boundary data for the sorted slots (wall distances), after the sort.
    Boundary,
}

/// Order inside [`SimSet::Density`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DensitySet {
    /// The fluid's own density sum.
    Fluid,
    /// Boundary (wall) contributions added to the density.
    Boundary,
    /// Pressure from density.
    EquationOfState,
}

/// Order inside [`SimSet::Forces`], fixed so that the float sums are reproducible.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ForceSet {
    /// Fluid pressure.
    Pressure,
    /// Fluid viscosity.
    Viscosity,
    /// Boundary forces: wall pressure, friction, adhesion.
    Boundary,
    /// External forces: gravity, wind, drag.
    External,
}

/// Order inside [`SimSet::Integrate`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum IntegrateSet {
    /// Choose dt.
    TimeStep,
    /// Move the particles.
    Advance,
    /// Collisions: no particle ends a step inside a wall; particles past open faces are marked.
    Constrain,
    /// NaN, infinity and blow-up checks.
    Check,
    /// Copy the arrays back to the components.
    WriteBack,
    /// Plugins book what the particles in `PendingRemovals` take with them (the dirt they
    /// carry), before they are despawned.
    BookRemovals,
    /// The particles in `PendingRemovals` are despawned and counted: the one way particles
    /// leave the world (a later stage that removes particles pushes them onto
    /// `PendingRemovals` and runs `remove_pending_particles` after its own booking).
    Remove,
}
