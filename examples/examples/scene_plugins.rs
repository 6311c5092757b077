//! A scene file naming kinds a plugin registers: the sprinkler, the moss model and the CSV
//! output format.
//!
//! `cargo run --release -p rainstain_examples --example scene_plugins -- [SCENE] [--out DIR] [--set path=value]...`
//! (default scene: `examples/scenes/moss_sprinkler.ron`, default output folder:
//! `out/scene_plugins`).

use std::path::PathBuf;

use rainstain::run::{RunOptions, run_scene_with};
use rainstain_examples::registry::example_registry;

fn main() {
    let mut args = std::env::args().skip(1);
    let mut scene_path = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/moss_sprinkler.ron"
    ));
    let mut out = PathBuf::from("out/scene_plugins");
    let mut sets = Vec::new();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = args.next().map(PathBuf::from).unwrap_or(out),
            "--set" => sets.extend(args.next()),
            _ => scene_path = PathBuf::from(a),
        }
    }
    let registry = example_registry();
    for kind in registry.emitter_kinds() {
        println!(
            "emitter kind `{}`, defaults {}",
            kind.name, kind.defaults_ron
        );
    }
    for kind in registry.dirt_model_kinds() {
        println!(
            "dirt model kind `{}`, defaults {}",
            kind.name, kind.defaults_ron
        );
    }
    for kind in registry.output_format_kinds() {
        println!(
            "output format kind `{}`, defaults {}",
            kind.name, kind.defaults_ron
        );
    }
    // The scene names the registry's kinds, so it is read with the registry's table.
    let result = registry.read_scene(&scene_path).and_then(|mut scene| {
        for s in &sets {
            scene.apply_override(s)?;
        }
        Ok(scene)
    });
    let scene = match result {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let options = RunOptions {
        out_dir: out.clone(),
        ..Default::default()
    };
    match run_scene_with(&scene, &options, &registry) {
        Ok(stats) => {
            let moss = stats.dirt.get("moss");
            println!(
                "{} steps, {} drops, moss on the slab {:.3e} kg (books balance to {:.1e}); outputs in {}",
                stats.steps,
                stats.particles_emitted,
                moss.map_or(0.0, |m| m.on_surface),
                moss.map_or(f64::NAN, |m| m.conservation_error),
                out.display()
            );
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    }
}
