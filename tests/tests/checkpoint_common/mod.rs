//! Shared by the checkpoint and memory tests: a small rain-on-a-box scene and a bit-exact
//! snapshot of a run's state.

#![allow(dead_code)]

use bevy_ecs::prelude::*;
use rainstain::dirt::{CarriedDirt, DirtLedger, DirtVolume, SurfaceContact};
use rainstain::scene::Scene;
use rainstain::sph::{
    Acceleration, Density, FluidParticle, ParticleCounters, Position, Pressure, SimClock, Velocity,
};
use rainstain::wall::{Wall, WallStats};

/// Rain, a point source, a drip line and a block (at 0.1 s) over a 20 cm box on the ground;
/// insoluble and soluble dirt; quick evaporation. Coarse (2 cm spacing) so it runs in seconds.
pub const BOX_RAIN: &str = r#"(
    name: "box-rain",
    seed: 7,
    duration_s: 1.0,
    domain: (min: [-0.3, -0.05, -0.3], max: [0.3, 0.7, 0.3]),
    resolution: (sdf_nodes: 24),
    sph: (spacing_m: 0.02, support_radius_m: 0.04,
          time_step: Adaptive(cfl: 0.4, max_dt_s: 0.002), max_particles: 20000),
    wall: (boundary: WallWeights, adhesion_k_w: 1000.0, drag_per_s: 30.0, impact_friction: 0.1),
    objects: [(name: "box", shape: Box(min: [-0.1, 0.0, -0.1], max: [0.1, 0.2, 0.1]))],
    ground: (height_m: 0.0),
    emitters: [
        Rain(area_min: [-0.15, -0.15], area_max: [0.15, 0.15], height_m: 0.5,
             intensity: DropsPerSecondPerM2(6000.0), drop_speed_m_s: 1.0,
             wind_m_s: [0.2, 0.0, 0.0]),
        Point(position: [0.05, 0.4, 0.0], rate_drops_per_s: 100.0,
              velocity_m_s: [0.0, -1.0, 0.0]),
        DripLine(from: [-0.1, 0.45, 0.05], to: [0.1, 0.45, 0.05], rate_drops_per_s: 80.0,
                 velocity_m_s: [0.0, -0.5, 0.0]),
        Block(min: [-0.06, 0.25, -0.06], max: [0.06, 0.33, 0.06], at_s: 0.1),
    ],
    dirt: [Insoluble(), Soluble()],
    evaporation: LifetimeS(0.15),
    outputs: (png: false, ply: false, glb: false, uv_texture: false, volume: true, stats: true),
)"#;

/// [`BOX_RAIN`] with overrides (`path=value`).
pub fn box_rain(overrides: &[&str]) -> Scene {
    let mut scene = Scene::from_str(BOX_RAIN, "box_rain.ron").expect("the test scene parses");
    scene
        .apply_overrides(overrides.iter())
        .expect("the overrides apply");
    scene
}

/// One particle, every field as bits.
pub type ParticleBits = (
    [u32; 3],
    [u32; 3],
    u32,
    u32,
    [u32; 3],
    [u64; rainstain::dirt::MAX_DIRT_KINDS],
    bool,
    Option<String>,
    [u32; 3],
    [u64; 3],
);

/// A wall's name and each channel's name and voxels as bits.
pub type WallVolumeBits = (String, Vec<(String, Vec<u64>)>);

/// Everything that must agree between an uninterrupted and a resumed run, as bits.
#[derive(Debug, PartialEq)]
pub struct Snapshot {
    pub clock: SimClock,
    pub counters: ParticleCounters,
    pub wall_stats: WallStats,
    pub ledger: DirtLedger,
    /// Particles in query iteration order.
    pub particles: Vec<ParticleBits>,
    /// (wall name, every voxel of every channel as bits).
    pub volumes: Vec<WallVolumeBits>,
}

fn bits3(v: glam::Vec3) -> [u32; 3] {
    v.to_array().map(f32::to_bits)
}

/// The state of `world` as bits.
pub fn snapshot(world: &mut World) -> Snapshot {
    let mut walls = world.query::<(Entity, &Wall)>();
    let names: Vec<(Entity, String)> = walls
        .iter(world)
        .map(|(e, w)| (e, w.name.clone()))
        .collect();
    let wall_name = |e: Entity| {
        names
            .iter()
            .find(|(w, _)| *w == e)
            .map(|(_, n)| n.clone())
            .unwrap_or_else(|| "?".into())
    };
    let mut q = world.query_filtered::<(
        &Position,
        &Velocity,
        &Density,
        &Pressure,
        &Acceleration,
        &CarriedDirt,
        &SurfaceContact,
    ), With<FluidParticle>>();
    let particles = q
        .iter(world)
        .map(|(p, v, d, pr, a, dirt, c)| {
            (
                bits3(p.0),
                bits3(v.0),
                d.0.to_bits(),
                pr.0.to_bits(),
                bits3(a.0),
                dirt.kg.map(f64::to_bits),
                c.in_contact,
                c.wall.map(wall_name),
                bits3(c.last_surface_point),
                [c.last_contact_time_s, c.contact_time_s, c.resting_time_s].map(f64::to_bits),
            )
        })
        .collect();
    let mut vq = world.query::<(&Wall, &DirtVolume)>();
    let volumes = vq
        .iter(world)
        .map(|(w, v)| {
            (
                w.name.clone(),
                v.channels()
                    .iter()
                    .map(|c| {
                        (
                            c.name.clone(),
                            c.stored_kg().iter().map(|x| x.to_bits()).collect(),
                        )
                    })
                    .collect(),
            )
        })
        .collect();
    Snapshot {
        clock: *world.resource::<SimClock>(),
        counters: *world.resource::<ParticleCounters>(),
        wall_stats: *world.resource::<WallStats>(),
        ledger: world.resource::<DirtLedger>().clone(),
        particles,
        volumes,
    }
}

/// Steps `world` until its clock reaches `t_s`.
pub fn run_until(world: &mut World, t_s: f64) {
    while world.resource::<SimClock>().time_s < t_s {
        rainstain::step(world).expect("the test scene runs without blow-up");
    }
}

/// The first difference between two snapshots, for a readable failure.
pub fn first_difference(a: &Snapshot, b: &Snapshot) -> String {
    if a.clock != b.clock {
        return format!("clock {:?} vs {:?}", a.clock, b.clock);
    }
    if a.counters != b.counters {
        return format!("counters {:?} vs {:?}", a.counters, b.counters);
    }
    if a.wall_stats != b.wall_stats {
        return format!("wall stats {:?} vs {:?}", a.wall_stats, b.wall_stats);
    }
    if a.ledger != b.ledger {
        return format!("ledger {:?} vs {:?}", a.ledger, b.ledger);
    }
    if a.particles.len() != b.particles.len() {
        return format!("{} vs {} particles", a.particles.len(), b.particles.len());
    }
    if let Some(i) = (0..a.particles.len()).find(|&i| a.particles[i] != b.particles[i]) {
        return format!(
            "particle {i} (query order): {:?} vs {:?}",
            a.particles[i], b.particles[i]
        );
    }
    if a.volumes != b.volumes {
        return "dirt volumes differ".into();
    }
    "none".into()
}
