//! Wall time per stage of a step, for `stats.json` and benchmarks.
//!
//! Small timer systems sit between the chained [`SimSet`]s of the step schedule
//! and add the wall time since the previous timer to [`StageTimings`]. Any app built from the
//! core's plugins (or from [`add_core_systems`](crate::plugin::add_core_systems)) gets them.
//! Nothing of the simulation reads the timings and they are not part of checkpoints, so they
//! cannot change a result.
//!
//! ```
//! use bevy_app::App;
//! use bevy_ecs::prelude::*;
//! use glam::Vec3;
//! use rainstain_sph::prelude::*;
//! use rainstain_sph::StageTimings;
//!
//! let mut app = App::new();
//! app.add_plugins(SphPlugin);
//! app.finish();
//! app.cleanup();
//! let world = app.world_mut();
//! world.spawn((FluidParticle, Position(Vec3::new(0.0, 1.0, 0.0))));
//! for _ in 0..3 {
//!     rainstain_sph::step(world).unwrap();
//! }
//! let t = world.resource::<StageTimings>();
//! assert_eq!(t.steps, 3);
//! assert!(t.seconds.sum() <= t.step_s);
//! ```

use std::time::Instant;

use bevy_ecs::prelude::*;
use serde::Serialize;

use crate::schedule::SimSet;

/// Seconds of wall time per stage, summed over steps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StageSeconds {
    /// [`SimSet::Emit`] and the spawning of its particles.
    pub emit: f64,
    /// [`SimSet::Grid`]: sorting, neighbour lists, wall distances.
    pub grid: f64,
    /// [`SimSet::Density`]: densities and pressures.
    pub density: f64,
    /// [`SimSet::Forces`]: every force term.
    pub forces: f64,
    /// [`SimSet::Integrate`]: time step, motion, collisions,
    /// checks, write-back, removals.
    pub integrate: f64,
    /// [`SimSet::Dirt`]: the dirt models.
    pub dirt: f64,
    /// Outputs written between steps (particle frames, time-lapse frames, checkpoints). The
    /// schedule does not write outputs: the runner that does adds their time here.
    pub outputs: f64,
}

impl StageSeconds {
    /// The stages' total, seconds.
    pub fn sum(&self) -> f64 {
        self.emit
            + self.grid
            + self.density
            + self.forces
            + self.integrate
            + self.dirt
            + self.outputs
    }

    /// `self − earlier`, stage by stage: the time spent between two readings.
    pub fn since(&self, earlier: &StageSeconds) -> StageSeconds {
        StageSeconds {
            emit: self.emit - earlier.emit,
            grid: self.grid - earlier.grid,
            density: self.density - earlier.density,
            forces: self.forces - earlier.forces,
            integrate: self.integrate - earlier.integrate,
            dirt: self.dirt - earlier.dirt,
            outputs: self.outputs - earlier.outputs,
        }
    }

    /// Every stage times `factor` (e.g. 1 / total for shares).
    pub fn scaled(&self, factor: f64) -> StageSeconds {
        StageSeconds {
            emit: self.emit * factor,
            grid: self.grid * factor,
            density: self.density * factor,
            forces: self.forces * factor,
            integrate: self.integrate * factor,
            dirt: self.dirt * factor,
            outputs: self.outputs * factor,
        }
    }

    /// Where `stage`'s time goes (the clock stage is too short to report: none).
    fn slot(&mut self, stage: SimSet) -> Option<&mut f64> {
        match stage {
            SimSet::Emit => Some(&mut self.emit),
            SimSet::Grid => Some(&mut self.grid),
            SimSet::Density => Some(&mut self.density),
            SimSet::Forces => Some(&mut self.forces),
            SimSet::Integrate => Some(&mut self.integrate),
            SimSet::Dirt => Some(&mut self.dirt),
            SimSet::Clock => None,
        }
    }
}

/// Wall-clock time spent in the step schedule, per stage, since the resource was made. For
/// figures and reports only: nothing of the simulation may read it.
#[derive(Resource, Clone, Debug, Default)]
pub struct StageTimings {
    /// Per stage, seconds.
    pub seconds: StageSeconds,
    /// Whole runs of the step schedule, seconds (≥ the schedule's stages in `seconds`; the
    /// clock stage and the gaps between timers make the difference).
    pub step_s: f64,
    /// Steps timed.
    pub steps: u64,
    /// When the step, and the stage now running, started.
    step_start: Option<Instant>,
    stage_start: Option<Instant>,
}

// The timers take the resource as an `Option`: a schedule made with `add_core_systems` in a
// world without `SphPlugin` (the unit tests' worlds) runs untimed instead of failing.

/// First system of a step: starts the step's and the first stage's clock.
pub(crate) fn start_step_timer(timings: Option<ResMut<StageTimings>>) {
    let Some(mut timings) = timings else {
        return;
    };
    let now = Instant::now();
    timings.step_start = Some(now);
    timings.stage_start = Some(now);
}

/// After `stage`: books the time since the previous timer to it.
pub(crate) fn end_stage_timer(stage: SimSet) -> impl FnMut(Option<ResMut<StageTimings>>) {
    move |timings: Option<ResMut<StageTimings>>| {
        let Some(mut timings) = timings else {
            return;
        };
        let now = Instant::now();
        if let (Some(start), Some(slot)) = (timings.stage_start, timings.seconds.slot(stage)) {
            *slot += (now - start).as_secs_f64();
        }
        timings.stage_start = Some(now);
    }
}

/// Last system of a step: books the whole step.
pub(crate) fn end_step_timer(timings: Option<ResMut<StageTimings>>) {
    let Some(mut timings) = timings else {
        return;
    };
    if let Some(start) = timings.step_start.take() {
        timings.step_s += start.elapsed().as_secs_f64();
        timings.steps += 1;
    }
    timings.stage_start = None;
}
