//! The film contact: the wall holds water off itself even when the water is under-dense.
//!
//! Rain on a wall is a film one or two particles thick whose density is well under ρ0
//! (390-700 kg/m³: half of its neighbours are missing). Its pressure is then ≤ 0, clamped, and
//! Harada's wall pressure `max(p_i, 0) Z_press n / ρ_i²` ([`crate::pressure`]) is zero: adhesion
//! pulls the film onto the collision skin and only the position projection holds it there, so
//! the film has no thickness of its own.
//!
//! The contact pressure reads the compression *against the wall* from the wall's share of the
//! density alone. A particle of a rest lattice sits half a spacing from the surface, where the
//! wall's share is Z_rho(d0), d0 = s/2 ([`WallParams::film_rest_spacing`] × s); closer than
//! that it is pressed against the wall whatever its fluid neighbours, and the fluid's own
//! equation of state (stiffness k, scaled by [`WallParams::film_stiffness_ratio`]) gives
//!
//! ```text
//! p_c(d) = r k max(0, Z_rho(d) − Z_rho(d0))                     (Pa)
//! a_c    = max(0, p_c − max(p_i, 0)) Z_press(d) / ρ_i²           (m/s², along n)
//! ```
//!
//! so the wall pushes with the larger of the particle's own pressure and its contact pressure
//! (the shortfall only: dense water against a wall, p_i ≥ p_c, is left to the wall pressure).
//! Against the adhesion `k_w Z_w(d) / ρ_i` (and gravity) it sets where a film rests: a little
//! inside d0, closer for a stronger k_w, and the film's thickness is that distance plus the
//! particle's half spacing (measured in `tests/tests/water_film.rs`).
//!
//! The contact is a stiff spring: for a lone particle at d0 its stiffness is
//! `K = r k |Z_rho'(d0)| Z_press(d0) / ρ_1²` (ρ_1 = m W(0) + Z_rho(d0)), about 3·10⁶ 1/s² at the
//! shipped 1 cm spacing and k = 200: a period of 3.5 ms, a few steps. Applied explicitly it
//! would throw rain back off the wall, so it is integrated implicitly, with critical damping
//! `c = 2 ζ √K` (ζ = [`WallParams::film_damping_ratio`]), on the velocity normal to the wall,
//! after the motion and the collision (linearised backward Euler):
//!
//! ```text
//! v_n ← (v_n + a_c dt) / (1 + c dt + K dt²),   x ← x + (Δv_n dt) n
//! ```
//!
//! Its fixed point is a_c = the other normal accelerations, whatever dt, and it never throws a
//! particle off: water meeting a wall stops on it. It acts only where a_c > 0 (an under-dense
//! particle inside d0); the tangential motion is the drag's ([`crate::drag`]). A particle the
//! contact stops from an inward speed above [`WallParams::impact_speed_m_s`] has hit the wall:
//! it loses [`WallParams::impact_friction`] of its tangential velocity, as in the collision
//! ([`crate::collision`]), which such a particle no longer reaches (a raindrop spreads and
//! stops where it lands instead of sliding off at its falling speed).

use bevy_ecs::prelude::*;
use rainstain_sph::{FluidArrays, SimClock, SphParams};

use crate::contacts::{WallContacts, for_each_moving_slot};
use crate::params::WallParams;
use rainstain_sph::wall_table::WallTables;

/// The film contact's constants for one set of parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmContact {
    /// Rest distance d0 from the wall, metres.
    pub rest_distance_m: f32,
    /// Z_rho(d0), kg/m³.
    pub rest_wall_density_kg_m3: f32,
    /// r k, m²/s².
    pub stiffness_k: f32,
    /// The lone particle's spring stiffness K at d0, 1/s².
    pub spring_per_s2: f32,
    /// Normal damping rate c = 2 ζ √K, 1/s.
    pub damping_per_s: f32,
}

impl FilmContact {
    /// The constants, or `None` when the film contact is off (ratio 0, d0 = 0, no tables).
    pub fn new(params: &SphParams, wall: &WallParams, tables: &WallTables) -> Option<Self> {
        let d0 = wall.film_rest_spacing * params.spacing_m;
        let k = wall.film_stiffness_ratio * params.stiffness_k;
        if !(d0 > 0.0 && k > 0.0 && d0.is_finite() && k.is_finite()) || tables.rho.len() < 2 {
            return None;
        }
        let rho_d0 = tables.z_rho(d0);
        // |Z_rho'(d0)| by a central difference over one table sample each side.
        let step = tables.support_radius_m / (tables.rho.len() - 1) as f32;
        let slope = (tables.z_rho(d0 - step) - tables.z_rho(d0 + step)) / (2.0 * step);
        let rho_1 = params.particle_mass_kg() * params.kernels().poly6(0.0) + rho_d0;
        let spring = k * slope.max(0.0) * tables.z_press(d0) / (rho_1 * rho_1).max(1e-9);
        Some(Self {
            rest_distance_m: d0,
            rest_wall_density_kg_m3: rho_d0,
            stiffness_k: k,
            spring_per_s2: spring,
            damping_per_s: 2.0 * wall.film_damping_ratio.max(0.0) * spring.sqrt(),
        })
    }

    /// The contact pressure p_c at distance `d_m`, Pa (0 at and beyond d0).
    #[inline]
    pub fn pressure_pa(&self, tables: &WallTables, d_m: f32) -> f32 {
        if d_m >= self.rest_distance_m {
            return 0.0;
        }
        self.stiffness_k * (tables.z_rho(d_m) - self.rest_wall_density_kg_m3).max(0.0)
    }

    /// The contact's acceleration away from the wall, m/s²: the shortfall of the particle's
    /// own (positive) pressure `p_pa` under p_c, times Z_press(d) / ρ².
    #[inline]
    pub fn acceleration_m_s2(&self, tables: &WallTables, d_m: f32, rho: f32, p_pa: f32) -> f32 {
        let shortfall = self.pressure_pa(tables, d_m) - p_pa.max(0.0);
        if shortfall > 0.0 && rho > 0.0 {
            shortfall * tables.z_press(d_m) / (rho * rho)
        } else {
            0.0
        }
    }
}

/// The implicit film contact on every particle inside d0 of a wall (d, n of the step's start),
/// after the collision and the drag.
pub fn apply_film_contact(
    params: Res<SphParams>,
    wall_params: Res<WallParams>,
    tables: Res<WallTables>,
    clock: Res<SimClock>,
    contacts: Res<WallContacts>,
    mut arrays: ResMut<FluidArrays>,
) {
    let Some(film) = FilmContact::new(&params, &wall_params, &tables) else {
        return;
    };
    let dt = clock.dt_s;
    let denominator = 1.0 + film.damping_per_s * dt + film.spring_per_s2 * dt * dt;
    let impact_speed = wall_params.impact_speed_m_s.max(0.0);
    let keep_tangential = 1.0 - wall_params.impact_friction.clamp(0.0, 1.0);
    for_each_moving_slot(&contacts, &mut arrays, |slot, v, x, near| {
        // The nearest wall (the first of those within h).
        let (d, n) = (near[0].distance_m, near[0].normal);
        if d >= film.rest_distance_m {
            return;
        }
        let push = film.acceleration_m_s2(&tables, d, slot.density, slot.pressure);
        if push <= 0.0 {
            return;
        }
        let vn = v.dot(n);
        if -vn > impact_speed {
            *v = n * vn + (*v - n * vn) * keep_tangential;
        }
        let dv = (vn + push * dt) / denominator - vn;
        *v += n * dv;
        *x += n * (dv * dt);
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::world_on_floor;
    use glam::{Vec3, Vec3A};
    use rainstain_sph::testing::run_system;

    /// [`world_on_floor`] with the shipped scenes' stiffness k = 200 m²/s².
    fn shipped_floor(points: &[Vec3]) -> World {
        let mut world = world_on_floor(points);
        world.resource_mut::<SphParams>().stiffness_k = 200.0;
        world.resource_mut::<WallParams>().film_stiffness_ratio = 1.0;
        world
    }

    fn film(world: &World) -> FilmContact {
        FilmContact::new(
            world.resource::<SphParams>(),
            world.resource::<WallParams>(),
            world.resource::<WallTables>(),
        )
        .expect("on")
    }

    #[test]
    fn pushes_an_under_dense_particle_inside_the_rest_distance_only() {
        // A lone particle: density far under ρ0, so its own pressure is ≤ 0.
        let world = shipped_floor(&[Vec3::new(0.0, 0.003, 0.0)]);
        let f = film(&world);
        assert!((f.rest_distance_m - 0.005).abs() < 1e-7);
        let a = world.resource::<FluidArrays>();
        let t = world.resource::<WallTables>();
        let rho = a.density[0];
        let push = f.acceleration_m_s2(t, 0.003, rho, -50.0);
        let want = 200.0 * (t.z_rho(0.003) - t.z_rho(0.005)) * t.z_press(0.003) / (rho * rho);
        assert!((push - want).abs() <= 1e-3 * want, "{push} vs {want}");
        // It beats the strongest shipped adhesion (k_w = 40000 pulls with ~0.7 km/s²).
        let pull = 40000.0 * t.z_adhesion(0.003) / rho;
        assert!(push > pull, "{push} vs {pull}");
        assert_eq!(f.acceleration_m_s2(t, 0.005, rho, -50.0), 0.0);
        // Only what the particle's own pressure lacks.
        let p_c = f.pressure_pa(t, 0.003);
        assert_eq!(f.acceleration_m_s2(t, 0.003, rho, 2.0 * p_c), 0.0);
        // A stiff spring, critically damped: a few thousand 1/s.
        assert!(f.spring_per_s2 > 1e6 && f.spring_per_s2 < 1e7, "{f:?}");
        assert!((f.damping_per_s - 2.0 * f.spring_per_s2.sqrt()).abs() < 1e-3 * f.damping_per_s);
    }

    #[test]
    fn stops_an_incoming_particle_without_throwing_it_back() {
        let mut world = shipped_floor(&[Vec3::new(0.0, 0.004, 0.0), Vec3::new(0.0, 0.3, 0.0)]);
        world.resource_mut::<SimClock>().dt_s = 5e-4;
        // The density a step sees: the particle's own share and the wall's.
        run_system(&mut world, crate::density::add_wall_density);
        {
            let mut a = world.resource_mut::<FluidArrays>();
            a.velocity.fill(Vec3A::new(0.2, -4.0, 0.0));
            a.pressure.fill(-10.0);
        }
        let before = world.resource::<FluidArrays>().clone();
        run_system(&mut world, apply_film_contact);
        let keep = 1.0 - world.resource::<WallParams>().impact_friction;
        assert!(keep < 1.0);
        let a = world.resource::<FluidArrays>();
        for i in 0..2 {
            let v = a.velocity[i];
            if a.position[i].y < 0.01 {
                // A real impact (4 m/s in): the tangential part loses impact_friction.
                assert!((v.x - 0.2 * keep).abs() < 1e-7, "{v:?}");
                assert!(v.y > -4.0 && v.y <= 0.0, "slowed, not reversed: {v:?}");
                let moved = a.position[i].y - before.position[i].y;
                assert!((moved - (v.y + 4.0) * 5e-4).abs() < 1e-6);
            } else {
                assert_eq!(v, before.velocity[i]);
                assert_eq!(a.position[i], before.position[i]);
            }
        }
    }

    #[test]
    fn off_with_a_zero_ratio() {
        let mut world = world_on_floor(&[Vec3::new(0.0, 0.003, 0.0)]);
        world.resource_mut::<WallParams>().film_stiffness_ratio = 0.0;
        assert!(
            FilmContact::new(
                world.resource::<SphParams>(),
                world.resource::<WallParams>(),
                world.resource::<WallTables>()
            )
            .is_none()
        );
    }
}
