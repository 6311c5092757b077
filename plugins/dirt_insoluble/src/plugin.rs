//! `InsolubleDirtPlugin`.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use rainstain_dirt::{DirtSet, INSOLUBLE, register_kind, sync_channels};
use rainstain_sph::SimStep;

use crate::params::InsolubleParams;
use crate::seed::seed_insoluble;
use crate::wash::wash_and_deposit;

/// Insoluble dirt (dust): seeded on every dirt volume by face orientation on the first step,
/// washed off by flowing water, carried and deposited where the water slows, evaporates or
/// leaves the surface. Needs `SphPlugin` and `DirtPlugin`. Parameters: [`InsolubleParams`].
#[derive(Default)]
pub struct InsolubleDirtPlugin;

impl Plugin for InsolubleDirtPlugin {
    fn build(&self, app: &mut App) {
        if register_kind(app, INSOLUBLE).is_none() {
            eprintln!("warning: no room for dirt kind `{INSOLUBLE}`; the insoluble model is off");
            return;
        }
        app.init_resource::<InsolubleParams>();
        app.init_schedule(SimStep);
        app.edit_schedule(SimStep, |s| {
            s.add_systems((
                seed_insoluble.after(sync_channels).in_set(DirtSet::Prepare),
                wash_and_deposit.in_set(DirtSet::Transfer),
            ));
        });
    }
}
