//! The built-in kinds, registered one line each in [`Registry::standard`] like any plugin
//! kind, and their builders: how each built-in scene section becomes its component or model
//! (one function per kind). A new built-in kind is a section in `rainstain_scene` (with its
//! checks) plus one line and one function here.

use bevy_app::App;
use glam::{Vec2, Vec3};
use rainstain_dirt_insoluble::{InsolubleDirtPlugin, InsolubleParams};
use rainstain_dirt_soluble::{SolubleDirtPlugin, SolubleParams};
use rainstain_emit::{BlockEmitter, DripLineEmitter, PointEmitter, RainEmitter, RainIntensity};
use rainstain_scene::{
    BlockSection, DripLineSection, InsolubleDirt, Intensity, PointSection, RainSection, SolubleDirt,
};
use rainstain_sph::SphParams;

use crate::registry::{EmitterContext, Registry};

impl Registry {
    /// The built-in kinds, one line each: the four emitters, the two dirt models and the two
    /// boundary methods. A scene
    /// names each by its kind name (`Rain(...)`, `Insoluble(...)`), as it names a plugin's.
    pub fn standard() -> Self {
        Self::default()
            .emitter::<RainSection, RainEmitter>("Rain", rain)
            .emitter::<DripLineSection, DripLineEmitter>("DripLine", drip_line)
            .emitter::<PointSection, PointEmitter>("Point", point)
            .emitter::<BlockSection, BlockEmitter>("Block", block)
            .dirt_model::<InsolubleDirt>("Insoluble", add_insoluble)
            .dirt_model::<SolubleDirt>("Soluble", add_soluble)
            .boundary_method("WallWeights", add_wall_weights)
            .boundary_method("BoundaryParticles", add_boundary_particles)
    }
}

/// The walls with Harada's wall weight functions (the paper's method, the default).
pub fn add_wall_weights(app: &mut App) {
    app.add_plugins(rainstain_wall::WallPlugin);
}

/// The walls with sampled boundary particles in place of the wall weights.
pub fn add_boundary_particles(app: &mut App) {
    use bevy_app::PluginGroup;
    app.add_plugins(
        rainstain_wall::WallPlugin
            .build()
            .disable::<rainstain_wall::WallWeightsPlugin>(),
    );
    app.add_plugins(rainstain_boundary_particles::BoundaryParticlesPlugin);
}

/// Start and stop of an emitter's section, seconds of the event, as seconds of the run.
fn times(ctx: &EmitterContext, start_s: f32, stop_s: Option<f32>) -> (f64, Option<f64>) {
    let offset = ctx.event_start_s;
    (
        offset + f64::from(start_s),
        stop_s.map(|s| offset + f64::from(s)),
    )
}

/// `Rain(...)`: the paper's rain.
fn rain(r: RainSection, ctx: &EmitterContext) -> Result<RainEmitter, String> {
    let (start, stop) = times(ctx, r.start_s, r.stop_s);
    let intensity = match r.intensity {
        Intensity::MmPerHour(x) => RainIntensity::MmPerHour(x),
        Intensity::DropsPerSecondPerM2(x) => RainIntensity::DropsPerSecondPerM2(x),
    };
    Ok(RainEmitter::new(
        Vec2::from(r.area_min),
        Vec2::from(r.area_max),
        r.height_m,
        intensity,
        ctx.seed,
    )
    .with_drop_speed(r.drop_speed_m_s)
    .with_wind(Vec3::from(r.wind_m_s))
    .with_times(start, stop))
}

/// `DripLine(...)`: drops along a segment.
fn drip_line(d: DripLineSection, ctx: &EmitterContext) -> Result<DripLineEmitter, String> {
    let (start, stop) = times(ctx, d.start_s, d.stop_s);
    Ok(DripLineEmitter::new(
        Vec3::from(d.from),
        Vec3::from(d.to),
        d.rate_drops_per_s,
        ctx.seed,
    )
    .with_velocity(Vec3::from(d.velocity_m_s))
    .with_times(start, stop))
}

/// `Point(...)`: drops from a point.
fn point(p: PointSection, ctx: &EmitterContext) -> Result<PointEmitter, String> {
    let (start, stop) = times(ctx, p.start_s, p.stop_s);
    Ok(PointEmitter::new(
        Vec3::from(p.position),
        p.rate_drops_per_s,
        Vec3::from(p.velocity_m_s),
        ctx.seed,
    )
    .with_times(start, stop))
}

/// `Block(...)`: a box of particles, once.
fn block(b: BlockSection, ctx: &EmitterContext) -> Result<BlockEmitter, String> {
    Ok(BlockEmitter::new(Vec3::from(b.min), Vec3::from(b.max))
        .with_velocity(Vec3::from(b.velocity_m_s))
        .with_time(ctx.event_start_s + f64::from(b.at_s)))
}

/// The insoluble model's parameters from its scene section: the one place the two meet.
pub fn insoluble_params(d: &InsolubleDirt) -> InsolubleParams {
    InsolubleParams {
        base_kg_m2: d.base_kg_m2 as f64,
        floor_kg_m2: d.floor_kg_m2 as f64,
        exponent: d.exponent_p as f64,
        up: Vec3::from(d.up),
        pickup_per_m: d.pickup_per_m as f64,
        capacity_kg: d.capacity_kg as f64,
        deposit_speed_m_s: d.deposit_speed_m_s,
        deposit_per_s: d.deposit_per_s as f64,
    }
}

/// `Insoluble(...)`: dust washed off and deposited.
fn add_insoluble(app: &mut App, d: InsolubleDirt) {
    app.insert_resource(insoluble_params(&d));
    app.add_plugins(InsolubleDirtPlugin);
}

/// `Soluble(...)`: stain carried by the rain (its concentration per kg of water at the scene's
/// rest density).
fn add_soluble(app: &mut App, d: SolubleDirt) {
    let rest_density = app
        .world()
        .get_resource::<SphParams>()
        .map_or(SphParams::default().rest_density_kg_m3, |p| {
            p.rest_density_kg_m3
        });
    app.insert_resource(SolubleParams {
        concentration_kg_per_kg: d.concentration_kg_m3 as f64 / rest_density as f64,
        transfer_per_s: d.transfer_per_s as f64,
    });
    app.add_plugins(SolubleDirtPlugin);
}
