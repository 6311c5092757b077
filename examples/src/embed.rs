//! Embedding rainstain in a host application.
//!
//! The host owns the `App` and its main loop. It adds its own systems to `Update`, adds
//! [`RainstainPlugins`] with the rain emitter swapped for its own emitter
//! ([`ShowerHeadPlugin`]), and advances the simulation one [`SimStep`] per frame by adding
//! [`rainstain::run_sim_step`] to `Update`. After the loop it reads the [`DirtVolume`] of the
//! wall and the [`DirtLedger`] back.
//!
//! [`run_embedded`] is the whole example: `examples/embed_host_app.rs` prints what it returns
//! and `tests/embed.rs` checks it.

use std::f32::consts::TAU;

use bevy_app::{App, Plugin, PluginGroup, Update};
use bevy_ecs::prelude::*;
use glam::{Vec2, Vec3};
use rainstain::emit::{ParticleSpawner, QueuedThisStep, RainIntensity};
use rainstain::mesh::{Plane, SdfSettings, box_mesh};
use rainstain::prelude::*;

/// The host's own emitter: a shower head, a disc of nozzles laid out on a sunflower (Vogel)
/// spiral, each drop from the next nozzle, falling at `speed_m_s`. Deterministic.
#[derive(Component, Clone, Debug, PartialEq)]
pub struct ShowerHead {
    /// Centre of the disc, metres (the disc is horizontal).
    pub centre: Vec3,
    /// Radius of the disc, metres.
    pub radius_m: f32,
    /// Drops per second.
    pub rate_drops_per_s: f64,
    /// Downward speed of a new drop, m/s.
    pub speed_m_s: f32,
    /// Fraction of a drop carried to the next step.
    pub carry: f64,
    /// Drops spawned so far (also the index of the next nozzle).
    pub emitted: u64,
}

impl ShowerHead {
    /// A shower head at `centre` of radius `radius_m` giving `rate_drops_per_s` at 2 m/s.
    pub fn new(centre: Vec3, radius_m: f32, rate_drops_per_s: f64) -> Self {
        Self {
            centre,
            radius_m,
            rate_drops_per_s,
            speed_m_s: 2.0,
            carry: 0.0,
            emitted: 0,
        }
    }

    /// Where nozzle `k` is: the `k`-th point of a 997-point sunflower spiral over the disc.
    pub fn nozzle(&self, k: u64) -> Vec3 {
        const NOZZLES: u64 = 997;
        let golden = TAU * (1.0 - 1.0 / 1.618_034);
        let i = (k % NOZZLES) as f32;
        let r = self.radius_m * ((i + 0.5) / NOZZLES as f32).sqrt();
        let (s, c) = (golden * i).sin_cos();
        self.centre + Vec3::new(r * c, 0.0, r * s)
    }
}

/// Emit stage: spawns the drops due from every [`ShowerHead`].
pub fn emit_shower_heads(mut heads: Query<&mut ShowerHead>, mut spawner: ParticleSpawner) {
    let dt = spawner.expected_dt_s();
    for mut head in &mut heads {
        if !(head.rate_drops_per_s.is_finite() && head.rate_drops_per_s > 0.0) {
            continue;
        }
        head.carry += head.rate_drops_per_s * dt;
        let n = head.carry.floor() as usize;
        head.carry -= n as f64;
        let v = Vec3::new(0.0, -head.speed_m_s, 0.0);
        let drops: Vec<(Vec3, Vec3)> = (0..n as u64)
            .map(|i| (head.nozzle(head.emitted + i), v))
            .collect();
        let spawned = spawner.spawn(drops);
        head.emitted += spawned as u64;
    }
}

/// The host's emitter plugin: [`emit_shower_heads`] in [`SimSet::Emit`].
#[derive(Default)]
pub struct ShowerHeadPlugin;

impl Plugin for ShowerHeadPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<QueuedThisStep>()
            .add_systems(SimStep, emit_shower_heads.in_set(SimSet::Emit));
    }
}

/// The host's own frame counter, advanced by a host system in `Update`.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HostFrames {
    /// Frames (host `Update` runs) so far.
    pub frames: u64,
    /// Frames in which the host saw the simulation clock advance by exactly one step.
    pub frames_with_one_step: u64,
    /// The simulation step the host saw at the end of the last frame.
    pub last_sim_step: u64,
}

/// Host system, before the simulation step: counts frames.
pub fn host_count_frames(mut frames: ResMut<HostFrames>) {
    frames.frames += 1;
}

/// Host system, after the simulation step: checks the clock advanced once this frame.
pub fn host_watch_clock(mut frames: ResMut<HostFrames>, clock: Res<SimClock>) {
    if clock.step == frames.last_sim_step + 1 {
        frames.frames_with_one_step += 1;
    }
    frames.last_sim_step = clock.step;
}

/// What one dirt volume holds at the end.
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeSummary {
    /// The wall's name.
    pub wall: String,
    /// Voxels along x, y, z.
    pub dims: [u32; 3],
    /// `(channel name, kg in the volume)`.
    pub channels: Vec<(String, f64)>,
}

/// What an embedded run produced.
#[derive(Clone, Debug)]
pub struct Summary {
    /// The host's frame bookkeeping.
    pub host: HostFrames,
    /// Simulation steps completed.
    pub sim_steps: u64,
    /// Simulated time, seconds.
    pub sim_time_s: f64,
    /// Particles the core counted as emitted, all emitters together.
    pub emitted_total: u64,
    /// Particles the shower head says it emitted.
    pub emitted_by_shower_head: u64,
    /// Whether a `RainEmitter` entity was present (it was: its plugin was disabled).
    pub rain_emitter_entities: usize,
    /// Particles alive at the end.
    pub alive: usize,
    /// Particles that left the domain.
    pub left_domain: u64,
    /// Every dirt volume, by wall.
    pub volumes: Vec<VolumeSummary>,
    /// The dirt books at the end.
    pub ledger: DirtLedger,
    /// The first simulation error, if any.
    pub error: Option<String>,
}

/// Builds the host app: host systems, rainstain (rain emitter swapped for the shower head), a
/// block on the ground, the shower head above it, and a rain emitter entity that must stay idle.
pub fn build_host_app() -> App {
    let mut app = App::new();
    // Parameters go in before the plugins, which only insert defaults for what is missing.
    app.insert_resource(SphParams::default());
    app.insert_resource(DomainBox::open(
        Vec3::new(-0.5, -0.1, -0.5),
        Vec3::new(0.5, 1.0, 0.5),
    ));
    app.add_plugins(
        RainstainPlugins
            .build()
            .disable::<RainEmitterPlugin>()
            .add(ShowerHeadPlugin),
    );
    // The host's own systems and the simulation step, in one frame.
    app.init_resource::<HostFrames>();
    app.add_systems(
        Update,
        (host_count_frames, rainstain::run_sim_step, host_watch_clock).chain(),
    );
    app.finish();
    app.cleanup();

    let world = app.world_mut();
    let mut block = box_mesh(Vec3::new(-0.15, 0.0, -0.15), Vec3::new(0.15, 0.3, 0.15));
    block.name = "block".into();
    let sdf = SdfSettings {
        max_nodes: 48,
        margin_m: 0.1,
        ..Default::default()
    };
    world.spawn(Wall::from_mesh(block, &sdf).expect("a box has an SDF"));
    world.spawn(Wall::analytic(
        "ground",
        Plane::through(Vec3::ZERO, Vec3::Y),
    ));
    world.spawn(ShowerHead::new(Vec3::new(0.0, 0.45, 0.0), 0.12, 4000.0));
    // Its plugin is disabled, so this emitter must never emit.
    world.spawn(RainEmitter::new(
        Vec2::splat(-0.4),
        Vec2::splat(0.4),
        0.9,
        RainIntensity::DropsPerSecondPerM2(5000.0),
        1,
    ));
    app
}

/// Runs the host loop for `frames` frames (one simulation step each) and reads the results.
pub fn run_embedded(frames: u64) -> Summary {
    let mut app = build_host_app();
    for _ in 0..frames {
        app.update();
        if app.world().resource::<SimHealth>().error.is_some() {
            break;
        }
    }
    summarize(&mut app)
}

/// Reads the dirt volumes, the ledger and the counters back from a host app.
pub fn summarize(app: &mut App) -> Summary {
    let world = app.world_mut();
    let mut volumes: Vec<VolumeSummary> = world
        .query::<(&Wall, &DirtVolume)>()
        .iter(world)
        .map(|(wall, v)| VolumeSummary {
            wall: wall.name.clone(),
            dims: v.dims.to_array(),
            channels: v
                .channels()
                .iter()
                .enumerate()
                .map(|(i, c)| (c.name.clone(), v.total_kg(i)))
                .collect(),
        })
        .collect();
    volumes.sort_by(|a, b| a.wall.cmp(&b.wall));
    let emitted_by_shower_head = world
        .query::<&ShowerHead>()
        .iter(world)
        .map(|h| h.emitted)
        .sum();
    let rain_emitter_entities = world.query::<&RainEmitter>().iter(world).count();
    let alive = world
        .query_filtered::<(), With<FluidParticle>>()
        .iter(world)
        .count();
    let clock = *world.resource::<SimClock>();
    let counters = *world.resource::<ParticleCounters>();
    Summary {
        host: *world.resource::<HostFrames>(),
        sim_steps: clock.step,
        sim_time_s: clock.time_s,
        emitted_total: counters.emitted,
        emitted_by_shower_head,
        rain_emitter_entities,
        alive,
        left_domain: counters.left_domain,
        volumes,
        ledger: world.resource::<DirtLedger>().clone(),
        error: world
            .resource::<SimHealth>()
            .error
            .as_ref()
            .map(|e| e.to_string()),
    }
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "host frames: {} ({} advanced the simulation by one step)",
            self.host.frames, self.host.frames_with_one_step
        )?;
        writeln!(
            f,
            "simulation: {} steps, {:.4} s; {} particles emitted ({} by the shower head), \
             {} alive, {} left the domain",
            self.sim_steps,
            self.sim_time_s,
            self.emitted_total,
            self.emitted_by_shower_head,
            self.alive,
            self.left_domain
        )?;
        for v in &self.volumes {
            writeln!(
                f,
                "dirt volume on `{}` ({}×{}×{} voxels):",
                v.wall, v.dims[0], v.dims[1], v.dims[2]
            )?;
            for (name, kg) in &v.channels {
                writeln!(f, "  {name:>10}: {kg:.6e} kg")?;
            }
        }
        writeln!(f, "dirt ledger:")?;
        for k in &self.ledger.kinds {
            writeln!(
                f,
                "  {:>10}: initial {:.6e} kg = surface {:.6e} + carried {:.6e} + left {:.6e} \
                 + removed {:.6e}; error {:.2e}",
                k.name,
                k.initial_kg,
                k.on_surface_kg,
                k.carried_kg,
                k.left_domain_kg,
                k.removed_other_kg,
                k.conservation_error
            )?;
        }
        if let Some(e) = &self.error {
            writeln!(f, "error: {e}")?;
        }
        Ok(())
    }
}
