//! Embedding rainstain in a host application, as a game engine would.
//!
//! The host owns `App::new()` and its loop. It adds its own systems to `Update`, adds
//! `RainstainPlugins` with the rain emitter replaced by its own shower-head emitter
//! (`RainstainPlugins.build().disable::<RainEmitterPlugin>().add(ShowerHeadPlugin)`), a block
//! wall built from a mesh and a ground plane, and runs one simulation step per frame through
//! `app.add_systems(Update, rainstain::run_sim_step)` and `app.update()`. After the loop it reads
//! the block's dirt volume and the dirt ledger back.
//!
//! The code is in `rainstain_examples::embed` so that `tests/embed.rs` runs the same thing.
//!
//! ```text
//! cargo run --release -p rainstain_examples --example embed_host_app [frames]
//! ```

use rainstain_examples::embed::run_embedded;

fn main() {
    let frames: u64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("frames: a whole number"))
        .unwrap_or(600);
    let summary = run_embedded(frames);
    print!("{summary}");
    if let Err(e) = summary.ledger.check(1e-6) {
        eprintln!("{e}");
        std::process::exit(1);
    }
    if let Some(e) = summary.error {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
