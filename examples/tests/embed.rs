//! The embedding example: a host App with its own systems and emitter.

use rainstain::dirt::{INSOLUBLE, SOLUBLE};
use rainstain_examples::embed::run_embedded;

const FRAMES: u64 = 400;

#[test]
fn the_host_loop_runs_rainstain_with_its_own_emitter() {
    let s = run_embedded(FRAMES);
    println!("{s}");
    assert!(s.error.is_none(), "{:?}", s.error);

    // The host's systems ran once per frame, and each frame advanced the simulation one step.
    assert_eq!(s.host.frames, FRAMES);
    assert_eq!(s.host.frames_with_one_step, FRAMES);
    assert_eq!(s.sim_steps, FRAMES);

    // Every particle came from the shower head; the rain emitter entity exists but its plugin
    // is disabled.
    assert_eq!(s.rain_emitter_entities, 1);
    assert!(
        s.emitted_by_shower_head > 100,
        "{}",
        s.emitted_by_shower_head
    );
    assert_eq!(s.emitted_total, s.emitted_by_shower_head);
    let expected = 4000.0 * s.sim_time_s;
    assert!(
        (s.emitted_total as f64 - expected).abs() < 0.05 * expected + 5.0,
        "{} drops in {} s",
        s.emitted_total,
        s.sim_time_s
    );

    // The block has a volume with both channels; the ground plane (no mesh) has none.
    assert_eq!(s.volumes.len(), 1, "{:?}", s.volumes);
    let v = &s.volumes[0];
    assert_eq!(v.wall, "block");
    assert!(v.dims.iter().all(|&d| d > 1));
    let dust = v
        .channels
        .iter()
        .find(|(n, _)| n == INSOLUBLE)
        .expect("an insoluble channel");
    assert!(dust.1 > 0.0, "the block is dusty");
    assert!(v.channels.iter().any(|(n, _)| n == SOLUBLE));

    // The books balance, and the volume agrees with them.
    s.ledger.check(1e-6).unwrap();
    assert!(s.ledger.max_error() < 1e-6);
    let books = s.ledger.by_name(INSOLUBLE).unwrap();
    assert!(books.initial_kg > 0.0);
    assert!(
        (books.on_surface_kg - dust.1).abs() <= 1e-9 * books.initial_kg,
        "{} vs {}",
        books.on_surface_kg,
        dust.1
    );
    let stain = s.ledger.by_name(SOLUBLE).unwrap();
    assert!(stain.initial_kg > 0.0, "the shower's water carries stain");
}

#[test]
fn no_frames_no_particles() {
    let s = run_embedded(0);
    assert_eq!(s.host.frames, 0);
    assert_eq!(s.emitted_total, 0);
    assert_eq!(s.sim_steps, 0);
}
