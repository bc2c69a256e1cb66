//! `penumbra mesh`: build the discontinuity mesh and write its files.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use penumbra::export;

use crate::args::MeshArgs;
use crate::{meshing, output, scene_arg};

/// Whether `rel` (relative to the output directory) is a file `mesh` writes.
fn owned(rel: &Path) -> bool {
    output::is_receiver_output(rel, &["mesh.glb", "mesh.json", "stats.json"], "receivers")
}

pub fn run(args: &MeshArgs) -> Result<()> {
    let scene = scene_arg::load(&args.scene)?;
    // Everything is written into a temporary directory, moved into place at the end.
    let out = output::AtomicDir::create(&args.output, &owned)?;
    let dir = &args.output;
    let start = Instant::now();
    let m = meshing::build(&scene);
    let t_total = start.elapsed().as_secs_f64();
    for rm in &m.receivers {
        out.write(
            &format!("receivers/receiver-{:04}.svg", rm.receiver.polygon),
            export::receiver_svg(&scene, rm).as_bytes(),
        )?;
    }
    out.write("mesh.glb", &export::scene_glb(&scene, &m))?;
    out.write(
        "mesh.json",
        serde_json::to_string(&export::mesh_json(&scene, &m))?.as_bytes(),
    )?;
    let stats = export::mesh_stats(&scene, &m);
    let mut value = serde_json::to_value(&stats)?;
    value["t_total_s"] = serde_json::json!(t_total);
    out.write(
        "stats.json",
        serde_json::to_string_pretty(&value)?.as_bytes(),
    )?;
    out.commit()?;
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
