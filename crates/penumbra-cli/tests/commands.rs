//! The commands end to end: what they print and write.

mod common;

use common::{channel_difference, penumbra, temp_dir};

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

#[test]
fn scenes_lists_the_papers_polygon_counts() {
    let (code, out, _) = penumbra(&["scenes", "--json"]);
    assert_eq!(code, 0);
    let v = json(&out);
    let count = |name: &str| {
        v["scenes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["name"] == name)
            .unwrap()["polygons"]
            .as_u64()
            .unwrap()
    };
    assert_eq!(
        (
            count("simple-desk"),
            count("desk-drawers"),
            count("big-scene")
        ),
        (73, 145, 373)
    );
}

#[test]
fn verify_prints_the_invariants() {
    let (code, out, err) = penumbra(&[
        "verify",
        "--scene",
        "simple-desk",
        "--light",
        "3",
        "--samples",
        "2000",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    for key in [
        "purity",
        "samples",
        "excluded_near_edges",
        "spurious_edges",
        "coverage_min",
        "coverage_max",
        "exactness_max_rel",
        "faces",
        "meshing_failures",
        "passed",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["passed"], true);
    assert_eq!(v["meshing_failures"], serde_json::json!([]));
    assert!(v["purity"].as_f64().unwrap() >= 0.999);
}

#[test]
fn mesh_writes_its_files() {
    let dir = temp_dir("mesh");
    let d = dir.to_str().unwrap();
    let (code, _, err) = penumbra(&["mesh", "--scene", "cornell-box", "-o", d]);
    assert_eq!(code, 0, "{err}");
    let stats = json(&std::fs::read_to_string(dir.join("stats.json")).unwrap());
    assert!(stats["faces"].as_u64().unwrap() > 16);
    assert!(stats["t_m_s"].as_f64().is_some() && stats["t_bp_s"].as_f64().is_some());
    assert!(
        stats["events"]["EV(source vertex, edge)"]["kept"]
            .as_u64()
            .unwrap()
            > 0
    );
    let mesh = json(&std::fs::read_to_string(dir.join("mesh.json")).unwrap());
    assert_eq!(mesh["receivers"].as_array().unwrap().len(), 16);
    let svgs = std::fs::read_dir(dir.join("receivers")).unwrap().count();
    assert_eq!(svgs, 16);
    let glb = std::fs::read(dir.join("mesh.glb")).unwrap();
    assert_eq!(&glb[0..4], b"glTF");
    // A file where the directory should be: a clean error.
    let file = dir.join("stats.json");
    let (code, _, err) = penumbra(&[
        "mesh",
        "--scene",
        "cornell-box",
        "-o",
        file.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("cannot create the output directory") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn render_through_the_mesh_equals_exact() {
    let dir = temp_dir("render");
    let (exact, mesh) = (dir.join("exact.png"), dir.join("mesh.png"));
    for (method, path) in [("exact", &exact), ("mesh", &mesh)] {
        let (code, _, err) = penumbra(&[
            "render",
            "--scene",
            "desk-drawers",
            "--light",
            "5",
            "--view",
            "detail",
            "--width",
            "160",
            "--height",
            "120",
            "--exposure",
            "400",
            "--method",
            method,
            "-o",
            path.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
    }
    let (worst, lit) = channel_difference(&exact, &mesh, 50);
    assert!(worst <= 1, "largest channel difference {worst}");
    assert!(lit, "the image is not black");
}

#[test]
fn irradiance_through_the_mesh_equals_exact() {
    let args = |m: &str| {
        [
            "irradiance",
            "--scene",
            "big-scene",
            "--light",
            "2",
            "--at",
            "-0.2,0,0.9",
            "--json",
            "--method",
            m,
        ]
        .map(String::from)
    };
    let run = |m: &str| {
        let a = args(m);
        let (code, out, err) = penumbra(&a.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(code, 0, "{err}");
        json(&out)
    };
    let (e, m) = (run("exact"), run("mesh"));
    let (ee, me) = (
        e["irradiance"].as_f64().unwrap(),
        m["irradiance"].as_f64().unwrap(),
    );
    assert!(
        (ee - me).abs() <= 1e-12 * ee.abs().max(1e-12),
        "{ee} vs {me}"
    );
    assert_eq!(e["backprojection"], m["backprojection"]);
    assert_eq!(e["gradient"], m["gradient"]);
}

#[test]
fn bench_mesh_reports_times() {
    let (code, out, err) = penumbra(&[
        "bench",
        "mesh",
        "--scene",
        "simple-desk",
        "--runs",
        "1",
        "--points",
        "500",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    for key in ["t_m_s", "t_bp_s", "faces", "mesh_points_per_s"] {
        assert!(v[key].as_f64().is_some(), "missing {key}");
    }
    assert_eq!(v["polygons"], 73);
    assert_eq!(v["meshing_failures"], 0);
    for key in ["cpu_s", "cpu_over_wall", "peak_memory_bytes"] {
        // A number, or null without /proc.
        assert!(v[key].is_number() || v[key].is_null(), "{key}: {}", v[key]);
    }
    if cfg!(target_os = "linux") {
        assert!(v["peak_memory_bytes"].as_u64().unwrap() > 1 << 20);
        assert!(v["cpu_s"].as_f64().unwrap() >= 0.0);
        let ratio = v["cpu_over_wall"].as_f64().unwrap();
        assert!((0.0..=64.0).contains(&ratio), "cpu/wall {ratio}");
    }
}

#[test]
fn bench_mesh_with_several_lights_meshes_each() {
    // Each light is meshed on its own: two lights give the faces of both.
    let faces = |lights: &[&str]| {
        let mut args = vec!["bench", "mesh", "--scene", "simple-desk", "--runs", "1"];
        for l in lights {
            args.extend(["--light", l]);
        }
        args.extend(["--points", "200", "--json"]);
        let (code, out, err) = penumbra(&args);
        assert_eq!(code, 0, "{err}");
        let v = json(&out);
        assert_eq!(v["lights"], lights.len());
        assert_eq!(v["meshing_failures"], 0);
        v["faces"].as_u64().unwrap()
    };
    let (a, b) = (faces(&["0"]), faces(&["4"]));
    assert!(a > 0 && b > 0);
    assert_eq!(faces(&["0", "4"]), a + b);
}

#[test]
fn plot_line_draws_plots_and_a_render() {
    let dir = temp_dir("plot");
    let (png, svg, render) = (dir.join("p.png"), dir.join("p.svg"), dir.join("r.png"));
    let args = |out: &std::path::Path| {
        vec![
            "plot-line".to_string(),
            "--scene".into(),
            "desk-drawers".into(),
            "--light".into(),
            "4".into(),
            "--from".into(),
            "0.0,0,0.9".into(),
            "--to".into(),
            "1.4,0,0.9".into(),
            "--from".into(),
            "0.4,0,0.3".into(),
            "--to".into(),
            "0.4,0,1.4".into(),
            "--samples".into(),
            "120".into(),
            "-o".into(),
            out.to_str().unwrap().into(),
        ]
    };
    let mut a = args(&png);
    a.extend(["--render".to_string(), render.to_str().unwrap().to_string()]);
    let (code, _, err) = penumbra(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    let plot = image::open(&png).unwrap().to_rgb8();
    assert_eq!(plot.dimensions(), (900, 1100));
    // Both segments' colours are on the plot.
    assert!(
        plot.pixels().any(|p| p.0 == [31, 96, 196]) && plot.pixels().any(|p| p.0 == [214, 39, 40])
    );
    let r = image::open(&render).unwrap().to_rgb8();
    assert!(
        r.pixels().any(|p| p.0 == [255, 255, 255]),
        "the segments are drawn"
    );
    let a = args(&svg);
    let (code, _, err) = penumbra(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("irradiance E") && text.contains("d3E/ds3"));
    // A segment leaving its receiver is refused.
    let (code, _, err) = penumbra(&[
        "plot-line",
        "--scene",
        "desk-drawers",
        "--from",
        "0,0,0",
        "--to",
        "0,1,-2",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("lies on no polygon") || err.contains("one receiver"),
        "{err}"
    );
}
