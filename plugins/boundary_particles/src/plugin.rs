//! [`BoundaryParticlesPlugin`]: swaps in for `rainstain_wall::WallWeightsPlugin`.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use rainstain_sph::{DensitySet, ForceSet, GridSet, SimStep};
use rainstain_wall::WallParams;

use crate::adhesion::apply_boundary_adhesion;
use crate::density::add_boundary_density;
use crate::friction::apply_boundary_friction;
use crate::particles::{
    BoundaryNeighbours, BoundaryParticles, find_boundary_neighbours, update_boundary_particles,
};
use crate::pressure::apply_boundary_pressure;

/// Akinci boundary particles on every mesh wall: density, pressure, friction and adhesion.
/// Keep `WallCollisionPlugin` (no penetration) and disable `WallWeightsPlugin`:
/// `WallPlugin.build().disable::<WallWeightsPlugin>().add(BoundaryParticlesPlugin)`.
#[derive(Default)]
pub struct BoundaryParticlesPlugin;

impl Plugin for BoundaryParticlesPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<WallParams>()
            .init_resource::<BoundaryParticles>()
            .init_resource::<BoundaryNeighbours>();
        app.add_systems(
            SimStep,
            (
                (update_boundary_particles, find_boundary_neighbours)
                    .chain()
                    .in_set(GridSet::Boundary),
                add_boundary_density.in_set(DensitySet::Boundary),
                (
                    apply_boundary_pressure,
                    apply_boundary_friction,
                    apply_boundary_adhesion,
                )
                    .chain()
                    .in_set(ForceSet::Boundary),
            ),
        );
    }
}
