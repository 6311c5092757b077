//! Water fed along a line at the top of a vertical wall, with the shipped SPH and wall
//! parameters, runs down in separate rivulets rather than one even sheet: across the wall,
//! below the feed, only part of the width is wet and the wet part is several separate runs.
//!
//! Measured over 1 cm columns across the wall (the particle spacing), in a band 10-30 cm below
//! the feed line, counting every particle within h of the wall over the last 0.3 s: a column is
//! wet when it holds at least 2 % of the band's particles per column on average... see
//! [`wet_columns`].
//!
//! Run with `--nocapture` to see the numbers.

mod water_common;

use rainstain_scene::{DripLineSection, EmitterSection};
use water_common::*;

const TOP: f32 = 0.6;
const HALF_WIDTH: f32 = 0.15;

/// Per 1 cm column across the wall (z from −HALF_WIDTH), the particle-steps seen in the band.
fn column_counts(k_w: f32, rate: f32, cohesion: bool) -> Vec<u64> {
    let mut scene = shipped_scene([-0.12, -0.05, -0.25], [0.12, 0.7, 0.25]);
    scene.wall.adhesion_k_w = k_w;
    if !cohesion {
        scene.sph.surface_tension = rainstain_scene::SurfaceTension::Off;
    }
    scene
        .objects
        .push(box_object("wall", [-0.1, 0.0, -0.22], [0.0, TOP, 0.22]));
    scene.emitters.push(EmitterSection::new(
        "DripLine",
        DripLineSection {
            from: [0.006, TOP - 0.01, -HALF_WIDTH],
            to: [0.006, TOP - 0.01, HALF_WIDTH],
            rate_drops_per_s: rate,
            velocity_m_s: [0.0, -0.1, 0.0],
            ..Default::default()
        },
    ));
    let s = scene.sph.spacing_m;
    let h = scene.sph.support_radius_m;
    let columns = (2.0 * HALF_WIDTH / s).round() as usize;
    let mut counts = vec![0u64; columns];
    let mut app = app(&scene);
    let world = app.world_mut();
    run_until(world, 1.5);
    while time(world) < 2.0 {
        rainstain::step(world).unwrap();
        for (p, v) in particles(world) {
            let below = TOP - p.y;
            if p.x < h && (0.1..0.3).contains(&below) && v.y < -0.02 {
                let c = ((p.z + HALF_WIDTH) / s).floor();
                if c >= 0.0 && (c as usize) < columns {
                    counts[c as usize] += 1;
                }
            }
        }
    }
    assert_eq!(rainstain_wall::particles_inside(world), 0);
    counts
}

/// Wet columns (holding at least a fifth of the mean column's water) and the runs of adjacent
/// wet columns (rivulets).
fn wet_columns(counts: &[u64]) -> (Vec<bool>, usize) {
    let mean = counts.iter().sum::<u64>() as f64 / counts.len() as f64;
    let wet: Vec<bool> = counts.iter().map(|&c| c as f64 >= 0.2 * mean).collect();
    let runs = wet
        .iter()
        .enumerate()
        .filter(|&(i, &w)| w && (i == 0 || !wet[i - 1]))
        .count();
    (wet, runs)
}

/// The wet fraction across the wall and the rivulet count at a feed of `rate` drops/s.
fn measure(k_w: f32, rate: f32, cohesion: bool) -> (f32, usize) {
    let counts = column_counts(k_w, rate, cohesion);
    assert!(counts.iter().sum::<u64>() > 0, "no water reached the band");
    let (wet, rivulets) = wet_columns(&counts);
    let fraction = wet.iter().filter(|&&w| w).count() as f32 / wet.len() as f32;
    let map: String = wet.iter().map(|&w| if w { '#' } else { '.' }).collect();
    eprintln!(
        "k_w = {k_w}{}, feed {:.2} drops/(s·cm): wet fraction across the wall {:.0} %, \
         {rivulets} rivulets: |{map}|",
        if cohesion { "" } else { ", no cohesion" },
        rate / (200.0 * HALF_WIDTH),
        fraction * 100.0
    );
    (fraction, rivulets)
}

#[test]
fn water_fed_along_the_top_of_a_wall_runs_down_in_rivulets() {
    let k_w = rainstain_scene::Scene::default_scene().wall.adhesion_k_w;
    // About what a sill sheds at the default facade's rain (a few drops per second over its
    // 20 cm) and ten times that: separate rivulets.
    for rate in [9.0, 30.0] {
        let (fraction, rivulets) = measure(k_w, rate, true);
        assert!(
            fraction < 0.75,
            "an even sheet: {:.0} % wet",
            fraction * 100.0
        );
        assert!(rivulets >= 3, "{rivulets} rivulets");
    }
    // A flood (10 drops/(s·cm), a litre a second per metre) covers the wall: a film breaks up
    // into rivulets only below a flow rate, as on a real wall.
    let (flood, _) = measure(k_w, 300.0, true);
    // For comparison, printed only: the same feeds with the cohesion off. Measured: the same
    // map at 0.3 drops/(s·cm) (6 paths, 30 %) and 73 % in 8 at 1: the separate runs come from
    // the drops of the feed and the wall's drag and pinning, not from the cohesion.
    for rate in [9.0, 30.0] {
        measure(k_w, rate, false);
    }
    assert!(
        flood > 0.9,
        "a flood should wet the whole width: {:.0} %",
        flood * 100.0
    );
}
