//! `penumbra fuzz`: the report adds up, findings are written as scene files,
//! the exit status says whether anything was found, bad arguments are
//! one-line errors.

mod common;

use common::{penumbra, temp_dir};

#[test]
fn a_short_run_reports_and_writes_its_findings() {
    let dir = temp_dir("fuzz-run");
    let out = dir.join("findings");
    let (code, stdout, stderr) = penumbra(&[
        "fuzz",
        "--cases",
        "12",
        "--seed",
        "5",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(!stderr.contains("panicked"), "{stderr}");
    let report: serde_json::Value = serde_json::from_str(&stdout).expect("JSON report");
    let n = |k: &str| report[k].as_u64().unwrap();
    let findings = report["findings"].as_array().unwrap();
    assert_eq!(n("cases"), 12);
    assert_eq!(
        n("clean_errors") + n("passed") + findings.len() as u64,
        12,
        "{report}"
    );
    assert_eq!(code != 0, !findings.is_empty(), "{stderr}");
    for f in findings {
        let name = format!(
            "{}-{}.json",
            f["kind"].as_str().unwrap(),
            f["seed"].as_u64().unwrap()
        );
        let text = std::fs::read_to_string(out.join(&name)).expect(&name);
        assert!(
            text.contains("\"polygons\"") || text.contains('{'),
            "{name}"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("findings.json")).unwrap()).unwrap();
    assert_eq!(summary["cases"], 12);
}

#[test]
fn check_gives_the_verdict_on_files() {
    let dir = temp_dir("fuzz-check");
    let good = dir.join("good.json");
    std::fs::write(
        &good,
        r#"{"polygons": [{"vertices": [[-3,0,-3],[-3,0,3],[3,0,3],[3,0,-3]]},
                         {"vertices": [[-0.4,1,-0.4],[-0.4,1,0.4],[0.4,1,0.4],[0.4,1,-0.4]]}],
            "light": {"vertices": [[-0.5,2,-0.5],[0.5,2,-0.5],[0.5,2,0.5],[-0.5,2,0.5]], "radiance": 1}}"#,
    )
    .unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"polygons": ["#).unwrap();
    let (code, stdout, stderr) = penumbra(&[
        "fuzz",
        "--check",
        good.to_str().unwrap(),
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 2, "{stdout}");
    assert!(lines[0].ends_with(": passed"), "{stdout}");
    assert!(lines[1].contains(": clean error: "), "{stdout}");
}

#[test]
fn bad_arguments_are_one_line_errors() {
    let dir = temp_dir("fuzz-args");
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let under_file = file.join("out");
    for (args, needle) in [
        (vec!["fuzz", "--seconds=-1"], "--seconds"),
        (vec!["fuzz", "--cases", "0"], "--cases"),
        (
            vec!["fuzz", "--cases", "1", "--time-limit", "0"],
            "--time-limit",
        ),
        (
            vec![
                "fuzz",
                "--cases",
                "1",
                "--out",
                under_file.to_str().unwrap(),
            ],
            "cannot create",
        ),
        (
            vec!["fuzz", "--check", "/nonexistent/x.json"],
            "cannot read",
        ),
    ] {
        let (code, stdout, stderr) = penumbra(&args);
        assert_ne!(code, 0, "{args:?}");
        assert!(stdout.is_empty(), "{args:?}: {stdout}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}
