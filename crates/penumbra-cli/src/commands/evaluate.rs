//! `penumbra evaluate`: the numerical evaluation of Sec. VII (Tables III-VIII).

use std::path::Path;

use anyhow::{bail, Result};
use penumbra::evaluation::runs::{self, RowRuns, RunEvaluation, Settings, VariantKind};
use penumbra::evaluation::{self, ErrorRow};
use penumbra::interpolation::Options;
use penumbra::scene::Scene;
use penumbra::study::paper::Group;

use crate::args::EvaluateArgs;
use crate::output::AtomicDir;
use crate::suite::{self, Runs};
use crate::{interpolating, meshing, output};

/// Gain of the difference images (the paper's Fig. 18a).
const DIFFERENCE_GAIN: f64 = 20.0;

/// Whether `rel` (relative to the output directory) is a file `evaluate` writes.
fn owned(rel: &Path) -> bool {
    let name = rel.to_string_lossy();
    let table =
        |n: &str| (3..=8).any(|k| n == format!("table{k}.md") || n == format!("table{k}.csv"));
    table(&name)
        || matches!(name.as_ref(), "evaluation.json" | "images")
        || (rel.parent() == Some(Path::new("images"))
            && rel.extension().is_some_and(|e| e == "png"))
}

/// Mesh one scene and evaluate it (Table III and the variants of Tables
/// IV-VII), writing its images into `out` if `images`.
fn evaluate(
    scene: &Scene,
    options: &Options,
    settings: &Settings,
    out: &AtomicDir,
) -> Result<RunEvaluation> {
    let m = meshing::build(scene);
    meshing::check(scene, &m)?;
    let run = runs::evaluate_run(scene, &m, options, settings)?;
    if settings.keep_images {
        write_images(&run, out)?;
    }
    Ok(run)
}

/// The renders of every view and variant, and their differences from the
/// exact render times 20 (Figs. 18a, 18b, 19): `images/SCENE-VIEW-exact.png`,
/// `-interpolant.png`, `-difference-x20.png` for the interpolant of Table
/// III, `-SLUG.png` and `-SLUG-difference-x20.png` for the others.
fn write_images(run: &RunEvaluation, out: &AtomicDir) -> Result<()> {
    for (k, view) in run.views.iter().enumerate() {
        let stem = format!("images/{}-{view}", run.scene);
        let exposure = run.exposures[k];
        out.write(
            &format!("{stem}-exact.png"),
            &run.references[k].encode_png(exposure)?,
        )?;
        for (v, variant) in run.variants.iter().enumerate() {
            let slug = &variant.slug;
            out.write(
                &format!("{stem}-{slug}.png"),
                &variant.images[k].encode_png(exposure)?,
            )?;
            let diff = run.difference(v, k, DIFFERENCE_GAIN).expect("images kept");
            let mut png = Vec::new();
            diff.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)?;
            let name = match variant.kind {
                VariantKind::Full => format!("{stem}-difference-x20.png"),
                _ => format!("{stem}-{slug}-difference-x20.png"),
            };
            out.write(&name, &png)?;
        }
    }
    Ok(())
}

/// The Table III row of `runs` (their interpolant on the exact mesh).
fn row(label: &str, runs: &[RunEvaluation], paper: Option<[f64; 2]>) -> ErrorRow {
    let full: Vec<&runs::Variant> = runs.iter().map(|r| &r.variants[0]).collect();
    let n = full.len().max(1) as f64;
    let views: Vec<f64> = full.iter().flat_map(|v| v.eps_is.iter().copied()).collect();
    ErrorRow {
        label: label.to_string(),
        runs: runs.len(),
        elements: full.iter().map(|v| v.elements as f64).sum::<f64>() / n,
        eps_os: full.iter().map(|v| v.eps_os).sum::<f64>() / n,
        eps_is: views.iter().sum::<f64>() / views.len().max(1) as f64,
        paper,
    }
}

/// The JSON record of one run: Table III's figures as before, every
/// variant with its statistics, the timings.
fn record(run: &RunEvaluation) -> serde_json::Value {
    let full = &run.variants[0];
    serde_json::json!({
        "scene": run.scene,
        "elements": full.elements,
        "eps_os": full.eps_os,
        "eps_is": run.views.iter().zip(&full.eps_is).zip(&run.exposures)
            .map(|((view, e), x)| serde_json::json!({"view": view, "eps_is": e, "exposure": x}))
            .collect::<Vec<_>>(),
        "t_m_s": run.t_m, "t_bp_s": run.t_bp,
        "t_ss_s": run.timings.structured_sampling, "t_tri_s": run.timings.triangulation,
        "t_int_s": run.timings.interpolants, "t_tot_s": run.t_tot(),
        "irradiance_scale": run.irradiance_scale,
        "variants": run.variants,
    })
}

/// Refuse argument combinations `evaluate` cannot run.
fn check_args(args: &EvaluateArgs) -> Result<()> {
    args.runs.check()?;
    if args.width == 0 || args.height == 0 || args.width > 16384 || args.height > 16384 {
        bail!("--width and --height must be between 1 and 16384");
    }
    if args.points == 0 {
        bail!("--points must be positive");
    }
    if args.interpolant.area_tol.is_some() || args.interpolant.linear_tol.is_some() {
        bail!("evaluate runs the paper's tolerances (--area-tol 0.01 and 0.09, --linear-tol 0.001 and 0.008) for Tables IV-VII: leave --area-tol and --linear-tol out");
    }
    Ok(())
}

/// A row of Table III being built: its label, its runs and the paper's group.
type Evaluated<'a> = (String, Vec<RunEvaluation>, Option<&'a Group>);

/// Evaluate the paper's suite (`--suite paper`, every group's runs, with a
/// progress bar) or one scene (`--scene`, its images kept).
fn evaluate_all<'a>(
    runs: &'a Runs,
    options: &Options,
    settings: &mut Settings,
    out: &AtomicDir,
) -> Result<Vec<Evaluated<'a>>> {
    Ok(match runs {
        Runs::Paper(groups) => {
            let evaluated = suite::each_run(groups, "evaluate", |scene| {
                evaluate(scene, options, settings, out)
            })?;
            (groups.iter().zip(evaluated))
                .map(|(g, runs)| (g.label.to_string(), runs, Some(g)))
                .collect()
        }
        Runs::One(scene) => {
            settings.keep_images = true;
            let run = evaluate(scene, options, settings, out)?;
            vec![(scene.name().to_string(), vec![run], None)]
        }
    })
}

pub fn run(args: &EvaluateArgs) -> Result<()> {
    check_args(args)?;
    let options = interpolating::options(&args.interpolant)?;
    let out = AtomicDir::create(&args.output, &owned)?;
    let mut settings = Settings {
        points: args.points,
        size: (args.width, args.height),
        keep_images: args.images,
        ..Settings::default()
    };
    let runs = args.runs.runs("evaluate")?;
    let evaluated = evaluate_all(&runs, &options, &mut settings, &out)?;
    let rows: Vec<ErrorRow> = evaluated
        .iter()
        .map(|(label, runs, g)| row(label, runs, g.map(|g| g.paper_errors)))
        .collect();
    let [md, csv] = evaluation::table3(&rows);
    out.write("table3.md", md.as_bytes())?;
    out.write("table3.csv", csv.as_bytes())?;
    let row_runs: Vec<RowRuns> = evaluated
        .iter()
        .map(|(label, runs, g)| RowRuns {
            label: label.clone(),
            runs,
            paper: *g,
        })
        .collect();
    let mut printed = md;
    for (stem, table) in runs::tables(&row_runs, &settings) {
        let md = table.markdown();
        out.write(&format!("{stem}.md"), md.as_bytes())?;
        out.write(&format!("{stem}.csv"), table.csv().as_bytes())?;
        printed.push('\n');
        printed.push_str(&md);
    }
    let records: Vec<serde_json::Value> = evaluated
        .iter()
        .flat_map(|(_, runs, _)| runs.iter().map(record))
        .collect();
    out.write(
        "evaluation.json",
        serde_json::to_string_pretty(&serde_json::json!({ "runs": records, "rows": rows }))?
            .as_bytes(),
    )?;
    out.commit()?;
    output::print(&printed)?;
    Ok(())
}
