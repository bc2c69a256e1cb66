//! `penumbra tradeoff` and `--max-error`.

mod common;

use common::{assert_each_refused, penumbra, temp_dir};

#[test]
fn tradeoff_writes_its_files() {
    let dir = temp_dir("tradeoff");
    let (code, _, err) = penumbra(&[
        "tradeoff",
        "--scene",
        "simple-desk",
        "--area-tols",
        "0.01,0.09",
        "--linear-tols",
        "0.001,0.008",
        "--combined",
        "0.09:0.008",
        "--width",
        "64",
        "--height",
        "48",
        "--points",
        "4",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("tradeoff.json")).unwrap()).unwrap();
    let rows = json["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    assert_eq!(rows[0]["series"], "baseline");
    assert!(rows
        .iter()
        .all(|r| r["eps_os"].as_f64().is_some_and(f64::is_finite)));
    assert!(rows.iter().filter(|r| r["paper"] == true).count() == 5);
    let csv = std::fs::read_to_string(dir.join("tradeoff.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7);
    assert!(csv.starts_with("series,area_tol,linear_tol"));
    let svg = std::fs::read_to_string(dir.join("tradeoff.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("eps_os"));
    let png = std::fs::read(dir.join("tradeoff.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn bad_tradeoff_arguments_name_the_parameter() {
    let cases = [
        (vec!["--area-tols", "0.01,1.5"], "--area-tols"),
        (vec!["--area-tols", "x"], "--area-tols"),
        (vec!["--linear-tols", "-1"], "--linear-tols"),
        (vec!["--combined", "0.01"], "--combined"),
        (vec!["--combined", "0.01:inf"], "--combined"),
        (vec!["--width", "0"], "--width"),
        (vec!["--points", "0"], "--points"),
    ];
    assert_each_refused("tradeoff", "cornell-box", &cases, "tradeoff.json");
}

#[test]
fn bad_max_error_values_are_named_by_every_command() {
    let dir = temp_dir("max-error-bad");
    let out = dir.join("x.png");
    let (out, dir) = (out.to_str().unwrap(), dir.to_str().unwrap());
    for value in ["0", "-1e-4", "nan", "inf", "abc"] {
        for command in [
            vec!["interpolate", "--scene", "cornell-box", "-o", dir],
            vec![
                "render",
                "--scene",
                "cornell-box",
                "--method",
                "interpolant",
                "-o",
                out,
            ],
            vec![
                "irradiance",
                "--scene",
                "cornell-box",
                "--at",
                "100,0,100",
                "--method",
                "interpolant",
            ],
            vec![
                "bench",
                "interpolate",
                "--scene",
                "cornell-box",
                "--runs",
                "1",
            ],
        ] {
            let mut all = command.clone();
            all.extend(["--max-error", value]);
            let (code, _, err) = penumbra(&all);
            assert_ne!(code, 0, "{all:?}");
            assert!(
                err.contains("--max-error") && !err.contains("panicked"),
                "{all:?}: {err}"
            );
        }
    }
}

#[test]
fn max_error_builds_a_bounded_interpolant_and_reports_it() {
    let dir = temp_dir("max-error");
    let (code, _, err) = penumbra(&[
        "interpolate",
        "--scene",
        "cornell-box",
        "--max-error",
        "1e-4",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("bounded cornell-box: max error 1.000e-4"),
        "{err}"
    );
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("stats.json")).unwrap()).unwrap();
    // The object-space sample points of stats.json are within the bound.
    let max = stats["eps_os"]["max_error"].as_f64().unwrap();
    assert!(max <= 1e-4, "{max}");
    let (code, out, err) = penumbra(&[
        "irradiance",
        "--scene",
        "cornell-box",
        "--at",
        "278,0,280",
        "--method",
        "interpolant",
        "--max-error",
        "1e-4",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let exact_run = penumbra(&[
        "irradiance",
        "--scene",
        "cornell-box",
        "--at",
        "278,0,280",
        "--json",
    ]);
    let v = |s: &str| serde_json::from_str::<serde_json::Value>(s).unwrap();
    let (i, e) = (v(&out), v(&exact_run.1));
    let irr = |x: &serde_json::Value| {
        x["irradiance"]
            .as_f64()
            .or_else(|| x["results"][0]["irradiance"].as_f64())
            .unwrap()
    };
    assert!(
        (irr(&i) - irr(&e)).abs() <= 1e-4,
        "{} vs {}",
        irr(&i),
        irr(&e)
    );
}
