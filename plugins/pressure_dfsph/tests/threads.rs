//! Results do not depend on the number of threads: the same dam break on 1 and on 2 rayon
//! threads ends bit for bit the same.

mod common;

use common::*;
use rainstain_pressure_dfsph::DfsphStats;

fn run_on(threads: usize) -> (Vec<(u64, [u32; 6])>, DfsphStats) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        // 16³ = 4096 particles: two of the error sums' 2048-slot chunks, and rayon splits.
        let mut app = dam_break(16);
        run_for(&mut app, 0.1);
        let stats = *app.world().resource::<DfsphStats>();
        (state_bits(&mut app), stats)
    })
}

#[test]
fn one_and_two_threads_give_the_same_bits() {
    let (one, s1) = run_on(1);
    let (two, s2) = run_on(2);
    assert!(s1.steps > 10);
    assert_eq!(s1, s2);
    assert_eq!(one.len(), 16 * 16 * 16);
    assert!(one == two, "positions or velocities differ");
}
