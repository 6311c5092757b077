//! `wall`: how the fluid meets the objects.

use serde::{Deserialize, Serialize};

/// Fluid–object interaction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Wall {
    /// The boundary method. Default `WallWeights`.
    pub boundary: BoundaryMethod,
    /// The paper's adhesion coefficient k_w (its "interfacial tension coefficient"), read as a
    /// force density: the pull towards the wall is `k_w · Z_w(d) / rho` m/s². The paper compares
    /// `100` (weak, well under g) with `10000` (strong, several g). Must be >= 0. Default `1000.0`,
    /// between the two.
    pub adhesion_k_w: f32,
    /// Fraction of a particle's tangential velocity removed when it is pushed back out of an
    /// object or the ground (0 = free slip, 1 = sticks). 0 ..= 1. Default `0.1`.
    pub friction: f32,
}

impl Default for Wall {
    fn default() -> Self {
        Self {
            boundary: BoundaryMethod::default(),
            adhesion_k_w: 1000.0,
            friction: 0.1,
        }
    }
}

/// How walls act on the fluid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum BoundaryMethod {
    /// Harada et al. 2007 wall weight functions: tables of the distance to the wall (the paper).
    #[default]
    WallWeights,
    /// Sampled boundary particles on the object surface (for comparison).
    BoundaryParticles,
}
