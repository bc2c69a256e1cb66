//! `penumbra interpolate`: build the mesh and its interpolant, write their files.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use penumbra::{evaluation, export};

use crate::args::InterpolateArgs;
use crate::{interpolating, meshing, output, scene_arg};

/// Sample points per face of `eps_os` in `stats.json` (Eq. 7).
const EPS_OS_POINTS: usize = 16;

/// Whether `rel` (relative to the output directory) is a file `interpolate` writes.
fn owned(rel: &Path) -> bool {
    output::is_receiver_output(
        rel,
        &["interpolant.glb", "interpolant.json", "stats.json"],
        "triangulation",
    )
}

pub fn run(args: &InterpolateArgs) -> Result<()> {
    let options = interpolating::options(&args.interpolant)?;
    let scene = scene_arg::load(&args.scene)?;
    let out = output::AtomicDir::create(&args.output, &owned)?;
    let start = Instant::now();
    let (m, reduction) = interpolating::mesh_for(&scene, &args.interpolant);
    let options = interpolating::for_scene(&options, &args.interpolant, &scene);
    let (i, timings) = interpolating::build(&scene, &m, &options);
    let t_total = start.elapsed().as_secs_f64();
    for (rm, ri) in m.receivers.iter().zip(&i.receivers) {
        out.write(
            &format!("triangulation/receiver-{:04}.svg", rm.receiver.polygon),
            export::interpolant::triangulation_svg(&scene, rm, ri).as_bytes(),
        )?;
    }
    out.write(
        "interpolant.glb",
        &export::interpolant::interpolant_glb(&scene, &m, &i),
    )?;
    out.write(
        "interpolant.json",
        serde_json::to_string(&export::interpolant::interpolant_json(&scene, &m, &i))?.as_bytes(),
    )?;
    let stats = export::interpolant::interpolant_stats(&scene, &m, &i);
    let error = evaluation::object_space(&scene, &m, &i, EPS_OS_POINTS);
    let mut value = serde_json::to_value(&stats)?;
    value["options"] = serde_json::json!({
        "degree": options.degree,
        "eps": options.subdivision.map(|s| s.eps),
        "max_passes": options.subdivision.map(|s| s.max_passes),
        "structured": options.structured,
        "singular": options.singular,
        "structured_tol": options.structured_tol,
        "area_tol": args.interpolant.area_tol,
        "linear_tol": args.interpolant.linear_tol,
        "linear_tol_absolute": options.degree_selection.map(|d| d.linear_tol),
    });
    // Mesh reduction (Sec. V-B.1): faces before and after, t_r.
    value["faces_before"] = serde_json::json!(reduction.as_ref().map_or_else(
        || m.receivers.iter().map(|r| r.faces.len()).sum(),
        |r| r.n_f
    ));
    value["faces_after"] =
        serde_json::json!(m.receivers.iter().map(|r| r.faces.len()).sum::<usize>());
    value["t_r_s"] = serde_json::json!(reduction.as_ref().map_or(0.0, |r| r.t_r));
    // Degree selection (Sec. VI-A): sides per degree.
    value["sides"] = serde_json::to_value(i.degree_stats())?;
    value["eps_os"] = serde_json::to_value(error)?;
    value["t_m_s"] = serde_json::json!(m.t_mesh);
    value["t_bp_s"] = serde_json::json!(m.t_backprojection);
    value["t_ss_s"] = serde_json::json!(timings.structured_sampling);
    value["t_tri_s"] = serde_json::json!(timings.triangulation);
    value["t_int_s"] = serde_json::json!(timings.interpolants);
    value["t_tot_s"] = serde_json::json!(t_total);
    out.write(
        "stats.json",
        serde_json::to_string_pretty(&value)?.as_bytes(),
    )?;
    out.commit()?;
    eprintln!(
        "{}: {} elements, {} nodes on {} receivers, eps_os {:.3e} in {:.3} s; wrote {}/{{interpolant.glb, interpolant.json, stats.json, triangulation/*.svg}}",
        scene.name(),
        stats.elements,
        stats.nodes,
        m.receivers.len(),
        error.eps_os,
        t_total,
        args.output.display()
    );
    meshing::check(&scene, &m)
}
