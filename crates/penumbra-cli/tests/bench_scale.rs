//! `penumbra bench scale`: a report per size from child processes, the
//! fitted exponents, the plot, and clean errors for bad arguments.

mod common;

use common::{penumbra, temp_dir};

#[test]
fn scale_reports_every_size_with_exponents_and_a_plot() {
    let plot = temp_dir("bench-scale").join("scale.svg");
    let plot_arg = plot.display().to_string();
    let (code, out, err) = penumbra(&[
        "bench", "scale", "--family", "tables", "--sizes", "1,2", "--json", "--plot", &plot_arg,
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"));
    assert_eq!(v["family"], "tables");
    let rows = v["rows"].as_array().expect("rows");
    let names: Vec<&str> = rows.iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["tables-1", "tables-2"]);
    let polygons: Vec<u64> = rows
        .iter()
        .map(|r| r["polygons"].as_u64().unwrap())
        .collect();
    assert_eq!(polygons, [38, 146]);
    for r in rows {
        let name = &r["name"];
        assert!(r["faces"].as_u64().unwrap() > 0, "{name}: no faces");
        assert_eq!(r["meshing_failures"], 0, "{name}");
        let (t_m, t_bp) = (r["t_m_s"].as_f64().unwrap(), r["t_bp_s"].as_f64().unwrap());
        assert!(t_m > 0.0 && t_bp > 0.0, "{name}: {t_m} {t_bp}");
        let total = r["t_total_s"].as_f64().unwrap();
        assert!(
            (total - (t_m + t_bp)).abs() <= 1e-9 * total,
            "{name}: {total}"
        );
        // Present, a number or null (no /proc).
        assert!(r["cpu_over_wall"].is_f64() || r["cpu_over_wall"].is_null());
        assert!(r["peak_memory_bytes"].is_u64() || r["peak_memory_bytes"].is_null());
        if cfg!(target_os = "linux") {
            assert!(r["peak_memory_bytes"].as_u64().unwrap() > 0, "{name}");
            let ratio = r["cpu_over_wall"].as_f64().unwrap();
            assert!((0.0..=64.0).contains(&ratio), "{name}: cpu/wall {ratio}");
        }
    }
    // Two sizes with times: both exponents are fitted.
    for key in ["exponent_vs_polygons", "exponent_vs_faces"] {
        assert!(
            v[key].as_f64().is_some_and(f64::is_finite),
            "{key}: {}",
            v[key]
        );
    }
    let svg = std::fs::read_to_string(&plot).expect("the plot is written");
    assert!(svg.starts_with("<svg") && svg.contains("peak memory"));
}

/// A clean failure: non-zero exit, no panic, nothing on standard output, one
/// line on standard error containing every `needle`.
fn fails_with(args: &[&str], needles: &[&str]) {
    let (code, stdout, stderr) = penumbra(args);
    assert_ne!(code, 0, "{args:?} should fail; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    assert!(stdout.is_empty(), "{args:?} printed output: {stdout}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{args:?}: '{n}' missing from: {stderr}");
    }
}

#[test]
fn bad_arguments_name_the_parameter() {
    let scale = |extra: &[&'static str]| [&["bench", "scale"], extra].concat();
    fails_with(
        &scale(&["--family", "cubes"]),
        &["--family", "cubes", "tables, clutter, sphere"],
    );
    fails_with(&scale(&["--sizes", "1,0"]), &["--sizes", "size 0"]);
    fails_with(&scale(&["--sizes", ""]), &["--sizes", "at least one size"]);
    fails_with(
        &scale(&["--sizes", ",,"]),
        &["--sizes", "at least one size"],
    );
    fails_with(&scale(&["--sizes", "1,two"]), &["--sizes", "'two'"]);
    fails_with(&scale(&["--runs", "0"]), &["--runs"]);
    fails_with(
        &scale(&["--plot", "scale.pdf"]),
        &["--plot", ".svg or .png"],
    );
    fails_with(
        &scale(&["--plot", "/nonexistent-dir/scale.svg"]),
        &["scale.svg", "does not exist"],
    );
    // A size beyond the family's limit fails in the child, reported in one line.
    fails_with(
        &scale(&["--family", "sphere", "--sizes", "70000", "--json"]),
        &["sphere-70000", "1 to 60000"],
    );
}
