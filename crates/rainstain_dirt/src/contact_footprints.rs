//! Every touching contact's footprint, resolved on its wall's dirt store once per exchange.
//!
//! Each dirt model (wash, stain, your own) exchanges dirt over the strip a touching particle
//! swept ([`Footprint`]); resolving the strip on the voxels is the costly part and is the same
//! for every model, so it is done here, once, for all contacts in parallel (the store is only
//! read). Models read [`ContactFootprints`] by the contact's index. Weights only are kept, not
//! amounts: models apply their exchanges in tiles ([`ContactTiles`](crate::ContactTiles)),
//! each tile one contact after another in slot order.

use bevy_ecs::prelude::*;
use rayon::prelude::*;

use crate::contact::{Contact, ContactEvent, DirtContacts};
use crate::footprint::{Footprint, VoxelFootprint};
use crate::volume::DirtVolume;

/// Per contact of [`DirtContacts`] (same index), its footprint on its wall's store; empty for
/// a contact that is not touching. Rebuilt in [`DirtSet::Contact`](crate::DirtSet::Contact).
#[derive(Resource, Clone, Debug, Default)]
pub struct ContactFootprints {
    /// The footprints, one per contact.
    pub footprints: Vec<VoxelFootprint>,
}

impl Contact {
    /// The strip this contact swept in its step, `width_m` wide.
    pub fn footprint(&self, width_m: f32) -> Footprint {
        Footprint::swept(self.from_point, self.surface_point, self.normal, width_m)
    }
}

impl ContactFootprints {
    /// The footprint of contact `index` (`contact`, on `volume`): the one resolved for this
    /// exchange (possibly empty: no stored voxel under it), or, where none was (a system run on
    /// its own, a contact added after the resolution), resolved now into `scratch`.
    pub fn get_or_resolve<'a>(
        &'a self,
        index: usize,
        contact: &Contact,
        width_m: f32,
        volume: &DirtVolume,
        scratch: &'a mut VoxelFootprint,
    ) -> &'a VoxelFootprint {
        match self.footprints.get(index) {
            Some(fp) => fp,
            None => {
                volume.resolve_footprint(&contact.footprint(width_m), scratch);
                scratch
            }
        }
    }
}

/// Dirt stage, contact (after [`update_contacts`](crate::update_contacts)): resolves every
/// touching contact's footprint on its wall's store, in parallel.
pub fn resolve_contact_footprints(
    contacts: Res<DirtContacts>,
    volumes: Query<&DirtVolume>,
    mut out: ResMut<ContactFootprints>,
) {
    let n = contacts.contacts.len();
    // Keep the footprints' storage from step to step: they are refilled in place.
    if out.footprints.len() != n {
        out.footprints.resize_with(n, Default::default);
    }
    let width = contacts.footprint_width_m;
    out.footprints
        .par_iter_mut()
        .with_min_len(64)
        .zip(contacts.contacts.par_iter())
        .for_each(|(fp, c)| match volumes.get(c.wall) {
            Ok(v) if c.event == ContactEvent::Touching => {
                v.resolve_footprint(&c.footprint(width), fp)
            }
            _ => fp.clear(),
        });
}
