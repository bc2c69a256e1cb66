//! `penumbra interpolate`: build the mesh and its interpolant, write their
//! files: the triangulation of every receiver (Fig. 10) and, with
//! `--linear-tol`, its sides' degrees (Sec. VI-A, Fig. 15).

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use penumbra::export::drawing::Drawing;
use penumbra::interpolation::{Interpolant, Options};
use penumbra::mesh::SceneMesh;
use penumbra::scene::Scene;
use penumbra::{evaluation, export};

use crate::args::InterpolateArgs;
use crate::{interpolating, meshing, output, scene_arg};

/// Sample points per face of `eps_os` in `stats.json` (Eq. 7).
const EPS_OS_POINTS: usize = 16;

/// Whether `rel` (relative to the output directory) is a file `interpolate` writes.
fn owned(rel: &Path) -> bool {
    output::is_receivers_output(
        rel,
        &["interpolant.glb", "interpolant.json", "stats.json"],
        &["triangulation", "degrees", "degrees-detail"],
    )
}

pub fn run(args: &InterpolateArgs) -> Result<()> {
    let options = interpolating::options(&args.interpolant)?;
    let scene = scene_arg::load(&args.scene)?;
    meshing::single_light(&scene, "interpolate")?;
    let out = output::AtomicDir::create(&args.output, &owned)?;
    let start = Instant::now();
    let (m, reduction) = interpolating::mesh_for(&scene, &args.interpolant);
    let options = interpolating::for_scene(&options, &args.interpolant, &scene);
    let (i, timings, bound) = interpolating::build_reporting(&scene, &m, &options);
    let t_total = start.elapsed().as_secs_f64();
    let drawings = drawings(&scene, &m, &i, &options);
    output::write_drawings(&out, &drawings, args.png)?;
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
    value["options"] = options_json(&options, args);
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
    // The bounded build (--max-error): what it chose and what it could not resolve.
    value["bound"] = serde_json::to_value(bound)?;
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
        "{}: {} elements, {} nodes on {} receivers, eps_os {:.3e} in {:.3} s; wrote {}/{{interpolant.glb, interpolant.json, stats.json}} and {} drawings in triangulation/{}",
        scene.name(),
        stats.elements,
        stats.nodes,
        m.receivers.len(),
        error.eps_os,
        t_total,
        args.output.display(),
        if args.png { "SVG and PNG" } else { "SVG" },
        if options.degree_selection.is_some() {
            ", degrees/, degrees-detail/"
        } else {
            ""
        }
    );
    meshing::check(&scene, &m)
}

/// The drawings of an interpolant: every receiver's triangulation (Fig. 10)
/// and, with degree selection, its sides' degrees (Sec. VI-A, Fig. 15) and a
/// detail of them on the receiver with the most faces.
fn drawings(
    scene: &Scene,
    m: &SceneMesh,
    i: &Interpolant,
    options: &Options,
) -> Vec<(String, Drawing)> {
    let mut drawings = Vec::new();
    for (rm, ri) in m.receivers.iter().zip(&i.receivers) {
        let name = |dir: &str| format!("{dir}/receiver-{:04}", rm.receiver.polygon);
        drawings.push((
            name("triangulation"),
            export::interpolant::triangulation_drawing(scene, rm, ri),
        ));
        // Degree selection (Sec. VI-A, Fig. 15): linear sides red, quadratic green.
        if options.degree_selection.is_some() {
            drawings.push((
                name("degrees"),
                export::interpolant::degree_drawing(scene, rm, ri, export::View::Whole),
            ));
        }
    }
    // And a detail of the receiver with the most faces (the first of them).
    let detail = (0..m.receivers.len())
        .rev()
        .max_by_key(|&k| m.receivers[k].faces.len());
    if let (Some(k), Some(_)) = (detail, options.degree_selection) {
        let (rm, ri) = (&m.receivers[k], &i.receivers[k]);
        let view = export::View::Detail(export::detail_window(rm));
        drawings.push((
            format!("degrees-detail/receiver-{:04}", rm.receiver.polygon),
            export::interpolant::degree_drawing(scene, rm, ri, view),
        ));
    }
    drawings
}

/// The options the interpolant was built with, for `stats.json`.
fn options_json(options: &Options, args: &InterpolateArgs) -> serde_json::Value {
    serde_json::json!({
        "degree": options.degree,
        "eps": options.subdivision.map(|s| s.eps),
        "max_passes": options.subdivision.map(|s| s.max_passes),
        "structured": options.structured,
        "singular": options.singular,
        "structured_tol": options.structured_tol,
        "area_tol": args.interpolant.area_tol,
        "linear_tol": args.interpolant.linear_tol,
        "linear_tol_absolute": options.degree_selection.map(|d| d.linear_tol),
        "max_error": options.max_error,
    })
}
