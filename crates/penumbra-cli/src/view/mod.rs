//! `penumbra view`: a local web viewer of a scene, its discontinuity mesh
//! and the backprojection at any point (README, *Viewer*).
//!
//! The scene is meshed once (with a progress bar), then served on
//! 127.0.0.1: a page ([`assets`]) drawing it with three.js, and a JSON API
//! ([`api`]) that the page, and any other tool, queries. Moving the light
//! re-meshes in the background ([`server`]).

mod api;
mod assets;
mod server;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use anyhow::{Context, Result};

use crate::args::ViewArgs;
use crate::{meshing, scene_arg};

pub fn run(args: &ViewArgs) -> Result<()> {
    let source = scene_arg::describe(&args.scene)?;
    let scene = source.build(source.description.clone())?;
    meshing::single_light(&scene, "the viewer")?;
    // Bind before meshing, so that a port in use is reported at once.
    let (server, port) = server::bind(args.port)?;
    let mesh = meshing::build(&scene);
    let first = api::Snapshot::new(
        scene,
        mesh,
        0,
        source.light_position,
        source.light_positions,
    );
    let name = first.scene.name().to_string();
    let viewer = server::Viewer::new(source, port, first);
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst))
        .context("cannot install the Ctrl-C handler")?;
    let url = format!("http://127.0.0.1:{port}/");
    println!("penumbra view: {name} at {url} (Ctrl-C stops)");
    if args.open {
        if let Err(e) = std::process::Command::new("xdg-open").arg(&url).spawn() {
            eprintln!("warning: could not open a browser ({e}); open {url} yourself");
        }
    }
    server::serve(server, viewer, stop);
    eprintln!("penumbra view: stopped");
    Ok(())
}
