//! A custom dirt model without touching the core: moss grows where water stays.
//!
//! `cargo run --release -p rainstain_examples --example moss`

fn main() {
    let r = rainstain_examples::moss::run_moss_scene(0.5);
    println!(
        "after {} steps: {:.3e} kg of moss, {:.3e} kg of it on the wet top face (books balance to {:.1e})",
        r.steps, r.moss_kg, r.moss_on_top_kg, r.conservation_error
    );
}
