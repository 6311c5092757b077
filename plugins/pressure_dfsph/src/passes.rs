//! The two passes of one Jacobi iteration, shared by the divergence and the constant-density
//! solve: the density change rate of a velocity field, and the velocity change of a κ field.
//!
//! Both use ∇W_spiky, the core's pressure gradient, so the fluid part of the push is the
//! transpose of the rate: every velocity the solves add is one the rate sees. (With ∇W_poly6 in the rate, the exact
//! derivative of the core's density sum, the solves left part of their own push unseen and a
//! column at rest gained speed every step: tried and measured.) The predicted rate then differs
//! from the measured density's change by the two kernels' mismatch (see the crate's
//! consistency test); the next step starts again from the measured ρ. Every per-particle sum runs over the neighbours in the grid's fixed order, and
//! the error sums are per fixed chunk, added in order: the result does not depend on the number
//! of threads.

use glam::Vec3A;
use rainstain_sph::{Kernels, NeighbourGrid};
use rayon::prelude::*;

/// How a wall face mirrors a particle's κ in the push: as a fluid neighbour with the particle's
/// own pressure would in the symmetric form (k_i + k_b = 2 k_i). With 1 (Akinci's and
/// SPlisHSPlasH's factor) a particle's own pressure pushes it into the wall as hard as the wall
/// pushes it out, so the bottom layer of a column at rest sank freely while the layer above
/// held (measured: the layer averages of a 20-layer column after one converged step).
pub const WALL_MIRROR: f32 = 2.0;

/// Slots per chunk of the fixed-order error sums.
pub const CHUNK: usize = 2048;

/// What the passes read that does not change during a step's solves.
#[derive(Clone, Copy)]
pub struct Frame<'a> {
    /// Neighbour lists.
    pub grid: &'a NeighbourGrid,
    /// Positions, metres.
    pub position: &'a [Vec3A],
    /// See [`DfsphState::wall_push`](crate::DfsphState).
    pub wall_push: &'a [Vec3A],
    /// The core's kernels.
    pub kernels: Kernels,
    /// Particle mass, kg.
    pub mass: f32,
}

impl Frame<'_> {
    /// Dρ_i/Dt = Σ_j m (v_i − v_j)·∇W_ij − v_i·Σ_faces Z_press n, kg/(m³·s).
    #[inline]
    pub fn density_rate(&self, i: usize, vel: &[Vec3A]) -> f32 {
        let (xi, vi) = (self.position[i], vel[i]);
        let mut sum = 0.0f32;
        self.grid.for_each_neighbour(i, |j| {
            let d = xi - self.position[j];
            let r2 = d.length_squared();
            if r2 <= 1e-24 {
                return;
            }
            let inv_r = r2.sqrt().recip();
            // ∇_i W_spiky(x_ij) = −spiky_grad(r)·x_ij/r.
            sum -= (vi - vel[j]).dot(d) * (self.kernels.spiky_grad(r2 * inv_r) * inv_r);
        });
        self.mass * sum - vi.dot(self.wall_push[i])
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
    /// a_i = −Σ_j m (k_i + k_j) ∇W_spiky(x_ij) + [`WALL_MIRROR`]·k_i Σ_faces Z_press n
    /// (k = κ/ρ = p/ρ²).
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
                    let r2 = d.length_squared();
                    if r2 <= 1e-24 {
                        return;
                    }
                    let inv_r = r2.sqrt().recip();
                    // −∇_i W_spiky(x_ij) = spiky_grad(r)·x_ij/r.
                    sum += d * (kij * self.kernels.spiky_grad(r2 * inv_r) * inv_r);
                });
                *v += (sum * self.mass + self.wall_push[i] * (WALL_MIRROR * ki)) * dt;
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
