//! Dirt per object: every wall's volume ([`object_volumes`]) and what moved on it between two
//! of them ([`object_dirt`]), for `stats.json` and the rain events' records.

use std::collections::BTreeMap;
use std::sync::Arc;

use bevy_ecs::prelude::*;
use rainstain_dirt::DirtVolume;
use rainstain_mesh::TriMesh;
use rainstain_wall::Wall;
use serde::{Deserialize, Serialize};

/// Where dirt moved on one object, kilograms (against the state after the first step).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ObjectDirt {
    /// The object.
    pub object: String,
    /// Kind name → amounts.
    pub kinds: BTreeMap<String, ObjectKindDirt>,
    /// The dirt store's cell (voxel edge), metres.
    pub dirt_cell_m: f32,
    /// Memory of the object's dirt store (all channels), bytes.
    pub dirt_store_bytes: u64,
}

/// One kind on one object.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ObjectKindDirt {
    /// On the surface after the first step (the seeded amount, for insoluble dirt).
    pub start: f64,
    /// On the surface at the end.
    pub end: f64,
    /// Sum over voxels of what was taken away (washed off).
    pub removed: f64,
    /// Sum over voxels of what was added (deposited or stained).
    pub added: f64,
}

/// An object's name, mesh and dirt volume.
pub type ObjectVolume = (String, Option<Arc<TriMesh>>, DirtVolume);

/// Every wall's name, mesh and dirt volume, in query order.
pub fn object_volumes(world: &mut World) -> Vec<ObjectVolume> {
    let mut q = world.query::<(&Wall, &DirtVolume)>();
    q.iter(world)
        .map(|(w, v)| (w.name.clone(), w.mesh.clone(), v.clone()))
        .collect()
}

/// The walls named in `names` (name, mesh, dirt volume), in query order: only their volumes
/// are copied (a time-lapse frame draws the scene's objects, not the ground's 100 MB store).
pub fn named_object_volumes(world: &mut World, names: &[&str]) -> Vec<ObjectVolume> {
    let mut q = world.query::<(&Wall, &DirtVolume)>();
    q.iter(world)
        .filter(|(w, _)| names.contains(&w.name.as_str()))
        .map(|(w, v)| (w.name.clone(), w.mesh.clone(), v.clone()))
        .collect()
}

/// Per object and kind: what was washed off and what was added between `start` and `end`.
pub fn object_dirt(start: &[ObjectVolume], end: &[ObjectVolume]) -> Vec<ObjectDirt> {
    let mut out = Vec::new();
    for ((name, _, v0), (_, _, v1)) in start.iter().zip(end) {
        let mut kinds = BTreeMap::new();
        // The area channel is the store's surface area, not a dirt kind.
        for (ch, c1) in v1
            .channels()
            .iter()
            .enumerate()
            .filter(|(_, c)| c.name != rainstain_dirt::AREA_CHANNEL)
        {
            // Voxel by voxel: the end's stored voxels (bricks are never dropped, so they hold
            // every voxel stored at the start) against the start's amount there.
            let c0 = v0.channel_index(&c1.name);
            let (mut start, mut end, mut removed, mut added) = (0.0, 0.0, 0.0, 0.0);
            for (v, x1) in v1.stored_voxels(ch) {
                let x0 = c0.map_or(0.0, |c| v0.voxel_kg(c, v));
                start += x0;
                end += x1;
                let d = x1 - x0;
                if d > 0.0 {
                    added += d;
                } else {
                    removed -= d;
                }
            }
            kinds.insert(
                c1.name.clone(),
                ObjectKindDirt {
                    start,
                    end,
                    removed,
                    added,
                },
            );
        }
        out.push(ObjectDirt {
            object: name.clone(),
            kinds,
            dirt_cell_m: v1.voxel_size_m,
            dirt_store_bytes: v1.memory_bytes(),
        });
    }
    out
}
