//! Serde helpers that keep the scene syntax friendly:
//! - fixed-size float arrays written `[x, y, z]` (tuples `(x, y, z)` are accepted too);
//! - a scale that is one number (uniform) or three;
//! - enums whose variants each wrap a struct, written as RON struct variants
//!   `Rain(area_min: [0, 0], ...)` instead of the newtype form `Rain((area_min: ...))`, so that
//!   every field of the wrapped struct keeps its `#[serde(default)]`.

use core::fmt;
use core::marker::PhantomData;

use serde::de::{self, DeserializeOwned, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::ser::{self, Impossible, SerializeStruct, SerializeStructVariant, Serializer};

/// Visitor for `[f32; N]` from a sequence or tuple of numbers.
struct ArrayVisitor<const N: usize> {
    uniform: bool,
}

impl<'de, const N: usize> Visitor<'de> for ArrayVisitor<N> {
    type Value = [f32; N];

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.uniform {
            write!(
                f,
                "a number or an array of {N} numbers like [1.0, 1.0, 1.0]"
            )
        } else {
            write!(f, "an array of {N} numbers like [0.0, 1.0, 0.0]")
        }
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut out = [0.0f32; N];
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = seq
                .next_element::<f32>()?
                .ok_or_else(|| de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<de::IgnoredAny>()?.is_some() {
            return Err(de::Error::invalid_length(N + 1, &self));
        }
        Ok(out)
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
        if self.uniform {
            Ok([v as f32; N])
        } else {
            Err(de::Error::invalid_type(de::Unexpected::Float(v), &self))
        }
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
        if self.uniform {
            Ok([v as f32; N])
        } else {
            Err(de::Error::invalid_type(de::Unexpected::Signed(v), &self))
        }
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
        if self.uniform {
            Ok([v as f32; N])
        } else {
            Err(de::Error::invalid_type(de::Unexpected::Unsigned(v), &self))
        }
    }
}

fn serialize_array<S: Serializer, const N: usize>(v: &[f32; N], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter())
}

/// `#[serde(with = "vec3")]` for `[f32; 3]`.
pub mod vec3 {
    use super::*;

    /// Writes the array as `[a, b, ...]`.
    pub fn serialize<S: Serializer>(v: &[f32; 3], s: S) -> Result<S::Ok, S::Error> {
        serialize_array(v, s)
    }

    /// Reads `[a, b, ...]` or `(a, b, ...)`.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f32; 3], D::Error> {
        d.deserialize_any(ArrayVisitor::<3> { uniform: false })
    }
}

/// `#[serde(with = "vec2")]` for `[f32; 2]`.
pub mod vec2 {
    use super::*;

    /// Writes the array as `[a, b, ...]`.
    pub fn serialize<S: Serializer>(v: &[f32; 2], s: S) -> Result<S::Ok, S::Error> {
        serialize_array(v, s)
    }

    /// Reads `[a, b, ...]` or `(a, b, ...)`.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f32; 2], D::Error> {
        d.deserialize_any(ArrayVisitor::<2> { uniform: false })
    }
}

/// `#[serde(with = "scale3")]` for a `[f32; 3]` that may be written as one number.
pub mod scale3 {
    use super::*;

    /// Writes the array as `[a, b, ...]`.
    pub fn serialize<S: Serializer>(v: &[f32; 3], s: S) -> Result<S::Ok, S::Error> {
        serialize_array(v, s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f32; 3], D::Error> {
        d.deserialize_any(ArrayVisitor::<3> { uniform: true })
    }
}

/// Visitor that hands a struct variant's field map to `T`'s own (derived) `Deserialize`.
pub(crate) struct StructVisitor<T>(PhantomData<T>);

impl<T> StructVisitor<T> {
    pub(crate) fn new() -> Self {
        Self(PhantomData)
    }
}

impl<'de, T: DeserializeOwned> Visitor<'de> for StructVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a struct with named fields")
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
        T::deserialize(de::value::MapAccessDeserializer::new(map))
    }
}

/// A variant name, read as an identifier.
pub(crate) struct VariantName(pub String);

impl<'de> serde::Deserialize<'de> for VariantName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct NameVisitor;
        impl Visitor<'_> for NameVisitor {
            type Value = VariantName;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "a variant name")
            }

            fn visit_str<E: de::Error>(self, v: &str) -> Result<VariantName, E> {
                Ok(VariantName(v.to_string()))
            }
        }
        d.deserialize_identifier(NameVisitor)
    }
}

/// A serializer that turns the `serialize_struct` call of a wrapped struct into
/// `serialize_struct_variant` on the inner serializer.
pub(crate) struct AsStructVariant<S> {
    pub inner: S,
    pub name: &'static str,
    pub index: u32,
    pub variant: &'static str,
}

/// Forwards struct fields to a struct variant.
pub(crate) struct StructVariantFields<T>(T);

impl<T: SerializeStructVariant> SerializeStruct for StructVariantFields<T> {
    type Ok = T::Ok;
    type Error = T::Error;

    fn serialize_field<V: ?Sized + ser::Serialize>(
        &mut self,
        key: &'static str,
        value: &V,
    ) -> Result<(), Self::Error> {
        self.0.serialize_field(key, value)
    }

    fn skip_field(&mut self, key: &'static str) -> Result<(), Self::Error> {
        self.0.skip_field(key)
    }

    fn end(self) -> Result<Self::Ok, Self::Error> {
        self.0.end()
    }
}

fn not_a_struct<E: ser::Error>() -> E {
    E::custom("a struct-variant payload must serialize as a struct")
}

macro_rules! reject {
    ($($f:ident($($t:ty),*)),* $(,)?) => {
        $(fn $f(self, $(_: $t),*) -> Result<Self::Ok, Self::Error> { Err(not_a_struct()) })*
    };
}

impl<S: Serializer> Serializer for AsStructVariant<S> {
    type Ok = S::Ok;
    type Error = S::Error;
    type SerializeSeq = Impossible<S::Ok, S::Error>;
    type SerializeTuple = Impossible<S::Ok, S::Error>;
    type SerializeTupleStruct = Impossible<S::Ok, S::Error>;
    type SerializeTupleVariant = Impossible<S::Ok, S::Error>;
    type SerializeMap = Impossible<S::Ok, S::Error>;
    type SerializeStruct = StructVariantFields<S::SerializeStructVariant>;
    type SerializeStructVariant = Impossible<S::Ok, S::Error>;

    reject!(
        serialize_bool(bool),
        serialize_i8(i8),
        serialize_i16(i16),
        serialize_i32(i32),
        serialize_i64(i64),
        serialize_u8(u8),
        serialize_u16(u16),
        serialize_u32(u32),
        serialize_u64(u64),
        serialize_f32(f32),
        serialize_f64(f64),
        serialize_char(char),
        serialize_str(&str),
        serialize_bytes(&[u8]),
        serialize_none(),
        serialize_unit(),
        serialize_unit_struct(&'static str),
        serialize_unit_variant(&'static str, u32, &'static str),
    );

    fn serialize_some<T: ?Sized + ser::Serialize>(self, _: &T) -> Result<S::Ok, S::Error> {
        Err(not_a_struct())
    }

    fn serialize_newtype_struct<T: ?Sized + ser::Serialize>(
        self,
        _: &'static str,
        _: &T,
    ) -> Result<S::Ok, S::Error> {
        Err(not_a_struct())
    }

    fn serialize_newtype_variant<T: ?Sized + ser::Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<S::Ok, S::Error> {
        Err(not_a_struct())
    }

    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, S::Error> {
        Err(not_a_struct())
    }

    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, S::Error> {
        Err(not_a_struct())
    }

    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, S::Error> {
        Err(not_a_struct())
    }

    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, S::Error> {
        Err(not_a_struct())
    }

    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, S::Error> {
        Err(not_a_struct())
    }

    fn serialize_struct(
        self,
        _: &'static str,
        len: usize,
    ) -> Result<Self::SerializeStruct, S::Error> {
        self.inner
            .serialize_struct_variant(self.name, self.index, self.variant, len)
            .map(StructVariantFields)
    }

    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, S::Error> {
        Err(not_a_struct())
    }
}

/// Implements `Serialize`, `Deserialize` and `variant_name` for an enum whose every variant wraps
/// one struct (`enum Shape { Box(BoxShape), Sphere(SphereShape) }`), writing each variant as a RON
/// struct variant: `Box(min: [0, 0, 0], max: [1, 1, 1])`. Unknown variants and unknown fields are
/// errors; missing fields take the wrapped struct's defaults.
macro_rules! struct_variant_enum {
    ($enum:ident { $($var:ident($ty:ty)),+ $(,)? }) => {
        impl $enum {
            /// The variant names, as written in a scene file.
            pub const VARIANTS: &'static [&'static str] = &[$(stringify!($var)),+];

            /// This value's variant name, as written in a scene file.
            pub fn variant_name(&self) -> &'static str {
                match self {
                    $($enum::$var(_) => stringify!($var),)+
                }
            }

            /// The wrapped struct, for code that builds a section by its kind's name
            /// (`rainstain::Registry` downcasts it to the type it registered).
            pub fn section(&self) -> &dyn core::any::Any {
                match self {
                    $($enum::$var(v) => v,)+
                }
            }
        }

        impl serde::Serialize for $enum {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                let variant = self.variant_name();
                let index = Self::VARIANTS.iter().position(|v| *v == variant).unwrap_or(0) as u32;
                let adapter = $crate::serde_util::AsStructVariant {
                    inner: s,
                    name: stringify!($enum),
                    index,
                    variant,
                };
                match self {
                    $($enum::$var(v) => serde::Serialize::serialize(v, adapter),)+
                }
            }
        }

        impl<'de> serde::Deserialize<'de> for $enum {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct EnumVisitor;
                impl<'de> serde::de::Visitor<'de> for EnumVisitor {
                    type Value = $enum;

                    fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                        write!(f, "one of {}", $enum::VARIANTS.join(", "))
                    }

                    fn visit_enum<A: serde::de::EnumAccess<'de>>(
                        self,
                        data: A,
                    ) -> Result<$enum, A::Error> {
                        use serde::de::{Error, VariantAccess};
                        let (name, access) = data.variant::<$crate::serde_util::VariantName>()?;
                        match name.0.as_str() {
                            $(stringify!($var) => access
                                .struct_variant(&[], $crate::serde_util::StructVisitor::<$ty>::new())
                                .map($enum::$var),)+
                            other => Err(A::Error::unknown_variant(other, $enum::VARIANTS)),
                        }
                    }
                }
                d.deserialize_enum(stringify!($enum), Self::VARIANTS, EnumVisitor)
            }
        }
    };
}

pub(crate) use struct_variant_enum;
