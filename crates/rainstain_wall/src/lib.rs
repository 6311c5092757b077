//! Walls for rainstain: objects as signed distance fields, Harada's wall weight functions,
//! the paper's adhesion, and a collision that keeps every particle out of every object.
//!
//! A [`Wall`] entity holds an SDF (positive in the fluid): a mesh's [`SdfGrid`], a ground
//! [`Plane`], the domain [`BoxInterior`]. Each step:
//!
//! | stage | system | what |
//! | --- | --- | --- |
//! | `GridSet::Boundary` | [`compute_wall_contacts`] | [`WallContacts`]: every wall within h per sorted slot (d, n) |
//! | `GridSet::Boundary` | [`update_wall_tables`] | [`WallTables`], [`WallCornerTable`] rebuilt if h/spacing changed |
//! | `DensitySet::Boundary` | [`add_wall_density`] | ρ += Σ Z_rho(d) − corner overlaps |
//! | `ForceSet::Boundary` | [`apply_wall_pressure`] | a += Σ p Z_press n / ρ² |
//! | `ForceSet::Boundary` | [`apply_wall_friction`] | a += μ_w (0 − v) Σ Z_visc / (ρ0 ρ) |
//! | `ForceSet::Boundary` | [`apply_wall_adhesion`] | a −= Σ k_w Z_w n / ρ |
//! | `IntegrateSet::Constrain` | [`resolve_wall_collisions`] | nobody ends inside; [`WallStats`] |
//! | `IntegrateSet::Constrain` | [`apply_wall_drag`] | v_t ← v_t / (1 + c w(d) dt), per wall |
//! | `IntegrateSet::Constrain` | [`apply_wall_pinning`] | \|v_t\| ← max(0, \|v_t\| − μ k_w Z_w dt / ρ), per wall |
//! | `IntegrateSet::Constrain` | [`apply_film_contact`] | film contact (d < s/2), implicit |
//!
//! The sums are over every wall within h of the particle; each term is one closure over the
//! contact iteration [`WallContacts::for_each_slot`] / [`wall_acceleration`] (see
//! [`contacts`]), which a new wall force adopts the same way; the terms that change velocities
//! after the motion and move the particles with them (pinning, the film contact) use
//! [`contacts::for_each_moving_slot`] (the film contact reads the nearest wall only).
//!
//! [`WallPlugin`] (a plugin group) adds them all: [`WallCollisionPlugin`] (contacts, collision)
//! and [`WallWeightsPlugin`] (tables, density and forces), so another boundary method can
//! replace the wall weights and keep the collision.
//!
//! **Adding a boundary method**: a plugin with a density system in `DensitySet::Boundary` and
//! force systems in `ForceSet::Boundary`, added with
//! `WallPlugin.build().disable::<WallWeightsPlugin>().add(MyMethod)`; the example is
//! `plugins/boundary_particles` (boundary particles, Akinci 2012), which a scene selects with
//! `wall.boundary: BoundaryParticles` (`rainstain::scene_build`).
//!
//! ```
//! use bevy_app::App;
//! use glam::Vec3;
//! use rainstain_mesh::Plane;
//! use rainstain_sph::prelude::*;
//! use rainstain_wall::{Wall, WallParams, WallPlugin, particles_inside};
//!
//! let mut app = App::new();
//! app.insert_resource(SphParams { spacing_m: 0.01, support_radius_m: 0.02, ..Default::default() });
//! app.insert_resource(WallParams { adhesion_k_w: 100.0, ..Default::default() });
//! app.add_plugins((SphPlugin, WallPlugin));
//! app.finish();
//! app.cleanup();
//! let world = app.world_mut();
//! world.spawn(Wall::analytic("ground", Plane::through(Vec3::ZERO, Vec3::Y)));
//! // A particle falling fast onto the ground.
//! world.spawn((FluidParticle, Position(Vec3::new(0.0, 0.05, 0.0)), Velocity(Vec3::new(0.0, -5.0, 0.0))));
//! for _ in 0..200 {
//!     rainstain_sph::step(world).unwrap();
//! }
//! assert_eq!(particles_inside(world), 0);
//! let y = world.query::<&Position>().single(world).unwrap().0.y;
//! assert!(y > 0.0 && y < 0.02, "it rests on the ground, y = {y}");
//! ```
//!
//! [`SdfGrid`]: rainstain_mesh::SdfGrid
//! [`Plane`]: rainstain_mesh::Plane
//! [`BoxInterior`]: rainstain_mesh::BoxInterior

pub mod adhesion;
pub mod collision;
pub mod components;
pub mod contacts;
pub mod corner;
pub mod density;
pub mod drag;
pub mod film;
pub mod friction;
pub mod leaks;
pub mod params;
pub mod pinning;
pub mod plugin;
pub mod pressure;
pub mod testing;

pub use adhesion::apply_wall_adhesion;
pub use collision::{WallStats, particles_inside, resolve_wall_collisions};
pub use components::Wall;
pub use contacts::{
    NO_WALL, SharedSdf, SlotState, WallContact, WallContacts, compute_wall_contacts, nearest_wall,
    wall_acceleration,
};
pub use corner::{WallCornerTable, update_wall_corner_table};
pub use density::{add_wall_density, update_wall_tables};
pub use drag::apply_wall_drag;
pub use film::{FilmContact, apply_film_contact};
pub use friction::apply_wall_friction;
pub use params::{WallParamError, WallParams};
pub use pinning::apply_wall_pinning;
pub use plugin::{WallCollisionPlugin, WallPlugin, WallWeightsPlugin};
pub use pressure::apply_wall_pressure;
// The wall-weight tables live in the SPH core, which uses them for the domain box's faces too.
pub use rainstain_sph::wall_table::{WallSample, WallTables, wall_sums};
