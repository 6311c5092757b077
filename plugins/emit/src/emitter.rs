//! The generic emitter: one trait ([`Emitter`]) for what differs between kinds, one system
//! ([`emit`]) and one plugin ([`EmitterPlugin`]) for the loop they share (ask how many are due,
//! cut to the shared particle ceiling, sample, spawn).

use std::marker::PhantomData;

use bevy_app::{App, Plugin};
use bevy_ecs::component::Mutable;
use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain_sph::prelude::*;

use crate::spawn::{ParticleSpawner, QueuedThisStep};

/// What an emitter sees of the step it emits in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmitStep {
    /// Simulated time at the start of the step, seconds.
    pub now_s: f64,
    /// The length the step is expected to have, seconds (see
    /// [`ParticleSpawner::expected_dt_s`]).
    pub dt_s: f64,
    /// The volume of water one particle stands for, m³.
    pub particle_volume_m3: f64,
    /// The rest spacing of particles, metres.
    pub spacing_m: f32,
}

/// A kind of emitter: a component that says, once per step, how many particles it wants and
/// where they start. [`emit`] does the rest for every entity with it.
pub trait Emitter: Component<Mutability = Mutable> {
    /// What [`plan`](Self::plan) found out that [`sample`](Self::sample) needs (the emission
    /// window, or the drops themselves).
    type Plan;

    /// Advances the emitter over `step` and returns how many particles are due with the plan
    /// to draw them; `None` when it emits nothing (invalid, finished, not started).
    fn plan(&mut self, step: &EmitStep) -> Option<(usize, Self::Plan)>;

    /// Appends `n` (≤ the count of `plan`, cut to the ceiling) `(position m, velocity m/s)`
    /// pairs to `out`.
    fn sample(&mut self, plan: Self::Plan, n: usize, step: &EmitStep, out: &mut Vec<(Vec3, Vec3)>);

    /// Told how many of the sampled particles were spawned.
    fn spawned(&mut self, _n: usize) {}
}

/// Marks every entity with an [`Emitter`] component added through [`EmitterPlugin`] (a
/// required component), so that a checkpoint can refuse emitters it cannot save.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EmitterEntity;

/// Emit stage: spawns the particles due from every `E`, in query order.
pub fn emit<E: Emitter>(mut emitters: Query<&mut E>, mut spawner: ParticleSpawner) {
    let step = EmitStep {
        now_s: spawner.now_s(),
        dt_s: spawner.expected_dt_s(),
        particle_volume_m3: spawner.particle_volume_m3(),
        spacing_m: spawner.params().spacing_m,
    };
    for mut emitter in &mut emitters {
        let emitter = &mut *emitter;
        let Some((wanted, plan)) = emitter.plan(&step) else {
            continue;
        };
        let n = spawner.allow(wanted);
        if n == 0 {
            continue;
        }
        let mut drops = Vec::with_capacity(n);
        emitter.sample(plan, n, &step, &mut drops);
        let spawned = spawner.spawn(drops);
        emitter.spawned(spawned);
    }
}

/// Adds [`emit::<E>`](emit) to the emit stage and marks `E` entities as [`EmitterEntity`].
pub fn add_emitter<E: Emitter>(app: &mut App) {
    app.init_resource::<QueuedThisStep>()
        .add_systems(SimStep, emit::<E>.in_set(SimSet::Emit));
    let _ = app
        .world_mut()
        .try_register_required_components::<E, EmitterEntity>();
}

/// The plugin of any [`Emitter`] kind: `app.add_plugins(EmitterPlugin::<MyEmitter>::default())`.
pub struct EmitterPlugin<E>(PhantomData<fn() -> E>);

impl<E> Default for EmitterPlugin<E> {
    fn default() -> Self {
        Self(PhantomData)
    }
}

impl<E: Emitter> Plugin for EmitterPlugin<E> {
    fn build(&self, app: &mut App) {
        add_emitter::<E>(app);
    }
}
