//! Bounded memory in a long rain: particles that leave or evaporate are freed, the particle
//! count settles at inflow × residence time, the hot buffers do not grow without bound, and the
//! particle ceiling holds (and is reported in stats.json).

mod checkpoint_common;

use checkpoint_common::box_rain;
use rainstain::run::{RunOptions, run_scene};
use rainstain::sph::{FluidArrays, FluidParticle, NeighbourGrid, ParticleCounters, SimClock};

/// Rain over a 20 cm box with no ground: water runs off the box and falls out of the domain's
/// bottom, water resting on the top evaporates after 0.3 s.
fn long_rain(duration_s: f32) -> rainstain::scene::Scene {
    box_rain(&[
        &format!("duration_s={duration_s}"),
        "ground=None",
        "evaporation=LifetimeS(0.3)",
        "emitters=[Rain(area_min: [-0.15, -0.15], area_max: [0.15, 0.15], height_m: 0.5, \
         intensity: DropsPerSecondPerM2(3000.0), drop_speed_m_s: 1.0)]",
    ])
}

#[test]
fn a_long_rain_keeps_a_bounded_particle_count_and_buffers() {
    let scene = long_rain(6.0);
    let mut app = rainstain::build_app(&scene).unwrap();
    let w = app.world_mut();
    // Inflow: 3000 drops/s/m² over 0.3 m × 0.3 m.
    let inflow_per_s = 3000.0 * 0.3 * 0.3;
    // Residence: the fall from 0.5 m at 1 m/s to the domain's bottom (−0.05 m), about 0.25 s,
    // plus the time water spends on the box: pooled on its top (rain keeps the pool moving, so
    // it evaporates later than the 0.3 s lifetime) and running down its sides, budgeted 2 s.
    // (Measured: about 430 particles at steady state, a mean residence of about 1.6 s.)
    let g = 9.81f64;
    let fall_s = (-1.0 + (1.0 + 2.0 * g * 0.55f64).sqrt()) / g;
    let bound = (inflow_per_s * (fall_s + 2.0)).ceil() as usize;
    let mut samples: Vec<(f64, usize, usize, usize)> = Vec::new();
    let mut next = 0.25;
    while w.resource::<SimClock>().time_s < scene.duration_s as f64 {
        rainstain::step(w).unwrap();
        let t = w.resource::<SimClock>().time_s;
        if t >= next {
            next += 0.25;
            let alive = w.query::<&FluidParticle>().iter(w).count();
            let c = *w.resource::<ParticleCounters>();
            assert_eq!(
                c.emitted - c.left_domain - c.removed_other,
                alive as u64,
                "at {t:.2} s: emitted − removed ≠ alive ({c:?})"
            );
            samples.push((
                t,
                alive,
                w.resource::<FluidArrays>().heap_bytes(),
                w.resource::<NeighbourGrid>().heap_bytes(),
            ));
        }
    }
    for s in &samples {
        eprintln!(
            "t = {:.2} s: {} particles, arrays {} B, grid {} B",
            s.0, s.1, s.2, s.3
        );
    }
    let c = *w.resource::<ParticleCounters>();
    eprintln!("bound {bound}, counters {c:?}");
    assert!(c.removed_other > 0 && c.left_domain > 0, "{c:?}");
    assert!(
        c.alive_max as usize <= bound,
        "{} particles alive at once, more than inflow × residence = {bound}",
        c.alive_max
    );
    // Steady: the last two seconds hold no more than the two before them (+20 %).
    let max_in = |a: f64, b: f64, i: fn(&(f64, usize, usize, usize)) -> usize| {
        samples
            .iter()
            .filter(|s| s.0 > a && s.0 <= b)
            .map(i)
            .max()
            .unwrap()
    };
    let (mid, late) = (max_in(2.0, 4.0, |s| s.1), max_in(4.0, 6.1, |s| s.1));
    assert!(
        late as f64 <= 1.2 * mid as f64,
        "particles still growing: {mid} then {late}"
    );
    // The hot buffers follow the particle count: no more than twice the most ever alive.
    let per_particle = 8 + 3 * 16 + 2 * 4;
    let arrays = max_in(4.0, 6.1, |s| s.2);
    assert!(
        arrays <= 2 * per_particle * c.alive_max as usize + 4096,
        "FluidArrays hold {arrays} B for at most {} particles",
        c.alive_max
    );
    let (grid_mid, grid_late) = (max_in(2.0, 4.0, |s| s.3), max_in(4.0, 6.1, |s| s.3));
    assert!(
        grid_late as f64 <= 1.5 * grid_mid as f64,
        "neighbour grid grows: {grid_mid} B then {grid_late} B"
    );
}

#[test]
fn the_particle_ceiling_holds_and_is_reported() {
    let scene = long_rain(1.0);
    let mut scene = scene;
    scene.sph.max_particles = 150;
    let dir = tempfile::tempdir().unwrap();
    let stats = run_scene(
        &scene,
        &RunOptions {
            out_dir: dir.path().to_path_buf(),
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(stats.particle_ceiling_reached);
    assert!(stats.particles_max <= 150, "{}", stats.particles_max);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("stats.json")).unwrap())
            .unwrap();
    assert_eq!(json["particle_ceiling_reached"], true);

    // Far from the ceiling, it is not reported.
    let mut scene = long_rain(0.3);
    scene.sph.max_particles = 100_000;
    let stats = run_scene(
        &scene,
        &RunOptions {
            out_dir: dir.path().join("free"),
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!stats.particle_ceiling_reached);
}
