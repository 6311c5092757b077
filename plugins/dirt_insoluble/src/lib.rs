//! Insoluble dirt (dust) for rainstain, after Tanaka & Tokoi §3.2.
//!
//! * Seeding: every face gets `base_kg_m2 · max(0, n·up)^p + floor_kg_m2` kg/m² (more where
//!   dust settles), distributed per triangle area into the volume: mass-exact.
//! * Washing: a particle touching the surface picks up dust at a rate that grows with its speed
//!   along the surface, up to a carrying capacity.
//! * Deposit: where the water slows below a threshold speed, where it leaves the surface and
//!   (through the core's evaporation) where it dries.
//!
//! Everything happens at the surface point under the particle, so faces looking down are
//! treated like any other. Dust is conserved; the core's `DirtLedger` checks it.
//!
//! ```
//! use std::sync::Arc;
//! use bevy_app::App;
//! use glam::Vec3;
//! use rainstain_dirt::{DirtLedger, DirtPlugin, INSOLUBLE};
//! use rainstain_dirt_insoluble::{InsolubleDirtPlugin, InsolubleParams};
//! use rainstain_mesh::{SdfGrid, SdfSettings, box_mesh};
//! use rainstain_wall::Wall;
//!
//! let mut app = App::new();
//! app.add_plugins((rainstain_sph::SphPlugin, DirtPlugin, InsolubleDirtPlugin));
//! let cube = box_mesh(Vec3::ZERO, Vec3::ONE);
//! let sdf = SdfGrid::build(&cube, &SdfSettings { max_nodes: 16, ..Default::default() }).unwrap();
//! let world = app.world_mut();
//! world.spawn(Wall { name: "cube".into(), sdf: Arc::new(sdf), mesh: Some(Arc::new(cube)) });
//! rainstain_sph::step(world).unwrap();
//! let p = InsolubleParams::default();
//! let books = world.resource::<DirtLedger>().by_name(INSOLUBLE).unwrap().clone();
//! // A 1 m cube: its top face is dusty, all six get the floor amount.
//! let expected = p.base_kg_m2 + 6.0 * p.floor_kg_m2;
//! assert!((books.initial_kg - expected).abs() < 1e-9);
//! assert!(books.conservation_error < 1e-12);
//! ```

mod params;
mod plugin;
mod seed;
mod wash;

pub use params::InsolubleParams;
pub use plugin::InsolubleDirtPlugin;
pub use seed::{InsolubleSeeded, seed_from_mesh, seed_from_sdf, seed_insoluble};
pub use wash::wash_and_deposit;
