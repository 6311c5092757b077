//! Warm start: each solve begins from the last step's pressure of the same particle, as
//! SPlisHSPlasH's DFSPH does. Without it the Jacobi iterations rebuild the hydrostatic pressure
//! of a deep column from zero every step, about one particle layer per iteration.
//!
//! Slots change every step; the grid stage's query order does not while no particle is
//! spawned or despawned, so a particle is found through the two steps' `rank` (slot by query
//! index), and checked by entity: a particle whose query index moved starts from zero.

use bevy_ecs::prelude::*;
use rainstain_sph::{FluidArrays, NeighbourGrid};

use crate::state::DfsphState;

/// The last step's (k_sum, kv_sum) for each slot of this step, zero where the particle is new
/// or moved in the query. Call after the grid stage, before the solves.
pub fn carry_over(arrays: &FluidArrays, grid: &NeighbourGrid, state: &mut DfsphState) {
    let n = arrays.len();
    state.k_sum.clear();
    state.k_sum.resize(n, 0.0);
    state.kv_sum.clear();
    state.kv_sum.resize(n, 0.0);
    for (q, &slot) in grid.rank.iter().enumerate() {
        let Some(&prev) = state.previous_rank.get(q) else {
            break;
        };
        let (slot, prev) = (slot as usize, prev as usize);
        if state.previous_entity.get(prev) == Some(&arrays.entity[slot]) {
            let (k, kv) = state.previous_k[prev];
            state.k_sum[slot] = k;
            state.kv_sum[slot] = kv;
        }
    }
}

/// Keeps this step's pressures for the next step's [`carry_over`]. Call after the solves.
pub fn keep(arrays: &FluidArrays, grid: &NeighbourGrid, state: &mut DfsphState) {
    let s = &mut *state;
    s.previous_k.clear();
    s.previous_k
        .extend(s.k_sum.iter().zip(&s.kv_sum).map(|(&k, &kv)| (k, kv)));
    s.previous_entity.clear();
    s.previous_entity.extend_from_slice(&arrays.entity);
    s.previous_rank.clear();
    s.previous_rank.extend_from_slice(&grid.rank);
}

/// A system form of [`keep`], for tests that run the solves by hand.
pub fn keep_pressures(
    arrays: Res<FluidArrays>,
    grid: Res<NeighbourGrid>,
    mut state: ResMut<DfsphState>,
) {
    keep(&arrays, &grid, &mut state);
}
