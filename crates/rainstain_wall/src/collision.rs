//! Integrate stage, constrain: no particle ends a step inside an object.
//!
//! After the motion, a particle closer to the nearest wall than the skin
//! ([`WallParams::collision_skin_spacing`] × spacing, 0.25 by default: well inside the rest
//! distance s/2 of a resting layer, so it only catches what the wall pressure did not stop) is
//! moved along the normal to the skin, `x ← x + (skin − d) n`; the SDF is sampled again and the
//! move repeated (up to [`WallParams::collision_iterations`] times) because at a corner the
//! first move can land inside the neighbouring face or another wall. Then the velocity loses its
//! component into the wall. Only a real impact, an inward speed above
//! [`WallParams::impact_speed_m_s`], also loses [`WallParams::impact_friction`] of its tangential
//! part: a film pulled back in by adhesion or gravity every step comes in at `a dt`, under the
//! threshold, so the cut stays an event per impact and does not turn into a damping of
//! `friction/dt` (the slow drag of a film is [`crate::drag`]'s, as a rate).
//!
//! Before that, the path of the step is checked ([`crate::leaks`]): a particle whose step went
//! through a wall (crossed it whole, or ended past its middle, where the push out would exit on the
//! far side) is counted in [`WallStats::particles_through_walls`] and put back before the wall.

use bevy_ecs::prelude::*;
use glam::{Vec3, Vec3A};
use rainstain_sph::{FluidArrays, FluidParticle, Position, SimClock, SphParams};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::components::Wall;
use crate::contacts::{SharedSdf, WallContacts, collect_walls, nearest_wall};
use crate::leaks::{PathCheck, leak_back_point};
use crate::params::WallParams;

/// Counts of the collision stage, over the whole run.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct WallStats {
    /// Particles found inside an object (d < 0) after the motion and put back.
    pub penetrations_corrected: u64,
    /// Particles found within the skin (0 ≤ d < skin) and pushed out to it.
    pub skin_corrections: u64,
    /// Particles still closer than the skin after all iterations (a crevice narrower than the
    /// skin); never inside: those are the ones [`particles_inside`] would count.
    pub unresolved: u64,
    /// Particles whose step went through a wall (see [`crate::leaks`]), put back on the side
    /// they came from. Should stay 0: it counts the leaks the SDF resolution and time step let
    /// happen, each one caught.
    #[serde(default)]
    pub particles_through_walls: u64,
}

/// What one particle's collision did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Outcome {
    Free,
    Skin,
    Inside,
}

/// The tangential cut of a real impact: `friction` of the tangential velocity is removed when a
/// particle comes in faster than `speed_m_s`.
#[derive(Clone, Copy, Debug)]
struct Impact {
    speed_m_s: f32,
    friction: f32,
}

/// Moves `x` out of the walls and removes the inward velocity; returns what happened and whether
/// it is resolved. `first` is the nearest wall's `(distance, normal)` at `x`.
#[inline]
fn collide(
    sdfs: &[SharedSdf],
    skin: f32,
    iterations: u32,
    impact: Impact,
    first: (f32, Vec3),
    x: &mut Vec3A,
    v: &mut Vec3A,
) -> (Outcome, bool) {
    let (d0, mut n) = first;
    if d0 >= skin || d0.is_nan() {
        return (Outcome::Free, true);
    }
    let outcome = if d0 < 0.0 {
        Outcome::Inside
    } else {
        Outcome::Skin
    };
    let mut d = d0;
    let mut pushed_n = Vec3A::ZERO;
    for _ in 0..iterations {
        let nn = Vec3A::from(n);
        *x += nn * (skin - d);
        pushed_n += nn;
        let (_, d2, n2) = nearest_wall(sdfs, Vec3::from(*x));
        d = d2;
        n = n2;
        if d >= skin * 0.999 || d.is_nan() {
            break;
        }
    }
    // Remove the velocity into the wall along each normal the particle was pushed along.
    let nn = pushed_n.normalize_or_zero();
    let vn = v.dot(nn);
    if vn < 0.0 {
        *v -= nn * vn;
        if -vn > impact.speed_m_s {
            *v *= 1.0 - impact.friction;
        }
    }
    // Resolved unless still inside (d < 0); within the skin but outside counts as fine.
    (outcome, d >= 0.0 || !d.is_finite())
}

/// How much faster than the path a wall field may change, at most: √3, that of a trilinear
/// interpolant whose nodes differ by at most their spacing along each axis (a sampled distance);
/// an exact distance changes no faster than the path (1).
const FIELD_SLOPE_MAX: f32 = 1.75;

/// True when a particle that was `start_m` from the nearest wall when the contacts were taken,
/// and is `moved_m` from that point now, after a step of `v dt` = `step_m`, can be neither
/// within `skin_m` of a wall nor have gone through one: the nearest distance now is at least
/// `start_m − FIELD_SLOPE_MAX · moved_m`, and the leak check passes every path shorter than
/// its start distance (see [`leak_back_point`]). `moved_m` is measured, not taken as `step_m`,
/// so a system that moves particles between the two stages cannot make a particle skip.
#[inline]
fn clear_of_walls(start_m: f32, moved_m: f32, step_m: f32, skin_m: f32) -> bool {
    start_m.is_finite()
        && moved_m.is_finite()
        && step_m.is_finite()
        && start_m - FIELD_SLOPE_MAX * moved_m >= skin_m
        && start_m > 1.02 * step_m
}

/// Puts every particle whose step went through a wall back before it, and every particle that
/// ended the motion inside (or within the skin of) a wall back out.
pub fn resolve_wall_collisions(
    walls: Query<(Entity, &Wall)>,
    params: Res<SphParams>,
    wall_params: Res<WallParams>,
    clock: Res<SimClock>,
    contacts: Option<Res<WallContacts>>,
    mut arrays: ResMut<FluidArrays>,
    mut stats: ResMut<WallStats>,
) {
    let (_, sdfs) = collect_walls(&walls);
    if sdfs.is_empty() {
        return;
    }
    let skin = params.spacing_m * wall_params.collision_skin_spacing.clamp(0.0, 1.0);
    let iterations = wall_params.collision_iterations.clamp(1, 64);
    let impact = Impact {
        speed_m_s: wall_params.impact_speed_m_s.max(0.0),
        friction: wall_params.impact_friction.clamp(0.0, 1.0),
    };
    let dt = clock.dt_s;
    let check = PathCheck {
        min_step_m: 0.25 * params.spacing_m,
        depth_tol_m: skin.max(0.1 * params.spacing_m),
    };
    let a = &mut *arrays;
    // The start-of-step distances, when the contacts were computed for these slots.
    let start_d = contacts
        .as_deref()
        .map(|c| c.distance_m.as_slice())
        .filter(|d| d.len() == a.position.len());
    // And where the slots were then.
    let start_x = contacts
        .as_deref()
        .map(|c| c.position.as_slice())
        .filter(|x| x.len() == a.position.len());
    // Integer counts: order-independent sums, so the result does not depend on threads.
    let (inside, skinned, unresolved, through) = a
        .position
        .par_iter_mut()
        .zip(a.velocity.par_iter_mut())
        .enumerate()
        .with_min_len(1024)
        .map(|(i, (x, v))| {
            // Started farther from every wall than this step can bring it within the skin:
            // nothing to check or push (the lookups below would say so, at a cost).
            if let (Some(d), Some(x_start)) = (start_d, start_x)
                && clear_of_walls(d[i], x.distance(x_start[i]), (*v * dt).length(), skin)
            {
                return (0, 0, 0, 0);
            }
            let (_, d1, n1) = nearest_wall(&sdfs, Vec3::from(*x));
            let x0 = *x - *v * dt;
            let d0 = match start_d {
                Some(d) => d[i],
                None => nearest_wall(&sdfs, Vec3::from(x0)).1,
            };
            let mut first = (d1, n1);
            let mut leaked = false;
            if let Some(back) = leak_back_point(&sdfs, check, x0, *x, d0, d1, n1) {
                *x = back;
                let (_, d, n) = nearest_wall(&sdfs, Vec3::from(back));
                first = (d, n);
                leaked = true;
            }
            let (o, ok) = collide(&sdfs, skin, iterations, impact, first, x, v);
            (
                (o == Outcome::Inside) as u64,
                (o == Outcome::Skin) as u64,
                (!ok) as u64,
                leaked as u64,
            )
        })
        .reduce(
            || (0, 0, 0, 0),
            |p, q| (p.0 + q.0, p.1 + q.1, p.2 + q.2, p.3 + q.3),
        );
    stats.penetrations_corrected += inside;
    stats.skin_corrections += skinned;
    stats.unresolved += unresolved;
    stats.particles_through_walls += through;
}

/// Number of fluid particles (by their [`Position`] components) inside any [`Wall`] (d < 0).
pub fn particles_inside(world: &mut World) -> usize {
    let mut wq = world.query::<&Wall>();
    let sdfs: Vec<SharedSdf> = wq.iter(world).map(|w| w.sdf.clone()).collect();
    let mut pq = world.query_filtered::<&Position, With<FluidParticle>>();
    let positions: Vec<Vec3> = pq.iter(world).map(|p| p.0).collect();
    positions
        .par_iter()
        .filter(|p| nearest_wall(&sdfs, **p).1 < 0.0)
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::world_on_floor;
    use rainstain_mesh::{Plane, box_mesh};
    use rainstain_sph::testing::run_system;

    #[test]
    fn only_particles_that_cannot_reach_a_wall_skip_the_collision() {
        // 10 cm from the nearest wall, a skin of 2.5 mm, steps of 1 cm.
        assert!(clear_of_walls(0.1, 0.01, 0.01, 0.0025));
        // Moved (by any system) farther than the field can change over the gap: checked.
        assert!(!clear_of_walls(0.1, 0.06, 0.01, 0.0025));
        // A step longer than the start distance: the leak check must see it.
        assert!(!clear_of_walls(0.01, 0.0, 0.02, 0.0));
        // No wall found at the start, or a broken number: checked.
        assert!(!clear_of_walls(f32::INFINITY, 0.0, 0.0, 0.0));
        assert!(!clear_of_walls(0.1, f32::NAN, 0.01, 0.0025));
    }

    #[test]
    fn a_particle_inside_the_floor_is_put_back_and_stops_sinking() {
        let mut world = world_on_floor(&[Vec3::new(0.0, 0.01, 0.0)]);
        world.insert_resource(WallStats::default());
        {
            let mut a = world.resource_mut::<FluidArrays>();
            a.position[0] = Vec3A::new(0.0, -0.03, 0.0);
            a.velocity[0] = Vec3A::new(1.0, -2.0, 0.0);
        }
        run_system(&mut world, resolve_wall_collisions);
        let a = world.resource::<FluidArrays>();
        assert!(
            (a.position[0].y - 0.0025).abs() < 1e-6,
            "{:?}",
            a.position[0]
        );
        // An impact (2 m/s inward): the inward part goes, and impact_friction of the rest.
        let keep = 1.0 - WallParams::default().impact_friction;
        assert_eq!(a.velocity[0], Vec3A::new(keep, 0.0, 0.0));
        let s = *world.resource::<WallStats>();
        assert_eq!(s.penetrations_corrected, 1);
        assert_eq!(s.unresolved, 0);
    }

    #[test]
    fn a_slow_contact_keeps_its_tangential_velocity() {
        // A film particle pulled back into the skin at a dt: no impact, no tangential cut.
        let mut world = world_on_floor(&[Vec3::new(0.0, 0.01, 0.0)]);
        {
            let mut a = world.resource_mut::<FluidArrays>();
            a.position[0] = Vec3A::new(0.0, 0.001, 0.0);
            a.velocity[0] = Vec3A::new(0.3, -0.1, 0.0);
        }
        run_system(&mut world, resolve_wall_collisions);
        let a = world.resource::<FluidArrays>();
        assert_eq!(a.velocity[0], Vec3A::new(0.3, 0.0, 0.0));
    }

    #[test]
    fn corners_of_a_box_and_a_floor_are_resolved() {
        // A particle deep in the corner between a box (a mesh SDF) and the floor.
        let mut world = world_on_floor(&[Vec3::new(0.5, 0.5, 0.5)]);
        world.insert_resource(WallStats::default());
        let cube = box_mesh(Vec3::new(0.0, -0.1, 0.0), Vec3::new(0.2, 0.2, 0.2));
        let settings = rainstain_mesh::SdfSettings {
            max_nodes: 32,
            margin_m: 0.05,
            ..Default::default()
        };
        world.spawn(Wall::from_mesh(cube, &settings).unwrap());
        world.spawn(Wall::analytic(
            "side",
            Plane::through(Vec3::new(-0.05, 0.0, 0.0), Vec3::X),
        ));
        let starts = [
            Vec3A::new(0.01, 0.01, 0.1),
            Vec3A::new(0.19, 0.005, 0.19),
            Vec3A::new(0.1, 0.19, 0.1),
        ];
        for start in starts {
            world.resource_mut::<FluidArrays>().position[0] = start;
            run_system(&mut world, resolve_wall_collisions);
            let p = world.resource::<FluidArrays>().position[0];
            world.resource_mut::<FluidArrays>().velocity[0] = Vec3A::ZERO;
            let mut wq = world.query::<&Wall>();
            let sdfs: Vec<SharedSdf> = wq.iter(&world).map(|w| w.sdf.clone()).collect();
            let d = nearest_wall(&sdfs, Vec3::from(p)).1;
            assert!(d >= 0.0, "from {start:?} to {p:?}: d = {d}");
        }
    }

    #[test]
    fn particles_inside_counts_components() {
        let mut world = world_on_floor(&[Vec3::new(0.0, 0.01, 0.0), Vec3::new(0.0, -0.01, 0.0)]);
        assert_eq!(particles_inside(&mut world), 1);
    }
}
