//! [`SceneKinds`]: the kinds of section a scene's `emitters`, `dirt` and `outputs.formats` can
//! name, each by its
//! name and the struct that reads it. The built-in kinds are registered here, one line each;
//! a plugin's kind is added by the facade's `rainstain::Registry` when the plugin registers
//! (one line in its registry), and a scene read with that registry's table names it like a
//! built-in: `Sprinkler(rate_drops_per_s: 800)`.

use core::any::TypeId;
use core::fmt;
use std::cell::RefCell;
use std::sync::{Arc, LazyLock};

use serde::de::DeserializeOwned;

use crate::schema::{
    BlockSection, DirtModel, DripLineSection, EmitterSection, InsolubleDirt, IntoKindBox, KindList,
    OutputFormat, PointSection, RainSection, Section, SolubleDirt, clone_as,
};
use crate::validate::{DirtRules, EmitterRules, OutputRules};

/// Reads a kind's section from the fields of its struct variant.
pub(crate) type ParseFn<R> =
    fn(&mut dyn erased_serde::Deserializer<'_>) -> Result<Box<R>, erased_serde::Error>;

/// One registered kind of a list: its name and how its section struct is read, cloned and
/// defaulted.
pub struct KindEntry<R: ?Sized> {
    pub(crate) name: &'static str,
    type_id: TypeId,
    type_name: &'static str,
    pub(crate) parse: ParseFn<R>,
    pub(crate) clone: fn(&R) -> Box<R>,
    defaults: fn() -> Box<R>,
}

impl<R: ?Sized> Clone for KindEntry<R> {
    fn clone(&self) -> Self {
        Self {
            name: self.name,
            type_id: self.type_id,
            type_name: self.type_name,
            parse: self.parse,
            clone: self.clone,
            defaults: self.defaults,
        }
    }
}

fn parse_as<R, S>(d: &mut dyn erased_serde::Deserializer<'_>) -> Result<Box<R>, erased_serde::Error>
where
    R: ?Sized,
    S: DeserializeOwned + IntoKindBox<R>,
{
    erased_serde::deserialize::<S>(d).map(IntoKindBox::into_kind_box)
}

fn defaults_as<R: ?Sized, S: Default + IntoKindBox<R>>() -> Box<R> {
    S::default().into_kind_box()
}

impl<R: ?Sized + KindList> KindEntry<R> {
    fn of<S>(name: &'static str) -> Self
    where
        S: DeserializeOwned + Default + Clone + IntoKindBox<R> + 'static,
    {
        Self {
            name,
            type_id: TypeId::of::<S>(),
            type_name: core::any::type_name::<S>(),
            parse: parse_as::<R, S>,
            clone: clone_as::<R, S>,
            defaults: defaults_as::<R, S>,
        }
    }

    /// The kind's name in scenes.
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// A section of this kind with every default.
    pub fn defaults(&self) -> Section<R> {
        Section::from_parts(self.name, (self.defaults)(), self.clone)
    }
}

/// The names of a list's kinds, in registration order.
fn names_of<R: ?Sized>(list: &[KindEntry<R>]) -> Vec<&'static str> {
    list.iter().map(|e| e.name).collect()
}

/// A section of the list's kind `name` with every default.
fn defaults_in<R: ?Sized + KindList>(list: &[KindEntry<R>], name: &str) -> Option<Section<R>> {
    list.iter()
        .find(|e| e.name == name)
        .map(KindEntry::defaults)
}

/// Adds `entry` to `list`, unless the same kind is there already. Two types under one name
/// are a programming error of the registering code, not bad input: that panics.
fn add<R: ?Sized + KindList>(list: &mut Arc<Vec<KindEntry<R>>>, entry: KindEntry<R>) {
    if let Some(old) = list.iter().find(|e| e.name == entry.name) {
        assert!(
            old.type_id == entry.type_id,
            "{} kind `{}` is registered twice, as {} and as {}",
            R::WHAT,
            entry.name,
            old.type_name,
            entry.type_name
        );
        return;
    }
    Arc::make_mut(list).push(entry);
}

/// The kinds a scene's `emitters`, `dirt` and `outputs.formats` can name (see the module
/// docs). Cheap to clone.
///
/// ```
/// use rainstain_scene::{PointSection, Scene, SceneKinds};
///
/// // A kind of another crate: its section struct, its checks (none here) and a name.
/// #[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
/// #[serde(default, deny_unknown_fields)]
/// struct Tap { drops_per_s: f32 }
/// impl rainstain_scene::EmitterRules for Tap {}
///
/// let kinds = SceneKinds::built_in().emitter::<Tap>("Tap");
/// let scene = Scene::from_str_with(
///     "(emitters: [Tap(drops_per_s: 4), Point(rate_drops_per_s: 2)])", "taps.ron", &kinds)?;
/// assert_eq!(scene.emitters[0].get::<Tap>(), Some(&Tap { drops_per_s: 4.0 }));
/// assert_eq!(scene.emitters[1].get::<PointSection>().unwrap().rate_drops_per_s, 2.0);
///
/// // Without the kind, the scene names where it is unknown.
/// let error = Scene::from_str("(emitters: [Tap()])", "taps.ron").unwrap_err();
/// assert!(error.to_string().starts_with("taps.ron:1:"), "{error}");
/// # Ok::<(), rainstain_scene::SceneError>(())
/// ```
#[derive(Clone)]
pub struct SceneKinds {
    emitters: Arc<Vec<KindEntry<dyn EmitterRules>>>,
    dirt: Arc<Vec<KindEntry<dyn DirtRules>>>,
    /// The output formats `outputs.formats` can name (no built-in one: the built-in outputs
    /// are the `outputs` flags).
    outputs: Arc<Vec<KindEntry<dyn OutputRules>>>,
    /// The boundary methods `wall.boundary` can name (they have no fields).
    boundary: Arc<Vec<&'static str>>,
}

static BUILT_IN: LazyLock<SceneKinds> = LazyLock::new(|| {
    SceneKinds::none()
        .emitter::<RainSection>("Rain")
        .emitter::<DripLineSection>("DripLine")
        .emitter::<PointSection>("Point")
        .emitter::<BlockSection>("Block")
        .dirt_model::<InsolubleDirt>("Insoluble")
        .dirt_model::<SolubleDirt>("Soluble")
        .boundary_method("WallWeights")
        .boundary_method("BoundaryParticles")
});

impl SceneKinds {
    /// The built-in kinds, one line each: the emitters `Rain`, `DripLine`, `Point` and
    /// `Block`, the dirt models `Insoluble` and `Soluble`.
    pub fn built_in() -> SceneKinds {
        BUILT_IN.clone()
    }

    /// No kind at all.
    pub fn none() -> SceneKinds {
        SceneKinds {
            emitters: Arc::new(Vec::new()),
            dirt: Arc::new(Vec::new()),
            outputs: Arc::new(Vec::new()),
            boundary: Arc::new(Vec::new()),
        }
    }

    /// Adds emitter kind `name`, read as `S` (which should be `#[serde(default,
    /// deny_unknown_fields)]`). The same kind again is a no-op; another type under a name
    /// already taken panics.
    pub fn emitter<S>(mut self, name: &'static str) -> SceneKinds
    where
        S: EmitterRules + DeserializeOwned + Default + Clone,
    {
        add(&mut self.emitters, KindEntry::of::<S>(name));
        self
    }

    /// Adds dirt model kind `name`, read as `S` (as for [`emitter`](Self::emitter)).
    pub fn dirt_model<S>(mut self, name: &'static str) -> SceneKinds
    where
        S: DirtRules + DeserializeOwned + Default + Clone,
    {
        add(&mut self.dirt, KindEntry::of::<S>(name));
        self
    }

    /// Adds output format kind `name`, read as `S` (as for [`emitter`](Self::emitter)): an
    /// entry of `outputs.formats`.
    pub fn output_format<S>(mut self, name: &'static str) -> SceneKinds
    where
        S: OutputRules + DeserializeOwned + Default + Clone,
    {
        add(&mut self.outputs, KindEntry::of::<S>(name));
        self
    }

    /// Adds boundary method `name` (what `wall.boundary` names; a method has no fields). The
    /// same name again is a no-op.
    pub fn boundary_method(mut self, name: &'static str) -> SceneKinds {
        if !self.boundary.contains(&name) {
            Arc::make_mut(&mut self.boundary).push(name);
        }
        self
    }

    /// The boundary methods' names, in registration order.
    pub fn boundary_method_names(&self) -> Vec<&'static str> {
        self.boundary.to_vec()
    }

    /// The registered boundary method called `name`.
    pub(crate) fn find_boundary_method(&self, name: &str) -> Option<&'static str> {
        self.boundary.iter().copied().find(|&m| m == name)
    }

    /// The emitter kinds, in registration order.
    pub fn emitter_entries(&self) -> &[KindEntry<dyn EmitterRules>] {
        &self.emitters
    }

    /// The dirt model kinds, in registration order.
    pub fn dirt_entries(&self) -> &[KindEntry<dyn DirtRules>] {
        &self.dirt
    }

    /// The output format kinds, in registration order.
    pub fn output_entries(&self) -> &[KindEntry<dyn OutputRules>] {
        &self.outputs
    }

    /// The emitter kinds' names.
    pub fn emitter_names(&self) -> Vec<&'static str> {
        names_of(&self.emitters)
    }

    /// The dirt model kinds' names.
    pub fn dirt_model_names(&self) -> Vec<&'static str> {
        names_of(&self.dirt)
    }

    /// The output format kinds' names.
    pub fn output_format_names(&self) -> Vec<&'static str> {
        names_of(&self.outputs)
    }

    /// An emitter section of kind `name` with every default.
    pub fn emitter_defaults(&self, name: &str) -> Option<EmitterSection> {
        defaults_in(&self.emitters, name)
    }

    /// A dirt model section of kind `name` with every default.
    pub fn dirt_model_defaults(&self, name: &str) -> Option<DirtModel> {
        defaults_in(&self.dirt, name)
    }

    /// An output format section of kind `name` with every default.
    pub fn output_format_defaults(&self, name: &str) -> Option<OutputFormat> {
        defaults_in(&self.outputs, name)
    }

    /// The message for a section whose kind this table does not have.
    pub(crate) fn unknown_kind<R: ?Sized + KindList>(&self, name: &str) -> String {
        let names: Vec<&str> = R::entries(self).iter().map(|e| e.name).collect();
        let known = if names.is_empty() {
            "no kind is registered".to_string()
        } else {
            format!("the kinds are {}", names.join(", "))
        };
        let hint = if name == "Plugin" {
            "; a plugin's kind is named by itself now, `Sprinkler(...)` rather than \
             `Plugin(kind: \"sprinkler\", params: (...))`"
        } else {
            "; a plugin's kind is known to the app that registers it (`rainstain::Registry`)"
        };
        format!("unknown {} kind `{name}`: {known}{hint}", R::WHAT)
    }
}

impl Default for SceneKinds {
    /// The built-in kinds.
    fn default() -> Self {
        Self::built_in()
    }
}

impl PartialEq for SceneKinds {
    fn eq(&self, other: &Self) -> bool {
        fn same<R: ?Sized>(a: &[KindEntry<R>], b: &[KindEntry<R>]) -> bool {
            a.len() == b.len()
                && a.iter()
                    .zip(b)
                    .all(|(x, y)| x.name == y.name && x.type_id == y.type_id)
        }
        same(&self.emitters, &other.emitters)
            && same(&self.dirt, &other.dirt)
            && same(&self.outputs, &other.outputs)
            && self.boundary == other.boundary
    }
}

impl fmt::Debug for SceneKinds {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SceneKinds")
            .field("emitters", &self.emitter_names())
            .field("dirt", &self.dirt_model_names())
            .field("outputs", &self.output_format_names())
            .field("boundary", &self.boundary)
            .finish()
    }
}

thread_local! {
    /// The tables scene text is being read with on this thread, innermost last. serde gives a
    /// `Deserialize` impl no context, so the section lists find their kinds here.
    static READING_WITH: RefCell<Vec<SceneKinds>> = const { RefCell::new(Vec::new()) };
}

/// Runs `read` with `kinds` as the table the sections it reads are looked up in.
pub(crate) fn reading_with<T>(kinds: &SceneKinds, read: impl FnOnce() -> T) -> T {
    struct Pop;
    impl Drop for Pop {
        fn drop(&mut self) {
            READING_WITH.with(|s| s.borrow_mut().pop());
        }
    }
    READING_WITH.with(|s| s.borrow_mut().push(kinds.clone()));
    let _pop = Pop;
    read()
}

/// The table sections are read with now: the innermost [`reading_with`], else the built-in
/// kinds.
pub(crate) fn current_kinds() -> SceneKinds {
    READING_WITH
        .with(|s| s.borrow().last().cloned())
        .unwrap_or_else(SceneKinds::built_in)
}
