//! The `rainstain` command: run scenes, re-render results, benchmark.

mod allocator;
mod bench_cmd;
mod bench_scene_cmd;
mod render_cmd;
mod run_cmd;

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Parser, Subcommand};

/// Rain weathering for 3-D models: SPH rain that washes, carries and deposits dirt.
#[derive(Parser, Debug)]
#[command(name = "rainstain", version, about)]
struct Cli {
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Runs a scene (default: the built-in facade scene) and writes renders, meshes, stats.
    Run(run_cmd::RunArgs),
    /// Re-renders the results of a run from its saved dirt volumes.
    Render(render_cmd::RenderArgs),
    /// The benchmarks: dam break (JSON lines), SDF build, boundary methods.
    Bench(bench_cmd::BenchArgs),
    /// Lists the registered emitter and dirt model kinds with their defaults, as scene entries
    /// (`Name(field: default, ...)`).
    Kinds,
}

fn main() -> ExitCode {
    allocator::return_large_blocks_to_the_system();
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if n == 0 {
            eprintln!("error: --threads must be at least 1");
            return ExitCode::from(2);
        }
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
        {
            eprintln!("error: cannot start {n} threads: {e}");
            return ExitCode::from(2);
        }
    }
    let interrupt = Arc::new(AtomicBool::new(false));
    {
        let flag = interrupt.clone();
        // Ctrl-C / SIGTERM: finish the step, write the outputs so far, exit cleanly.
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed));
    }
    let result = match &cli.command {
        Command::Run(args) => run_cmd::run(args, interrupt),
        Command::Render(args) => render_cmd::run(args),
        Command::Bench(args) => bench_cmd::run(args),
        Command::Kinds => {
            print!("{}", rainstain::registry::Registry::standard().describe());
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
