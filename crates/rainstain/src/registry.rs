//! One place per kind: the [`Registry`] says, for every emitter, dirt model, boundary method
//! and output format a scene can name, how its section is read (parse, defaults), how it is
//! built into the app (or, for an output format, written at the end), and, for every
//! component a checkpoint must keep (the emitters with their generators), how it is saved and
//! restored.
//!
//! The built-in kinds are registered like any other, one line each, in
//! [`Registry::standard`] (`crate::kinds`, with their section-to-component functions). Every
//! kind, built-in or not, is named in a scene by its own section, read by its section struct
//! (the registry keeps the [`SceneKinds`] table scenes are read with), and checked by that
//! struct's `EmitterRules`, `DirtRules` or `OutputRules`. A new kind is its own crate plus one
//! registration line:
//!
//! ```ignore
//! let registry = Registry::standard()
//!     .emitter::<SprinklerSection, SpiralSprinkler>("Sprinkler", SprinklerSection::build)
//!     .dirt_model::<MossParams>("Moss", |app, params| {
//!         app.insert_resource(params);
//!         app.add_plugins(MossPlugin);
//!     })
//!     .output_format::<DirtCsv>("DirtCsv", DirtCsv::write);
//! // emitters: [Sprinkler(rate_drops_per_s: 800)], dirt: [Moss(growth_kg_per_s: 1e-6)],
//! // outputs: (formats: [DirtCsv(decimals: 6)])
//! let scene = registry.read_scene("moss_sprinkler.ron")?;
//! let app = rainstain::scene_build::build_app_with(&scene, &registry)?;
//! ```
//!
//! It is then reachable from scene files, `--set emitters.0.rate_drops_per_s=800`, sweeps
//! and checkpoints (`examples/examples/scene_plugins.rs`, tested in
//! `examples/tests/scene_plugins.rs`). A checkpoint refuses an emitter entity whose component
//! no registered kind saves, rather than dropping it.

use std::sync::Arc;

use bevy_app::App;
use bevy_ecs::component::{Component, Mutable};
use bevy_ecs::prelude::*;
use rainstain_emit::{Emitter, EmitterEntity, add_emitter};
use rainstain_scene::{
    DirtModel, DirtRules, EmitterRules, EmitterSection, OutputFormat, OutputRules, Scene,
    SceneError, SceneKinds,
};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::output_format::{OutputContext, OutputFormatKind};

type SpawnFn =
    dyn Fn(&mut World, &EmitterSection, &EmitterContext) -> Result<(), String> + Send + Sync;
type AddFn = dyn Fn(&mut App) + Send + Sync;
type BuildDirtFn = dyn Fn(&mut App, &DirtModel) -> Result<(), String> + Send + Sync;
type CaptureFn = dyn Fn(&mut World) -> Result<Vec<String>, String> + Send + Sync;
type RestoreFn = dyn Fn(&mut World, &[String]) -> Result<(), String> + Send + Sync;
type HasFn = dyn Fn(&World, Entity) -> bool + Send + Sync;

/// What an emitter kind's build gets besides its section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmitterContext {
    /// The emitter's own seed (mixed from the scene's seed, the rain event and its index).
    pub seed: u64,
    /// When the rain event starts, seconds of simulated time: the built-in sections' times
    /// count from it.
    pub event_start_s: f64,
}

/// An emitter kind: how its section (`Rain(...)`, `Sprinkler(...)`) becomes an emitter.
#[derive(Clone)]
pub struct EmitterKind {
    /// The name in scenes.
    pub name: &'static str,
    /// Its section with every default, as RON (for `reference.ron` and `--help`).
    pub defaults_ron: String,
    add_plugin: Arc<AddFn>,
    spawn: Arc<SpawnFn>,
}

/// A dirt model kind: how its section in `dirt` (`Insoluble(...)`, `Moss(...)`) is built
/// into the app.
#[derive(Clone)]
pub struct DirtModelKind {
    /// The name in scenes.
    pub name: &'static str,
    /// Its section with every default, as RON.
    pub defaults_ron: String,
    build: Arc<BuildDirtFn>,
}

/// A component a checkpoint saves on every entity that has it, and respawns on resume.
#[derive(Clone)]
pub struct SavedKind {
    /// The name in `state.ron`.
    pub name: String,
    has: Arc<HasFn>,
    capture: Arc<CaptureFn>,
    restore: Arc<RestoreFn>,
}

/// A function that adds a kind's plugins to an app.
type AddPlugins = fn(&mut App);

/// Every kind a scene, `--set` and a checkpoint can reach (see the module docs).
#[derive(Resource, Clone)]
pub struct Registry {
    scene_kinds: SceneKinds,
    emitters: Vec<EmitterKind>,
    dirt_models: Vec<DirtModelKind>,
    boundary_methods: Vec<(&'static str, AddPlugins)>,
    output_formats: Vec<OutputFormatKind>,
    saved: Vec<SavedKind>,
}

impl Default for Registry {
    /// No kind at all (not even the built-in ones: see [`Registry::standard`]).
    fn default() -> Self {
        Self {
            scene_kinds: SceneKinds::none(),
            emitters: Vec::new(),
            dirt_models: Vec::new(),
            boundary_methods: Vec::new(),
            output_formats: Vec::new(),
            saved: Vec::new(),
        }
    }
}

fn defaults_of<S: Default + Serialize>() -> String {
    ron::ser::to_string(&S::default()).unwrap_or_default()
}

/// A section's struct, as the kind that registered `S` reads it.
fn section_as<S: Clone + 'static>(kind: &str, section: Option<&S>) -> Result<S, String> {
    section.cloned().ok_or_else(|| {
        format!(
            "the `{kind}` section is not a `{}`, which its kind reads",
            std::any::type_name::<S>()
        )
    })
}

/// The name a kind's components are saved under in `state.ron`: the kind's name in snake case
/// (`DripLine` → `drip_line`), as checkpoints have named them from the start.
fn saved_name(name: &str) -> String {
    let mut out = String::new();
    for (i, ch) in name.chars().enumerate() {
        if ch.is_uppercase() {
            if i > 0 {
                out.push('_');
            }
            out.extend(ch.to_lowercase());
        } else {
            out.push(ch);
        }
    }
    out
}

impl Registry {
    /// Registers emitter kind `name`: a scene's section of that kind, `name(...)`, is read as
    /// `S` (which should be `#[serde(default, deny_unknown_fields)]`: left-out fields take
    /// their defaults, a misspelt one is an error at its line) and checked by its
    /// `EmitterRules`; `build` turns it into the component `E` (with the emitter's seed and
    /// its event's start; an `Err` names what is wrong), which is spawned. `E`'s plugin is
    /// added to every app built with the registry, and checkpoints save every `E` (as `name`
    /// in snake case). A name taken by another section type panics (a programming error).
    pub fn emitter<S, E>(
        mut self,
        name: &'static str,
        build: fn(S, &EmitterContext) -> Result<E, String>,
    ) -> Self
    where
        S: EmitterRules + DeserializeOwned + Serialize + Default + Clone,
        E: Emitter + Clone + Serialize + DeserializeOwned,
    {
        self.scene_kinds = self.scene_kinds.emitter::<S>(name);
        self.emitters.push(EmitterKind {
            name,
            defaults_ron: defaults_of::<S>(),
            add_plugin: Arc::new(add_emitter::<E>),
            spawn: Arc::new(move |world, section, ctx| {
                let emitter = build(section_as(name, section.get::<S>())?, ctx)?;
                world.spawn(emitter);
                Ok(())
            }),
        });
        self.saved::<E>(&saved_name(name))
    }

    /// Registers dirt model `name`: a scene's section of that kind in `dirt` is read as `S`
    /// and checked by its `DirtRules` (as for [`emitter`](Self::emitter)), and `build` adds
    /// the model to the app (its parameters and plugin; the app holds the scene's
    /// `SphParams` already).
    pub fn dirt_model<S>(mut self, name: &'static str, build: fn(&mut App, S)) -> Self
    where
        S: DirtRules + DeserializeOwned + Serialize + Default + Clone,
    {
        self.scene_kinds = self.scene_kinds.dirt_model::<S>(name);
        self.dirt_models.push(DirtModelKind {
            name,
            defaults_ron: defaults_of::<S>(),
            build: Arc::new(move |app, section| {
                build(app, section_as(name, section.get::<S>())?);
                Ok(())
            }),
        });
        self
    }

    /// Registers output format `name`: a scene's section of that kind in `outputs.formats` is
    /// read as `S` and checked by its `OutputRules` (as for [`emitter`](Self::emitter)), and
    /// at the end of a run `write` writes its files from the run's end state (see
    /// [`OutputContext`]) and returns their paths, which `stats.json` lists; an `Err` stops
    /// the run naming the section (`outputs.formats.0`).
    pub fn output_format<S>(
        mut self,
        name: &'static str,
        write: fn(&S, &OutputContext) -> Result<Vec<std::path::PathBuf>, String>,
    ) -> Self
    where
        S: OutputRules + DeserializeOwned + Serialize + Default + Clone,
    {
        self.scene_kinds = self.scene_kinds.output_format::<S>(name);
        self.output_formats.retain(|k| k.name != name);
        self.output_formats.push(OutputFormatKind {
            name,
            defaults_ron: defaults_of::<S>(),
            write: Arc::new(move |section, ctx| write(&section_as(name, section.get::<S>())?, ctx)),
        });
        self
    }

    /// The registered output format kinds.
    pub fn output_format_kinds(&self) -> &[OutputFormatKind] {
        &self.output_formats
    }

    /// The output format kind `name`, or an error listing the registered ones.
    pub fn need_output_format(&self, name: &str) -> Result<&OutputFormatKind, String> {
        self.output_formats
            .iter()
            .find(|k| k.name == name)
            .ok_or_else(|| {
                format!(
                    "no output format kind `{name}` ({})",
                    Self::names(self.output_formats.iter().map(|k| k.name))
                )
            })
    }

    /// Checks that every format of `sections` (a scene's `outputs.formats`) is registered;
    /// the error names the section's field.
    pub fn check_output_formats(&self, sections: &[OutputFormat]) -> Result<(), (String, String)> {
        for (i, f) in sections.iter().enumerate() {
            self.need_output_format(f.kind())
                .map_err(|e| (format!("outputs.formats.{i}"), e))?;
        }
        Ok(())
    }

    /// Registers boundary method `name`: a scene's `wall: (boundary: name)` selects it, and
    /// `add` adds its plugins in the walls' place (in `RainstainPlugins`' order: after the
    /// emitters, before the dirt core). A method adds the wall's density in
    /// `DensitySet::Boundary` and its forces in `ForceSet::Boundary`; the built-in ones are
    /// registered in [`kinds`](crate::kinds). The same name again replaces the method.
    pub fn boundary_method(mut self, name: &'static str, add: fn(&mut App)) -> Self {
        self.scene_kinds = self.scene_kinds.boundary_method(name);
        self.boundary_methods.retain(|(n, _)| *n != name);
        self.boundary_methods.push((name, add));
        self
    }

    /// The registered boundary methods' names, in registration order.
    pub fn boundary_method_names(&self) -> Vec<&'static str> {
        self.boundary_methods.iter().map(|(n, _)| *n).collect()
    }

    /// Adds the plugins of boundary method `name`, or an error listing the registered ones.
    pub fn add_boundary_method(&self, app: &mut App, name: &str) -> Result<(), String> {
        let (_, add) = self
            .boundary_methods
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| {
                format!(
                    "no boundary method `{name}` ({})",
                    Self::names(self.boundary_methods.iter().map(|(n, _)| *n))
                )
            })?;
        add(app);
        Ok(())
    }

    /// The table of section kinds scenes are read with: every kind registered here.
    pub fn scene_kinds(&self) -> &SceneKinds {
        &self.scene_kinds
    }

    /// Reads a scene file naming this registry's kinds (relative paths in it are resolved
    /// against its folder); overrides of the scene read them too.
    pub fn read_scene(&self, path: impl AsRef<std::path::Path>) -> Result<Scene, SceneError> {
        Scene::from_path_with(path, &self.scene_kinds)
    }

    /// Parses scene text naming this registry's kinds; `origin` names it in errors.
    pub fn parse_scene(&self, text: &str, origin: &str) -> Result<Scene, SceneError> {
        Scene::from_str_with(text, origin, &self.scene_kinds)
    }

    /// Registers component `C` for checkpoints under `name`: every entity with it is saved (its
    /// RON, in query order) and respawned in that order on resume, replacing the ones the
    /// rebuilt app spawned.
    pub fn saved<C>(mut self, name: &str) -> Self
    where
        C: Component<Mutability = Mutable> + Clone + Serialize + DeserializeOwned,
    {
        self.saved.push(SavedKind {
            name: name.to_string(),
            has: Arc::new(|world, e| world.get::<C>(e).is_some()),
            capture: Arc::new(|world| {
                let mut q = world.query::<&C>();
                q.iter(world)
                    .map(|c| ron::ser::to_string(c).map_err(|e| e.to_string()))
                    .collect()
            }),
            restore: Arc::new(|world, saved| {
                let parsed = saved
                    .iter()
                    .map(|text| ron::from_str::<C>(text).map_err(|e| e.to_string()))
                    .collect::<Result<Vec<C>, String>>()?;
                let mut q = world.query_filtered::<Entity, With<C>>();
                let old: Vec<Entity> = q.iter(world).collect();
                for e in old {
                    world.despawn(e);
                }
                for c in parsed {
                    world.spawn(c);
                }
                Ok(())
            }),
        });
        self
    }

    /// The emitter kind called `name`.
    pub fn emitter_kind(&self, name: &str) -> Option<&EmitterKind> {
        self.emitters.iter().find(|k| k.name == name)
    }

    /// The dirt model kind called `name`.
    pub fn dirt_model_kind(&self, name: &str) -> Option<&DirtModelKind> {
        self.dirt_models.iter().find(|k| k.name == name)
    }

    /// The registered emitter kinds.
    pub fn emitter_kinds(&self) -> &[EmitterKind] {
        &self.emitters
    }

    /// The registered dirt model kinds.
    pub fn dirt_model_kinds(&self) -> &[DirtModelKind] {
        &self.dirt_models
    }

    /// Every registered kind with its defaults, as the scene entries that reach it
    /// (`Rain(...)`, `Sprinkler(...)`), under `emitters:`, `dirt:` and `outputs: (formats:`,
    /// and the boundary methods' names in a last comment line. The reference for the
    /// kinds `scenes/reference.ron` cannot know (an embedding app's own); `rainstain kinds`
    /// prints it for the standard registry.
    pub fn describe(&self) -> String {
        // One entry a line, `Name(defaults),`, as a scene lists it.
        fn entries<'k>(kinds: impl Iterator<Item = (&'k str, &'k str)>) -> String {
            kinds
                .map(|(name, defaults)| format!("    {name}{defaults},\n"))
                .collect()
        }
        let emitters = entries(self.emitters.iter().map(|k| (k.name, &*k.defaults_ron)));
        let dirt = entries(self.dirt_models.iter().map(|k| (k.name, &*k.defaults_ron)));
        let formats = entries(
            self.output_formats
                .iter()
                .map(|k| (k.name, &*k.defaults_ron)),
        );
        format!(
            "emitters: [\n{emitters}],\ndirt: [\n{dirt}],\noutputs: (formats: [\n{formats}]),\n\
             // wall: (boundary: NAME), NAME one of: {}\n",
            self.boundary_method_names().join(", ")
        )
    }

    /// The kinds a checkpoint saves, in the order it saves and restores them.
    pub fn saved_kinds(&self) -> &[SavedKind] {
        &self.saved
    }

    /// The emitter and dirt model names, for error messages.
    fn names(kinds: impl Iterator<Item = &'static str>) -> String {
        let names: Vec<&str> = kinds.collect();
        if names.is_empty() {
            "none is registered".into()
        } else {
            format!("registered: {}", names.join(", "))
        }
    }

    /// The emitter kind `name`, or an error listing the registered ones.
    pub fn need_emitter(&self, name: &str) -> Result<&EmitterKind, String> {
        self.emitter_kind(name).ok_or_else(|| {
            format!(
                "no emitter kind `{name}` ({})",
                Self::names(self.emitters.iter().map(|k| k.name))
            )
        })
    }

    /// The dirt model kind `name`, or an error listing the registered ones.
    pub fn need_dirt_model(&self, name: &str) -> Result<&DirtModelKind, String> {
        self.dirt_model_kind(name).ok_or_else(|| {
            format!(
                "no dirt model kind `{name}` ({})",
                Self::names(self.dirt_models.iter().map(|k| k.name))
            )
        })
    }

    /// Adds the plugin of every registered emitter kind, in registration order (an unused
    /// one costs a near-empty query per step).
    pub fn add_emitter_plugins(&self, app: &mut App) {
        for kind in &self.emitters {
            kind.add_plugin(app);
        }
    }

    /// Builds the dirt models `sections` name (a scene's `dirt`) into `app`, in registration
    /// order (the order their systems are added in). The error names the section's field.
    pub fn add_dirt_models(
        &self,
        app: &mut App,
        sections: &[DirtModel],
    ) -> Result<(), (String, String)> {
        for (i, d) in sections.iter().enumerate() {
            self.need_dirt_model(d.kind())
                .map_err(|e| (format!("dirt.{i}"), e))?;
        }
        for kind in &self.dirt_models {
            for (i, d) in sections.iter().enumerate() {
                if d.kind() == kind.name {
                    kind.build(app, d).map_err(|e| (format!("dirt.{i}"), e))?;
                }
            }
        }
        Ok(())
    }

    /// Emitter entities (marked [`EmitterEntity`]) that no saved kind covers: a checkpoint of
    /// them would lose them.
    pub fn unsaved_emitters(&self, world: &mut World) -> Vec<Entity> {
        let mut q = world.query_filtered::<Entity, With<EmitterEntity>>();
        let all: Vec<Entity> = q.iter(world).collect();
        all.into_iter()
            .filter(|&e| !self.saved.iter().any(|k| (k.has)(world, e)))
            .collect()
    }
}

impl EmitterKind {
    /// Adds the kind's plugin.
    pub fn add_plugin(&self, app: &mut App) {
        (self.add_plugin)(app)
    }

    /// Spawns the emitter of `section` (a section of this kind) with `ctx`.
    pub fn spawn(
        &self,
        world: &mut World,
        section: &EmitterSection,
        ctx: &EmitterContext,
    ) -> Result<(), String> {
        (self.spawn)(world, section, ctx)
    }
}

impl DirtModelKind {
    /// Adds the model of `section` (a section of this kind) to `app`.
    pub fn build(&self, app: &mut App, section: &DirtModel) -> Result<(), String> {
        (self.build)(app, section)
    }
}

impl SavedKind {
    /// The RON of every entity's component, in query order.
    pub fn capture(&self, world: &mut World) -> Result<Vec<String>, String> {
        (self.capture)(world)
    }

    /// Replaces the components in `world` with the saved ones.
    pub fn restore(&self, world: &mut World, saved: &[String]) -> Result<(), String> {
        (self.restore)(world, saved)
    }
}
