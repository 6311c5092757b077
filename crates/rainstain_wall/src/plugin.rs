//! The wall plugins: [`WallPlugin`] = [`WallCollisionPlugin`] + [`WallWeightsPlugin`].

use bevy_app::{App, Plugin, PluginGroup, PluginGroupBuilder};
use bevy_ecs::prelude::*;
use rainstain_sph::{DensitySet, ForceSet, GridSet, IntegrateSet, SimStep};

use crate::adhesion::apply_wall_adhesion;
use crate::collision::{WallStats, resolve_wall_collisions};
use crate::contacts::{WallContacts, compute_wall_contacts};
use crate::corner::{WallCornerTable, update_wall_corner_table};
use crate::density::{add_wall_density, update_wall_tables};
use crate::drag::apply_wall_drag;
use crate::film::apply_film_contact;
use crate::friction::apply_wall_friction;
use crate::params::WallParams;
use crate::pinning::apply_wall_pinning;
use crate::pressure::apply_wall_pressure;
use rainstain_sph::wall_table::WallTables;

/// Wall contacts (distance and normal per particle, in `GridSet::Boundary`), the wall drag and
/// the collision (in `IntegrateSet::Constrain`). Every boundary method needs it: it is what keeps particles
/// out of objects.
#[derive(Default)]
pub struct WallCollisionPlugin;

impl Plugin for WallCollisionPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<WallParams>()
            .init_resource::<WallContacts>()
            .init_resource::<WallStats>();
        app.add_systems(
            SimStep,
            (
                compute_wall_contacts.in_set(GridSet::Boundary),
                // Before the domain clamp: the leak check reads the step's path as v dt. The
                // drag acts on the velocity after it.
                (resolve_wall_collisions, apply_wall_drag)
                    .chain()
                    .in_set(IntegrateSet::Constrain)
                    .before(rainstain_sph::domain::constrain_to_domain),
            ),
        );
    }
}

/// Harada's wall weights: the tables, and the wall density, pressure, friction, adhesion and
/// film contact systems, each its own system. Needs the contacts of [`WallCollisionPlugin`].
#[derive(Default)]
pub struct WallWeightsPlugin;

impl Plugin for WallWeightsPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<WallParams>()
            .init_resource::<WallContacts>()
            .init_resource::<WallTables>()
            .init_resource::<WallCornerTable>();
        app.add_systems(
            SimStep,
            (
                (update_wall_tables, update_wall_corner_table).in_set(GridSet::Boundary),
                add_wall_density.in_set(DensitySet::Boundary),
                (
                    apply_wall_pressure,
                    apply_wall_friction,
                    apply_wall_adhesion,
                )
                    .chain()
                    .in_set(ForceSet::Boundary),
                // After the collision (which must see the impacts as they come) and the drag.
                (apply_wall_pinning, apply_film_contact)
                    .chain()
                    .in_set(IntegrateSet::Constrain)
                    .after(apply_wall_drag)
                    .before(rainstain_sph::domain::constrain_to_domain),
            ),
        );
    }
}

/// All of the walls: [`WallCollisionPlugin`] and [`WallWeightsPlugin`]. Swap the boundary
/// method with `WallPlugin.build().disable::<WallWeightsPlugin>().add(OtherMethod)`.
#[derive(Default)]
pub struct WallPlugin;

impl PluginGroup for WallPlugin {
    fn build(self) -> PluginGroupBuilder {
        PluginGroupBuilder::start::<Self>()
            .add(WallCollisionPlugin)
            .add(WallWeightsPlugin)
    }
}
