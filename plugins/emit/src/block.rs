//! The block spawner: a box of particles on a cubic lattice, spawned once (the dam break).
//!
//! Not random: the lattice is the rest spacing, cell-centred, so the block starts at rest
//! density.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::emitter::{EmitStep, Emitter, add_emitter};
use crate::rate::validate_finite;

/// An emitter entity that fills `[min, max]` with particles at the rest spacing, once: on the
/// first step that reaches `at_s`.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BlockEmitter {
    /// Minimum corner of the block, metres.
    pub min: Vec3,
    /// Maximum corner of the block, metres.
    pub max: Vec3,
    /// Initial velocity of the particles, m/s.
    pub velocity: Vec3,
    /// True once the block has been spawned.
    pub done: bool,
    /// When the block appears, seconds of simulated time (0: on the first step).
    #[serde(default)]
    pub at_s: f64,
}

impl BlockEmitter {
    /// A block at rest.
    pub fn new(min: Vec3, max: Vec3) -> Self {
        Self {
            min,
            max,
            velocity: Vec3::ZERO,
            done: false,
            at_s: 0.0,
        }
    }

    /// With this initial velocity, m/s.
    pub fn with_velocity(mut self, velocity: Vec3) -> Self {
        self.velocity = velocity;
        self
    }

    /// Appearing at `at_s`, seconds of simulated time.
    pub fn with_time(mut self, at_s: f64) -> Self {
        self.at_s = at_s;
        self
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        validate_finite("min", self.min)?;
        validate_finite("max", self.max)?;
        for (axis, lo, hi) in [
            ("x", self.min.x, self.max.x),
            ("y", self.min.y, self.max.y),
            ("z", self.min.z, self.max.z),
        ] {
            if hi <= lo {
                return Err(format!(
                    "`max.{axis}` = {hi}: expected more than min.{axis} = {lo} (the block is empty)"
                ));
            }
        }
        validate_finite("velocity", self.velocity)?;
        if !self.at_s.is_finite() {
            return Err(format!(
                "`at_s` = {}: expected a finite time, seconds",
                self.at_s
            ));
        }
        Ok(())
    }

    /// Lattice points of the block: first point half a spacing in from `min`, spacing `s`.
    pub fn lattice_points(&self, s: f32) -> Vec<Vec3> {
        self.first_lattice_points(s, usize::MAX)
    }

    /// The first `max` points of [`lattice_points`](Self::lattice_points), in the same order.
    fn first_lattice_points(&self, s: f32, max: usize) -> Vec<Vec3> {
        let n = ((self.max - self.min) / s)
            .floor()
            .max(Vec3::ZERO)
            .as_uvec3();
        let mut out = Vec::with_capacity(lattice_count(self, s).min(max));
        'fill: for k in 0..n.z {
            for j in 0..n.y {
                for i in 0..n.x {
                    if out.len() == max {
                        break 'fill;
                    }
                    out.push(self.min + (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * s);
                }
            }
        }
        out
    }
}

/// A block is due on the step whose interval [now, now + dt) reaches `at_s`, once; an invalid
/// block is skipped, with a warning. Building the lattice waits for the ceiling's answer, so a
/// huge block under the ceiling costs nothing.
impl Emitter for BlockEmitter {
    type Plan = ();

    fn plan(&mut self, step: &EmitStep) -> Option<(usize, ())> {
        if self.done || self.at_s >= step.now_s + step.dt_s {
            return None;
        }
        self.done = true;
        if let Err(e) = self.validate() {
            eprintln!("warning: BlockEmitter does not emit: {e}");
            return None;
        }
        Some((lattice_count(self, step.spacing_m), ()))
    }

    fn sample(&mut self, _: (), n: usize, step: &EmitStep, out: &mut Vec<(Vec3, Vec3)>) {
        let v = self.velocity;
        out.extend(
            self.first_lattice_points(step.spacing_m, n)
                .into_iter()
                .map(|p| (p, v)),
        );
    }
}

/// How many lattice points the block has at spacing `s` (saturating).
fn lattice_count(block: &BlockEmitter, s: f32) -> usize {
    let n = ((block.max - block.min) / s).floor().max(Vec3::ZERO);
    if !n.is_finite() {
        return 0;
    }
    (n.x as usize)
        .saturating_mul(n.y as usize)
        .saturating_mul(n.z as usize)
}

/// Adds the [`BlockEmitter`] to the emit stage ([`add_emitter`]).
#[derive(Default)]
pub struct BlockEmitterPlugin;

impl Plugin for BlockEmitterPlugin {
    fn build(&self, app: &mut App) {
        add_emitter::<BlockEmitter>(app);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[allow(unused_imports)]
    use rainstain_sph::prelude::*;

    #[test]
    fn block_has_the_expected_lattice() {
        let b = BlockEmitter::new(Vec3::ZERO, Vec3::new(0.8, 0.4, 0.2));
        let pts = b.lattice_points(0.02);
        assert_eq!(pts.len(), 40 * 20 * 10);
        assert!(
            pts.iter()
                .all(|p| p.cmpgt(b.min).all() && p.cmplt(b.max).all())
        );
    }

    #[test]
    fn spawns_once_and_counts() {
        let mut app = App::new();
        app.add_plugins((SphPlugin, BlockEmitterPlugin));
        app.finish();
        let w = app.world_mut();
        w.spawn(BlockEmitter::new(Vec3::ZERO, Vec3::splat(0.1)));
        rainstain_sph::step(w).unwrap();
        rainstain_sph::step(w).unwrap();
        let n = w.query::<&FluidParticle>().iter(w).count();
        assert_eq!(n, 125);
        assert_eq!(w.resource::<ParticleCounters>().emitted, 125);
    }

    #[test]
    fn appears_at_its_time() {
        let mut app = crate::test_util::app(crate::test_util::fixed_params(), BlockEmitterPlugin);
        let w = app.world_mut();
        w.spawn(BlockEmitter::new(Vec3::ZERO, Vec3::splat(0.1)).with_time(0.01));
        crate::test_util::run_until(w, 0.0095);
        assert_eq!(w.resource::<ParticleCounters>().emitted, 0);
        crate::test_util::run_until(w, 0.0105);
        assert_eq!(w.resource::<ParticleCounters>().emitted, 125);
    }

    #[test]
    fn a_huge_block_is_cut_by_the_ceiling_without_building_it() {
        let mut app = App::new();
        app.add_plugins((SphPlugin, BlockEmitterPlugin));
        app.finish();
        app.cleanup();
        let w = app.world_mut();
        w.resource_mut::<ParticleLimit>().max_particles = 1000;
        // 1e12 lattice points: building them would not fit in memory.
        w.spawn(BlockEmitter::new(Vec3::ZERO, Vec3::splat(200.0)));
        w.spawn(BlockEmitter::new(Vec3::splat(300.0), Vec3::splat(300.1)));
        rainstain_sph::step(w).unwrap();
        assert_eq!(w.query::<&FluidParticle>().iter(w).count(), 1000);
        assert_eq!(w.resource::<ParticleCounters>().emitted, 1000);
    }

    #[test]
    fn validation_names_the_field() {
        let b = BlockEmitter::new(Vec3::ZERO, Vec3::ONE);
        b.validate().unwrap();
        let cases = [
            (
                BlockEmitter::new(Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0)),
                "max.y",
            ),
            (BlockEmitter::new(Vec3::NAN, Vec3::ONE), "min"),
            (b.clone().with_velocity(Vec3::INFINITY), "velocity"),
            (b.clone().with_time(f64::NAN), "at_s"),
        ];
        for (e, field) in cases {
            let err = e.validate().unwrap_err();
            assert!(err.contains(&format!("`{field}`")), "{field}: {err}");
        }
    }

    #[test]
    fn an_invalid_block_is_skipped() {
        let mut app = App::new();
        app.add_plugins((SphPlugin, BlockEmitterPlugin));
        app.finish();
        app.cleanup();
        let w = app.world_mut();
        w.spawn(BlockEmitter::new(Vec3::ZERO, Vec3::NAN));
        rainstain_sph::step(w).unwrap();
        assert_eq!(w.resource::<ParticleCounters>().emitted, 0);
    }
}
