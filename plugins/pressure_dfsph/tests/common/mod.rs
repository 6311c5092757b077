//! Shared set-up of the DFSPH tests: a block of water on the rest lattice in a tank.

#![allow(dead_code)]

use bevy_app::App;
use bevy_ecs::entity::Entity;
use glam::Vec3;
use rainstain_pressure_dfsph::{DfsphParams, DfsphPlugin};
use rainstain_sph::prelude::*;
use rainstain_sph::stats::density_error;

/// An app with the SPH core (and DFSPH when `dfsph` is given), a tank `tank` (m) with floor and
/// side walls, and a block of `nx × ny × nz` particles on the rest lattice from the origin.
pub fn tank_app(
    params: SphParams,
    dfsph: Option<DfsphParams>,
    tank: Vec3,
    (nx, ny, nz): (u32, u32, u32),
) -> App {
    let s = params.spacing_m;
    let mut app = App::new();
    app.insert_resource(params);
    app.insert_resource(DomainBox::tank(Vec3::ZERO, tank));
    app.add_plugins(SphPlugin);
    if let Some(d) = dfsph {
        app.insert_resource(d);
        app.add_plugins(DfsphPlugin);
    }
    app.finish();
    app.cleanup();
    let world = app.world_mut();
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let p = (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * s;
                world.spawn((FluidParticle, Position(p)));
            }
        }
    }
    app
}

/// The bench's dam break at `side`³ particles (viscosity 0.1, a tank four columns long,
/// three high, one deep) with DFSPH's defaults.
pub fn dam_break(side: u32) -> App {
    let params = SphParams {
        viscosity_mu: 0.1,
        ..Default::default()
    };
    let w = side as f32 * params.spacing_m;
    tank_app(
        params,
        Some(DfsphParams::default()),
        Vec3::new(4.0 * w, 3.0 * w, w),
        (side, side, side),
    )
}

/// Steps until `seconds` of simulated time; returns the largest density error seen.
pub fn run_for(app: &mut App, seconds: f64) -> f32 {
    let world = app.world_mut();
    let params = world.resource::<SphParams>().clone();
    let mut max_err = 0.0f32;
    let end = world.resource::<SimClock>().time_s + seconds;
    while world.resource::<SimClock>().time_s < end {
        rainstain_sph::step(world).expect("stable");
        max_err = max_err.max(density_error(world.resource::<FluidArrays>(), &params).max);
    }
    max_err
}

/// Positions and velocities of every particle by entity order, as bits (for exact comparison).
pub fn state_bits(app: &mut App) -> Vec<(u64, [u32; 6])> {
    let world = app.world_mut();
    let mut q = world.query::<(Entity, &Position, &Velocity)>();
    let mut out: Vec<_> = q
        .iter(world)
        .map(|(e, p, v)| {
            (
                e.to_bits(),
                [
                    p.0.x.to_bits(),
                    p.0.y.to_bits(),
                    p.0.z.to_bits(),
                    v.0.x.to_bits(),
                    v.0.y.to_bits(),
                    v.0.z.to_bits(),
                ],
            )
        })
        .collect();
    out.sort_unstable();
    out
}
