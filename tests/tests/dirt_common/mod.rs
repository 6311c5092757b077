//! Shared scene builder and checks of the dirt tests (`tests/dirt_*.rs`).
#![allow(dead_code)]

use bevy_app::App;
use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain_dirt::{
    DirtLedger, DirtPlugin, DirtVolume, DirtVolumeSettings, Evaporation, INSOLUBLE, SOLUBLE,
};
use rainstain_dirt_insoluble::{InsolubleDirtPlugin, InsolubleParams};
use rainstain_dirt_soluble::{SolubleDirtPlugin, SolubleParams};
use rainstain_emit::{DripLineEmitter, DripLineEmitterPlugin};
use rainstain_mesh::{SdfSettings, TriMesh};
use rainstain_sph::prelude::*;
use rainstain_wall::{Wall, WallParams, WallPlugin};

/// Relative tolerance of the conservation checks.
pub const CONSERVATION_TOL: f64 = 1e-6;

/// SPH parameters of the small dirt scenes: 1 cm particles, h = 2 cm.
pub fn sph() -> SphParams {
    SphParams {
        spacing_m: 0.01,
        support_radius_m: 0.02,
        stiffness_k: 400.0,
        viscosity_mu: 0.2,
        ..Default::default()
    }
}

/// An app with the core, the real walls, the drip-line emitter and both dirt models.
pub fn app(adhesion_k_w: f32, voxel_m: f32) -> App {
    let mut app = App::new();
    app.insert_resource(sph());
    app.insert_resource(WallParams {
        adhesion_k_w,
        ..Default::default()
    });
    app.insert_resource(DirtVolumeSettings {
        voxel_size_m: Some(voxel_m),
        margin_m: Some(0.03),
    });
    app.add_plugins((
        SphPlugin,
        WallPlugin,
        DripLineEmitterPlugin,
        DirtPlugin,
        InsolubleDirtPlugin,
        SolubleDirtPlugin,
    ));
    app.finish();
    app.cleanup();
    app
}

/// Spawns a mesh wall with an SDF of cell ≈ `cell_m`.
pub fn spawn_mesh_wall(world: &mut World, mesh: TriMesh, cell_m: f32) -> Entity {
    let (lo, hi) = mesh.bounds();
    let longest = (hi - lo).max_element() + 0.1;
    let settings = SdfSettings {
        max_nodes: (longest / cell_m).ceil() as u32 + 1,
        margin_m: 0.05,
        ..Default::default()
    };
    let wall = Wall::from_mesh(mesh, &settings).expect("sdf");
    world.spawn(wall).id()
}

/// Spawns an analytic wall with no dirt volume.
pub fn spawn_plane(world: &mut World, point: Vec3, normal: Vec3) -> Entity {
    world
        .spawn(Wall::analytic(
            "ground",
            rainstain_mesh::Plane::through(point, normal),
        ))
        .id()
}

/// A drip line `from`–`to` (metres), `rate` drops per second, stopping at `stop_s`.
pub fn spawn_drip(world: &mut World, from: Vec3, to: Vec3, rate: f32, stop_s: f64) {
    world.spawn(DripLineEmitter::new(from, to, rate, 11).with_times(0.0, Some(stop_s)));
}

/// The soluble channel of every volume, in entity order.
pub fn soluble_snapshot(world: &mut World) -> Vec<Vec<f64>> {
    let mut q = world.query::<(Entity, &DirtVolume)>();
    let mut v: Vec<_> = q
        .iter(world)
        .map(|(e, v)| {
            (
                e,
                v.channel(SOLUBLE)
                    .map(|c| c.stored_kg().to_vec())
                    .unwrap_or_default(),
            )
        })
        .collect();
    v.sort_by_key(|(e, _)| *e);
    v.into_iter().map(|(_, c)| c).collect()
}

/// What the every-step checks found.
#[derive(Debug, Default, Clone)]
pub struct RunReport {
    /// Steps run.
    pub steps: u64,
    /// The largest conservation error seen, per kind (insoluble, soluble).
    pub max_error: [f64; 2],
    /// Voxels whose soluble amount ever went down (should be 0).
    pub soluble_decreases: usize,
    /// Particles alive at the end.
    pub alive: usize,
}

/// Steps until `until_s` of simulated time, checking conservation and the soluble channel
/// every step.
pub fn run_checked(world: &mut World, until_s: f64) -> RunReport {
    let mut report = RunReport::default();
    let mut before = soluble_snapshot(world);
    while world.resource::<SimClock>().time_s < until_s {
        rainstain_sph::step(world).expect("step");
        report.steps += 1;
        let ledger = world.resource::<DirtLedger>();
        for (i, name) in [INSOLUBLE, SOLUBLE].iter().enumerate() {
            let k = ledger.by_name(name).expect("kind");
            report.max_error[i] = report.max_error[i].max(k.conservation_error);
        }
        ledger
            .check(CONSERVATION_TOL)
            .unwrap_or_else(|e| panic!("step {}: {e}", report.steps));
        let now = soluble_snapshot(world);
        for (a, b) in before.iter().zip(&now) {
            if a.len() == b.len() {
                report.soluble_decreases += a.iter().zip(b).filter(|(x, y)| y < x).count();
            }
        }
        before = now;
    }
    let mut q = world.query_filtered::<(), With<FluidParticle>>();
    report.alive = q.iter(world).count();
    report
}

/// Insoluble kg at the surface point `p` of `wall`'s volume (trilinear sample).
pub fn sample(world: &World, wall: Entity, channel: &str, p: Vec3) -> f64 {
    let v = world.get::<DirtVolume>(wall).expect("volume");
    v.channel_index(channel).map_or(0.0, |c| v.sample(c, p))
}

/// Sum of `channel` over the voxels whose centres lie in `[lo, hi]`, kg.
pub fn sum_in_box(world: &World, wall: Entity, channel: &str, lo: Vec3, hi: Vec3) -> f64 {
    let v = world.get::<DirtVolume>(wall).expect("volume");
    let Some(c) = v.channel_index(channel) else {
        return 0.0;
    };
    v.stored_voxels(c)
        .filter(|(at, _)| {
            let x = v.voxel_centre(at.x, at.y, at.z);
            x.cmpge(lo).all() && x.cmple(hi).all()
        })
        .map(|(_, kg)| kg)
        .sum()
}

/// Keeps the defaults visible in one place for the reports.
pub fn describe_models(world: &World) -> String {
    format!(
        "{:?}\n{:?}\n{:?}",
        world.resource::<InsolubleParams>(),
        world.resource::<SolubleParams>(),
        world.resource::<Evaporation>()
    )
}
