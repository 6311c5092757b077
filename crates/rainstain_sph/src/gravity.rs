//! Forces stage: gravity, the only external force of the paper.

use bevy_ecs::prelude::*;
use glam::Vec3A;
use rayon::prelude::*;

use crate::arrays::FluidArrays;
use crate::params::SphParams;

/// a_i += g (the force density ρ_i g divided by ρ_i).
pub fn apply_gravity(params: Res<SphParams>, mut arrays: ResMut<FluidArrays>) {
    let g = Vec3A::from(params.gravity_m_s2);
    arrays
        .acceleration
        .par_iter_mut()
        .with_min_len(4096)
        .for_each(|a| *a += g);
}
