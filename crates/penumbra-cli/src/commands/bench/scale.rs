//! `penumbra bench scale`: how meshing time and memory grow with the size of
//! a generated scene family (`tables-K`, `clutter-N`, `sphere-N`).
//!
//! Each size is measured by `penumbra bench mesh --json` in a child process
//! of its own, so its peak memory is its own and no size warms the caches or
//! the allocator of the next. The growth exponent `k` of `time = c x^k`
//! (time = `t_m + t_bp`, `x` = polygons or faces) is fitted by least squares
//! on log-log axes.

use std::path::Path;
use std::process::{Command, Stdio};

use anyhow::{anyhow, bail, Context, Result};
use penumbra::plot::{self, ScalingPoint};
use penumbra::scene::builtin;
use serde::Serialize;

use crate::args::BenchScaleArgs;
use crate::output;

/// One measured size.
#[derive(Clone, Debug, Serialize)]
struct Row {
    name: String,
    polygons: u64,
    faces: u64,
    /// Median time of the event tracing and arrangement (s).
    t_m_s: f64,
    /// Median time of the faces' backprojections (s).
    t_bp_s: f64,
    /// `t_m_s + t_bp_s`: the time the exponents are fitted to.
    t_total_s: f64,
    /// CPU time over wall time of the meshing (all threads), if known.
    cpu_over_wall: Option<f64>,
    /// Peak resident memory of the child process (bytes), if known.
    peak_memory_bytes: Option<u64>,
    /// Receivers whose meshing failed: the mesh is incomplete, its time is
    /// not the meshing time, and the row is left out of the fits.
    meshing_failures: u64,
}

/// Run `penumbra bench scale`.
pub fn scale(args: &BenchScaleArgs) -> Result<()> {
    let family = family(&args.family)?;
    let sizes = parse_sizes(&args.sizes)?;
    if args.runs == 0 {
        bail!("--runs must be positive (got 0)");
    }
    let plot_svg = match &args.plot {
        Some(path) => Some(plot_format(path)?),
        None => None,
    };
    let exe =
        std::env::current_exe().context("bench scale: cannot find the penumbra executable")?;
    let mut rows = Vec::with_capacity(sizes.len());
    let mut threads = None;
    if !args.json {
        output::print(&format!(
            "{family}: meshing time and peak memory, {} run(s) per size, each size in its own process",
            args.runs
        ))?;
        output::print(&header())?;
    }
    for size in sizes {
        let (row, t) = measure(&exe, &format!("{family}-{size}"), args.runs)?;
        threads = t;
        if !args.json {
            output::print(&format_row(&row))?;
        }
        rows.push(row);
    }
    let complete = || rows.iter().filter(|r| r.meshing_failures == 0);
    let vs_polygons = fit_exponent(complete().map(|r| (r.polygons as f64, r.t_total_s)));
    let vs_faces = fit_exponent(complete().map(|r| (r.faces as f64, r.t_total_s)));
    if args.json {
        let v = serde_json::json!({
            "family": family, "runs": args.runs, "threads": threads, "rows": rows,
            "exponent_vs_polygons": vs_polygons, "exponent_vs_faces": vs_faces,
        });
        output::print(&serde_json::to_string_pretty(&v)?)?;
    } else {
        if rows.iter().any(|r| r.meshing_failures > 0) {
            output::print("* meshing failed on some receivers (see above): the mesh is incomplete; left out of the fits")?;
        }
        let threads = threads.map_or("?".into(), |t| t.to_string());
        output::print(&format!(
            "time = t_m + t_bp on {threads} threads; least squares on log-log: time ~ polygons^{}, time ~ faces^{}",
            exponent(vs_polygons),
            exponent(vs_faces)
        ))?;
    }
    if let (Some(path), Some(svg)) = (&args.plot, plot_svg) {
        write_plot(path, svg, family, &rows, vs_polygons)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// The family named by `--family`, as its name prefix.
fn family(name: &str) -> Result<&'static str> {
    let families = builtin::families();
    match families.iter().find(|(prefix, _)| *prefix == name) {
        Some((prefix, _)) => Ok(prefix),
        None => {
            let known: Vec<&str> = families.iter().map(|(p, _)| *p).collect();
            bail!(
                "--family: unknown family '{name}'; the families are {}",
                known.join(", ")
            )
        }
    }
}

/// The sizes of `--sizes`: a comma-separated list of positive whole numbers.
fn parse_sizes(text: &str) -> Result<Vec<usize>> {
    let items: Vec<&str> = text
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    if items.is_empty() {
        bail!("--sizes: give at least one size, as in --sizes 1,2,4,8");
    }
    items
        .iter()
        .map(|item| match item.parse::<usize>() {
            Ok(0) => bail!("--sizes: size 0 is not allowed; every size must be at least 1"),
            Ok(k) => Ok(k),
            Err(_) => {
                bail!("--sizes: '{item}' is not a whole number (expected a list like 1,2,4,8)")
            }
        })
        .collect()
}

/// Whether the plot is SVG (`true`) or PNG; fails on another extension or
/// a path that cannot be written.
fn plot_format(path: &Path) -> Result<bool> {
    let svg = match path.extension().and_then(|e| e.to_str()) {
        Some("svg") => true,
        Some("png") => false,
        _ => bail!(
            "--plot {}: the plot must be a .svg or .png file",
            path.display()
        ),
    };
    output::check_writable(path)?;
    Ok(svg)
}

/// Mesh scene `name` in a child `penumbra bench mesh --json` and read its
/// report: the row, and the number of threads the child meshed on.
fn measure(exe: &Path, name: &str, runs: usize) -> Result<(Row, Option<u64>)> {
    let runs = runs.to_string();
    let args = [
        "bench", "mesh", "--scene", name, "--runs", &runs, "--points", "1", "--json",
    ];
    let out = Command::new(exe)
        .args(args)
        .stdin(Stdio::null())
        .output()
        .with_context(|| format!("{name}: cannot run {}", exe.display()))?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        bail!(
            "{name}: `penumbra bench mesh` failed ({}): {}",
            out.status,
            child_message(&stderr)
        );
    }
    // Meshing failures of single receivers do not fail the child: pass them on.
    for line in stderr.lines() {
        eprintln!("{line}");
    }
    let v: serde_json::Value = serde_json::from_slice(&out.stdout)
        .with_context(|| format!("{name}: `penumbra bench mesh --json` printed no JSON"))?;
    let get = |key: &str| {
        v.get(key)
            .ok_or_else(|| anyhow!("{name}: `penumbra bench mesh --json` gave no '{key}'"))
    };
    let number = |key: &str| -> Result<f64> {
        get(key)?
            .as_f64()
            .ok_or_else(|| anyhow!("{name}: '{key}' is not a number"))
    };
    let count = |key: &str| -> Result<u64> {
        get(key)?
            .as_u64()
            .ok_or_else(|| anyhow!("{name}: '{key}' is not a count"))
    };
    let (t_m_s, t_bp_s) = (number("t_m_s")?, number("t_bp_s")?);
    let row = Row {
        name: name.to_string(),
        polygons: count("polygons")?,
        faces: count("faces")?,
        t_m_s,
        t_bp_s,
        t_total_s: t_m_s + t_bp_s,
        cpu_over_wall: get("cpu_over_wall")?.as_f64(),
        peak_memory_bytes: get("peak_memory_bytes")?.as_u64(),
        meshing_failures: count("meshing_failures")?,
    };
    Ok((row, v.get("threads").and_then(|t| t.as_u64())))
}

/// The one line that says why a child failed: a panic with its message,
/// else the allocator's "memory allocation of N bytes failed" (printed
/// before any backtrace), else its last `error: ` line, else its first line.
fn child_message(stderr: &str) -> String {
    let lines: Vec<&str> = stderr
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    if let Some(i) = lines.iter().position(|l| l.contains("panicked at")) {
        return format!("{} {}", lines[i], lines.get(i + 1).unwrap_or(&""));
    }
    if let Some(l) = lines.iter().find(|l| l.starts_with("memory allocation of")) {
        return l.to_string();
    }
    if let Some(e) = lines.iter().rev().find_map(|l| l.strip_prefix("error: ")) {
        return e.to_string();
    }
    lines.first().unwrap_or(&"no message").to_string()
}

/// The growth exponent `k` of `y = c x^k`: the least-squares slope of
/// `ln y` against `ln x` over the points with `x` and `y` positive and
/// finite; `None` unless at least two of them have different `x`.
pub(crate) fn fit_exponent(points: impl IntoIterator<Item = (f64, f64)>) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points
        .into_iter()
        .filter(|&(x, y)| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite())
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    let first = logs.first()?.0;
    if logs.iter().all(|p| p.0 == first) {
        return None;
    }
    let n = logs.len() as f64;
    let mx = logs.iter().map(|p| p.0).sum::<f64>() / n;
    let my = logs.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    Some(sxy / sxx)
}

/// An exponent with two decimals, or `n/a`.
fn exponent(k: Option<f64>) -> String {
    k.map_or("n/a".into(), |k| format!("{k:.2}"))
}

fn header() -> String {
    format!(
        "{:<14} {:>9} {:>9} {:>10} {:>10} {:>10} {:>9} {:>12}",
        "scene", "polygons", "faces", "t_m (s)", "t_bp (s)", "total (s)", "cpu/wall", "peak memory"
    )
}

fn format_row(r: &Row) -> String {
    let cpu = r.cpu_over_wall.map_or("n/a".into(), |c| format!("{c:.2}"));
    let mem = r.peak_memory_bytes.map_or("n/a".into(), |b| {
        format!("{:.1} MiB", b as f64 / (1024.0 * 1024.0))
    });
    let name = if r.meshing_failures > 0 {
        format!("{} *", r.name)
    } else {
        r.name.clone()
    };
    format!(
        "{:<14} {:>9} {:>9} {:>10.3} {:>10.3} {:>10.3} {:>9} {:>12}",
        name, r.polygons, r.faces, r.t_m_s, r.t_bp_s, r.t_total_s, cpu, mem
    )
}

/// Draw the log-log plot of `rows` and write it atomically.
fn write_plot(
    path: &Path,
    svg: bool,
    family: &str,
    rows: &[Row],
    vs_polygons: Option<f64>,
) -> Result<()> {
    let points: Vec<ScalingPoint> = rows
        .iter()
        .map(|r| ScalingPoint {
            polygons: r.polygons as f64,
            time_s: r.t_total_s,
            memory_bytes: r.peak_memory_bytes.map(|b| b as f64),
        })
        .collect();
    let title = format!(
        "{family}: meshing time (t_m + t_bp) ~ polygons^{}",
        exponent(vs_polygons)
    );
    let (width, height) = (1000, 460);
    let bytes = if svg {
        plot::scaling_svg(&title, &points, width, height).map(String::into_bytes)
    } else {
        plot::scaling_png(&title, &points, width, height)
    }
    .map_err(|e| anyhow!("drawing the plot: {e}"))?;
    output::write_atomic(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_recovers_the_exponent_of_a_power_law() {
        for k in [0.5, 1.0, 1.7, 2.3] {
            let points = [1.0, 3.0, 10.0, 38.0, 146.0, 5000.0].map(|x| (x, 0.02 * f64::powf(x, k)));
            let fitted = fit_exponent(points).unwrap();
            assert!((fitted - k).abs() < 1e-12, "{k}: {fitted}");
        }
    }

    #[test]
    fn fit_skips_non_positive_times_and_needs_two_sizes() {
        let points = [(10.0, 0.0), (20.0, 4.0), (40.0, 16.0), (80.0, -1.0)];
        assert!((fit_exponent(points).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(fit_exponent([(10.0, 1.0)]), None);
        assert_eq!(fit_exponent([(10.0, 1.0), (10.0, 3.0)]), None);
        assert_eq!(fit_exponent([(10.0, 0.0), (20.0, 0.0)]), None);
        assert_eq!(fit_exponent(std::iter::empty()), None);
    }

    #[test]
    fn fit_of_noisy_data_is_the_least_squares_slope() {
        // ln y = 1 + 2 ln x, then +e, -e, +e, -e: the slope of the fit of
        // (0, 1+e), (1, 3-e), (2, 5+e), (3, 7-e) is 2 - 2e / 5.
        let e = 0.1;
        let points = (0..4).map(|i| {
            let lx = i as f64;
            let ly = 1.0 + 2.0 * lx + if i % 2 == 0 { e } else { -e };
            (lx.exp(), ly.exp())
        });
        let fitted = fit_exponent(points).unwrap();
        assert!((fitted - (2.0 - 0.4 * e)).abs() < 1e-12, "{fitted}");
    }

    #[test]
    fn child_failures_are_told_in_one_line() {
        let oom = "memory allocation of 2315517952 bytes failed\nstack backtrace:\n   0: std::alloc::rust_oom\nnote: Some details are omitted\n";
        assert_eq!(
            child_message(oom),
            "memory allocation of 2315517952 bytes failed"
        );
        let panic =
            "\nthread 'main' panicked at src/x.rs:3:5:\nboom\nnote: run with `RUST_BACKTRACE=1`\n";
        assert_eq!(
            child_message(panic),
            "thread 'main' panicked at src/x.rs:3:5: boom"
        );
        let error = "error: tables-1: receiver 3 failed\nerror: 'tables-0': bad size\n";
        assert_eq!(child_message(error), "'tables-0': bad size");
        assert_eq!(child_message(""), "no message");
        // A meshing failure reported before running out of memory.
        let both = format!("error: sphere-9: receiver 7 failed\n{oom}");
        assert_eq!(
            child_message(&both),
            "memory allocation of 2315517952 bytes failed"
        );
    }

    #[test]
    fn sizes_and_families_are_checked() {
        assert_eq!(parse_sizes("1,2, 4,8").unwrap(), vec![1, 2, 4, 8]);
        assert_eq!(parse_sizes("3,").unwrap(), vec![3]);
        for (bad, needle) in [
            ("", "at least one"),
            (",", "at least one"),
            ("1,0", "size 0"),
            ("1,x", "'x'"),
            ("-2", "'-2'"),
        ] {
            let err = parse_sizes(bad).unwrap_err().to_string();
            assert!(
                err.starts_with("--sizes") && err.contains(needle),
                "{bad}: {err}"
            );
        }
        assert_eq!(family("sphere").unwrap(), "sphere");
        let err = family("cubes").unwrap_err().to_string();
        assert!(
            err.contains("--family") && err.contains("tables, clutter, sphere"),
            "{err}"
        );
    }
}
