//! Integrate stage, after the drag: the wall's dry friction, loaded by the adhesion.
//!
//! A drop on a window pane stays put until it is big enough to run: its contact line pins it.
//! The linear drag ([`crate::drag`]) cannot do that (anything on a vertical wall slides at
//! `g/c`), and it does not see k_w, so the paper's contrast "strong adhesion, slower water"
//! would come from the number of particles in contact alone. We add Coulomb friction whose
//! normal load is the adhesion pull that presses the particle onto the wall,
//! `a_w = k_w Z_w(d) / ρ_i` (balanced by the collision projection, or by the film contact
//! [`crate::film`] where that is on):
//!
//! ```text
//! |v_t| ← max(0, |v_t| − μ a_w dt)           (μ = WallParams::pinning_mu, dimensionless)
//! ```
//!
//! A particle pulled along the wall by less than `μ a_w` stops (pinned); above it slides with
//! the excess, and the drag sets its speed. It is a rate (an impulse `μ a_w dt` per step), so it
//! does not depend on dt. Only particles in contact carry it, so a drop stays pinned while its
//! weight along the wall is under `μ Σ a_w` over its first layer, and slides above that size;
//! a stronger k_w pins bigger drops.
//!
//! The shipped coefficient is 0.005: at the facade's k_w = 40000 it holds 3.2 m/s² per
//! particle in contact, so water slows on a vertical wall (a lone particle slides at 0.15 m/s
//! instead of g/c = 0.33) and stands on a 10° sill (g sin 10° = 1.7 m/s²), and the paper's
//! incline contrast holds (k_w 10000 runs 11 % slower than 100, `tests/tests/walls_adhesion.rs`). Four times that pins drops of up
//! to 8 particles on a vertical wall (`tests/tests/water_pinned_drop.rs`), but then every
//! raindrop stays where it lands, which a shower of a few seconds turns into dots.

use bevy_ecs::prelude::*;
use rainstain_sph::wall_table::WallTables;
use rainstain_sph::{FluidArrays, SimClock};

use crate::contacts::{WallContacts, for_each_moving_slot};
use crate::params::WallParams;

/// |v_t| ← max(0, |v_t| − μ k_w Z_w(d) dt / ρ) for every particle within h of a wall, for each
/// wall within h (d, n of the step's start), one after the other as the drag does; the step's
/// move is corrected by the velocity taken, so a held particle does not move.
pub fn apply_wall_pinning(
    wall_params: Res<WallParams>,
    tables: Res<WallTables>,
    clock: Res<SimClock>,
    contacts: Res<WallContacts>,
    mut arrays: ResMut<FluidArrays>,
) {
    let (mu, k_w) = (wall_params.pinning_mu, wall_params.adhesion_k_w);
    if !(mu > 0.0 && k_w > 0.0 && k_w.is_finite()) {
        return;
    }
    let dt = clock.dt_s;
    for_each_moving_slot(&contacts, &mut arrays, |slot, v, x, near| {
        for contact in near {
            let n = contact.normal;
            let vt = *v - n * v.dot(n);
            let speed = vt.length();
            if speed == 0.0 {
                continue;
            }
            let cut = mu * k_w * tables.z_adhesion(contact.distance_m) / slot.density * dt;
            *v -= vt * (cut.min(speed) / speed);
        }
        // The step has already moved the particle with the velocity before the cut: take that
        // part of the move back, or a pinned drop would creep at g·dt (dt-dependent).
        *x += (*v - slot.velocity) * dt;
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::world_on_floor;
    use glam::{Vec3, Vec3A};
    use rainstain_sph::testing::run_system;

    #[test]
    fn removes_up_to_mu_times_the_adhesion_pull_of_the_tangential_speed() {
        let pts = [
            Vec3::new(0.0, 0.005, 0.0),
            Vec3::new(0.5, 0.005, 0.0),
            Vec3::new(0.0, 0.5, 0.0),
        ];
        let mut world = world_on_floor(&pts);
        world.resource_mut::<WallParams>().pinning_mu = 0.02;
        world.resource_mut::<WallParams>().adhesion_k_w = 40000.0;
        world.resource_mut::<SimClock>().dt_s = 1e-3;
        let cut = {
            let a = world.resource::<FluidArrays>();
            let t = world.resource::<WallTables>();
            0.02 * 40000.0 * t.z_adhesion(0.005) / a.density[0] * 1e-3
        };
        assert!(cut > 0.01, "{cut}");
        {
            let mut a = world.resource_mut::<FluidArrays>();
            for (p, v) in a.position.clone().iter().zip(a.velocity.iter_mut()) {
                // A fast slider, a slow one (pinned this step) and one far from the wall.
                *v = if p.x > 0.1 {
                    Vec3A::new(0.5 * cut, -0.2, 0.0)
                } else {
                    Vec3A::new(1.0, -0.2, 0.0)
                };
            }
        }
        let before = world.resource::<FluidArrays>().position.clone();
        run_system(&mut world, apply_wall_pinning);
        let a = world.resource::<FluidArrays>();
        for i in 0..3 {
            let (p, v) = (a.position[i], a.velocity[i]);
            // The step's move with the velocity cut is taken back: x moves by Δv dt.
            let moved = p - before[i];
            let dv_x = if p.y > 0.1 {
                0.0
            } else if p.x > 0.1 {
                -0.5 * cut
            } else {
                -cut
            };
            assert!((moved.x - dv_x * 1e-3).abs() < 1e-7, "{moved:?}");
            assert_eq!(v.y, -0.2, "the normal part is left alone");
            if p.y > 0.1 {
                assert_eq!(v.x, 1.0);
            } else if p.x > 0.1 {
                assert_eq!(v.x, 0.0, "pinned");
            } else {
                assert!((v.x - (1.0 - cut)).abs() < 1e-6, "{v:?}");
            }
        }
    }
}
