//! One module per subcommand.

mod bench;
mod evaluate;
mod fuzz;
mod interpolate;
mod irradiance;
mod mesh;
mod plot_line;
mod render;
mod scenes;
mod study;
mod tradeoff;
mod verify;

use anyhow::Result;

use crate::args::{BenchCommand, Cli, Command};

/// Run the parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Scenes { json } => scenes::run(json),
        Command::Irradiance(args) => irradiance::run(&args),
        Command::Render(args) => render::run(&args),
        Command::Mesh(args) => mesh::run(&args),
        Command::Interpolate(args) => interpolate::run(&args),
        Command::Evaluate(args) => evaluate::run(&args),
        Command::Study(args) => study::run(&args),
        Command::Tradeoff(args) => tradeoff::run(&args),
        Command::PlotLine(args) => plot_line::run(&args),
        Command::Verify(args) => verify::run(&args),
        Command::Bench(BenchCommand::Irradiance(args)) => bench::irradiance(&args),
        Command::Bench(BenchCommand::Mesh(args)) => bench::mesh(&args),
        Command::Bench(BenchCommand::Interpolate(args)) => bench::interpolate(&args),
        Command::Bench(BenchCommand::Scale(args)) => bench::scale(&args),
        Command::Fuzz(args) => fuzz::run(&args),
        Command::View(args) => crate::view::run(&args),
    }
}
