//! `penumbra`: exact soft shadows from polygonal area lights, on the command line.

mod args;
mod commands;
mod describe;
mod interpolating;
mod meshing;
mod output;
mod progress;
mod scene_arg;
mod suite;
mod view;

use clap::Parser;

/// The mesher allocates many small vectors (clipped polygons, loops, event
/// lists) on every thread at once; mimalloc's per-thread heaps serve them
/// much faster than the system allocator (README, Scale).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    let cli = args::Cli::parse();
    if let Err(err) = commands::run(cli) {
        eprintln!("error: {err:#}");
        std::process::exit(1);
    }
}
