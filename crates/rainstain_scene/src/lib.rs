//! The rainstain scene file: a typed [RON](https://docs.rs/ron) schema for a rain-weathering
//! simulation, parsing with `file:line:column` errors, `--set path=value` overrides, sweeps, and
//! validation with messages that name the field and the limit.
//!
//! This crate only describes a simulation; building an `App` from a [`Scene`] is done elsewhere.
//!
//! A scene is one RON struct. Every field has a default, so a file lists only what differs;
//! a misspelt field is an error. Optional fields may be written without `Some(..)`. Enums whose
//! variants carry fields are written as struct variants: `Rain(height_m: 1.5, ...)`.
//! `scenes/reference.ron` in the repository documents every field.
//!
//! ```
//! use rainstain_scene::{EmitterSection, Intensity, Scene};
//!
//! let mut scene = Scene::from_str(
//!     r#"(
//!         name: "slab",
//!         duration_s: 1.5,
//!         threads: 4,
//!         objects: [(shape: Box(min: [-0.2, 0, -0.2], max: [0.2, 0.1, 0.2]))],
//!         emitters: [Rain(area_min: [-0.2, -0.2], area_max: [0.2, 0.2], height_m: 1.0,
//!                         intensity: MmPerHour(5000))],
//!     )"#,
//!     "slab.ron",
//! )?;
//! scene.apply_override("emitters.0.intensity=DropsPerSecondPerM2(800)")?;
//! assert!(matches!(
//!     &scene.emitters[0],
//!     EmitterSection::Rain(r) if r.intensity == Intensity::DropsPerSecondPerM2(800.0)
//! ));
//! assert_eq!(scene.threads, Some(4));
//! scene.validate().map_err(|errors| errors[0].clone())?;
//!
//! let error = Scene::from_str("(duration_s: 1.0,\n wal: ())", "bad.ron").unwrap_err();
//! assert!(error.to_string().starts_with("bad.ron:2:2: "), "{error}");
//! # Ok::<(), rainstain_scene::SceneError>(())
//! ```
//!
//! **Kinds.** The built-in emitters and dirt models are typed sections here (their checks in
//! `validate/emitter_rules.rs` and `validate/dirt_rules.rs`, one `impl` per kind), built into
//! an app by the facade's `rainstain::Registry`, where every kind is one registration line
//! (`crates/rainstain/src/kinds.rs`). A plugin's kind needs nothing here: a scene names it as
//! `Plugin(kind: "...", params: (...))` ([`PluginSection`]), and [`KindSection`] is how the
//! registry sees either form.
//!
//! Modules: [`schema`] (the types, one file per section), `parse` ([`Scene::from_path`],
//! [`Scene::from_str`], [`Scene::default_scene`]), [`overrides`] ([`Override`], [`Sweep`]),
//! `validate` ([`Scene::validate`]), `error` ([`SceneError`]).

mod error;
pub mod overrides;
mod parse;
pub mod schema;
mod serde_util;
mod tree;
mod validate;

pub use error::SceneError;
pub use overrides::{Override, Sweep};
pub use parse::DEFAULT_SCENE_RON;
pub use schema::*;
pub use validate::{MAX_SDF_NODES, MIN_SDF_NODES};
