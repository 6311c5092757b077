//! Dirt for rainstain: what every dirt model shares.
//!
//! * [`DirtVolume`]: a sparse voxel grid (bricks of [`BRICK`]³ voxels over the surface band)
//!   with one channel (kg per voxel) per dirt kind, on the same entity as the object's `Wall`. Models deposit at and take from the **surface point**
//!   `x − d·n` under a particle ([`surface_point`]) through the trilinear stencil
//!   ([`DirtVolume::deposit_at`], [`DirtVolume::take_at`]), both exactly conservative.
//! * [`CarriedDirt`]: kilograms of each [`DirtKind`] a fluid particle carries.
//! * [`SurfaceContact`] and [`DirtContacts`]: which particle touches which wall this step, in a
//!   fixed (slot) order, so deposits do not depend on the thread count. The exchange runs every
//!   [`ContactParams::interval_steps`] steps ([`dirt_exchange_due`]).
//! * [`Footprint`] and [`ContactFootprints`]: the strip a touching particle swept, evaluated
//!   once per contact on its store's voxels ([`VoxelFootprint`]); models exchange over it
//!   through [`DirtExchange::run`]: contacts in tiles of the store whose footprints cannot meet
//!   ([`ContactTiles`]), tiles of one colour in parallel, each model's closure reading and
//!   writing its contact's footprint on one channel ([`ContactCells`]: density, take, deposit). On a volume directly:
//!   [`DirtVolume::density_over_voxels`], [`DirtVolume::take_over_voxels`] and
//!   [`DirtVolume::deposit_over_resolved`].
//! * [`DirtLedger`]: initial = on surface + carried + left the domain (+ removed otherwise),
//!   recounted every step; [`DirtLedger::check`] tests it.
//! * [`Evaporation`]: resting water dries, leaving its dirt where it rests.
//!
//! [`DirtPlugin`] adds all that and names no model; the insoluble and soluble models are the
//! plugins `rainstain_dirt_insoluble` and `rainstain_dirt_soluble`. A model registers its kind
//! with [`register_kind`] and adds systems to [`DirtSet::Transfer`]; to reach it from scene
//! files, `--set` and checkpoints, it is registered in the facade's `rainstain::Registry`
//! (`dirt_model`, one line; example: `examples/src/moss.rs`, registered in
//! `examples/src/registry.rs`).
//!
//! ```
//! use bevy_app::App;
//! use bevy_ecs::prelude::*;
//! use glam::Vec3;
//! use rainstain_dirt::{DirtLedger, DirtPlugin, DirtVolume, INSOLUBLE};
//!
//! // A volume around a 1 m cube, 5 cm voxels, with 1 g of dust dropped on its top face.
//! let mut v = DirtVolume::around_box(Vec3::ZERO, Vec3::ONE, 0.1, 0.05).unwrap();
//! let dust = v.ensure_channel(INSOLUBLE);
//! v.deposit_at(dust, Vec3::new(0.5, 1.0, 0.5), 1e-3);
//! assert!((v.total_kg(dust) - 1e-3).abs() < 1e-15);
//! // One take gets at most the amount sampled there, and exactly what it gets leaves the voxels.
//! let here = v.sample(dust, Vec3::new(0.5, 1.0, 0.5));
//! let got = v.take_at(dust, Vec3::new(0.5, 1.0, 0.5), 1.0);
//! assert!((got - here).abs() < 1e-15);
//! assert!((v.total_kg(dust) + got - 1e-3).abs() < 1e-15);
//!
//! // The plugin, next to the SPH core; a step with no dirt balances trivially.
//! let mut app = App::new();
//! app.add_plugins((rainstain_sph::SphPlugin, DirtPlugin));
//! let world = app.world_mut();
//! rainstain_sph::step(world).unwrap();
//! assert!(world.resource::<DirtLedger>().check(1e-6).is_ok());
//! ```

mod brick_sums;
mod bricks;
mod carried;
mod cells;
mod contact;
mod contact_footprints;
mod contact_tiles;
mod deposit_stream;
mod evaporation;
mod footprint;
mod kinds;
mod ledger;
mod mesh_samples;
mod plugin;
mod removal;
mod set_timings;
mod streaks;
mod surface;
mod volume;

pub use carried::CarriedDirt;
pub use cells::ContactCells;
pub use contact::{
    Contact, ContactEvent, ContactParams, DirtContacts, SurfaceContact, dirt_exchange_due,
    update_contacts,
};
pub use contact_footprints::{ContactFootprints, resolve_contact_footprints};
pub use contact_tiles::{ContactTiles, DirtExchange, TILE_VOXELS, group_contact_tiles};
pub use deposit_stream::DepositStream;
pub use evaporation::{DRYING_FOOTPRINT_SPACINGS, Evaporation, evaporate_resting};
pub use footprint::{Footprint, VoxelFootprint};
pub use kinds::{DirtKind, DirtKinds, INSOLUBLE, MAX_DIRT_KINDS, SOLUBLE};
pub use ledger::{ConservationError, DirtLedger, KindLedger, update_ledger};
pub use mesh_samples::{ExposedSurface, ExposedSurfaces, SurfaceSample, surface_samples};
pub use plugin::{
    DirtPlugin, DirtSet, DirtVolumeSettings, SurfaceAreaSplatted, attach_volumes,
    dirt_stage_needed, insert_missing_components, register_kind, splat_surface_areas,
    sync_channels,
};
pub use removal::book_removed_particles;
pub use set_timings::{DirtSetSeconds, DirtSetTimings};
pub use streaks::{FaceWindow, StreakFigure, fall_line_anisotropy, grid_figure, streak_figure};
pub use surface::surface_point;
pub use volume::{AREA_CHANNEL, BRICK, BRICK_VOXELS, DirtChannel, DirtVolume, VolumeError};
