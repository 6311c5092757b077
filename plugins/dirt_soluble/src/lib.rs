//! Soluble dirt (stain) for rainstain, after Tanaka & Tokoi §3.2.
//!
//! Every rain particle is born carrying dissolved dirt (a concentration times its mass). Where
//! it touches a surface it hands a fraction per second to the surface point under it, and
//! deposited stain never moves again: the dust model's washing only touches its own channel.
//! What is emitted is booked as the initial amount in the core's `DirtLedger`.
//!
//! ```
//! use bevy_app::App;
//! use glam::Vec3;
//! use rainstain_dirt::{CarriedDirt, DirtKinds, DirtLedger, DirtPlugin, SOLUBLE};
//! use rainstain_dirt_soluble::{SolubleDirtPlugin, SolubleParams};
//! use rainstain_sph::{FluidParticle, Position, SphParams};
//!
//! let mut app = App::new();
//! app.add_plugins((rainstain_sph::SphPlugin, DirtPlugin, SolubleDirtPlugin));
//! let world = app.world_mut();
//! let e = world.spawn((FluidParticle, Position(Vec3::Y))).id();
//! rainstain_sph::step(world).unwrap();
//! let kind = world.resource::<DirtKinds>().get(SOLUBLE).unwrap();
//! let each = SolubleParams::default().concentration_kg_per_kg
//!     * f64::from(world.resource::<SphParams>().particle_mass_kg());
//! assert_eq!(world.get::<CarriedDirt>(e).unwrap().get(kind), each);
//! let books = world.resource::<DirtLedger>().by_name(SOLUBLE).unwrap();
//! assert_eq!(books.initial_kg, each);
//! assert!(books.conservation_error < 1e-12);
//! ```

mod params;
mod plugin;
mod stain;

pub use params::SolubleParams;
pub use plugin::SolubleDirtPlugin;
pub use stain::{give_newborn_particles, stain_on_contact};
