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
