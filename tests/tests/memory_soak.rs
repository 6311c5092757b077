//! Soak test (ignored by default; minutes to hours): the default facade scene in endless rain
//! for 60 simulated seconds, resident memory sampled every 5 s, must stay flat.
//!
//! `cargo test --release -p rainstain_tests --test memory_soak -- --ignored --nocapture`
//! (`RAINSTAIN_SOAK_S=12` for a shorter soak).

use rainstain::scene::{RainSection, Scene};
use rainstain::sph::{FluidArrays, ParticleCounters, SimClock};

#[test]
#[ignore = "a soak test: run with --ignored"]
fn default_scene_memory_is_flat_over_a_minute_of_rain() {
    let duration: f64 = std::env::var("RAINSTAIN_SOAK_S")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60.0);
    let every = duration / 12.0;
    let mut scene = Scene::default_scene();
    scene.duration_s = duration as f32;
    for e in &mut scene.emitters {
        if let Some(r) = e.get_mut::<RainSection>() {
            r.stop_s = None;
        }
    }
    let mut app = rainstain::build_app(&scene).unwrap();
    let w = app.world_mut();
    let mut samples: Vec<(f64, u64, usize)> = Vec::new();
    let mut next = every;
    let start = std::time::Instant::now();
    while w.resource::<SimClock>().time_s < duration {
        rainstain::step(w).unwrap();
        let t = w.resource::<SimClock>().time_s;
        if t >= next {
            next += every;
            let rss = rainstain::memory::resident_bytes().expect("VmRSS is readable on Linux");
            let alive = w.resource::<FluidArrays>().len();
            eprintln!(
                "t = {t:6.2} s: RSS {:7.1} MiB, {alive} particles, {:.0} s wall",
                rss as f64 / (1 << 20) as f64,
                start.elapsed().as_secs_f64()
            );
            samples.push((t, rss, alive));
        }
    }
    let c = *w.resource::<ParticleCounters>();
    eprintln!("{c:?}");
    let third = duration / 3.0;
    let max_rss = |a: f64, b: f64| {
        samples
            .iter()
            .filter(|s| s.0 > a && s.0 <= b + 1e-9)
            .map(|s| s.1)
            .max()
            .expect("samples in every third")
    };
    let (middle, last) = (
        max_rss(third, 2.0 * third),
        max_rss(2.0 * third, duration + 1.0),
    );
    assert!(
        last as f64 <= 1.2 * middle as f64,
        "resident memory grows: {middle} B in the middle third, {last} B in the last"
    );
}
