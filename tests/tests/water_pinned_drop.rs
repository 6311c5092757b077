//! A drop on a vertical wall, with the shipped SPH and wall parameters but four times the
//! shipped pinning coefficient: it stays pinned below a size and slides above it, and the
//! adhesion k_w moves that size (issue 11 item 4).
//!
//! Not the product's behaviour yet: the scenes ship `wall.pinning_mu: 0.005`, under which a drop
//! of any size slides down a vertical wall at the facade's k_w = 40000 (a lone particle at
//! 0.15 m/s, `walls_drag.rs`) and only water on gentle slopes (the 10° sills) is held. At 0.02
//! every raindrop that hits the facade stays where it lands and dries there: in the default
//! scene's 4 s shower that gives a wall of dots (streak figure 1.1 against 15 with 0.005),
//! since the shower is far too short for pinned drops to gather into runners.
//!
//! The drop is a cube of k³ particles at the spacing, released at rest with its first layer half
//! a spacing off the wall; its speed is that of its centre of mass over 0.6-1.0 s. Pinning is
//! the wall's dry friction ([`rainstain_wall::pinning`]), loaded by the adhesion pull: a layer
//! in contact holds `μ k_w Z_w / ρ` per particle, so a drop stays while its weight is under
//! what its contact layer holds, and bigger drops (more water per contact particle) run.
//!
//! Run with `--nocapture` to see the numbers.

mod water_common;

use glam::Vec3;
use rainstain_mesh::Plane;
use rainstain_wall::Wall;
use water_common::*;

/// The mean speed down the wall (m/s) over 0.6-1.0 s of a cube of `k`³ particles released at
/// rest against the wall x = 0 with adhesion `k_w` (everything else shipped; the Courant number
/// halved with `fine`).
fn slide_speed(k_w: f32, k: u32, fine: bool) -> f32 {
    let mut scene = shipped_scene([-0.05, -0.6, -0.2], [0.2, 0.2, 0.2]);
    scene.wall.adhesion_k_w = k_w;
    scene.wall.pinning_mu = PINNING_MU;
    if fine {
        halve_courant(&mut scene);
    }
    let s = scene.sph.spacing_m;
    let mut app = app(&scene);
    let world = app.world_mut();
    world.spawn(Wall::analytic("wall", Plane::through(Vec3::ZERO, Vec3::X)));
    let centre = Vec3::new((0.5 + 0.5 * (k as f32 - 1.0)) * s, 0.0, 0.0);
    spawn_points(world, &block(centre, [k, k, k], s));
    run_until(world, 0.6);
    let y0 = mean_y(world);
    run_until(world, 1.0);
    assert_eq!(rainstain_wall::particles_inside(world), 0);
    (y0 - mean_y(world)) / 0.4
}

fn mean_y(world: &mut bevy_ecs::world::World) -> f32 {
    let p = particles(world);
    p.iter().map(|(x, _)| x.y).sum::<f32>() / p.len() as f32
}

/// The pinning coefficient tested, four times the shipped one (see the module docs).
const PINNING_MU: f32 = 0.02;

/// Pinned: the centre of mass moves under 3 mm/s (a tenth of a spacing in the 0.4 s). Sliding:
/// over 2 cm/s.
const PINNED_M_S: f32 = 0.003;
const SLIDING_M_S: f32 = 0.02;

#[test]
fn a_drop_on_a_vertical_wall_stays_below_a_size_and_slides_above_it() {
    let sizes = [1u32, 2, 3, 4];
    let mut rows = Vec::new();
    for (k_w, fine) in [
        (20000.0f32, false),
        (40000.0, false),
        (40000.0, true),
        (80000.0, false),
    ] {
        let speeds: Vec<f32> = sizes.iter().map(|&k| slide_speed(k_w, k, fine)).collect();
        eprintln!(
            "k_w {k_w:>6}{}: speed down the wall (m/s) of drops of {:?} particles: {:.3?}",
            if fine { ", Courant halved" } else { "" },
            sizes.map(|k| k * k * k),
            speeds
        );
        rows.push((k_w, fine, speeds));
    }
    // The pinning size of a drop: the largest size held (all smaller held too, all larger run).
    let held = |speeds: &[f32]| -> usize {
        let n = speeds.iter().take_while(|&&v| v < PINNED_M_S).count();
        for &v in &speeds[n..] {
            assert!(v > SLIDING_M_S, "neither held nor sliding: {speeds:?}");
        }
        n
    };
    let shipped = held(&rows[1].2);
    // The facade's k_w: a raindrop (one particle) and a drop of 8 stay, 27 and 64 run.
    assert_eq!(shipped, 2, "{rows:?}");
    // The time step does not move it.
    assert_eq!(held(&rows[2].2), shipped, "{rows:?}");
    // Weaker adhesion pins less, stronger more.
    assert!(held(&rows[0].2) < shipped, "{rows:?}");
    assert!(held(&rows[3].2) > shipped, "{rows:?}");
}
