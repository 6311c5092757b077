//! Films feel the wall (`rainstain_wall::film`, at `film_stiffness_ratio` 1; the shipped
//! scenes leave it off, see the README): with the shipped SPH and wall parameters, a
//! thin patch of water on a vertical wall rests where the film contact and the adhesion balance,
//! about half a spacing from the surface, held there by the force and not by the collision
//! projection; the film's thickness follows, and a stronger adhesion makes it thinner. Water
//! thrown at the wall stops on it instead of bouncing off.
//!
//! Run with `--nocapture` to see the numbers.

mod water_common;

use glam::Vec3;
use rainstain_sph::{SphParams, wall_table::WallTables};
use rainstain_wall::{FilmContact, WallParams, WallStats};
use water_common::*;

/// What a resting film did over the measuring window.
#[derive(Debug)]
struct Film {
    /// Mean distance from the wall of the particles in the first layer (d < 0.75 s), metres.
    first_layer_m: f32,
    /// Skin corrections per first-layer particle and step: 1 = the projection holds every
    /// particle every step, 0 = the force alone holds them.
    projected: f32,
    /// Fraction of the particles within h of the wall at the end.
    on_wall: f32,
}

/// The shipped default scene with a vertical wall (its face the plane x = 0, fluid at x > 0).
fn wall_scene(k_w: f32) -> rainstain_scene::Scene {
    let mut scene = shipped_scene([-0.15, -0.05, -0.15], [0.15, 0.6, 0.15]);
    scene.wall.adhesion_k_w = k_w;
    scene
        .objects
        .push(box_object("wall", [-0.1, 0.0, -0.1], [0.0, 0.55, 0.1]));
    scene
}

/// A 1 × 4 × 4 patch of water placed 6 mm off the wall, left 0.3 s to settle and slide; the
/// window is t ∈ [0.15, 0.3] s, with the film contact at `film_ratio` (0 = off).
fn resting_film(k_w: f32, film_ratio: f32) -> Film {
    let scene = wall_scene(k_w);
    let s = scene.sph.spacing_m;
    let mut app = app(&scene);
    let world = app.world_mut();
    world.resource_mut::<WallParams>().film_stiffness_ratio = film_ratio;
    let patch = block(Vec3::new(0.006, 0.4, 0.0), [1, 4, 4], s);
    let n = patch.len();
    spawn_points(world, &patch);
    run_until(world, 0.15);
    let skin0 = world.resource::<WallStats>().skin_corrections;
    let (mut sum_d, mut layer_steps) = (0.0f64, 0u64);
    while time(world) < 0.3 {
        rainstain::step(world).unwrap();
        for (p, _) in particles(world) {
            if p.x < 0.75 * s {
                sum_d += p.x as f64;
                layer_steps += 1;
            }
        }
    }
    assert_eq!(rainstain_wall::particles_inside(world), 0);
    let skinned = world.resource::<WallStats>().skin_corrections - skin0;
    let on = particles(world).iter().filter(|(p, _)| p.x < 0.02).count();
    assert!(layer_steps > 0, "no first layer");
    Film {
        first_layer_m: (sum_d / layer_steps as f64) as f32,
        projected: skinned as f32 / layer_steps as f32,
        on_wall: on as f32 / n as f32,
    }
}

/// Where a lone particle rests against the wall for `k_w`: the root of
/// film push − adhesion pull, from the tables (bisection), metres.
fn lone_rest_distance(k_w: f32) -> f32 {
    let scene = wall_scene(k_w);
    let app = app(&scene);
    let world = app.world();
    let params = world.resource::<SphParams>();
    let wall = &WallParams {
        film_stiffness_ratio: 1.0,
        ..world.resource::<WallParams>().clone()
    };
    let tables = WallTables::build(params, wall.table_samples);
    let film = FilmContact::new(params, wall, &tables).expect("the film contact is on");
    let self_rho = params.particle_mass_kg() * params.kernels().poly6(0.0);
    let net = |d: f32| {
        let rho = self_rho + tables.z_rho(d);
        film.pressure_pa(&tables, d) * tables.z_press(d) / (rho * rho)
            - k_w * tables.z_adhesion(d) / rho
    };
    let (mut lo, mut hi) = (0.0f32, film.rest_distance_m);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if net(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

#[test]
fn a_film_rests_on_the_wall_held_by_the_contact_force() {
    let s = 0.01;
    let skin = WallParams::default().collision_skin_spacing * s;
    let mut rows = Vec::new();
    for k_w in [100.0, 1000.0, 10000.0, 40000.0] {
        let film = resting_film(k_w, 1.0);
        let lone = lone_rest_distance(k_w);
        eprintln!(
            "k_w = {k_w:>7}: first layer at {:.2} mm (a lone particle's balance: {:.2} mm), film \
             {:.1} mm thick (one layer + s/2); projected {:.3} per particle-step; on the wall {:.0} %",
            film.first_layer_m * 1e3,
            lone * 1e3,
            (film.first_layer_m + 0.5 * s) * 1e3,
            film.projected,
            film.on_wall * 100.0
        );
        assert!(film.on_wall > 0.9, "the water left the wall: {film:?}");
        // Held by the force, not by the projection: well off the skin, never put back.
        assert!(
            film.first_layer_m > skin + 0.15 * s,
            "the film lies on the skin ({skin} m): {film:?}"
        );
        assert!(film.projected < 0.02, "the projection holds it: {film:?}");
        // Where adhesion presses the film onto the contact (k_w ≥ 1000; at 100 the pull is
        // under 2 m/s² and the film floats beyond d0), it rests near the lone balance.
        if k_w >= 1000.0 {
            assert!(
                (film.first_layer_m - lone).abs() < 0.05 * s,
                "first layer {} m, balance {lone} m",
                film.first_layer_m
            );
        }
        rows.push((k_w, film.first_layer_m, lone));
    }
    // Adhesion against the contact sets the thickness: the stronger, the thinner.
    for w in rows.windows(2) {
        assert!(w[1].2 < w[0].2, "balance {rows:?}");
        assert!(w[1].1 < w[0].1, "measured {rows:?}");
    }

    // Without the contact the same film lies on the collision skin, put back every step.
    let off = resting_film(40000.0, 0.0);
    eprintln!("film contact off, k_w = 40000: {off:?}");
    assert!(off.first_layer_m < skin + 0.05 * s, "{off:?}");
    assert!(off.projected > 0.5, "{off:?}");
}

/// Water thrown at the wall at `speed` m/s: the largest distance from the wall (metres) any
/// particle reaches after it first touched (within half a spacing).
fn rebound(speed: f32) -> f32 {
    let scene = wall_scene(scene_k_w());
    let mut app = app(&scene);
    let world = app.world_mut();
    world.resource_mut::<WallParams>().film_stiffness_ratio = 1.0;
    for p in block(Vec3::new(0.05, 0.4, 0.0), [1, 2, 2], 0.01) {
        world.spawn((
            rainstain_sph::FluidParticle,
            rainstain_sph::Position(p),
            rainstain_sph::Velocity(Vec3::new(-speed, 0.0, 0.0)),
        ));
    }
    let mut touched = false;
    let mut furthest = 0.0f32;
    while time(world) < 0.15 {
        rainstain::step(world).unwrap();
        let pv = particles(world);
        touched |= pv.iter().any(|(p, _)| p.x < 0.005);
        if touched {
            furthest = pv.iter().map(|(p, _)| p.x).fold(furthest, f32::max);
        }
    }
    assert!(touched);
    assert_eq!(rainstain_wall::particles_inside(world), 0);
    furthest
}

fn scene_k_w() -> f32 {
    rainstain_scene::Scene::default_scene().wall.adhesion_k_w
}

#[test]
fn water_thrown_at_the_wall_stays_on_it() {
    for speed in [1.0, 4.0] {
        let back = rebound(speed);
        eprintln!(
            "thrown at {speed} m/s: furthest from the wall after touching {:.1} mm",
            back * 1e3
        );
        // It stays within the support radius (2 cm): no bounce off the wall.
        assert!(back < 0.02, "bounced {back} m off at {speed} m/s");
    }
}
