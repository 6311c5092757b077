//! The block spawner: a box of particles on a cubic lattice, spawned once (the dam break).

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain_sph::prelude::*;
use serde::{Deserialize, Serialize};

/// An emitter entity that fills `[min, max]` with particles at the rest spacing on its first step.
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
}

impl BlockEmitter {
    /// A block at rest.
    pub fn new(min: Vec3, max: Vec3) -> Self {
        Self {
            min,
            max,
            velocity: Vec3::ZERO,
            done: false,
        }
    }

    /// Lattice points of the block: first point half a spacing in from `min`, spacing `s`.
    pub fn lattice_points(&self, s: f32) -> Vec<Vec3> {
        let n = ((self.max - self.min) / s)
            .floor()
            .max(Vec3::ZERO)
            .as_uvec3();
        let mut out = Vec::with_capacity((n.x * n.y * n.z) as usize);
        for k in 0..n.z {
            for j in 0..n.y {
                for i in 0..n.x {
                    out.push(self.min + (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * s);
                }
            }
        }
        out
    }
}

/// Spawns every pending [`BlockEmitter`] (respecting the [`ParticleLimit`]).
pub fn spawn_blocks(
    mut commands: Commands,
    mut emitters: Query<&mut BlockEmitter>,
    params: Res<SphParams>,
    arrays: Res<FluidArrays>,
    mut limit: ResMut<ParticleLimit>,
    mut counters: ResMut<ParticleCounters>,
) {
    let mut alive = arrays.len();
    for mut block in &mut emitters {
        if block.done {
            continue;
        }
        block.done = true;
        let points = block.lattice_points(params.spacing_m);
        let allowed = limit.allow(alive, points.len());
        let v = block.velocity;
        commands.spawn_batch(
            points[..allowed]
                .iter()
                .map(move |&p| (FluidParticle, Position(p), Velocity(v)))
                .collect::<Vec<_>>(),
        );
        alive += allowed;
        counters.emitted += allowed as u64;
    }
}

/// Adds [`spawn_blocks`] to the emit stage.
#[derive(Default)]
pub struct BlockEmitterPlugin;

impl Plugin for BlockEmitterPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(SimStep, spawn_blocks.in_set(SimSet::Emit));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
