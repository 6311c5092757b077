//! The benchmark: the same small scene with both boundary methods.

use std::time::Instant;

use bevy_app::{App, PluginGroup};
use glam::Vec3;
use rainstain_mesh::{SdfSettings, uv_sphere};
use rainstain_sph::prelude::*;
use rainstain_wall::{
    Wall, WallContacts, WallParams, WallPlugin, WallStats, WallTables, WallWeightsPlugin,
    particles_inside,
};

use crate::particles::{BoundaryNeighbours, BoundaryParticles};
use crate::plugin::BoundaryParticlesPlugin;

/// The scene of [`compare_boundary_methods`]: a block of water dropped on a sphere.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareSettings {
    /// Particles along each side of the block (the block has `side³`).
    pub block_side: u32,
    /// Steps to run.
    pub steps: u32,
    /// Sphere radius, metres.
    pub sphere_radius_m: f32,
    /// SDF nodes along the sphere's box (64 like the paper).
    pub sdf_nodes: u32,
    /// Adhesion k_w.
    pub adhesion_k_w: f32,
}

impl Default for CompareSettings {
    fn default() -> Self {
        Self {
            block_side: 16,
            steps: 400,
            sphere_radius_m: 0.15,
            sdf_nodes: 64,
            adhesion_k_w: 1000.0,
        }
    }
}

/// What one boundary method cost and did on the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryMethodReport {
    /// `"wall_weights"` or `"boundary_particles"`.
    pub method: String,
    /// Steps run.
    pub steps: u32,
    /// Mean wall-clock time of one whole step, seconds.
    pub wall_s_per_step: f64,
    /// Bytes held by the method's own data at the end: tables and contacts for the wall
    /// weights; boundary particles, their grid, neighbour lists and contacts for the other.
    /// The SDF, which both use for the collision, is not counted.
    pub memory_bytes: usize,
    /// Particles found inside the sphere after a motion and put back ([`WallStats`]).
    pub penetrations_corrected: u64,
    /// Particles inside at the end (0 is required).
    pub particles_inside_at_end: usize,
    /// Boundary particles sampled (0 for the wall weights).
    pub boundary_particles: usize,
    /// Fluid particles left at the end (the rest fell out of the domain).
    pub fluid_particles_at_end: usize,
}

fn run(settings: &CompareSettings, sdf: &Wall, particles_method: bool) -> BoundaryMethodReport {
    let (s, h) = (0.01, 0.02);
    let mut params = SphParams {
        spacing_m: s,
        support_radius_m: h,
        ..Default::default()
    };
    params.time_step = TimeStepMode::Fixed {
        dt_s: params.max_stable_dt_s(),
    };
    let r = settings.sphere_radius_m;
    let mut app = App::new();
    app.insert_resource(params);
    app.insert_resource(WallParams {
        adhesion_k_w: settings.adhesion_k_w,
        ..Default::default()
    });
    app.insert_resource(DomainBox::open(Vec3::splat(-3.0 * r), Vec3::splat(3.0 * r)));
    if particles_method {
        app.add_plugins((
            SphPlugin,
            WallPlugin
                .build()
                .disable::<WallWeightsPlugin>()
                .add(BoundaryParticlesPlugin),
        ));
    } else {
        app.add_plugins((SphPlugin, WallPlugin));
    }
    app.finish();
    app.cleanup();
    let world = app.world_mut();
    world.spawn(sdf.clone());
    let n = settings.block_side.max(1);
    let half = (n as f32 - 1.0) * 0.5 * s;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let p = Vec3::new(
                    i as f32 * s - half + 0.3 * r,
                    r + 0.5 * s + j as f32 * s,
                    k as f32 * s - half,
                );
                world.spawn((FluidParticle, Position(p), Velocity(Vec3::ZERO)));
            }
        }
    }
    let mut seconds = 0.0;
    for _ in 0..settings.steps {
        let t0 = Instant::now();
        // A blow-up is reported by the counts (particles go missing), not as a panic.
        let _ = rainstain_sph::step(world);
        seconds += t0.elapsed().as_secs_f64();
    }
    let contacts = world.resource::<WallContacts>().heap_bytes();
    let (memory_bytes, boundary_particles) = if particles_method {
        let bp = world.resource::<BoundaryParticles>();
        (
            contacts + bp.heap_bytes() + world.resource::<BoundaryNeighbours>().heap_bytes(),
            bp.len(),
        )
    } else {
        (contacts + world.resource::<WallTables>().heap_bytes(), 0)
    };
    let stats = *world.resource::<WallStats>();
    BoundaryMethodReport {
        method: if particles_method {
            "boundary_particles"
        } else {
            "wall_weights"
        }
        .into(),
        steps: settings.steps,
        wall_s_per_step: seconds / settings.steps.max(1) as f64,
        memory_bytes,
        penetrations_corrected: stats.penetrations_corrected,
        particles_inside_at_end: particles_inside(world),
        boundary_particles,
        fluid_particles_at_end: world.resource::<FluidArrays>().len(),
    }
}

/// Runs the scene (a `block_side³` block dropped on a sphere, fixed dt at the CFL bound) with
/// Harada's wall weights and with Akinci's boundary particles, and reports both, in that order.
/// Returns an empty list if the sphere's SDF cannot be built (it can for any positive radius).
pub fn compare_boundary_methods(settings: &CompareSettings) -> Vec<BoundaryMethodReport> {
    let r = settings.sphere_radius_m.abs().max(0.01);
    let sdf_settings = SdfSettings {
        max_nodes: settings.sdf_nodes,
        margin_m: 0.04,
        ..Default::default()
    };
    let Ok(sphere) = Wall::from_mesh(uv_sphere(Vec3::ZERO, r, 64), &sdf_settings) else {
        return Vec::new();
    };
    let settings = CompareSettings {
        sphere_radius_m: r,
        ..settings.clone()
    };
    vec![
        run(&settings, &sphere, false),
        run(&settings, &sphere, true),
    ]
}
