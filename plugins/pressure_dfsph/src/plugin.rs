//! [`DfsphPlugin`]: swaps the core's explicit pressure for the DFSPH solves.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use rainstain_sph::{DensitySet, ForceSet, GridSet, ImplicitPressureSolver, SimSet, SimStep};
use rainstain_wall::{WallCornerTable, update_wall_corner_table};

use crate::alpha::compute_alpha_factors;
use crate::density_solver::solve_density;
use crate::divergence::solve_divergence;
use crate::params::DfsphParams;
use crate::state::{DfsphState, DfsphStats};
use crate::time_step::choose_dfsph_time_step;

/// Divergence-free SPH in the core's stages. Add it after `SphPlugin`; it inserts
/// [`ImplicitPressureSolver`], so the core's equation of state, pressure force, domain-wall
/// force and sound-speed time step stand aside, and adds
///
/// * density stage ([`DensitySet::EquationOfState`]): 1/ρ, α and the domain walls' terms;
/// * forces stage, [`ForceSet::Pressure`]: the velocity CFL step, then the divergence solve;
/// * forces stage, after [`ForceSet::External`]: the constant-density solve, which turns the
///   summed non-pressure accelerations into the step's final acceleration.
///
/// Inserts default [`DfsphParams`] unless present.
#[derive(Default)]
pub struct DfsphPlugin;

impl Plugin for DfsphPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<DfsphParams>()
            .init_resource::<DfsphState>()
            .init_resource::<DfsphStats>()
            .init_resource::<WallCornerTable>()
            .insert_resource(ImplicitPressureSolver);
        app.add_systems(
            SimStep,
            (
                update_wall_corner_table.in_set(GridSet::Boundary),
                compute_alpha_factors.in_set(DensitySet::EquationOfState),
                (choose_dfsph_time_step, solve_divergence)
                    .chain()
                    .in_set(ForceSet::Pressure),
                solve_density
                    .in_set(SimSet::Forces)
                    .after(ForceSet::External),
            ),
        );
    }
}
