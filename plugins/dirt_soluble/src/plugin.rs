//! `SolubleDirtPlugin`.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use rainstain_dirt::{DirtSet, SOLUBLE, register_kind, sync_channels};
use rainstain_sph::SimStep;

use crate::params::SolubleParams;
use crate::stain::{give_newborn_particles, stain_on_contact};

/// Soluble dirt (stain): every new particle carries `concentration_kg_per_kg` of its mass;
/// touching a dirty wall it hands a fraction per second to the surface, where the stain stays.
/// Needs `SphPlugin` and `DirtPlugin`. Parameters: [`SolubleParams`].
#[derive(Default)]
pub struct SolubleDirtPlugin;

impl Plugin for SolubleDirtPlugin {
    fn build(&self, app: &mut App) {
        if register_kind(app, SOLUBLE).is_none() {
            eprintln!("warning: no room for dirt kind `{SOLUBLE}`; the soluble model is off");
            return;
        }
        app.init_resource::<SolubleParams>();
        app.init_schedule(SimStep);
        app.edit_schedule(SimStep, |s| {
            s.add_systems((
                give_newborn_particles
                    .after(sync_channels)
                    .in_set(DirtSet::Prepare),
                stain_on_contact.in_set(DirtSet::Transfer),
            ));
        });
    }
}
