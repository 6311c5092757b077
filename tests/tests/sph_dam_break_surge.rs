//! Validation against an experiment: the surge front of a collapsing water column against
//! Martin & Moyce (1952).
//!
//! J. C. Martin and W. J. Moyce, "An experimental study of the collapse of liquid columns on a
//! rigid horizontal plane", Phil. Trans. R. Soc. Lond. A 244 (882), 312-324 (1952), Fig. 3:
//! the front position Z = z/a of a column of width a and height n²a = 2a, against
//! T = t √(2g/a), for a = 2.25 in. The points below are that figure's, as digitised in PySPH's
//! `pysph/examples/db_exp_data.py` (`mm_data_2`), up to T = 3.4 (the front at 4.1 a).
//!
//! The simulation: a column a = 0.2 m wide and 0.4 m high (20 × 40 particles) in a slab 5
//! particles deep between two walls, on the ground, released at t = 0; everything else
//! (spacing, h, stiffness, equation of state, viscosity, time step, wall parameters, SDF
//! resolution) is `scenes/dam_break.ron`'s, the shipped dam-break scene. The front is where
//! the last 0.5 % of the particles begin (a lone splash particle does not move it).
//!
//! Asserted: the RMS of the relative error of Z over the points is under 7 % (4.6 % measured
//! on this code), each point within 12 % (the largest, +6.3 %, at T = 2.00), and no particle
//! goes through a wall. The table it prints is the README's. About 10 s of CPU.

use rainstain::scene::Scene;
use rainstain_sph::{FluidArrays, SimClock};
use rainstain_wall::WallStats;

/// (T, Z) of Martin & Moyce (1952), Fig. 3, n² = 2, a = 2.25 in (digitised by PySPH).
const MARTIN_MOYCE: [(f64, f64); 5] = [
    (0.832, 1.217),
    (1.219, 1.474),
    (1.997, 2.292),
    (2.547, 2.995),
    (3.345, 4.134),
];

/// Column width a, metres.
const A: f64 = 0.2;
const G: f64 = 9.81;

/// The geometry; the physics comes from scenes/dam_break.ron.
const GEOMETRY: &str = r#"(
    name: "dam_break_surge",
    duration_s: 1.0,
    domain: (min: [-0.05, -0.05, -0.05], max: [1.2, 0.6, 0.1]),
    objects: [
        (name: "wall_left", shape: Box(min: [-0.02, 0.0, -0.02], max: [0.0, 0.5, 0.07])),
        (name: "wall_back", shape: Box(min: [-0.02, 0.0, -0.02], max: [1.15, 0.5, 0.0])),
        (name: "wall_front", shape: Box(min: [-0.02, 0.0, 0.05], max: [1.15, 0.5, 0.07])),
    ],
    ground: (height_m: 0.0),
    emitters: [
        Block(min: [0.0, 0.0, 0.0], max: [0.2, 0.4, 0.05], at_s: 0.0),
    ],
    outputs: (png: false, ply: false, glb: false, uv_texture: false, volume: false),
)"#;

/// The front: the x (metres) beyond which only 0.5 % of the particles lie.
fn front_m(a: &FluidArrays) -> f64 {
    let mut x: Vec<f32> = a.position.iter().map(|p| p.x).collect();
    x.sort_by(f32::total_cmp);
    let k = ((x.len() as f64) * 0.995) as usize;
    f64::from(x[k.min(x.len() - 1)])
}

#[test]
fn surge_front_follows_martin_and_moyce() {
    let shipped = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/dam_break.ron");
    let dam = Scene::from_path(shipped).expect("dam_break.ron parses");
    let mut scene = Scene::from_str(GEOMETRY, "dam_break_surge").unwrap();
    scene.sph = dam.sph.clone();
    scene.wall = dam.wall.clone();
    scene.resolution = dam.resolution.clone();
    let mut app = rainstain::build_app(&scene).expect("the scene builds");
    let world = app.world_mut();
    rainstain::step(world).unwrap();
    let n0 = world.resource::<FluidArrays>().len();
    assert_eq!(n0, 20 * 40 * 5);
    let t_scale = (2.0 * G / A).sqrt(); // T = t · t_scale
    let mut rows = Vec::new();
    for &(t_exp, z_exp) in &MARTIN_MOYCE {
        while world.resource::<SimClock>().time_s * t_scale < t_exp {
            rainstain::step(world).expect("no blow-up");
        }
        let t = world.resource::<SimClock>().time_s * t_scale;
        let z = front_m(world.resource::<FluidArrays>()) / A;
        rows.push((t_exp, z_exp, t, z));
    }
    println!("| T = t√(2g/a) | Z = z/a, Martin & Moyce | Z, simulated (at T) | error |");
    println!("| ---: | ---: | ---: | ---: |");
    let mut sq = 0.0;
    for &(t_exp, z_exp, t, z) in &rows {
        let err = z / z_exp - 1.0;
        sq += err * err;
        println!(
            "| {t_exp:.2} | {z_exp:.2} | {z:.2} ({t:.2}) | {:+.1} % |",
            100.0 * err
        );
    }
    let rms = (sq / rows.len() as f64).sqrt();
    let stats = *world.resource::<WallStats>();
    println!(
        "RMS relative error {:.1} %; {} particles, {} through walls",
        100.0 * rms,
        world.resource::<FluidArrays>().len(),
        stats.particles_through_walls
    );
    assert_eq!(stats.particles_through_walls, 0, "{stats:?}");
    // Measured on this code: RMS 4.6 %, the largest +6.3 % (at T = 2.00); 5.8 % and +8.5 % on
    // the 64-node SDF dam_break.ron had before.
    assert!(rms < 0.07, "RMS relative error of the front {rms}");
    for &(t_exp, z_exp, _, z) in &rows {
        assert!(
            (z / z_exp - 1.0).abs() < 0.12,
            "T = {t_exp}: Z = {z} vs {z_exp}"
        );
    }
}
