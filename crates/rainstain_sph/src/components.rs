//! Per-particle state as ECS components.
//!
//! The hot loops do not run over these components: the grid stage copies them into
//! [`FluidArrays`](crate::FluidArrays), sorted by cell, and the write-back at the end of the
//! integrate stage copies the results back. User systems read and write particles through these
//! components with ordinary queries.

use bevy_ecs::component::Component;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Marks an entity as an SPH fluid particle. Spawning it brings the other state components.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[require(Position, Velocity, Density, Pressure, Acceleration)]
pub struct FluidParticle;

/// Particle position, metres.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Position(pub Vec3);

/// Particle velocity, metres per second.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Velocity(pub Vec3);

/// SPH density of the last step, kg/m³ (fluid sum plus wall terms).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Density(pub f32);

/// Pressure of the last step from the equation of state, pascals.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pressure(pub f32);

/// Total acceleration of the last step (all forces divided by density), m/s².
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Acceleration(pub Vec3);
