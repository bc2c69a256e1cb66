//! The commands on scenes with several lights: repeatable `--light`, the
//! JSON `"lights"` list, per-light results that add up, the overlays `mesh`
//! writes, `verify`, and clear refusals where a command handles one light.

mod common;

use common::{channel_difference, penumbra, temp_dir};

fn json(args: &[&str]) -> serde_json::Value {
    let (code, stdout, stderr) = penumbra(args);
    assert_eq!(code, 0, "{args:?}: {stderr}");
    serde_json::from_str(&stdout).unwrap()
}

const AT: &str = "1.5,0,1.2";

#[test]
fn repeated_light_positions_add_up() {
    let irradiance = |lights: &[&str], method: &str| {
        let mut args = vec!["irradiance", "--scene", "simple-desk", "--at", AT, "--json"];
        for l in lights {
            args.extend(["--light", l]);
        }
        args.extend(["--method", method]);
        json(&args)
    };
    let both = irradiance(&["0", "4"], "exact");
    let a = irradiance(&["0"], "exact")["irradiance"].as_f64().unwrap();
    let b = irradiance(&["4"], "exact")["irradiance"].as_f64().unwrap();
    let total = both["irradiance"].as_f64().unwrap();
    assert!(a > 0.0 && b > 0.0);
    assert!(
        (total - (a + b)).abs() <= 1e-12 * total,
        "{total} vs {a} + {b}"
    );
    let lights = both["lights"].as_array().unwrap();
    assert_eq!(lights.len(), 2);
    assert_eq!(lights[1]["irradiance"].as_f64().unwrap(), b);
    assert!(lights[0]["backprojection"].is_array());
    // Through the meshes: the same total.
    let mesh = irradiance(&["0", "4"], "mesh")["irradiance"]
        .as_f64()
        .unwrap();
    assert!((mesh - total).abs() <= 1e-9 * total, "{mesh} vs {total}");
    // Monte Carlo: within 4 standard errors of the total.
    let mc = irradiance(&["0", "4"], "montecarlo");
    let (mean, se) = (
        mc["irradiance"].as_f64().unwrap(),
        mc["stderr"].as_f64().unwrap(),
    );
    assert!(
        (mean - total).abs() <= 4.0 * se.max(1e-12 * total),
        "{mean} +- {se} vs {total}"
    );
}

/// Two lights in a JSON file: a square and an L (non-convex) over a floor
/// with a box.
fn two_light_scene(dir: &std::path::Path) -> String {
    let path = dir.join("two.json");
    std::fs::write(
        &path,
        r#"{"polygons": [
            {"vertices": [[-3,0,-3],[-3,0,3],[3,0,3],[3,0,-3]], "name": "floor"},
            {"vertices": [[-0.5,0.6,-0.5],[0.5,0.6,-0.5],[0.5,0.6,0.5],[-0.5,0.6,0.5]], "name": "table"}
           ],
           "lights": [
            {"vertices": [[-1.2,2,-0.2],[-0.8,2,-0.2],[-0.8,2,0.2],[-1.2,2,0.2]], "radiance": 3},
            {"vertices": [[0.6,2,-0.4],[1.2,2,-0.4],[1.2,2,0],[0.9,2,0],[0.9,2,0.4],[0.6,2,0.4]], "radiance": 2}
           ]}"#,
    )
    .unwrap();
    path.display().to_string()
}

#[test]
fn mesh_writes_overlays_and_verify_passes() {
    let dir = temp_dir("lights-mesh");
    let scene = two_light_scene(&dir);
    let out = dir.join("out");
    let (code, _, stderr) = penumbra(&["mesh", "--scene", &scene, "-o", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let overlay: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("overlay.json")).unwrap()).unwrap();
    // The L is split in two: three lights from two emitters.
    let lights = overlay["lights"].as_array().unwrap();
    assert_eq!(lights.len(), 3);
    assert_eq!(lights[2]["emitter"], 1);
    let overlays = overlay["overlays"].as_array().unwrap();
    let floor = overlays.iter().find(|o| o["polygon"] == 0).unwrap();
    assert_eq!(floor["lights"].as_array().unwrap().len(), 3);
    let edges = floor["edges"].as_array().unwrap();
    assert!(
        edges.iter().any(|e| e["artefact"] == true),
        "the L's cut casts artefact edges"
    );
    assert!(out.join("overlay/receiver-0000.svg").exists());
    let glb = std::fs::read(out.join("mesh.glb")).unwrap();
    assert_eq!(&glb[..4], b"glTF");
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stats.json")).unwrap()).unwrap();
    assert_eq!(stats["lights"].as_array().unwrap().len(), 3);
    let v = json(&["verify", "--scene", &scene, "--json", "--samples", "4000"]);
    assert_eq!(v["passed"], true, "{v}");
    assert!(v["artefact_edges"].as_u64().unwrap() > 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn render_through_the_meshes_matches_exact() {
    let dir = temp_dir("lights-render");
    let scene = two_light_scene(&dir);
    let (exact, mesh) = (dir.join("exact.png"), dir.join("mesh.png"));
    for (method, path) in [("exact", &exact), ("mesh", &mesh)] {
        let (code, _, stderr) = penumbra(&[
            "render",
            "--scene",
            &scene,
            "--method",
            method,
            "--width",
            "64",
            "--height",
            "48",
            "--exposure",
            "1",
            "-o",
            path.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{stderr}");
    }
    let (worst, lit) = channel_difference(&exact, &mesh, 20);
    assert!(worst <= 1, "pixels differ by {worst}");
    assert!(lit, "the image is lit");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn one_light_commands_refuse_several_lights_clearly() {
    let dir = temp_dir("lights-refuse");
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let plot = dir.join("line.svg");
    let plot = plot.to_str().unwrap();
    for args in [
        vec![
            "interpolate",
            "--scene",
            "simple-desk",
            "--light",
            "0",
            "--light",
            "4",
            "-o",
            out,
        ],
        vec![
            "mesh",
            "--scene",
            "simple-desk",
            "--light",
            "0",
            "--light",
            "4",
            "--area-tol",
            "0.1",
            "-o",
            out,
        ],
        vec![
            "plot-line",
            "--scene",
            "simple-desk",
            "--light",
            "0",
            "--light",
            "4",
            "--from",
            "0,0,0",
            "--to",
            "1,0,0",
            "-o",
            plot,
        ],
    ] {
        let (code, _, stderr) = penumbra(&args);
        assert_ne!(code, 0, "{args:?}");
        assert!(
            stderr.contains("works with one light") && stderr.contains("has 2"),
            "{stderr}"
        );
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    }
    let scene = two_light_scene(&dir);
    let (code, _, stderr) = penumbra(&[
        "irradiance",
        "--scene",
        &scene,
        "--at",
        AT,
        "--light",
        "0,2,0;1,2,0;1,2,1",
        "--light",
        "0,2.5,0;1,2.5,0;1,2.5,1",
        "--radiance",
        "1",
        "--radiance",
        "2",
        "--radiance",
        "3",
    ]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("--radiance is given 3 times for 2 --light"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
