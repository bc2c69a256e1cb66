//! `penumbra`: exact soft shadows from polygonal area lights, on the command line.

mod args;
mod commands;
mod interpolating;
mod meshing;
mod output;
mod progress;
mod scene_arg;

use clap::Parser;

fn main() {
    let cli = args::Cli::parse();
    if let Err(err) = commands::run(cli) {
        eprintln!("error: {err:#}");
        std::process::exit(1);
    }
}
