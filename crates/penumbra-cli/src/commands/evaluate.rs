//! `penumbra evaluate`: the numerical evaluation of Sec. VII (Table III).

use std::path::Path;

use anyhow::{bail, Result};
use penumbra::evaluation::{self, ErrorRow};
use penumbra::interpolation::Options;
use penumbra::scene::Scene;
use penumbra::study::paper::suite;

use crate::args::{EvaluateArgs, SceneArgs};
use crate::output::AtomicDir;
use crate::{interpolating, meshing, output, progress, scene_arg};

/// Gain of the difference images (the paper's Fig. 18a).
const DIFFERENCE_GAIN: f64 = 20.0;

/// Whether `rel` (relative to the output directory) is a file `evaluate` writes.
fn owned(rel: &Path) -> bool {
    let name = rel.to_string_lossy();
    matches!(
        name.as_ref(),
        "table3.md" | "table3.csv" | "evaluation.json" | "images"
    ) || (rel.parent() == Some(Path::new("images")) && rel.extension().is_some_and(|e| e == "png"))
}

/// One scene's evaluation: its row values and its JSON record.
struct Run {
    elements: usize,
    eps_os: f64,
    eps_is: Vec<f64>,
    record: serde_json::Value,
}

/// Mesh, interpolate and evaluate one scene at every view, writing its
/// images into `out` if `images`.
fn evaluate(
    scene: &Scene,
    options: &Options,
    args: &EvaluateArgs,
    out: &AtomicDir,
    images: bool,
) -> Result<Run> {
    let m = meshing::build(scene);
    meshing::check(scene, &m)?;
    let (i, timings) = interpolating::build(scene, &m, options);
    let os = evaluation::object_space(scene, &m, &i, args.points);
    let mut views = Vec::new();
    for view in scene.views() {
        let v = evaluation::image_space_view(scene, &m, &i, view, (args.width, args.height))?;
        if images {
            let stem = format!("images/{}-{}", scene.name(), v.view);
            out.write(
                &format!("{stem}-exact.png"),
                &v.reference.encode_png(v.exposure)?,
            )?;
            out.write(
                &format!("{stem}-interpolant.png"),
                &v.approximate.encode_png(v.exposure)?,
            )?;
            let diff = evaluation::difference_image(
                &v.reference,
                &v.approximate,
                v.exposure,
                DIFFERENCE_GAIN,
            )
            .expect("one camera, one size");
            let mut png = Vec::new();
            diff.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)?;
            out.write(&format!("{stem}-difference-x20.png"), &png)?;
        }
        views.push(v);
    }
    let elements = i.receivers.iter().map(|r| r.elements.len()).sum();
    let eps_is: Vec<f64> = views.iter().map(|v| v.eps_is).collect();
    let record = serde_json::json!({
        "scene": scene.name(),
        "elements": elements,
        "eps_os": os,
        "eps_is": views.iter().map(|v| serde_json::json!({"view": v.view, "eps_is": v.eps_is, "exposure": v.exposure})).collect::<Vec<_>>(),
        "t_m_s": m.t_mesh, "t_bp_s": m.t_backprojection,
        "t_ss_s": timings.structured_sampling, "t_tri_s": timings.triangulation, "t_int_s": timings.interpolants,
    });
    Ok(Run {
        elements,
        eps_os: os.eps_os,
        eps_is,
        record,
    })
}

/// The row averaging `runs`.
fn row(label: &str, runs: &[Run], paper: Option<[f64; 2]>) -> ErrorRow {
    let n = runs.len().max(1) as f64;
    let views: Vec<f64> = runs.iter().flat_map(|r| r.eps_is.iter().copied()).collect();
    ErrorRow {
        label: label.to_string(),
        runs: runs.len(),
        elements: runs.iter().map(|r| r.elements as f64).sum::<f64>() / n,
        eps_os: runs.iter().map(|r| r.eps_os).sum::<f64>() / n,
        eps_is: views.iter().sum::<f64>() / views.len().max(1) as f64,
        paper,
    }
}

pub fn run(args: &EvaluateArgs) -> Result<()> {
    if args.suite.is_some() && (args.light.is_some() || args.radiance.is_some()) {
        bail!("--light and --radiance apply with --scene, not with --suite paper (which uses the paper's light positions)");
    }
    if args.width == 0 || args.height == 0 || args.width > 16384 || args.height > 16384 {
        bail!("--width and --height must be between 1 and 16384");
    }
    if args.points == 0 {
        bail!("--points must be positive");
    }
    let options = interpolating::options(&args.interpolant)?;
    let out = AtomicDir::create(&args.output, &owned)?;
    let mut rows = Vec::new();
    let mut records = Vec::new();
    match (&args.suite, &args.scene) {
        (Some(_), _) => {
            let groups = suite();
            let bar = progress::bar(groups.iter().map(|g| g.runs.len() as u64).sum(), "evaluate");
            for g in groups {
                let mut runs = Vec::new();
                for (name, k) in &g.runs {
                    let scene = penumbra::scene::builtin::load(name, *k)?;
                    runs.push(evaluate(&scene, &options, args, &out, args.images)?);
                    bar.inc(1);
                }
                rows.push(row(g.label, &runs, Some(g.paper_errors)));
                records.extend(runs.into_iter().map(|r| r.record));
            }
            bar.finish_and_clear();
        }
        (None, Some(name)) => {
            let scene = scene_arg::load(&SceneArgs {
                scene: name.clone(),
                light: args.light.clone(),
                radiance: args.radiance,
            })?;
            let run = evaluate(&scene, &options, args, &out, true)?;
            rows.push(row(scene.name(), std::slice::from_ref(&run), None));
            records.push(run.record);
        }
        (None, None) => bail!("give --suite paper or --scene NAME"),
    }
    let [md, csv] = evaluation::table3(&rows);
    out.write("table3.md", md.as_bytes())?;
    out.write("table3.csv", csv.as_bytes())?;
    out.write(
        "evaluation.json",
        serde_json::to_string_pretty(&serde_json::json!({ "runs": records, "rows": rows }))?
            .as_bytes(),
    )?;
    out.commit()?;
    output::print(&md)?;
    Ok(())
}
