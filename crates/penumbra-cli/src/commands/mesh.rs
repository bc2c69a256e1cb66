//! `penumbra mesh`: build the discontinuity mesh and write its files.

use std::time::Instant;

use anyhow::{Context, Result};
use penumbra::export;

use crate::args::MeshArgs;
use crate::{meshing, output, scene_arg};

pub fn run(args: &MeshArgs) -> Result<()> {
    let scene = scene_arg::load(&args.scene)?;
    let dir = &args.output;
    let svg_dir = dir.join("receivers");
    std::fs::create_dir_all(&svg_dir)
        .with_context(|| format!("{}: cannot create the output directory", svg_dir.display()))?;
    let start = Instant::now();
    let m = meshing::build(&scene);
    let t_total = start.elapsed().as_secs_f64();
    for rm in &m.receivers {
        let path = svg_dir.join(format!("receiver-{:04}.svg", rm.receiver.polygon));
        output::write_atomic(&path, export::receiver_svg(&scene, rm).as_bytes())?;
    }
    output::write_atomic(&dir.join("mesh.glb"), &export::scene_glb(&scene, &m))?;
    output::write_atomic(
        &dir.join("mesh.json"),
        serde_json::to_string(&export::mesh_json(&scene, &m))?.as_bytes(),
    )?;
    let stats = export::mesh_stats(&scene, &m);
    let mut value = serde_json::to_value(&stats)?;
    value["t_total_s"] = serde_json::json!(t_total);
    output::write_atomic(
        &dir.join("stats.json"),
        serde_json::to_string_pretty(&value)?.as_bytes(),
    )?;
    eprintln!(
        "{}: {} faces, {} edges, {} vertices on {} receivers in {:.3} s; wrote {}/{{mesh.glb, mesh.json, stats.json, receivers/*.svg}}",
        scene.name(),
        stats.faces,
        stats.edges,
        stats.vertices,
        m.receivers.len(),
        t_total,
        dir.display()
    );
    meshing::check(&scene, &m)
}
