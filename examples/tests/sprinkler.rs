//! The custom-emitter example: a spiral sprinkler through `ParticleSpawner`.

use glam::Vec3;
use rainstain_examples::sprinkler::{SpiralSprinkler, run_sprinkler};

#[test]
fn the_sprinkler_emits_at_its_rate_and_the_core_counts_it() {
    let s = run_sprinkler(500, 400.0, 100_000);
    assert_eq!(s.steps, 500);
    assert!((s.time_s - 0.5).abs() < 1e-6, "{}", s.time_s);
    // 400 drops/s for 0.5 s, exactly on average with the carried fraction.
    assert!(
        (s.sprinkler_emitted as i64 - 200).abs() <= 1,
        "{}",
        s.sprinkler_emitted
    );
    assert_eq!(s.counted_emitted, s.sprinkler_emitted);
    assert_eq!(
        s.positions.len() as u64 + s.left_domain,
        s.counted_emitted,
        "every drop is alive or left the domain"
    );
}

#[test]
fn the_spray_goes_round() {
    let s = run_sprinkler(800, 400.0, 100_000);
    let mut quadrants = [0usize; 4];
    for p in &s.positions {
        assert!(p.is_finite());
        quadrants[(p.x >= 0.0) as usize + 2 * (p.z >= 0.0) as usize] += 1;
    }
    assert!(
        quadrants.iter().all(|&n| n >= 10),
        "drops in every quadrant: {quadrants:?}"
    );
    // Thrown out at 1.5 m/s: nothing stays on the axis.
    let far = s
        .positions
        .iter()
        .filter(|p| (p.x * p.x + p.z * p.z).sqrt() > 0.1)
        .count();
    assert!(
        far * 2 > s.positions.len(),
        "{far} of {}",
        s.positions.len()
    );
}

#[test]
fn a_run_is_reproducible() {
    assert_eq!(
        run_sprinkler(300, 400.0, 100_000),
        run_sprinkler(300, 400.0, 100_000)
    );
}

#[test]
fn the_particle_ceiling_holds() {
    // 0.08 s: 80 drops are due, none has left the box yet, so the ceiling stops 30.
    let s = run_sprinkler(80, 1000.0, 50);
    assert_eq!(s.left_domain, 0);
    assert_eq!(s.positions.len(), 50);
    assert_eq!(s.counted_emitted, 50);
    assert_eq!(s.sprinkler_emitted, 50);
}

#[test]
fn drops_leave_along_the_spiral() {
    let mut s = SpiralSprinkler::new(Vec3::ZERO, 1000.0);
    let drops = s.drops_for_step(0.0, 0.01);
    assert_eq!(drops.len(), 10);
    for (p, v) in &drops {
        assert!((v.length() - 1.5).abs() < 1e-5);
        assert!((v.y / v.length() - 0.5).abs() < 1e-5, "30° up");
        assert!(p.length() < 1.5 * 0.01 + 1e-6, "near the nozzle: {p}");
    }
    // Two arms: consecutive drops go in roughly opposite directions.
    let (a, b) = (drops[0].1, drops[1].1);
    assert!(a.x * b.x + a.z * b.z < 0.0, "{a} {b}");
    // Bad rates emit nothing rather than panicking.
    s.rate_drops_per_s = f64::NAN;
    assert!(s.drops_for_step(0.01, 0.01).is_empty());
}
