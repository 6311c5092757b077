//! The two passes of one Jacobi iteration, shared by the divergence and the constant-density
//! solve: the density change rate of a velocity field, and the velocity change of a κ field.
//!
//! Both use ∇W_spiky, the core's pressure gradient, so the fluid part of the push is the
//! transpose of the rate: every velocity the solves add is one the rate sees. (Tried and
//! measured: ∇W_poly6, the exact derivative of the core's density sum, in the rate with
//! ∇W_spiky in the push left part of the push unseen, and a column at rest gained speed every
//! step; ∇W_poly6 in both blew up at dt = 4 ms.) The predicted rate then differs
//! from the measured density's change by the two kernels' mismatch (see the crate's
//! consistency test); the next step starts again from the measured ρ. Every per-particle sum runs over the neighbours in the grid's fixed order, and
//! the error sums are per fixed chunk, added in order: the result does not depend on the number
//! of threads.

use glam::Vec3A;
use rainstain_sph::{Kernels, NeighbourGrid, SphParams};
use rayon::prelude::*;

/// How a wall face mirrors a particle's κ in the push, as a multiple of the walls' density
/// gradient G_i (the rate counts G_i once). 1 makes the wall term of the push the transpose of
/// its term in the rate, like the fluid pairs': measured on 1000 particles shaken in a closed
/// box without gravity, the kinetic energy fell by 40 % in 0.4 s at 1, fell by 80 % at 1.5,
/// and more than doubled at 2 (the factor the symmetric form gives a wall at the particle's
/// own pressure, which holds a column's bottom layer with a smooth hydrostatic pressure but
/// feeds the wall's contacts energy). At 1 the bottom layer's pressure is about twice the
/// hydrostatic one: its own pressure pushes it into the floor about as hard as the floor pushes
/// back, so it holds the layer above.
pub const WALL_MIRROR: f32 = 1.0;

/// Slots per chunk of the fixed-order error sums.
pub const CHUNK: usize = 2048;

/// What the passes read that does not change during a step's solves.
#[derive(Clone, Copy)]
pub struct Frame<'a> {
    /// Neighbour lists.
    pub grid: &'a NeighbourGrid,
    /// Positions, metres.
    pub position: &'a [Vec3A],
    /// See [`DfsphState::wall_gradient`](crate::DfsphState).
    pub wall_gradient: &'a [Vec3A],
    /// The core's kernels.
    pub kernels: Kernels,
    /// Particle mass, kg.
    pub mass: f32,
}

/// The solves' kernel gradient: g such that ∇_i W_spiky(x_ij) = −g·x_ij, 1/m⁵.
#[inline]
pub fn grad_factor(kernels: &Kernels, r2: f32) -> f32 {
    if r2 <= 1e-24 {
        return 0.0;
    }
    let r = r2.sqrt();
    kernels.spiky_grad(r) / r
}

impl<'a> Frame<'a> {
    /// The frame of this step: the grid, the sorted positions and the walls' gradients.
    pub fn new(
        params: &SphParams,
        grid: &'a NeighbourGrid,
        position: &'a [Vec3A],
        wall_gradient: &'a [Vec3A],
    ) -> Self {
        Self {
            grid,
            position,
            wall_gradient,
            kernels: params.kernels(),
            mass: params.particle_mass_kg(),
        }
    }

    /// Dρ_i/Dt = Σ_j m (v_i − v_j)·∇W_ij + v_i·G_i (G the walls' density gradient),
    /// kg/(m³·s).
    #[inline]
    pub fn density_rate(&self, i: usize, vel: &[Vec3A]) -> f32 {
        let (xi, vi) = (self.position[i], vel[i]);
        let mut sum = 0.0f32;
        self.grid.for_each_neighbour(i, |j| {
            let d = xi - self.position[j];
            sum -= (vi - vel[j]).dot(d) * grad_factor(&self.kernels, d.length_squared());
        });
        self.mass * sum + vi.dot(self.wall_gradient[i])
    }

    /// For every slot, `k[i] = f(i, Dρ_i/Dt)` (the new k and this slot's error term); returns the
    /// error terms' sum (in a fixed order) and their maximum.
    pub fn residual(
        &self,
        vel: &[Vec3A],
        k: &mut [f32],
        f: impl Fn(usize, f32) -> (f32, f32) + Sync,
    ) -> (f64, f32) {
        let parts: Vec<(f64, f32)> = k
            .par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(c, ks)| {
                let (mut sum, mut max) = (0.0f64, 0.0f32);
                for (o, kk) in ks.iter_mut().enumerate() {
                    let i = c * CHUNK + o;
                    let (new_k, e) = f(i, self.density_rate(i, vel));
                    *kk = new_k;
                    sum += f64::from(e);
                    max = max.max(e);
                }
                (sum, max)
            })
            .collect();
        parts
            .iter()
            .fold((0.0, 0.0), |(s, m), &(ps, pm)| (s + ps, m.max(pm)))
    }

    /// v_i += dt·a_i with the pressure acceleration
    /// a_i = −Σ_j m (k_i + k_j) ∇W_spiky(x_ij) − [`WALL_MIRROR`]·k_i G_i (k = κ/ρ = p/ρ²).
    pub fn push(&self, k: &[f32], dt: f32, vel: &mut [Vec3A]) {
        vel.par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, v)| {
                let (xi, ki) = (self.position[i], k[i]);
                let mut sum = Vec3A::ZERO;
                self.grid.for_each_neighbour(i, |j| {
                    let kij = ki + k[j];
                    if kij == 0.0 {
                        return;
                    }
                    let d = xi - self.position[j];
                    sum += d * (kij * grad_factor(&self.kernels, d.length_squared()));
                });
                *v += (sum * self.mass - self.wall_gradient[i] * (WALL_MIRROR * ki)) * dt;
            });
    }
}

/// `sum[i] += add[i]`.
pub fn add_into(sum: &mut [f32], add: &[f32]) {
    sum.par_iter_mut()
        .zip(add.par_iter())
        .with_min_len(4096)
        .for_each(|(s, a)| *s += *a);
}
