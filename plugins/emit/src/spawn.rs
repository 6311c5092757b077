//! [`ParticleSpawner`]: what every emitter system needs to spawn particles — the clock, the
//! expected time step, the particle ceiling shared by all emitters, and the counters.

use bevy_ecs::prelude::*;
use bevy_ecs::system::SystemParam;
use glam::Vec3;
use rainstain_sph::integrate::adaptive_dt;
use rainstain_sph::prelude::*;

use crate::rate::particle_volume_m3;

/// Particles queued by emitters during the current step (their spawn commands are applied only
/// at the end of the emit stage), so that several emitters together respect the ceiling.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct QueuedThisStep {
    /// The step the count belongs to ([`SimClock::step`]).
    pub step: u64,
    /// Particles queued so far in that step.
    pub count: usize,
}

/// A system parameter for emitters: spawns `(FluidParticle, Position, Velocity)` particles,
/// respecting the [`ParticleLimit`] and counting [`ParticleCounters::emitted`].
///
/// Emitter plugins must `init_resource::<QueuedThisStep>()` (the plugins of this crate do).
#[derive(SystemParam)]
pub struct ParticleSpawner<'w, 's> {
    commands: Commands<'w, 's>,
    particles: Query<'w, 's, (), With<FluidParticle>>,
    clock: Res<'w, SimClock>,
    params: Res<'w, SphParams>,
    limit: ResMut<'w, ParticleLimit>,
    counters: ResMut<'w, ParticleCounters>,
    queued: ResMut<'w, QueuedThisStep>,
}

impl ParticleSpawner<'_, '_> {
    /// Simulated time at the start of this step, seconds.
    pub fn now_s(&self) -> f64 {
        self.clock.time_s
    }

    /// The length this step is expected to have, seconds: the fixed dt, or (adaptive) the last
    /// step's dt, or on the first step the bound for particles at rest. The emit stage runs
    /// before the step's dt is chosen; the rate accumulators correct any difference next step.
    pub fn expected_dt_s(&self) -> f64 {
        match self.params.time_step {
            TimeStepMode::Fixed { dt_s } => dt_s as f64,
            TimeStepMode::Adaptive { cfl, max_dt_s } => {
                if self.clock.dt_s > 0.0 {
                    self.clock.dt_s as f64
                } else {
                    adaptive_dt(&self.params, cfl, max_dt_s, 0.0, 0.0) as f64
                }
            }
        }
    }

    /// The SPH parameters.
    pub fn params(&self) -> &SphParams {
        &self.params
    }

    /// The volume of water one particle stands for, m³.
    pub fn particle_volume_m3(&self) -> f64 {
        particle_volume_m3(&self.params)
    }

    /// How many of `wanted` particles may be spawned now under the ceiling (warns once when it
    /// cuts emission). Does not reserve them: [`spawn`](Self::spawn) does.
    pub fn allow(&mut self, wanted: usize) -> usize {
        if self.queued.step != self.clock.step {
            *self.queued = QueuedThisStep {
                step: self.clock.step,
                count: 0,
            };
        }
        let alive = self.particles.iter().len() + self.queued.count;
        self.limit.allow(alive, wanted)
    }

    /// Spawns particles at the given `(position m, velocity m/s)` pairs, as many as the ceiling
    /// allows (the rest are dropped), and returns how many were spawned.
    pub fn spawn(&mut self, particles: Vec<(Vec3, Vec3)>) -> usize {
        let n = self.allow(particles.len());
        if n == 0 {
            return 0;
        }
        let mut particles = particles;
        particles.truncate(n);
        self.commands.spawn_batch(
            particles
                .into_iter()
                .map(|(p, v)| (FluidParticle, Position(p), Velocity(v))),
        );
        self.queued.count += n;
        self.counters.emitted += n as u64;
        n
    }
}
