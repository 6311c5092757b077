//! `Plugin(kind: "...", params: (...))`: a section whose kind a plugin registers (in the facade's
//! `rainstain::registry::Registry`), which parses, validates and builds it.

use serde::{Deserialize, Serialize};

/// A section of a kind registered by a plugin: an emitter (`emitters`) or a dirt model
/// (`dirt`) that the scene schema does not list. The registered kind reads `params` (unknown
/// fields and wrong types are errors naming the field) and documents its defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PluginSection {
    /// The registered kind's name, e.g. `"sprinkler"`. Default `""` (an error).
    pub kind: String,
    /// The kind's parameters, `(field: value, ...)`; fields left out take the kind's defaults.
    /// Default `()` (all defaults).
    pub params: ron::Value,
}

impl Default for PluginSection {
    fn default() -> Self {
        Self {
            kind: String::new(),
            params: ron::Value::Map(ron::Map::new()),
        }
    }
}

/// A section as the facade's registry sees it: the name of its kind and its parameters, typed
/// (a built-in kind's section struct) or as RON (a plugin kind's `params`).
#[derive(Clone, Copy, Debug)]
pub struct KindSection<'a> {
    /// The kind's name: the variant name (`"Rain"`) or the plugin's `kind`.
    pub kind: &'a str,
    /// Its parameters.
    pub params: KindParams<'a>,
}

/// A kind's parameters, in whichever form the scene holds them.
#[derive(Clone, Copy, Debug)]
pub enum KindParams<'a> {
    /// The section struct of a built-in kind (`RainSection`, ...), to be downcast.
    Typed(&'a dyn core::any::Any),
    /// A plugin section's `params`: fields left out take the kind's defaults.
    Value(&'a ron::Value),
    /// RON text of the whole section, e.g. a kind's documented defaults.
    Text(&'a str),
}

impl PluginSection {
    /// This section as its registered kind reads it.
    pub fn kind_section(&self) -> KindSection<'_> {
        KindSection {
            kind: &self.kind,
            params: KindParams::Value(&self.params),
        }
    }
}

/// `kind_section()` for the section enums (`EmitterSection`, `DirtModel`): a built-in variant is
/// its own kind, a `Plugin` one names its kind.
macro_rules! kind_sections {
    ($($enum:ident),+) => {
        $(impl crate::schema::$enum {
            /// The section as the facade's registry reads it (see [`KindSection`]).
            pub fn kind_section(&self) -> KindSection<'_> {
                match self {
                    crate::schema::$enum::Plugin(p) => p.kind_section(),
                    other => KindSection {
                        kind: other.variant_name(),
                        params: KindParams::Typed(other.section()),
                    },
                }
            }
        })+
    };
}

kind_sections!(EmitterSection, DirtModel);
