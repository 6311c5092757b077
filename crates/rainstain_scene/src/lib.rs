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
//! use rainstain_scene::{Intensity, RainSection, Scene};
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
//! let rain = scene.emitters[0].get::<RainSection>().unwrap();
//! assert_eq!(rain.intensity, Intensity::DropsPerSecondPerM2(800.0));
//! assert_eq!(scene.threads, Some(4));
//! scene.validate().map_err(|errors| errors[0].clone())?;
//!
//! let error = Scene::from_str("(duration_s: 1.0,\n wal: ())", "bad.ron").unwrap_err();
//! assert!(error.to_string().starts_with("bad.ron:2:2: "), "{error}");
//! # Ok::<(), rainstain_scene::SceneError>(())
//! ```
//!
//! **Kinds.** `emitters` and `dirt` hold sections of registered kinds ([`EmitterSection`],
//! [`DirtModel`]), looked up by name in a [`SceneKinds`] table as the text is read, so a
//! plugin's kind is written like a built-in one (`Sprinkler(rate_drops_per_s: 800)`) once its
//! table is given ([`Scene::from_str_with`], [`Scene::from_path_with`]; the facade's
//! `rainstain::Registry` keeps the table of its kinds). Each kind's section struct implements
//! [`EmitterRules`] or [`DirtRules`], its checks. The built-in kinds are one line each in
//! `kinds.rs`, their checks in `validate/emitter_rules.rs` and `validate/dirt_rules.rs`. The
//! same goes for `outputs.formats` ([`OutputFormat`], checked by [`OutputRules`]; no built-in
//! kind: the built-in outputs are the `outputs` flags) and for `wall.boundary`, which names a
//! registered boundary method ([`SceneKinds::boundary_method`]; built in: `WallWeights`,
//! `BoundaryParticles`). Where each is added: an emitter in `rainstain_emit`, a dirt model in
//! `rainstain_dirt`, a boundary method in `rainstain_wall`, an output format in the facade
//! (`rainstain::output_format`); the facade's `rainstain::Registry` registers all four, and
//! `examples/src/registry.rs` shows one line each.
//!
//! Modules: [`schema`] (the types, one file per section), `parse` ([`Scene::from_path`],
//! [`Scene::from_str`], [`Scene::default_scene`]), [`overrides`] ([`Override`], [`Sweep`]),
//! `validate` ([`Scene::validate`], [`Checker`]), `kinds` ([`SceneKinds`]), `error`
//! ([`SceneError`]).

mod error;
mod kinds;
pub mod overrides;
mod parse;
pub mod schema;
mod serde_util;
mod tree;
mod validate;

/// `#[serde(with = "...")]` helpers for a kind's section struct, so that its fields read as the
/// built-in ones do: `vec3` and `vec2` for `[f32; 3]` and `[f32; 2]` written `[x, y, z]`,
/// `scale3` for a `[f32; 3]` that may be one number.
pub mod fields {
    pub use crate::serde_util::{scale3, vec2, vec3};
}

pub use error::SceneError;
pub use kinds::{KindEntry, SceneKinds};
pub use overrides::{Override, Sweep};
pub use parse::DEFAULT_SCENE_RON;
pub use schema::*;
pub use validate::{Checker, DirtRules, EmitterRules, MAX_SDF_NODES, MIN_SDF_NODES, OutputRules};
