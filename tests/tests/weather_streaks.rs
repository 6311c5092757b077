//! Streaks over many rain events (issue 12 item 3): `scenes/sill_wall.ron` as shipped (a wall
//! with one sill under random rain, default dirt parameters) for three events with dry spells
//! between them. The water takes the same paths under the sill every time, so their pattern
//! adds up, while each event's random splashes are its own and average out: the pattern the
//! events share grows, and the streak figure of the 30 cm below the sill (STREAKS.md) gets
//! longer along the fall line.
//!
//! Not reached with this code (so the test is ignored; run it with `--ignored --nocapture`,
//! about 6 minutes). With the law of 2026-12-17 evening (pickup 30/m, v_d 0.5 m/s) and the
//! sill wall on the default scene's parameters, measured on the loaded machine: the figure below
//! the sill is 24.1 after one event (along 140 mm, CV 0.43), 0.50 after two (3.4 mm, CV 0.84:
//! one spot dominates) and 26.2 after three (150 mm, the cap of half the window, CV 0.97); the
//! window's mean grows 2.4e-4 -> 3.5e-4 -> 5.1e-4 kg/m², the events share a pattern (1-2: 0.307,
//! 2-3: 0.311), so the paths do add up; but events 1+2 against 3 correlate 0.238, below the
//! single events, so "random splashes average out" fails. (Before, with pickup 100/m and
//! v_d 0.1 m/s, on branch `events` at 753f4f5: 8.94, 2.20, 7.49, the mean falling every event
//! and the events anti-correlated, -0.11 and -0.89.)
//!
//! Re-run 2026-12-22 (one run each, machine loaded): on main at 243758f the figure is 13.22
//! after one event (72 mm along), 9.49 after two, 7.64 after three (40 mm), the events'
//! patterns correlate 0.258 (1-2) and -0.033 (2-3), 1+2 against 3 -0.085: they no longer share
//! a pattern. With the wall and sill exact box walls (8dabc1d, same physics otherwise): 12.42
//! (89 mm), 0.78, 0.54 (3.4 mm: spots of dried water dominate after the dry spells), the
//! patterns 0.070 and 0.345, 1+2 against 3 0.341. A straight, level sill gives its water no
//! preferred place to run off, so each event's drips fall where its own rain put them; real
//! sills have low points and ends that collect the water every time, which this sill lacks.
//!
//! 2026-12-25, drying over two spacings (`rainstain_dirt::DRYING_FOOTPRINT_SPACINGS`; one
//! run, machine loaded): 12.42 (89 mm), 1.15 (7.5 mm), 0.56 (3.7 mm), the patterns 0.071 and
//! 0.362, 1+2 against 3 0.351: only the streak's length fails. 696 of the 700 particles of
//! an event dry where they stand (the adhesion holds them on the sill, in the corner under it
//! and on the wall below; a second more without rain did not drain them), so each dry spell
//! prints a dark line under the sill and isolated drops, which the residual's
//! autocorrelation then measures.
//!
//! 2026-12-25 afternoon, seeds 7 (shipped), 1, 2, 3, 4 (`RAINSTAIN_SET="seed=N"`, one run
//! each, 18 s a run): what collapses the figure after the second event is the tide line in
//! the window's top 4-5 mm, where the water hanging in the corner under the sill dries (the
//! window's 99.5th-percentile samples all lie in its top two rows, up to 30 times the window's
//! mean after three events). The test also prints the window less that band (from 1.5
//! spacings below the sill, the corner water's drying reach): there the figure after one, two
//! and three events is 14.6 / 16.5 / 19.7, 19.5 / 25.7 / 25.5, 18.4 / 21.2 / 22.2,
//! 21.4 / 17.3 / 14.1 and 16.6 / 11.0 / 18.2 (at least 11 after every event; on the full
//! window 0.5-12.7), so the streaks themselves last. But there the events' changes are not
//! correlated (1-2 from -0.18 to 0.19, 1+2 against 3 from -0.17 to 0.12): the pattern the
//! full window's events share is the tide line itself, which forms in the same corner every
//! time. Under this straight sill the streaks form in new places each event, as said above.
//! Longer drain time (`duration_s=4.0`, rain still stopping at 2 s) and a drying footprint of
//! four spacings changed neither (the sill keeps feeding drops for seconds after the rain).
//! The patterns themselves do persist: below the line the state after one event correlates
//! 0.57-0.74 with the state after two and 0.31-0.57 with the state after three (seeds 7, 1,
//! 2). A sill tilted sideways by 3° or 6° (`objects.1.transform.rotation_deg=[10,0,6]`), to
//! give its water a low end, changed none of this (changes -0.16 to 0.24; states 0.30-0.69):
//! so a fixed run-off point alone did not make the events' changes correlate either.

use rainstain::dirt::{DirtLedger, DirtVolume, FaceWindow, INSOLUBLE, StreakFigure};
use rainstain::run::object_volumes;
use rainstain::scene::Scene;
use rainstain::sph::SimClock;
use rainstain::wall::Wall;
use rainstain::weather::{advance, event_over};
use rainstain_tests::streaks::{figure, sill_windows};

/// The volume of the scene's object `name`.
fn volume_of(world: &mut bevy_ecs::world::World, name: &str) -> DirtVolume {
    let mut q = world.query::<(&Wall, &DirtVolume)>();
    q.iter(world)
        .find(|(w, _)| w.name == name)
        .map(|(_, v)| v.clone())
        .expect("the object has a volume")
}

/// Runs `scene` through all its events, the ledger balanced to 1e-6 every step, and returns
/// `take` of the world at the start and at each event's end (before its water dries).
fn states_at_event_ends<T>(
    scene: &Scene,
    mut take: impl FnMut(&mut bevy_ecs::world::World) -> T,
) -> Vec<T> {
    let mut app = rainstain::build_app(scene).expect("the scene builds");
    let world = app.world_mut();
    let mut first = Vec::new();
    let mut states = Vec::new();
    while world.resource::<SimClock>().time_s < scene.total_duration_s() {
        if event_over(world, scene) {
            states.push(take(world));
        }
        advance(world, scene, &first).unwrap();
        rainstain::step(world).expect("no blow-up");
        if first.is_empty() {
            first = object_volumes(world);
            states.push(take(world));
        }
        let ledger = world.resource::<DirtLedger>();
        assert!(ledger.check(1e-6).is_ok(), "{:?}", ledger.check(1e-6));
    }
    states.push(take(world));
    states
}

/// The window's insoluble surface density on its 2 mm grid, each row's mean subtracted
/// (the residual the streak figure correlates), row by row.
fn residual(volume: &DirtVolume, w: &FaceWindow) -> Vec<f64> {
    let ch = volume.channel_index(INSOLUBLE).unwrap();
    let (cols, rows) = w.grid();
    let mut out = Vec::with_capacity(cols * rows);
    for r in 0..rows {
        let row: Vec<f64> = (0..cols)
            .map(|c| volume.surface_density_kg_m2(ch, w.point(c, r), w.normal))
            .collect();
        let mean = row.iter().sum::<f64>() / cols as f64;
        out.extend(row.iter().map(|x| x - mean));
    }
    out
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>();
    let n = (dot(a, a) * dot(b, b)).sqrt();
    if n > 0.0 { dot(a, b) / n } else { 0.0 }
}

fn diff(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

#[test]
#[ignore = "issue 12 item 3 not reached: the events share a pattern, but three do not yet average out the splashes (see the module docs)"]
fn streaks_under_a_sill_add_up_over_rain_events() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/sill_wall.ron");
    let mut scene = Scene::from_path(path).expect("sill_wall.ron parses");
    scene.weather.events = 3;
    // For experiments only (the assertions are about the scene as shipped): `RAINSTAIN_SET`,
    // `;`-separated `--set` specs applied on top.
    for spec in std::env::var("RAINSTAIN_SET")
        .unwrap_or_default()
        .split(';')
    {
        if !spec.trim().is_empty() {
            scene
                .apply_override(spec.trim())
                .expect("RAINSTAIN_SET is a valid --set");
        }
    }
    let meshes = rainstain::scene_build::object_meshes(&scene).unwrap();
    let window = sill_windows(&scene, &meshes)[0].window;
    // A diagnostic, not asserted: the same window less the band where the water hanging in
    // the corner under the sill dries (its centre half a spacing below the sill, its load
    // spread DRYING_FOOTPRINT_SPACINGS wide: 1.5 spacings in all, against the window's one).
    let tide_m = 0.5 * scene.sph.spacing_m;
    let mut below_tide = window;
    below_tide.top_left += window.down * tide_m;
    below_tide.height_m -= tide_m;
    // The wall below the sill at the start and at each event's end (before its water dries).
    type State = (StreakFigure, Vec<f64>);
    let both: Vec<(State, State)> = states_at_event_ends(&scene, |world| {
        let v = volume_of(world, "wall");
        (
            (figure(&v, &window), residual(&v, &window)),
            (figure(&v, &below_tide), residual(&v, &below_tide)),
        )
    });
    let (states, lower): (Vec<State>, Vec<State>) = both.into_iter().unzip();
    assert_eq!(states.len(), 4, "the start and three event ends");
    for (k, ((f, _), (g, _))) in states.iter().zip(&lower).enumerate().skip(1) {
        println!("after {k} event(s): {f}; below the tide line: {g}");
    }
    let lower_change: Vec<Vec<f64>> = (1..4).map(|k| diff(&lower[k].1, &lower[k - 1].1)).collect();
    let lower_sum: Vec<f64> = lower_change[0]
        .iter()
        .zip(&lower_change[1])
        .map(|(a, b)| a + b)
        .collect();
    println!(
        "below the tide line, pattern correlation between events: 1-2 {:.3}, 2-3 {:.3}; \
         events 1+2 against 3: {:.3}",
        correlation(&lower_change[0], &lower_change[1]),
        correlation(&lower_change[1], &lower_change[2]),
        correlation(&lower_sum, &lower_change[2])
    );
    println!(
        "below the tide line, pattern after 1 against after 2 and 3 events: {:.3}, {:.3}",
        correlation(&lower[1].1, &lower[2].1),
        correlation(&lower[1].1, &lower[3].1)
    );
    // What each event did to the wall below the sill, as a residual pattern.
    let change: Vec<Vec<f64>> = (1..4)
        .map(|k| diff(&states[k].1, &states[k - 1].1))
        .collect();
    let shared_12 = correlation(&change[0], &change[1]);
    let shared_23 = correlation(&change[1], &change[2]);
    // Two events' sum against the third: the part they share has grown against the noise.
    let sum_12: Vec<f64> = change[0]
        .iter()
        .zip(&change[1])
        .map(|(a, b)| a + b)
        .collect();
    let shared_sum = correlation(&sum_12, &change[2]);
    println!(
        "pattern correlation between events: 1-2 {shared_12:.3}, 2-3 {shared_23:.3}; \
         events 1+2 against 3: {shared_sum:.3}"
    );
    let (one, three) = (states[1].0, states[3].0);
    println!(
        "along the fall line: {:.1} mm after one event, {:.1} mm after three; figure {:.2} -> {:.2}",
        1e3 * one.along_m,
        1e3 * three.along_m,
        one.anisotropy(),
        three.anisotropy()
    );
    assert!(
        shared_12 > 0.0 && shared_23 > 0.0,
        "the events share a pattern"
    );
    assert!(
        shared_sum > shared_12.min(shared_23),
        "random splashes average out"
    );
    assert!(
        three.along_m > one.along_m,
        "the streak grows longer: {one} -> {three}"
    );
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The same measurement on the shipped default facade (`scenes/default.ron`, its four sill
/// windows as the README's figure takes them), three events with the default dry spells: the
/// medians over the windows of the figure after each event and of the events' pattern
/// correlations. About 2.5 minutes on the 2-core machine; printed, and asserted as above.
///
/// Not reached (2026-12-25, main at 217faf9, one run): the figure stays a streak figure
/// (10.36, 10.35, 9.00 after 1, 2, 3 events; 59, 62, 55 mm along) and the pattern grows in
/// strength (residual rms 0.21, 0.45, 0.71 g/m²), but consecutive events' changes are
/// anti-correlated (median −0.11 and −0.11; 1+2 against 3 −0.20: the water of one event washes
/// where the last one left dust) and the pattern after one event correlates only 0.10-0.33
/// with the pattern after three: the drips fall from different places along the straight sills
/// each time, as on the sill wall above.
#[test]
#[ignore = "issue 12 item 3 not reached on the facade either (see the docs); three default-scene events, minutes"]
fn the_default_facade_over_three_rain_events() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/default.ron");
    let mut scene = Scene::from_path(path).expect("default.ron parses");
    scene.weather.events = 3;
    let meshes = rainstain::scene_build::object_meshes(&scene).unwrap();
    let windows = sill_windows(&scene, &meshes);
    assert_eq!(windows.len(), 4, "the facade's four sills");
    let name = scene.objects[windows[0].object].name.clone();
    // Per state (start, event ends), per window: figure and residual.
    let states: Vec<Vec<(StreakFigure, Vec<f64>)>> = states_at_event_ends(&scene, |world| {
        let v = volume_of(world, &name);
        windows
            .iter()
            .map(|w| (figure(&v, &w.window), residual(&v, &w.window)))
            .collect()
    });
    assert_eq!(states.len(), 4, "the start and three event ends");
    let figures: Vec<f64> = (1..4)
        .map(|k| median(states[k].iter().map(|s| s.0.anisotropy()).collect()))
        .collect();
    let lengths: Vec<f64> = (1..4)
        .map(|k| median(states[k].iter().map(|s| f64::from(s.0.along_m)).collect()))
        .collect();
    let (mut c12, mut c23, mut c_sum) = (Vec::new(), Vec::new(), Vec::new());
    for w in 0..windows.len() {
        let change: Vec<Vec<f64>> = (1..4)
            .map(|k| diff(&states[k][w].1, &states[k - 1][w].1))
            .collect();
        let sum_12: Vec<f64> = change[0]
            .iter()
            .zip(&change[1])
            .map(|(a, b)| a + b)
            .collect();
        c12.push(correlation(&change[0], &change[1]));
        c23.push(correlation(&change[1], &change[2]));
        c_sum.push(correlation(&sum_12, &change[2]));
    }
    println!(
        "median figure after 1, 2, 3 events: {figures:.2?}; along the fall line {lengths:.4?} m"
    );
    println!("per window correlations 1-2 {c12:.3?}, 2-3 {c23:.3?}, 1+2 against 3 {c_sum:.3?}");
    // The patterns themselves (not their changes): does the first event's stay and grow?
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let kept: Vec<f64> = (0..windows.len())
        .map(|w| correlation(&states[1][w].1, &states[3][w].1))
        .collect();
    let strength: Vec<f64> = (1..4)
        .map(|k| 1e3 * median(states[k].iter().map(|s| rms(&s.1)).collect()))
        .collect();
    println!(
        "pattern after 1 against after 3 events, per window {kept:.3?}; residual rms after 1, 2, 3: {strength:.3?} g/m²"
    );
    let (m12, m23, msum) = (median(c12), median(c23), median(c_sum));
    println!("medians: 1-2 {m12:.3}, 2-3 {m23:.3}, 1+2 against 3 {msum:.3}");
    assert!(m12 > 0.0 && m23 > 0.0, "the events share a pattern");
    assert!(msum > m12.min(m23), "random splashes average out");
    assert!(
        figures[2] >= 8.0,
        "still streaks after three events: {figures:?}"
    );
}
