//! An entry of `emitters`, `dirt` or `outputs.formats`: a section of a registered kind, written as its kind's
//! struct variant (`Rain(height_m: 1.5, ...)`, `Insoluble(...)`, a plugin's
//! `Sprinkler(...)`) and read by that kind's own section struct, whichever crate defines it.
//!
//! The kinds a scene can name are a [`SceneKinds`](crate::SceneKinds) table, not an enum:
//! built-in and plugin kinds are read the same way, so enum values inside a plugin's section
//! (`MmPerHour(5)`) keep their names and errors keep their `file:line:column`.

use core::any::Any;
use core::fmt;

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::kinds::{KindEntry, SceneKinds, current_kinds};
use crate::serde_util::{AsStructVariant, VariantName};
use crate::validate::{DirtRules, EmitterRules, OutputRules};

/// What every section struct is to the scene: inspectable, printable, comparable and
/// serializable behind a trait object. Implemented for every `'static` type that is `Debug`,
/// `PartialEq`, `Serialize`, `Send` and `Sync`.
pub trait SectionValue: Any + fmt::Debug + Send + Sync {
    /// The section as `Any`, to downcast to its struct.
    fn as_any(&self) -> &dyn Any;
    /// The section as `Any`, mutably.
    fn as_any_mut(&mut self) -> &mut dyn Any;
    /// The section for serde, behind a trait object.
    fn as_serialize(&self) -> &dyn erased_serde::Serialize;
    /// Whether `other` is a section of the same type with equal fields.
    fn same_as(&self, other: &dyn SectionValue) -> bool;
}

impl<T> SectionValue for T
where
    T: Any + fmt::Debug + Send + Sync + Serialize + PartialEq,
{
    fn as_any(&self) -> &dyn Any {
        self
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }

    fn as_serialize(&self) -> &dyn erased_serde::Serialize {
        self
    }

    fn same_as(&self, other: &dyn SectionValue) -> bool {
        other.as_any().downcast_ref::<T>() == Some(self)
    }
}

/// How a list's sections (held as `dyn EmitterRules` in `emitters`, `dyn DirtRules` in
/// `dirt`) are found in a [`SceneKinds`] table and named in messages.
pub trait KindList: 'static {
    /// The list's name in messages: `"emitter"`, `"dirt model"`.
    const WHAT: &'static str;
    /// The enum name the section is serialized under.
    const ENUM: &'static str;
    /// The list's kinds in `kinds`.
    fn entries(kinds: &SceneKinds) -> &[KindEntry<Self>];
    /// The section as a [`SectionValue`].
    fn value(&self) -> &dyn SectionValue;
    /// The section as a mutable [`SectionValue`].
    fn value_mut(&mut self) -> &mut dyn SectionValue;
}

/// The one `KindList` impl of a list of kinds, for its trait object.
macro_rules! kind_list {
    ($rules:ident, $what:literal, $enum:literal, $entries:ident) => {
        impl KindList for dyn $rules {
            const WHAT: &'static str = $what;
            const ENUM: &'static str = $enum;

            fn entries(kinds: &SceneKinds) -> &[KindEntry<Self>] {
                kinds.$entries()
            }

            fn value(&self) -> &dyn SectionValue {
                self
            }

            fn value_mut(&mut self) -> &mut dyn SectionValue {
                self
            }
        }
    };
}

kind_list!(EmitterRules, "emitter", "EmitterSection", emitter_entries);
kind_list!(DirtRules, "dirt model", "DirtModel", dirt_entries);
kind_list!(OutputRules, "output format", "OutputFormat", output_entries);

/// Boxes a section struct as its list's trait object (`Box<dyn EmitterRules>`).
pub trait IntoKindBox<R: ?Sized> {
    /// The boxed section.
    fn into_kind_box(self) -> Box<R>;
}

impl<S: EmitterRules> IntoKindBox<dyn EmitterRules> for S {
    fn into_kind_box(self) -> Box<dyn EmitterRules> {
        Box::new(self)
    }
}

impl<S: DirtRules> IntoKindBox<dyn DirtRules> for S {
    fn into_kind_box(self) -> Box<dyn DirtRules> {
        Box::new(self)
    }
}

impl<S: OutputRules> IntoKindBox<dyn OutputRules> for S {
    fn into_kind_box(self) -> Box<dyn OutputRules> {
        Box::new(self)
    }
}

/// One section of a list: its kind's name and its section struct.
pub struct Section<R: ?Sized + KindList> {
    kind: &'static str,
    value: Box<R>,
    clone: fn(&R) -> Box<R>,
}

/// An entry of `emitters`: a source of water particles, of a registered kind (`Rain`,
/// `DripLine`, `Point`, `Block`, or a plugin's).
pub type EmitterSection = Section<dyn EmitterRules>;

/// An entry of `dirt`: a dirt model, of a registered kind (`Insoluble`, `Soluble`, or a
/// plugin's). A scene may list several, each once.
pub type DirtModel = Section<dyn DirtRules>;

/// An entry of `outputs.formats`: an output format of a registered kind (a plugin's, such as
/// the examples' `DirtCsv(...)`), written after the built-in outputs. A scene may list several,
/// each once.
pub type OutputFormat = Section<dyn OutputRules>;

/// Clones a boxed section of type `S`.
pub(crate) fn clone_as<R, S>(value: &R) -> Box<R>
where
    R: ?Sized + KindList,
    S: IntoKindBox<R> + Clone + 'static,
{
    let s = value
        .value()
        .as_any()
        .downcast_ref::<S>()
        .expect("a section is cloned as the type it was made of");
    s.clone().into_kind_box()
}

impl<R: ?Sized + KindList> Section<R> {
    /// A section of kind `kind` (its name in scenes, as its kind is registered) holding
    /// `section`.
    ///
    /// ```
    /// use rainstain_scene::{EmitterSection, PointSection};
    /// let e = EmitterSection::new("Point", PointSection { rate_drops_per_s: 5.0, ..Default::default() });
    /// assert_eq!(e.kind(), "Point");
    /// assert_eq!(e.get::<PointSection>().unwrap().rate_drops_per_s, 5.0);
    /// ```
    pub fn new<S>(kind: &'static str, section: S) -> Self
    where
        S: IntoKindBox<R> + Clone + 'static,
    {
        Self {
            kind,
            value: section.into_kind_box(),
            clone: clone_as::<R, S>,
        }
    }

    pub(crate) fn from_parts(kind: &'static str, value: Box<R>, clone: fn(&R) -> Box<R>) -> Self {
        Self { kind, value, clone }
    }

    /// The kind's name, as written in the scene (`"Rain"`).
    pub fn kind(&self) -> &'static str {
        self.kind
    }

    /// The section struct, if it is an `S` (`e.get::<RainSection>()`).
    pub fn get<S: 'static>(&self) -> Option<&S> {
        self.value.value().as_any().downcast_ref::<S>()
    }

    /// The section struct, mutably, if it is an `S`.
    pub fn get_mut<S: 'static>(&mut self) -> Option<&mut S> {
        self.value.value_mut().as_any_mut().downcast_mut::<S>()
    }

    /// The section as its list's rules (its times, its checks).
    pub fn rules(&self) -> &R {
        &self.value
    }
}

impl<R: ?Sized + KindList> Clone for Section<R> {
    fn clone(&self) -> Self {
        Self {
            kind: self.kind,
            value: (self.clone)(&self.value),
            clone: self.clone,
        }
    }
}

impl<R: ?Sized + KindList> fmt::Debug for Section<R> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_tuple(self.kind).field(&self.value.value()).finish()
    }
}

impl<R: ?Sized + KindList> PartialEq for Section<R> {
    fn eq(&self, other: &Self) -> bool {
        self.kind == other.kind && self.value.value().same_as(other.value.value())
    }
}

impl<R: ?Sized + KindList> Serialize for Section<R> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let adapter = AsStructVariant {
            inner: s,
            name: R::ENUM,
            index: 0,
            variant: self.kind,
        };
        erased_serde::serialize(self.value.value().as_serialize(), adapter)
    }
}

impl<'de, R: ?Sized + KindList> Deserialize<'de> for Section<R> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_enum(R::ENUM, &[], SectionVisitor::<R>(core::marker::PhantomData))
    }
}

struct SectionVisitor<R: ?Sized>(core::marker::PhantomData<fn() -> Box<R>>);

impl<'de, R: ?Sized + KindList> Visitor<'de> for SectionVisitor<R> {
    type Value = Section<R>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an {} section such as `Name(...)`", R::WHAT)
    }

    fn visit_enum<A: de::EnumAccess<'de>>(self, data: A) -> Result<Section<R>, A::Error> {
        use serde::de::{Error, VariantAccess};
        let (name, access) = data.variant::<VariantName>()?;
        let kinds = current_kinds();
        let Some(entry) = R::entries(&kinds).iter().find(|e| e.name == name.0) else {
            return Err(A::Error::custom(kinds.unknown_kind::<R>(&name.0)));
        };
        let value = access.struct_variant(&[], ErasedStructVisitor { entry })?;
        Ok(Section::from_parts(entry.name, value, entry.clone))
    }
}

/// Hands a struct variant's fields to the kind's own (derived) `Deserialize`, through
/// `erased_serde` because the kind's type is known only to its table entry.
struct ErasedStructVisitor<'k, R: ?Sized> {
    entry: &'k KindEntry<R>,
}

impl<'de, R: ?Sized + KindList> Visitor<'de> for ErasedStructVisitor<'_, R> {
    type Value = Box<R>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the fields of `{}(...)`", self.entry.name)
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Box<R>, A::Error> {
        use serde::de::Error;
        let mut first_error = None;
        let parsed = {
            let fields = KeepingErrors {
                inner: map,
                first_error: &mut first_error,
            };
            let mut erased = <dyn erased_serde::Deserializer>::erase(
                de::value::MapAccessDeserializer::new(fields),
            );
            (self.entry.parse)(&mut erased)
        };
        // The format's own error, where it made one, keeps its kind (ron's messages are
        // reworded by kind, `crate::parse::error_message`); erasure would keep only the text.
        parsed.map_err(|e| first_error.unwrap_or_else(|| A::Error::custom(e)))
    }
}

/// A field map that keeps the first error the format returns, and hands on a copy of its
/// text.
struct KeepingErrors<'k, A, E> {
    inner: A,
    first_error: &'k mut Option<E>,
}

impl<'de, A: MapAccess<'de>> KeepingErrors<'_, A, A::Error> {
    fn keep(&mut self, e: A::Error) -> A::Error {
        use serde::de::Error;
        let copy = A::Error::custom(&e);
        self.first_error.get_or_insert(e);
        copy
    }
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for KeepingErrors<'_, A, A::Error> {
    type Error = A::Error;

    fn next_key_seed<K: de::DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        self.inner.next_key_seed(seed).map_err(|e| self.keep(e))
    }

    fn next_value_seed<V: de::DeserializeSeed<'de>>(
        &mut self,
        seed: V,
    ) -> Result<V::Value, A::Error> {
        self.inner.next_value_seed(seed).map_err(|e| self.keep(e))
    }

    fn size_hint(&self) -> Option<usize> {
        self.inner.size_hint()
    }
}
