//! The registry of dirt kinds: a small index per kind, shared by particles, volumes and the ledger.

use bevy_ecs::resource::Resource;
use serde::{Deserialize, Serialize};

/// The most dirt kinds one run can track (the size of [`CarriedDirt`](crate::CarriedDirt)).
pub const MAX_DIRT_KINDS: usize = 8;

/// The channel name of insoluble dirt (dust): washed, carried and deposited again.
pub const INSOLUBLE: &str = "insoluble";
/// The channel name of soluble dirt (stain): carried by the rain, never moves once deposited.
pub const SOLUBLE: &str = "soluble";

/// A registered dirt kind: its index into [`CarriedDirt`](crate::CarriedDirt) and the ledger.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct DirtKind(pub u8);

impl DirtKind {
    /// The index into per-kind arrays.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The dirt kinds of this run, in registration order. Each model registers its kinds when its
/// plugin is built; every [`DirtVolume`](crate::DirtVolume) gets a channel of the same name.
#[derive(Resource, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DirtKinds {
    names: Vec<String>,
}

impl DirtKinds {
    /// The kind called `name`, registering it if new. `None` when [`MAX_DIRT_KINDS`] kinds are
    /// already registered.
    pub fn register(&mut self, name: &str) -> Option<DirtKind> {
        if let Some(k) = self.get(name) {
            return Some(k);
        }
        if self.names.len() >= MAX_DIRT_KINDS {
            return None;
        }
        self.names.push(name.to_string());
        Some(DirtKind((self.names.len() - 1) as u8))
    }

    /// The kind called `name`, if registered.
    pub fn get(&self, name: &str) -> Option<DirtKind> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| DirtKind(i as u8))
    }

    /// The name of `kind` (empty if unknown).
    pub fn name(&self, kind: DirtKind) -> &str {
        self.names.get(kind.index()).map_or("", |s| s.as_str())
    }

    /// All kinds with their names, in registration order.
    pub fn iter(&self) -> impl Iterator<Item = (DirtKind, &str)> {
        self.names
            .iter()
            .enumerate()
            .map(|(i, n)| (DirtKind(i as u8), n.as_str()))
    }

    /// Number of registered kinds.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// True when no kind is registered.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn register_is_idempotent_and_bounded() {
        let mut k = DirtKinds::default();
        assert_eq!(k.register(INSOLUBLE), Some(DirtKind(0)));
        assert_eq!(k.register(SOLUBLE), Some(DirtKind(1)));
        assert_eq!(k.register(INSOLUBLE), Some(DirtKind(0)));
        for i in 2..MAX_DIRT_KINDS {
            assert!(k.register(&format!("k{i}")).is_some());
        }
        assert_eq!(k.register("one too many"), None);
        assert_eq!(k.name(DirtKind(1)), SOLUBLE);
        assert_eq!(k.name(DirtKind(200)), "");
    }
}
