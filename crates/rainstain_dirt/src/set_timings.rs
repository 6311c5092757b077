//! Wall time per set of the dirt stage, for benchmarks: where the dirt stage's time goes.
//!
//! Timer systems sit between the chained [`DirtSet`]s (outside them, so they run on every
//! step, exchange or not) and add the wall time since the previous timer to
//! [`DirtSetTimings`]. Nothing of the simulation reads the timings and they are not part of
//! checkpoints, so they cannot change a result.

use std::time::Instant;

use bevy_ecs::prelude::*;
use serde::Serialize;

use crate::plugin::DirtSet;

/// Seconds of wall time per dirt set, summed over steps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct DirtSetSeconds {
    /// [`DirtSet::Prepare`]: volumes, channels, area splat and seeding (the first step's is
    /// most of it), newborn particles' dirt.
    pub prepare: f64,
    /// [`DirtSet::Contact`]: the contact search, the footprints, the tiles.
    pub contact: f64,
    /// [`DirtSet::Transfer`]: the models' exchanges.
    pub transfer: f64,
    /// [`DirtSet::Evaporate`]: drying particles and their removal.
    pub evaporate: f64,
    /// [`DirtSet::Account`]: the ledger's recount.
    pub account: f64,
}

impl DirtSetSeconds {
    /// `self − earlier`, set by set.
    pub fn since(&self, earlier: &DirtSetSeconds) -> DirtSetSeconds {
        DirtSetSeconds {
            prepare: self.prepare - earlier.prepare,
            contact: self.contact - earlier.contact,
            transfer: self.transfer - earlier.transfer,
            evaporate: self.evaporate - earlier.evaporate,
            account: self.account - earlier.account,
        }
    }

    fn slot(&mut self, set: DirtSet) -> &mut f64 {
        match set {
            DirtSet::Prepare => &mut self.prepare,
            DirtSet::Contact => &mut self.contact,
            DirtSet::Transfer => &mut self.transfer,
            DirtSet::Evaporate => &mut self.evaporate,
            DirtSet::Account => &mut self.account,
        }
    }
}

/// Wall-clock time spent in each dirt set since the resource was made (inserted by
/// [`DirtPlugin`](crate::DirtPlugin)). For figures only.
#[derive(Resource, Clone, Debug, Default)]
pub struct DirtSetTimings {
    /// Per set, seconds.
    pub seconds: DirtSetSeconds,
    started: Option<Instant>,
}

/// Before [`DirtSet::Prepare`]: starts the clock.
pub(crate) fn start_dirt_timer(timings: Option<ResMut<DirtSetTimings>>) {
    if let Some(mut t) = timings {
        t.started = Some(Instant::now());
    }
}

/// After `set`: books the time since the previous timer to it.
pub(crate) fn end_dirt_timer(set: DirtSet) -> impl FnMut(Option<ResMut<DirtSetTimings>>) {
    move |timings| {
        let Some(mut t) = timings else {
            return;
        };
        let now = Instant::now();
        if let Some(start) = t.started.replace(now) {
            *t.seconds.slot(set) += (now - start).as_secs_f64();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DirtPlugin;
    use bevy_app::App;

    #[test]
    fn every_step_books_its_dirt_sets() {
        let mut app = App::new();
        app.add_plugins((rainstain_sph::SphPlugin, DirtPlugin));
        let world = app.world_mut();
        for _ in 0..3 {
            rainstain_sph::step(world).unwrap();
        }
        let t = world.resource::<DirtSetTimings>().seconds;
        let sets = [t.prepare, t.contact, t.transfer, t.evaporate, t.account];
        assert!(sets.iter().all(|&s| s > 0.0 && s < 1.0), "{t:?}");
        let dirt = world.resource::<rainstain_sph::StageTimings>().seconds.dirt;
        assert!(
            sets.iter().sum::<f64>() <= dirt,
            "{t:?} against the stage's {dirt}"
        );
    }
}
