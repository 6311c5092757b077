//! A custom dirt model: moss grows where the surface stays wet, in kg per second of contact.
//!
//! It uses only the public API of `rainstain_dirt`: it registers a kind (a channel in every
//! volume), reads the step's [`DirtContacts`] in their fixed order, deposits at the surface point
//! and books what it grows as entering the run, so the core's conservation check still holds.
//! The core is not touched; the insoluble and soluble models are not needed.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain_dirt::{
    ContactEvent, DirtContacts, DirtKinds, DirtLedger, DirtPlugin, DirtSet, DirtVolume,
    DirtVolumeSettings, register_kind,
};
use rainstain_mesh::{SdfSettings, box_mesh};
use rainstain_scene::{Checker, DirtRules};
use rainstain_sph::prelude::*;
use rainstain_wall::{Wall, WallPlugin};
use serde::{Deserialize, Serialize};

/// The moss channel's name.
pub const MOSS: &str = "moss";

/// How fast moss grows; also its scene section, `Moss(...)` in `dirt` (see
/// `crate::registry`).
#[derive(Resource, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MossParams {
    /// Moss grown per touching particle per second of contact, kg/s.
    pub growth_kg_per_s: f64,
    /// Moss only grows under water that has been touching for at least this long, seconds
    /// (a splash does not count, a film does).
    pub wet_after_s: f64,
}

impl Default for MossParams {
    fn default() -> Self {
        Self {
            growth_kg_per_s: 1e-6,
            wet_after_s: 0.05,
        }
    }
}

/// The checks `Scene::validate` runs on the section.
impl DirtRules for MossParams {
    fn check(&self, at: &str, c: &mut Checker) {
        c.non_negative(
            &format!("{at}.growth_kg_per_s"),
            self.growth_kg_per_s as f32,
        );
        c.non_negative(&format!("{at}.wet_after_s"), self.wet_after_s as f32);
    }
}

/// The moss model. Add it next to `DirtPlugin`.
#[derive(Default)]
pub struct MossPlugin;

impl Plugin for MossPlugin {
    fn build(&self, app: &mut App) {
        if register_kind(app, MOSS).is_none() {
            eprintln!("warning: no room for dirt kind `{MOSS}`");
            return;
        }
        // A scene's section (`crate::registry`) inserts its parameters before the plugin.
        app.init_resource::<MossParams>();
        app.add_systems(SimStep, grow_moss.in_set(DirtSet::Transfer));
    }
}

/// Dirt stage, transfer: every particle that has been wet long enough grows moss at its surface
/// point, in contact order (deterministic).
pub fn grow_moss(
    params: Res<MossParams>,
    kinds: Res<DirtKinds>,
    contacts: Res<DirtContacts>,
    mut volumes: Query<&mut DirtVolume>,
    mut ledger: ResMut<DirtLedger>,
) {
    let Some(kind) = kinds.get(MOSS) else { return };
    let kg = params.growth_kg_per_s * contacts.dt_s;
    for c in &contacts.contacts {
        if c.event != ContactEvent::Touching || c.contact_time_s < params.wet_after_s {
            continue;
        }
        let Ok(mut volume) = volumes.get_mut(c.wall) else {
            continue;
        };
        let channel = volume.ensure_channel(MOSS);
        let grown = volume.deposit_at(channel, c.surface_point, kg);
        ledger.add_initial(kind, grown);
    }
}

/// What the tiny moss scene produced.
#[derive(Clone, Debug, PartialEq)]
pub struct MossReport {
    /// Moss on the slab at the end, kg.
    pub moss_kg: f64,
    /// Moss on the slab's top face (where the water sits), kg.
    pub moss_on_top_kg: f64,
    /// The moss books' conservation error (grown = on the surface).
    pub conservation_error: f64,
    /// Steps run.
    pub steps: u64,
}

/// A 20 cm slab with a small block of water on it, run for `seconds` with only the core dirt
/// plugin and the moss model.
pub fn run_moss_scene(seconds: f64) -> MossReport {
    let mut app = App::new();
    app.insert_resource(SphParams {
        spacing_m: 0.01,
        support_radius_m: 0.02,
        stiffness_k: 400.0,
        ..Default::default()
    });
    app.insert_resource(DirtVolumeSettings {
        voxel_size_m: Some(0.005),
        margin_m: Some(0.03),
    });
    app.add_plugins((SphPlugin, WallPlugin, DirtPlugin, MossPlugin));
    app.finish();
    app.cleanup();
    let world = app.world_mut();
    world.insert_resource(DomainBox::open(Vec3::splat(-0.3), Vec3::splat(0.3)));
    let slab = box_mesh(Vec3::new(-0.1, -0.05, -0.1), Vec3::new(0.1, 0.0, 0.1));
    let settings = SdfSettings {
        max_nodes: 64,
        margin_m: 0.05,
        ..Default::default()
    };
    let Ok(wall) = Wall::from_mesh(slab, &settings) else {
        return MossReport {
            moss_kg: 0.0,
            moss_on_top_kg: 0.0,
            conservation_error: 0.0,
            steps: 0,
        };
    };
    let slab = world.spawn(wall).id();
    for x in 0..5 {
        for y in 0..3 {
            for z in 0..5 {
                let p = Vec3::new(x as f32 - 2.0, y as f32 + 0.5, z as f32 - 2.0) * 0.01;
                world.spawn((FluidParticle, Position(p)));
            }
        }
    }
    let mut steps = 0;
    while world.resource::<SimClock>().time_s < seconds && rainstain_sph::step(world).is_ok() {
        steps += 1;
    }
    let (moss_kg, moss_on_top_kg) = world.get::<DirtVolume>(slab).map_or((0.0, 0.0), |v| {
        let Some(c) = v.channel_index(MOSS) else {
            return (0.0, 0.0);
        };
        let top = v
            .stored_voxels(c)
            .filter(|(at, _)| v.voxel_centre(at.x, at.y, at.z).y > -0.01)
            .map(|(_, kg)| kg)
            .sum();
        (v.total_kg(c), top)
    });
    let conservation_error = world
        .resource::<DirtLedger>()
        .by_name(MOSS)
        .map_or(f64::NAN, |k| k.conservation_error);
    MossReport {
        moss_kg,
        moss_on_top_kg,
        conservation_error,
        steps,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moss_grows_where_the_water_sits() {
        let r = run_moss_scene(0.3);
        assert!(r.steps > 100);
        assert!(r.moss_kg > 0.0, "{r:?}");
        assert!(
            r.moss_on_top_kg > 0.9 * r.moss_kg,
            "moss is on the wet top face: {r:?}"
        );
        assert!(r.conservation_error < 1e-9, "{r:?}");
    }
}
