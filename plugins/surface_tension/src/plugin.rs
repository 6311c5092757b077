//! [`SurfaceTensionPlugin`]: the normals and the force, in the forces stage.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use rainstain_sph::{ForceSet, SimSet, SimStep};

use crate::force::apply_surface_tension;
use crate::normals::{SurfaceNormals, compute_surface_normals};
use crate::params::SurfaceTensionParams;

/// Akinci 2013 cohesion and surface tension: [`compute_surface_normals`] then
/// [`apply_surface_tension`], after the fluid viscosity and before the wall forces. Leave it out
/// (or `.disable::<SurfaceTensionPlugin>()` in a plugin group) for a fluid without cohesion,
/// or swap in another model the same way.
#[derive(Default)]
pub struct SurfaceTensionPlugin;

impl Plugin for SurfaceTensionPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<SurfaceTensionParams>()
            .init_resource::<SurfaceNormals>();
        app.add_systems(
            SimStep,
            (compute_surface_normals, apply_surface_tension)
                .chain()
                .in_set(SimSet::Forces)
                .after(ForceSet::Viscosity)
                .before(ForceSet::Boundary),
        );
    }
}
