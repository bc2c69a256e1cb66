//! Every kind of bad input gets a one-line error naming the file, line, polygon
//! or parameter and the problem, a non-zero exit status, no panic, and no output.

mod common;

use common::{penumbra, temp_dir};

use std::process::Command;

fn write(name: &str, file: &str, text: &str) -> String {
    let path = temp_dir(name).join(file);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// Assert a clean failure whose single-line message contains every `needle`.
fn fails_with(args: &[&str], needles: &[&str]) {
    let (code, stdout, stderr) = penumbra(args);
    assert_ne!(code, 0, "{args:?} should fail; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    assert!(stdout.is_empty(), "{args:?} printed output: {stdout}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "{args:?}: one line expected: {stderr}"
    );
    for n in needles {
        assert!(stderr.contains(n), "{args:?}: '{n}' missing from: {stderr}");
    }
}

const LIGHT: &str = r#""light": {"vertices": [[-0.5,-0.5,1],[-0.5,0.5,1],[0.5,0.5,1],[0.5,-0.5,1]], "radiance": 1.0}"#;
const FLOOR: &str = r#"{"vertices": [[-5,-5,0],[5,-5,0],[5,5,0],[-5,5,0]], "name": "floor"}"#;

fn scene_with_polygon(name: &str, polygon: &str) -> String {
    write(
        name,
        "scene.json",
        &format!(r#"{{"polygons": [{FLOOR}, {polygon}], {LIGHT}}}"#),
    )
}

fn scene_with_light(name: &str, light: &str) -> String {
    write(
        name,
        "scene.json",
        &format!(r#"{{"polygons": [{FLOOR}], "light": {light}}}"#),
    )
}

fn irradiance_at_origin(scene: &str) -> Vec<String> {
    ["irradiance", "--scene", scene, "--at", "0,0,0"]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

fn fails_scene(scene: &str, needles: &[&str]) {
    let args = irradiance_at_origin(scene);
    fails_with(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        needles,
    );
}

#[test]
fn unreadable_and_malformed_files() {
    fails_scene(
        "/nonexistent/scene.json",
        &["/nonexistent/scene.json", "cannot read"],
    );
    let bad = write(
        "malformed",
        "scene.json",
        "{\"polygons\": [\n  {\"vertices\": [[0,0,0],}\n]}",
    );
    fails_scene(&bad, &[&bad, "invalid scene JSON", "line 2"]);
    let typo = write(
        "typo",
        "scene.json",
        &format!(r#"{{"polygons": [{FLOOR}], "ligth": {{}}}}"#),
    );
    fails_scene(&typo, &[&typo, "unknown field `ligth`"]);
    let obj = write(
        "malformed-obj",
        "scene.obj",
        "v 0 0 0\nv 1 0 0\nv 1 x 0\nf 1 2 3\n",
    );
    fails_scene(&obj, &[&obj, "line 3"]);
    let obj = write(
        "missing-vertex",
        "scene.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n",
    );
    fails_scene(&obj, &[&obj, "line 4", "vertex 9"]);
    let obj = write(
        "nan-obj",
        "scene.obj",
        "v 0 0 0\nv 1 0 nan\nv 1 1 0\nf 1 2 3\n",
    );
    fails_scene(&obj, &[&obj, "line 2"]);
    let obj = write(
        "huge-obj",
        "scene.obj",
        "v 0 0 0\nv 1 0 -1e308\nv 1 1 0\nf 1 2 3\n",
    );
    fails_scene(
        &obj,
        &[
            &obj,
            "line 2",
            "'-1e308' exceeds the limit |coordinate| <= 1e30",
        ],
    );
    let unknown = write("unknown-ext", "scene.txt", "hello");
    fails_scene(&unknown, &[&unknown, "unknown scene file type"]);
}

#[test]
fn invalid_polygons_are_named() {
    let cases = [
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[1,0,1]], "name": "thin"}"#,
            "2 distinct vertices",
        ),
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[2,0,1]], "name": "thin"}"#,
            "zero area",
        ),
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[1,1,1.1],[0,1,1]], "name": "thin"}"#,
            "not planar",
        ),
        (
            r#"{"vertices": [[0,0,1],[1,1,1],[1,0,1],[0,1,1]], "name": "thin"}"#,
            "self-intersecting",
        ),
        (
            // A vertex snapped onto a non-adjacent edge, in a rotated plane
            // (fuzz regression `touching-itself-refused-*`): rounding in the
            // polygon's frame moves it off the edge for the exact test.
            r#"{"vertices": [[0.6391900043147074,-0.8263718547429311,0.4044078338421408],[-0.04368575052101055,-0.640415879188306,-0.9181280176995389],[0.5724623416520823,-0.815523171278499,0.3836780219116996],[0.6164274791535168,-0.8201733222244435,0.36032330545741814]], "name": "thin"}"#,
            "touches itself",
        ),
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[0,1,1e999]], "name": "thin"}"#,
            "invalid scene JSON",
        ),
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[0,1,1]], "name": "thin", "reflectance": 1.5}"#,
            "reflectance",
        ),
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[0,1,1e308]], "name": "thin"}"#,
            "vertex 2 has z = 1e308, beyond the limit |coordinate| <= 1e30",
        ),
    ];
    // Degenerate, non-planar and too bright polygons are repaired by
    // default (`repaired_polygons_warn`) and refused with --strict.
    let repairable = [
        "distinct vertices",
        "zero area",
        "not planar",
        "reflectance",
    ];
    for (k, (polygon, problem)) in cases.iter().enumerate() {
        let scene = scene_with_polygon(&format!("polygon-{k}"), polygon);
        let mut args = irradiance_at_origin(&scene);
        if repairable.iter().any(|r| problem.contains(r)) {
            args.push("--strict".into());
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        if problem.starts_with("invalid") {
            fails_with(&args, &[&scene, problem]);
        } else {
            fails_with(&args, &[&scene, "polygon 1 (\"thin\")", problem]);
        }
    }
}

#[test]
fn repaired_polygons_warn() {
    // Without --strict: one warning line per kind of repair, naming the
    // polygons (JSON) or the lines (OBJ), and the command runs.
    let cases = [
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[1,0,1]], "name": "thin"}"#,
            "dropped 1 degenerate polygon (fewer than three distinct vertices, or zero area): polygon 1",
        ),
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[1,1,1.1],[0,1,1]], "name": "bent"}"#,
            "split 1 non-planar polygon into triangles: polygon 1",
        ),
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[0,1,1]], "name": "bright", "reflectance": 1.5}"#,
            "clamped the reflectance of 1 polygon into [0, 1]: polygon 1",
        ),
    ];
    for (k, (polygon, warning)) in cases.iter().enumerate() {
        let scene = scene_with_polygon(&format!("repair-{k}"), polygon);
        let (code, stdout, stderr) = penumbra(&["irradiance", "--scene", &scene, "--at", "2,2,0"]);
        assert_eq!(code, 0, "{stderr}");
        assert!(stdout.contains("irradiance"), "{stdout}");
        let lines: Vec<&str> = stderr
            .lines()
            .filter(|l| l.starts_with("warning:"))
            .collect();
        assert_eq!(lines.len(), 1, "{stderr}");
        assert!(
            lines[0].contains(&scene) && lines[0].contains(warning),
            "{stderr}"
        );
    }
    // An OBJ with many degenerate faces names the first lines and counts the rest.
    let mut obj = String::from("v -5 -5 0\nv 5 -5 0\nv 5 5 0\nv -5 5 0\nf 1 2 3 4\n");
    for _ in 0..7 {
        obj.push_str("f 1 2 2\n");
    }
    let path = write("repair-obj", "scene.obj", &obj);
    let (code, _, stderr) = penumbra(&[
        "irradiance",
        "--scene",
        &path,
        "--at",
        "0,0,0",
        "--light",
        "-1,-1,2;-1,1,2;1,1,2;1,-1,2",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("dropped 7 degenerate polygons")
            && stderr.contains("line 6, line 7, line 8, line 9, line 10 and 2 more"),
        "{stderr}"
    );
    let (code, _, stderr) = penumbra(&[
        "irradiance",
        "--scene",
        &path,
        "--at",
        "0,0,0",
        "--light",
        "-1,-1,2;-1,1,2;1,1,2;1,-1,2",
        "--strict",
    ]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("line 6") && stderr.contains("distinct vertices"),
        "{stderr}"
    );
}

#[test]
fn invalid_lights() {
    let no_light = write(
        "no-light",
        "scene.json",
        &format!(r#"{{"polygons": [{FLOOR}]}}"#),
    );
    fails_scene(&no_light, &[&no_light, "light", "no \"light\""]);
    let cases = [
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[0,1,1],[1,1,1]], "radiance": 1}"#,
            "self-intersecting",
        ),
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[2,0,1]], "radiance": 1}"#,
            "zero area",
        ),
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[0,1,1]], "radiance": 0}"#,
            "radiance must be positive",
        ),
        (
            r#"{"vertices": [[0,0,1],[1,0,1],[0,1,1]], "radiance": -2}"#,
            "radiance must be positive",
        ),
    ];
    for (k, (light, problem)) in cases.iter().enumerate() {
        let scene = scene_with_light(&format!("light-{k}"), light);
        fails_scene(&scene, &[&scene, "light:", problem]);
    }
    let obj = write(
        "obj-no-light",
        "scene.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n",
    );
    fails_scene(&obj, &[&obj, "no light", "--light"]);
    let args = [
        "irradiance",
        "--scene",
        &obj,
        "--at",
        "0.5,0.2,0",
        "--light",
        "0,0,1;1,0",
    ];
    fails_with(&args, &["--light", "vertex 2"]);
}

#[test]
fn unknown_scene_light_index_and_view() {
    fails_with(
        &["irradiance", "--scene", "no-such-scene", "--at", "0,0,0"],
        &["no-such-scene", "penumbra scenes"],
    );
    fails_with(
        &[
            "irradiance",
            "--scene",
            "simple-desk",
            "--light",
            "12",
            "--at",
            "0,0,0",
        ],
        &["simple-desk", "12"],
    );
    fails_with(
        &[
            "irradiance",
            "--scene",
            "simple-desk",
            "--light",
            "two",
            "--at",
            "0,0,0",
        ],
        &["--light", "index"],
    );
    let out = temp_dir("view").join("x.png");
    let out = out.to_str().unwrap();
    fails_with(
        &[
            "render",
            "--scene",
            "cornell-box",
            "--view",
            "nope",
            "-o",
            out,
        ],
        &["no view named 'nope'"],
    );
    assert!(!std::path::Path::new(out).exists());
}

#[test]
fn query_point_off_every_polygon() {
    let scene = scene_with_polygon(
        "off",
        r#"{"vertices": [[0,0,2],[1,0,2],[0,1,2]], "name": "tri"}"#,
    );
    fails_with(
        &["irradiance", "--scene", &scene, "--at", "0,0,0.5"],
        &["lies on no polygon", "--normal"],
    );
    fails_with(
        &["irradiance", "--scene", &scene, "--at", "0,0"],
        &["--at", "three"],
    );
    fails_with(
        &[
            "irradiance",
            "--scene",
            &scene,
            "--at",
            "0,0,0",
            "--normal",
            "0,0,0",
        ],
        &["normal"],
    );
    let batch = write(
        "batch",
        "q.json",
        r#"{"queries": [{"point": [0,0,0]}, {"point": [0,0,0.5]}]}"#,
    );
    fails_with(
        &["irradiance", "--scene", &scene, "--points", &batch],
        &[&batch, "query 1", "lies on no polygon"],
    );
    // With a normal the same point is fine.
    let (code, stdout, _) = penumbra(&[
        "irradiance",
        "--scene",
        &scene,
        "--at",
        "0,0,0.5",
        "--normal",
        "0,0,1",
    ]);
    assert_eq!(code, 0);
    assert!(stdout.contains("irradiance"));
}

#[test]
fn unwritable_output_leaves_nothing() {
    let scene = scene_with_polygon(
        "out",
        r#"{"vertices": [[0,0,0.5],[1,0,0.5],[0,1,0.5]], "name": "tri"}"#,
    );
    fails_with(
        &[
            "render",
            "--scene",
            &scene,
            "--width",
            "8",
            "--height",
            "8",
            "-o",
            "/nonexistent/dir/out.png",
        ],
        &["/nonexistent/dir/out.png", "cannot write"],
    );
    // The target is a directory: refused before rendering; no temporary file remains.
    let dir = temp_dir("out-dir");
    let target = dir.join("taken.png");
    std::fs::create_dir_all(&target).unwrap();
    let t = target.to_str().unwrap();
    fails_with(
        &[
            "render", "--scene", &scene, "--width", "8", "--height", "8", "-o", t,
        ],
        &[t, "cannot write"],
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        leftovers.len(),
        1,
        "only the directory itself: {leftovers:?}"
    );
}

#[test]
fn a_numerical_failure_names_the_receiver_and_event_and_keeps_the_rest() {
    let dir = temp_dir("fault");
    let out = Command::new(env!("CARGO_BIN_EXE_penumbra"))
        .args([
            "mesh",
            "--scene",
            "simple-desk",
            "-o",
            dir.to_str().unwrap(),
        ])
        .env("PENUMBRA_FAULT_RECEIVER", "0")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_ne!(out.status.code(), Some(0));
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stderr.contains("receiver polygon 0: event EV")
            || stderr.contains("receiver polygon 0: event EEE"),
        "{stderr}"
    );
    // Every receiver still has its picture and the statistics are written.
    assert_eq!(
        std::fs::read_dir(dir.join("receivers")).unwrap().count(),
        73
    );
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("stats.json")).unwrap()).unwrap();
    assert!(stats["faces"].as_u64().unwrap() > 73);
}

#[test]
fn study_and_plot_line_report_numerical_failures() {
    let dir = temp_dir("fault-study");
    let cases: [Vec<String>; 2] = [
        [
            "study",
            "--scene",
            "simple-desk",
            "-o",
            dir.to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec(),
        [
            "plot-line",
            "--scene",
            "simple-desk",
            "--from",
            "0.5,0,0.9",
            "--to",
            "1,0,0.9",
            "-o",
            dir.join("p.png").to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec(),
    ];
    for args in cases {
        let out = Command::new(env!("CARGO_BIN_EXE_penumbra"))
            .args(&args)
            .env("PENUMBRA_FAULT_RECEIVER", "0")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_ne!(out.status.code(), Some(0), "{args:?}");
        assert!(
            !stderr.contains("panicked") && stderr.contains("receiver polygon 0"),
            "{args:?}: {stderr}"
        );
    }
    assert!(!dir.join("p.png").exists(), "no plot after a failure");
    // A bad view is found before anything is written.
    let svg = dir.join("q.svg");
    let (code, _, err) = penumbra(&[
        "plot-line",
        "--scene",
        "simple-desk",
        "--from",
        "0.5,0,0.9",
        "--to",
        "1,0,0.9",
        "-o",
        svg.to_str().unwrap(),
        "--render",
        dir.join("r.png").to_str().unwrap(),
        "--view",
        "nosuch",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("no view named 'nosuch'"), "{err}");
    assert!(!svg.exists());
}

#[test]
fn plot_line_segment_leaving_a_non_convex_receiver() {
    // An L-shaped floor: both ends on it, the middle outside the notch.
    let scene = write(
        "l-floor",
        "scene.json",
        r#"{"polygons": [{"vertices": [[0,0,0],[2,0,0],[2,1,0],[1,1,0],[1,2,0],[0,2,0]], "name": "L"}],
            "light": {"vertices": [[0,0,3],[0,1,3],[1,1,3],[1,0,3]], "radiance": 1}}"#,
    );
    let out = temp_dir("l-floor").join("p.png");
    fails_with(
        &[
            "plot-line",
            "--scene",
            &scene,
            "--from",
            "1.8,0.5,0",
            "--to",
            "0.5,1.8,0",
            "-o",
            out.to_str().unwrap(),
        ],
        &["leaves polygon 0 (\"L\")"],
    );
    assert!(!out.exists());
}

#[test]
fn verify_json_agrees_with_the_exit_status_after_a_meshing_failure() {
    let out = Command::new(env!("CARGO_BIN_EXE_penumbra"))
        .args([
            "verify",
            "--scene",
            "simple-desk",
            "--samples",
            "2000",
            "--json",
        ])
        .env("PENUMBRA_FAULT_RECEIVER", "0")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_ne!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["passed"], false, "{v}");
    let failures = v["meshing_failures"].as_array().unwrap();
    assert!(!failures.is_empty(), "{v}");
    for f in failures {
        assert_eq!(f["receiver"], 0, "{f}");
        assert!(f["message"].as_str().unwrap().contains("injected"), "{f}");
    }
    // The injected failure is in the first event traced: it is named.
    assert!(failures.iter().any(|f| f["event"]["kind"].is_string()
        && f["family"]
            .as_str()
            .is_some_and(|s| s.starts_with("EV") || s.starts_with("EEE"))));
}

#[test]
fn invalid_cameras_are_named_and_write_nothing() {
    let views = [
        (
            r#"{"name": "flat", "eye": [0,0,5], "target": [0,0,0], "fov_y_deg": 0}"#,
            "fov_y_deg",
        ),
        (
            r#"{"name": "wide", "eye": [0,0,5], "target": [0,0,0], "fov_y_deg": 180}"#,
            "fov_y_deg",
        ),
        (
            r#"{"name": "blind", "eye": [0,0,5], "target": [0,0,5]}"#,
            "same point",
        ),
        (
            r#"{"name": "rolled", "eye": [0,0,5], "target": [0,0,0], "up": [0,0,2]}"#,
            "parallel",
        ),
    ];
    for (k, (view, problem)) in views.iter().enumerate() {
        let dir = temp_dir(&format!("camera-{k}"));
        let scene = dir.join("scene.json");
        std::fs::write(
            &scene,
            format!(r#"{{"polygons": [{FLOOR}], {LIGHT}, "views": [{view}]}}"#),
        )
        .unwrap();
        let s = scene.to_str().unwrap();
        let name = view.split('"').nth(3).unwrap();
        let out = dir.join("out.png");
        let o = out.to_str().unwrap();
        let quoted = format!("view '{name}'");
        let render = ["render", "--scene", s, "--width", "8", "--height", "8"];
        // Named, and as the scene's default view.
        for extra in [&["--view", name, "-o", o][..], &["-o", o][..]] {
            let args: Vec<&str> = render.iter().chain(extra).copied().collect();
            fails_with(&args, &[s, &quoted, problem]);
        }
        let plot = dir.join("p.png");
        fails_with(
            &[
                "plot-line",
                "--scene",
                s,
                "--from",
                "-1,-1,0",
                "--to",
                "1,-1,0",
                "--samples",
                "20",
                "-o",
                plot.to_str().unwrap(),
                "--render",
                o,
            ],
            &[s, &quoted, problem],
        );
        assert!(
            !out.exists() && !plot.exists(),
            "{view}: an output was written"
        );
    }
    // A camera file: the file is named.
    let dir = temp_dir("camera-file");
    let camera = dir.join("camera.json");
    std::fs::write(
        &camera,
        r#"{"eye": [0,5,0], "target": [0,0,0], "up": [0,-1,0]}"#,
    )
    .unwrap();
    let out = dir.join("out.png");
    fails_with(
        &[
            "render",
            "--scene",
            "cornell-box",
            "--camera",
            camera.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ],
        &[camera.to_str().unwrap(), "up", "parallel"],
    );
    assert!(!out.exists());
}

#[test]
fn huge_and_tiny_normals_give_the_unit_normals_result() {
    let run = |normal: &str| {
        let (code, out, err) = penumbra(&[
            "irradiance",
            "--scene",
            "simple-desk",
            "--light",
            "4",
            "--at",
            "0.3,0,0.6",
            "--normal",
            normal,
            "--json",
        ]);
        assert_eq!(code, 0, "{normal}: {err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    let unit = run("0,1,0");
    assert!(unit["irradiance"].as_f64().unwrap() > 0.0, "{unit}");
    for normal in ["0,1e155,0", "0,1e-300,0", "0,1e308,0"] {
        let v = run(normal);
        assert_eq!(v["normal"], serde_json::json!([0.0, 1.0, 0.0]), "{normal}");
        assert_eq!(v["irradiance"], unit["irradiance"], "{normal}");
        assert_eq!(v["gradient"], unit["gradient"], "{normal}");
        assert_eq!(v["backprojection"], unit["backprojection"], "{normal}");
    }
    fails_with(
        &[
            "irradiance",
            "--scene",
            "simple-desk",
            "--at",
            "0.3,0,0.6",
            "--normal",
            "0,1e-310,0",
        ],
        &["normal", "subnormal"],
    );
}
