//! A second boundary method for rainstain: boundary particles sampled on the mesh surfaces
//! (Akinci et al. 2012), each with the volume-based mass ψ_b = ρ0 / Σ_b' W(x_b − x_b'), adding
//! to the fluid's density and pushing with the symmetric boundary pressure; friction and the
//! paper's adhesion summed over them (each weighted by ψ_b/m, so k_w means the same as with the
//! wall weights). The collision (no particle inside an object) stays the SDF's, from
//! `rainstain_wall::WallCollisionPlugin`.
//!
//! Boundary particles sit in their own static grid, sorted once; each step every fluid particle
//! finds its boundary neighbours once ([`BoundaryNeighbours`]) for the four systems.
//! Walls without a mesh (analytic planes, the domain box) get no particles: they only collide.
//!
//! ```
//! use bevy_app::{App, PluginGroup};
//! use glam::Vec3;
//! use rainstain_boundary_particles::{BoundaryParticles, BoundaryParticlesPlugin};
//! use rainstain_mesh::{SdfSettings, box_mesh};
//! use rainstain_sph::prelude::*;
//! use rainstain_wall::{Wall, WallPlugin, WallWeightsPlugin, particles_inside};
//!
//! let mut app = App::new();
//! app.insert_resource(SphParams { spacing_m: 0.01, support_radius_m: 0.02, ..Default::default() });
//! app.add_plugins((
//!     SphPlugin,
//!     WallPlugin.build().disable::<WallWeightsPlugin>().add(BoundaryParticlesPlugin),
//! ));
//! app.finish();
//! app.cleanup();
//! let world = app.world_mut();
//! let cube = box_mesh(Vec3::new(-0.1, -0.1, -0.1), Vec3::new(0.1, 0.0, 0.1));
//! let settings = SdfSettings { max_nodes: 32, margin_m: 0.04, ..Default::default() };
//! world.spawn(Wall::from_mesh(cube, &settings).unwrap());
//! world.spawn((FluidParticle, Position(Vec3::new(0.0, 0.03, 0.0))));
//! for _ in 0..200 {
//!     rainstain_sph::step(world).unwrap();
//! }
//! assert!(world.resource::<BoundaryParticles>().len() > 100);
//! assert_eq!(particles_inside(world), 0);
//! ```

pub mod adhesion;
pub mod compare;
pub mod density;
pub mod friction;
pub mod particles;
pub mod plugin;
pub mod pressure;
pub mod sampling;

pub use adhesion::apply_boundary_adhesion;
pub use compare::{BoundaryMethodReport, CompareSettings, compare_boundary_methods};
pub use density::add_boundary_density;
pub use friction::apply_boundary_friction;
pub use particles::{
    BoundaryNeighbours, BoundaryParticles, find_boundary_neighbours, update_boundary_particles,
};
pub use plugin::BoundaryParticlesPlugin;
pub use pressure::apply_boundary_pressure;
pub use sampling::sample_mesh_surface;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_methods_run_the_tiny_scene_without_penetration() {
        let reports = compare_boundary_methods(&CompareSettings {
            block_side: 5,
            steps: 300,
            sphere_radius_m: 0.06,
            sdf_nodes: 32,
            adhesion_k_w: 1000.0,
        });
        assert_eq!(reports.len(), 2);
        assert_eq!(reports[0].method, "wall_weights");
        assert_eq!(reports[1].method, "boundary_particles");
        for r in &reports {
            eprintln!("{r:?}");
            assert_eq!(r.steps, 300);
            assert_eq!(r.particles_inside_at_end, 0, "{}", r.method);
            assert!(r.wall_s_per_step > 0.0 && r.memory_bytes > 0);
            assert!(r.fluid_particles_at_end > 0);
        }
        assert!(reports[1].boundary_particles > 500);
        assert!(reports[1].memory_bytes > reports[0].memory_bytes);
    }

    /// The default scene, for numbers: `cargo test --release -p rainstain_boundary_particles
    /// -- --ignored --nocapture`.
    #[test]
    #[ignore]
    fn default_scene_numbers() {
        for r in compare_boundary_methods(&CompareSettings::default()) {
            eprintln!("{r:?}");
            assert_eq!(r.particles_inside_at_end, 0);
        }
    }
}
