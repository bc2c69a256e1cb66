//! `penumbra tradeoff`: the interpolant's size against its error over a
//! sweep of the area and linear tolerances (Secs. V-B.1, VI-A, VII).

use std::path::Path;

use anyhow::{anyhow, bail, Result};
use penumbra::evaluation::tradeoff::{self, Settings};
use penumbra::interpolation::Options;
use penumbra::plot;

use crate::args::TradeoffArgs;
use crate::{meshing, output, progress, scene_arg};

/// The files `tradeoff` writes.
const FILES: [&str; 4] = [
    "tradeoff.json",
    "tradeoff.csv",
    "tradeoff.svg",
    "tradeoff.png",
];

/// Size of the plots in pixels.
const PLOT_SIZE: (u32, u32) = (1100, 460);

fn owned(rel: &Path) -> bool {
    FILES.iter().any(|f| rel == Path::new(f))
}

/// A comma-separated list of tolerances, each checked by `ok`.
fn tolerances(flag: &str, text: &str, ok: fn(f64) -> bool, what: &str) -> Result<Vec<f64>> {
    text.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            let v: f64 = s
                .parse()
                .map_err(|_| anyhow!("{flag}: {s:?} is not a number"))?;
            if !ok(v) {
                bail!("{flag} must be {what}, got {v}");
            }
            Ok(v)
        })
        .collect()
}

fn area_ok(t: f64) -> bool {
    t > 0.0 && t < 1.0
}

fn linear_ok(t: f64) -> bool {
    t > 0.0 && t.is_finite()
}

/// The sweep the arguments ask for, checked.
fn settings(args: &TradeoffArgs) -> Result<Settings> {
    if args.width == 0 || args.height == 0 || args.width > 16384 || args.height > 16384 {
        bail!("--width and --height must be between 1 and 16384");
    }
    if args.points == 0 {
        bail!("--points must be at least 1");
    }
    let area = "in (0, 1) (a share of the largest penumbral face's area)";
    let linear = "positive and finite (a share of the scene's largest unoccluded irradiance)";
    let combined = args
        .combined
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|pair| {
            let (a, l) = pair
                .split_once(':')
                .ok_or_else(|| anyhow!("--combined: {pair:?} is not AREA:LINEAR"))?;
            let a = tolerances("--combined", a, area_ok, area)?;
            let l = tolerances("--combined", l, linear_ok, linear)?;
            match (a.as_slice(), l.as_slice()) {
                (&[a], &[l]) => Ok((a, l)),
                _ => bail!("--combined: {pair:?} is not AREA:LINEAR"),
            }
        })
        .collect::<Result<_>>()?;
    Ok(Settings {
        area_tols: tolerances("--area-tols", &args.area_tols, area_ok, area)?,
        linear_tols: tolerances("--linear-tols", &args.linear_tols, linear_ok, linear)?,
        combined,
        points: args.points,
        size: (args.width, args.height),
    })
}

pub fn run(args: &TradeoffArgs) -> Result<()> {
    let settings = settings(args)?;
    let scene = scene_arg::load(&args.scene)?;
    meshing::single_light(&scene, "tradeoff")?;
    let out = output::AtomicDir::create(&args.output, &owned)?;
    let m = meshing::build(&scene);
    meshing::check(&scene, &m)?;
    let bar = progress::bar(settings.variants() as u64, "tradeoff");
    let t = tradeoff::sweep(&scene, &m, &Options::default(), &settings, &|_| bar.inc(1))
        .map_err(|e| anyhow!("{}: {e}", args.scene.scene))?;
    bar.finish_and_clear();
    out.write(
        "tradeoff.json",
        serde_json::to_string_pretty(&t)?.as_bytes(),
    )?;
    out.write("tradeoff.csv", t.csv().as_bytes())?;
    let (w, h) = PLOT_SIZE;
    out.write(
        "tradeoff.svg",
        plot::tradeoff_svg(&t, w, h)
            .map_err(|e| anyhow!(e))?
            .as_bytes(),
    )?;
    out.write(
        "tradeoff.png",
        &plot::tradeoff_png(&t, w, h).map_err(|e| anyhow!(e))?,
    )?;
    out.commit()?;
    for r in &t.rows {
        eprintln!(
            "{:>10} area {:>6} linear {:>7}: {:>7} nodes, {:>6} elements, eps_os {:.3e}, eps_is {:.3}",
            r.series.name(),
            r.area_tol.map_or("-".into(), |v| v.to_string()),
            r.linear_tol.map_or("-".into(), |v| v.to_string()),
            r.nodes,
            r.elements,
            r.eps_os,
            r.eps_is
        );
    }
    eprintln!(
        "{}: {} settings; wrote {}/{{{}}}",
        scene.name(),
        t.rows.len(),
        args.output.display(),
        FILES.join(", ")
    );
    Ok(())
}
