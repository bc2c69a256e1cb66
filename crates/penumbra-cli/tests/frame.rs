//! World coordinates at the command line: a scene far from the origin takes
//! and prints world points and gives the results of the same scene near it.

mod common;

use common::{penumbra, temp_dir};

const SQUARE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/square.json");
const OFFSET: [f64; 3] = [1.0e6, -2.5e6, 7.0e5];

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

fn moved(p: [f64; 3]) -> [f64; 3] {
    [p[0] + OFFSET[0], p[1] + OFFSET[1], p[2] + OFFSET[2]]
}

fn arg(p: [f64; 3]) -> String {
    format!("{},{},{}", p[0], p[1], p[2])
}

/// scenes/square.json moved by OFFSET (vertices and views).
fn far_square(dir: &std::path::Path) -> String {
    let mut v = json(&std::fs::read_to_string(SQUARE).unwrap());
    let shift = |p: &mut serde_json::Value| {
        let q: Vec<f64> = p
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        *p = serde_json::json!(moved([q[0], q[1], q[2]]));
    };
    for poly in v["polygons"].as_array_mut().unwrap() {
        poly["vertices"]
            .as_array_mut()
            .unwrap()
            .iter_mut()
            .for_each(shift);
    }
    v["light"]["vertices"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .for_each(shift);
    for view in v["views"].as_array_mut().unwrap() {
        shift(&mut view["eye"]);
        shift(&mut view["target"]);
    }
    let path = dir.join("far-square.json");
    std::fs::write(&path, v.to_string()).unwrap();
    path.display().to_string()
}

fn irradiance(scene: &str, at: [f64; 3]) -> serde_json::Value {
    let (code, out, err) = penumbra(&["irradiance", "--scene", scene, "--at", &arg(at), "--json"]);
    assert_eq!(code, 0, "{err}");
    json(&out)
}

#[test]
fn irradiance_takes_and_prints_world_points() {
    let dir = temp_dir("frame-irradiance");
    let far = far_square(&dir);
    for p in [[0.8, 0.1, 0.0], [3.0, 3.0, 0.0], [0.1, 0.2, 1.0]] {
        let near = irradiance(SQUARE, p);
        let away = irradiance(&far, moved(p));
        let (e0, e1) = (
            near["irradiance"].as_f64().unwrap(),
            away["irradiance"].as_f64().unwrap(),
        );
        assert!(e0 > 0.0);
        assert!(
            (e1 - e0).abs() <= 1e-6 * e0,
            "at {p:?}: {e1} far, {e0} near"
        );
        assert_eq!(away["receiver"], near["receiver"]);
        let printed: Vec<f64> = away["point"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        for k in 0..3 {
            assert!(
                (printed[k] - moved(p)[k]).abs() < 1e-6,
                "printed point {printed:?}"
            );
        }
        // The backprojection's positions on the light are world positions too.
        let (l0, l1) = (
            &near["backprojection"][0]["positions"][0],
            &away["backprojection"][0]["positions"][0],
        );
        for k in 0..3 {
            let (a, b) = (l0[k].as_f64().unwrap(), l1[k].as_f64().unwrap());
            assert!(
                (b - (a + OFFSET[k])).abs() < 1e-6,
                "light position {l1} vs {l0}"
            );
        }
    }
    // Batch queries are world points as well.
    let queries = dir.join("queries.json");
    std::fs::write(
        &queries,
        serde_json::json!({"queries": [{"point": moved([0.8, 0.1, 0.0])}, {"point": moved([0.8, 0.1, 0.0]), "normal": [0, 0, 1]}]}).to_string(),
    )
    .unwrap();
    let (code, out, err) = penumbra(&[
        "irradiance",
        "--scene",
        &far,
        "--points",
        &queries.display().to_string(),
    ]);
    assert_eq!(code, 0, "{err}");
    let results = json(&out)["results"].as_array().unwrap().clone();
    let e0 = irradiance(SQUARE, [0.8, 0.1, 0.0])["irradiance"]
        .as_f64()
        .unwrap();
    assert!((results[0]["irradiance"].as_f64().unwrap() - e0).abs() <= 1e-6 * e0);
    assert_eq!(results[1]["irradiance"], results[0]["irradiance"]);
    // A point off the scene is named in world coordinates.
    let (code, _, err) = penumbra(&[
        "irradiance",
        "--scene",
        &far,
        "--at",
        &arg(moved([0.0, 0.0, 0.5])),
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("point (1000000, -2500000, 700000.5) lies on no polygon"),
        "{err}"
    );
}

#[test]
fn verify_mesh_plot_and_render_of_a_far_scene() {
    let dir = temp_dir("frame-commands");
    let far = far_square(&dir);
    let (code, out, err) = penumbra(&["verify", "--scene", &far, "--samples", "4000", "--json"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(json(&out)["passed"], true);
    let out_dir = dir.join("mesh");
    let (code, _, err) = penumbra(&[
        "mesh",
        "--scene",
        &far,
        "-o",
        &out_dir.display().to_string(),
    ]);
    assert_eq!(code, 0, "{err}");
    let mesh = json(&std::fs::read_to_string(out_dir.join("mesh.json")).unwrap());
    let v = &mesh["receivers"][0]["vertices"][0];
    assert!(
        (v[2].as_f64().unwrap() - OFFSET[2]).abs() < 1e-6,
        "mesh.json vertex {v}"
    );
    let plot = dir.join("plot.svg");
    let (code, _, err) = penumbra(&[
        "plot-line",
        "--scene",
        &far,
        "--from",
        &arg(moved([0.32, 0.0, 0.0])),
        "--to",
        &arg(moved([1.29, 0.0, 0.0])),
        "-o",
        &plot.display().to_string(),
    ]);
    assert_eq!(code, 0, "{err}");
    // The same camera, in world coordinates, sees the same image.
    let camera = |shift: bool| {
        let t = |p: [f64; 3]| if shift { moved(p) } else { p };
        let path = dir.join(format!("camera-{shift}.json"));
        std::fs::write(
            &path,
            serde_json::json!({"eye": t([0.5, -3.5, 3.0]), "target": t([0.3, 0.0, 0.0]), "up": [0, 0, 1]}).to_string(),
        )
        .unwrap();
        path.display().to_string()
    };
    let render = |scene: &str, shift: bool| {
        let png = dir.join(format!("render-{shift}.png"));
        let (code, _, err) = penumbra(&[
            "render",
            "--scene",
            scene,
            "--camera",
            &camera(shift),
            "--width",
            "48",
            "--height",
            "36",
            "--exposure",
            "1",
            "-o",
            &png.display().to_string(),
        ]);
        assert_eq!(code, 0, "{err}");
        image::open(&png).unwrap().to_rgb8()
    };
    let (a, b) = (render(SQUARE, false), render(&far, true));
    let differing = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 1))
        .count();
    assert!(differing <= 4, "{differing} pixels differ");
    assert!(
        a.pixels().any(|p| p.0[0] > 50),
        "the image shows something lit"
    );
}
