//! A custom emitter: a spiral sprinkler, with the SPH core alone.
//!
//! The emitter is a component (`SpiralSprinkler`) and a plugin (`SprinklerPlugin`) that adds
//! one system to `SimSet::Emit`; the system spawns drops through `ParticleSpawner`, which keeps
//! the particle ceiling and the counters right. The code is in `rainstain_examples::sprinkler`
//! so that `tests/sprinkler.rs` runs the same thing.
//!
//! ```text
//! cargo run --release -p rainstain_examples --example custom_emitter [steps]
//! ```

use rainstain_examples::sprinkler::run_sprinkler;

fn main() {
    let steps: u64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("steps: a whole number"))
        .unwrap_or(1000);
    let s = run_sprinkler(steps, 400.0, 100_000);
    println!(
        "{} steps ({:.3} s): the sprinkler spawned {} drops (the core counted {}), {} alive, {} \
         left the domain",
        s.steps,
        s.time_s,
        s.sprinkler_emitted,
        s.counted_emitted,
        s.positions.len(),
        s.left_domain
    );
    // Where the spray is: drops per quadrant around the sprinkler.
    let mut quadrants = [0usize; 4];
    for p in &s.positions {
        quadrants[(p.x >= 0.0) as usize + 2 * (p.z >= 0.0) as usize] += 1;
    }
    println!("drops by quadrant (-x-z, +x-z, -x+z, +x+z): {quadrants:?}");
}
