//! Which particles touch which dirty wall, this step: the input of every dirt model.

use bevy_ecs::prelude::*;
use glam::{Vec3, Vec3A};
use rainstain_sph::{FluidArrays, SimClock, SphParams};
use rainstain_wall::Wall;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::surface::surface_point_from;
use crate::volume::DirtVolume;
use rainstain_wall::contacts::{SharedSdf, for_each_candidate_wall};

/// How contact with a wall is decided, and when a touching particle rests.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactParams {
    /// A particle closer than this to a wall touches it, metres. `None`: the particle
    /// spacing (the water touching the wall; the wall forces reach farther, to h, but a
    /// particle one spacing out is the second layer of the film, not in contact).
    pub contact_distance_m: Option<f32>,
    /// Below this speed a touching particle is resting (its `resting_time_s` grows), m/s.
    pub resting_speed_m_s: f32,
    /// The dirt exchange runs every this many steps (≥ 1; 0 counts as 1): contacts, transfer
    /// and evaporation see the path and the time of that many steps at once (`dt_s` is that
    /// many times the step's). The fluid's step is set by the raindrops' speed (a fraction of a
    /// millisecond); dust moves on the scale of the water film's flow, so a few steps at once
    /// change the streaks little and cost a fraction (see the README's dirt cost section).
    /// The ledger still recounts every step.
    pub interval_steps: u32,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self {
            contact_distance_m: None,
            resting_speed_m_s: 0.05,
            interval_steps: 1,
        }
    }
}

impl ContactParams {
    /// The contact distance in metres for `sph` (finite and ≥ 0).
    pub fn distance_m(&self, sph: &SphParams) -> f32 {
        let d = self.contact_distance_m.unwrap_or(sph.spacing_m);
        if d.is_finite() { d.max(0.0) } else { 0.0 }
    }

    /// Steps between two dirt exchanges (at least 1).
    pub fn interval(&self) -> u32 {
        self.interval_steps.max(1)
    }
}

/// Run condition of the dirt stage's contact, transfer and evaporation sets: this step is one
/// of every [`ContactParams::interval_steps`] (from the step counter, so a resumed run
/// exchanges on the same steps).
pub fn dirt_exchange_due(params: Res<ContactParams>, clock: Res<SimClock>) -> bool {
    clock.step % u64::from(params.interval()) == 0
}

/// A particle's wetting history (a required component of fluid particles under
/// [`DirtPlugin`](crate::DirtPlugin)). Only walls with a [`DirtVolume`] count.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct SurfaceContact {
    /// Touching a wall at the end of this step.
    pub in_contact: bool,
    /// The wall entity touched last (its `Wall` and `DirtVolume`).
    pub wall: Option<Entity>,
    /// The surface point `x − d·n` of the last contact, metres.
    pub last_surface_point: Vec3,
    /// The simulated time of the last contact, seconds.
    pub last_contact_time_s: f64,
    /// Total time spent touching walls, seconds.
    pub contact_time_s: f64,
    /// Time spent touching and resting without a break (reset when it moves or leaves), seconds.
    pub resting_time_s: f64,
}

/// What happened between a particle and a wall this step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactEvent {
    /// The particle touches the wall.
    Touching,
    /// The particle touched the wall last step and is now farther than the contact distance:
    /// models deposit what they want to drop where it left (`surface_point` is the last
    /// contact point).
    Left,
}

/// One particle's contact this step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// The particle.
    pub particle: Entity,
    /// The wall entity (it has a [`DirtVolume`]).
    pub wall: Entity,
    /// Touching or just left.
    pub event: ContactEvent,
    /// Distance to the wall, metres.
    pub distance_m: f32,
    /// Unit wall normal, into the fluid.
    pub normal: Vec3,
    /// Where to deposit and sample: `x − d·n`, metres (for `Left`, the last contact point).
    pub surface_point: Vec3,
    /// Where the particle touched this wall at the end of the last step (`surface_point` if
    /// it did not): the step's path on the surface runs from here to `surface_point`, metres.
    pub from_point: Vec3,
    /// Particle velocity, m/s.
    pub velocity: Vec3,
    /// Speed along the surface `|v − (v·n) n|`, m/s.
    pub tangential_speed_m_s: f32,
    /// Time in contact so far, including this step, seconds.
    pub contact_time_s: f64,
    /// Unbroken resting time, seconds.
    pub resting_time_s: f64,
}

/// This step's contacts, in `FluidArrays` slot order (a fixed order: models exchange in tiles
/// made from it, [`ContactTiles`](crate::ContactTiles), so results do not depend on the thread
/// count). Rebuilt at the start of
/// [`DirtSet::Contact`](crate::DirtSet::Contact).
#[derive(Resource, Clone, Debug, Default)]
pub struct DirtContacts {
    /// The contacts.
    pub contacts: Vec<Contact>,
    /// The step's time step, seconds.
    pub dt_s: f64,
    /// Simulated time at the start of the step, seconds.
    pub time_s: f64,
    /// Width of one particle's contact patch (the particle spacing), metres.
    pub footprint_width_m: f32,
}

/// The nearest dirty wall of one slot: (wall index, distance, normal, surface point).
type Nearest = Option<(usize, f32, Vec3, Vec3)>;

/// Dirt stage, contact: finds for every particle the nearest wall with a [`DirtVolume`],
/// updates its [`SurfaceContact`] and lists the contacts in slot order.
#[allow(clippy::too_many_arguments)]
pub fn update_contacts(
    walls: Query<(Entity, &Wall), With<DirtVolume>>,
    mut particles: Query<&mut SurfaceContact>,
    arrays: Res<FluidArrays>,
    clock: Res<SimClock>,
    sph: Res<SphParams>,
    params: Res<ContactParams>,
    mut out: ResMut<DirtContacts>,
    mut nearest: Local<Vec<Nearest>>,
) {
    let mut walls: Vec<(Entity, &Wall)> = walls.iter().collect();
    walls.sort_by_key(|(e, _)| *e);
    let reach = params.distance_m(&sph);
    // The exchange covers the steps since the last one (as many as the interval).
    let dt = f64::from(clock.dt_s) * f64::from(params.interval());
    // The clock advances after the dirt stage: it still reads this step's start.
    let now = clock.time_s + f64::from(clock.dt_s);
    out.contacts.clear();
    out.dt_s = dt;
    out.time_s = clock.time_s;
    out.footprint_width_m = sph.spacing_m;

    // Per-slot SDF queries in parallel: each slot is computed by one thread alone. Walls that
    // cannot be the nearest are not looked up (`for_each_candidate_wall`).
    let sdfs: Vec<SharedSdf> = walls.iter().map(|(_, w)| w.sdf.clone()).collect();
    nearest.clear();
    arrays
        .position
        .par_iter()
        .with_min_len(1024)
        .map(|&x: &Vec3A| {
            let x = Vec3::from(x);
            let mut best: Nearest = None;
            for_each_candidate_wall(&sdfs, x, f32::NEG_INFINITY, |w, d, n| {
                let (p, d, n) = surface_point_from(x, d, n);
                if d.is_finite() && best.is_none_or(|b| d < b.1) {
                    best = Some((w, d, n, p));
                }
            });
            best
        })
        .collect_into_vec(&mut nearest);

    for (slot, &e) in arrays.entity.iter().enumerate() {
        // Particles removed this step are still listed in the arrays.
        let Ok(mut c) = particles.get_mut(e) else {
            continue;
        };
        let v = Vec3::from(arrays.velocity[slot]);
        match nearest.get(slot).copied().flatten() {
            Some((w, d, n, p)) if d < reach => {
                let wall = walls[w].0;
                if c.wall != Some(wall) {
                    c.resting_time_s = 0.0;
                }
                let from_point = if c.in_contact && c.wall == Some(wall) {
                    c.last_surface_point
                } else {
                    p
                };
                c.in_contact = true;
                c.wall = Some(wall);
                c.last_surface_point = p;
                c.last_contact_time_s = now;
                c.contact_time_s += dt;
                if v.length() < params.resting_speed_m_s {
                    c.resting_time_s += dt;
                } else {
                    c.resting_time_s = 0.0;
                }
                out.contacts.push(Contact {
                    particle: e,
                    wall,
                    event: ContactEvent::Touching,
                    distance_m: d,
                    normal: n,
                    surface_point: p,
                    from_point,
                    velocity: v,
                    tangential_speed_m_s: (v - v.dot(n) * n).length(),
                    contact_time_s: c.contact_time_s,
                    resting_time_s: c.resting_time_s,
                });
            }
            found => {
                if c.in_contact
                    && let Some(wall) = c.wall
                {
                    let (d, n) = found.map_or((f32::MAX, Vec3::Y), |f| (f.1, f.2));
                    out.contacts.push(Contact {
                        particle: e,
                        wall,
                        event: ContactEvent::Left,
                        distance_m: d,
                        normal: n,
                        surface_point: c.last_surface_point,
                        from_point: c.last_surface_point,
                        velocity: v,
                        tangential_speed_m_s: (v - v.dot(n) * n).length(),
                        contact_time_s: c.contact_time_s,
                        resting_time_s: 0.0,
                    });
                }
                c.in_contact = false;
                c.resting_time_s = 0.0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy_ecs::system::RunSystemOnce;
    use glam::Vec3A;

    /// Particles 4 mm, 9 mm and 15 mm above a dusty floor y = 0; spacing 1 cm, h = 2 cm.
    #[test]
    fn only_water_within_one_spacing_touches() {
        let mut w = World::new();
        w.insert_resource(SphParams {
            spacing_m: 0.01,
            support_radius_m: 0.02,
            ..Default::default()
        });
        w.insert_resource(ContactParams::default());
        w.insert_resource(DirtContacts::default());
        w.insert_resource(SimClock {
            time_s: 0.001,
            step: 1,
            dt_s: 0.001,
        });
        let floor = rainstain_mesh::Plane::through(Vec3::ZERO, Vec3::Y);
        let wall = w
            .spawn((
                Wall::analytic("floor", floor),
                DirtVolume::covering(Vec3::splat(-0.1), Vec3::splat(0.1), 0.01),
            ))
            .id();
        let heights = [0.004f32, 0.009, 0.015];
        let ps: Vec<Entity> = heights
            .iter()
            .map(|_| w.spawn(SurfaceContact::default()).id())
            .collect();
        let mut arrays = FluidArrays::default();
        for (&e, &y) in ps.iter().zip(&heights) {
            arrays.entity.push(e);
            arrays.position.push(Vec3A::new(0.0, y, 0.0));
            arrays.velocity.push(Vec3A::new(0.3, 0.0, 0.0));
        }
        w.insert_resource(arrays);
        w.run_system_once(update_contacts).unwrap();
        let out = w.resource::<DirtContacts>();
        assert_eq!(out.contacts.len(), 2, "{:?}", out.contacts);
        assert!(
            out.contacts
                .iter()
                .all(|c| c.wall == wall && c.event == ContactEvent::Touching)
        );
        assert_eq!(out.footprint_width_m, 0.01);
        let c = out.contacts[0];
        assert!((c.surface_point - Vec3::ZERO).length() < 1e-6);
        assert!((c.tangential_speed_m_s - 0.3).abs() < 1e-6);
        // First contact: the path starts where it is.
        assert_eq!(c.from_point, c.surface_point);
        assert!(w.get::<SurfaceContact>(ps[0]).unwrap().in_contact);
        assert!(!w.get::<SurfaceContact>(ps[2]).unwrap().in_contact);

        // Next step the first particle moved 3 mm: its path runs from the last point.
        w.resource_mut::<FluidArrays>().position[0] = Vec3A::new(0.003, 0.004, 0.0);
        w.resource_mut::<SimClock>().time_s = 0.002;
        w.run_system_once(update_contacts).unwrap();
        let c = w.resource::<DirtContacts>().contacts[0];
        assert!((c.from_point - Vec3::ZERO).length() < 1e-6);
        assert!((c.surface_point - Vec3::new(0.003, 0.0, 0.0)).length() < 1e-6);
    }
}
