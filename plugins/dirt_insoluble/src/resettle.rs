//! Dust settling again in a dry spell between two rain events: the exposure law of the initial
//! layer ([`InsolubleParams::density_kg_m2`]), scaled by the spell's share of that layer.

use bevy_ecs::prelude::*;
use rainstain_dirt::{DirtKinds, DirtLedger, DirtVolume, ExposedSurfaces, INSOLUBLE};
use rainstain_wall::Wall;

use crate::params::InsolubleParams;
use crate::seed::{InsolubleSeeded, seed_wall};

/// Settles `fraction` of the initial dust layer again on every seeded volume (walls in entity
/// order, so the float sums are the same in every run), on top of what lies there, and books
/// it as entering the run. Returns the kg added. Does nothing without the insoluble model or
/// for a fraction that is not finite and > 0.
pub fn resettle_dust(world: &mut World, fraction: f64) -> f64 {
    if !(fraction.is_finite() && fraction > 0.0) {
        return 0.0;
    }
    let Some(kind) = world
        .get_resource::<DirtKinds>()
        .and_then(|k| k.get(INSOLUBLE))
    else {
        return 0.0;
    };
    let Some(base) = world.get_resource::<InsolubleParams>().copied() else {
        return 0.0;
    };
    // The same law, every term scaled: the settled layer is `fraction` of the initial one.
    let params = InsolubleParams {
        base_kg_m2: base.base_kg_m2 * fraction,
        floor_kg_m2: base.floor_kg_m2 * fraction,
        ..base
    };
    // The seeding's exposed surfaces, made once (their winding queries are the costly part).
    let mut exposed = world.remove_resource::<ExposedSurfaces>();
    let mut q = world.query_filtered::<(Entity, &Wall, &mut DirtVolume), With<InsolubleSeeded>>();
    let mut walls: Vec<_> = q.iter_mut(world).collect();
    walls.sort_by_key(|(e, _, _)| *e);
    let mut total = 0.0;
    for (e, wall, mut volume) in walls {
        let Some(channel) = volume.channel_index(INSOLUBLE) else {
            continue;
        };
        total += seed_wall(&mut volume, channel, (e, wall), exposed.as_mut(), &params);
    }
    if let Some(cache) = exposed {
        world.insert_resource(cache);
    }
    world.resource_mut::<DirtLedger>().add_initial(kind, total);
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    use bevy_app::App;
    use glam::Vec3;
    use rainstain_dirt::DirtPlugin;
    use rainstain_mesh::{SdfGrid, SdfSettings, box_mesh};

    #[test]
    fn a_dry_spell_adds_its_share_of_the_initial_layer_and_books_it() {
        let mut app = App::new();
        app.add_plugins((
            rainstain_sph::SphPlugin,
            DirtPlugin,
            crate::InsolubleDirtPlugin,
        ));
        let cube = box_mesh(Vec3::ZERO, Vec3::ONE);
        let sdf = SdfGrid::build(
            &cube,
            &SdfSettings {
                max_nodes: 16,
                ..Default::default()
            },
        )
        .unwrap();
        let world = app.world_mut();
        world.spawn(Wall {
            name: "cube".into(),
            sdf: Arc::new(sdf),
            mesh: Some(Arc::new(cube)),
        });
        rainstain_sph::step(world).unwrap();
        let before = world
            .resource::<DirtLedger>()
            .by_name(INSOLUBLE)
            .unwrap()
            .initial_kg;
        let p = InsolubleParams::default();
        let layer = p.base_kg_m2 + 6.0 * p.floor_kg_m2;
        assert!((before - layer).abs() < 1e-9);
        let added = resettle_dust(world, 0.25);
        assert!((added - 0.25 * layer).abs() < 1e-9 * layer, "{added}");
        rainstain_sph::step(world).unwrap();
        let books = world
            .resource::<DirtLedger>()
            .by_name(INSOLUBLE)
            .unwrap()
            .clone();
        assert!((books.initial_kg - 1.25 * layer).abs() < 1e-9 * layer);
        assert!(books.conservation_error < 1e-12, "{books:?}");
        assert_eq!(resettle_dust(world, 0.0), 0.0);
        assert_eq!(resettle_dust(world, f64::NAN), 0.0);
    }
}
