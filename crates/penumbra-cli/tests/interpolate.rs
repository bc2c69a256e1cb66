//! `penumbra interpolate`, `--method interpolant` and `bench interpolate` end to end.

mod common;

use common::{assert_each_refused, penumbra, temp_dir};

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

/// The JSON chunk of a GLB file.
fn glb_json(glb: &[u8]) -> serde_json::Value {
    assert_eq!(&glb[0..4], b"glTF");
    let len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    assert_eq!(&glb[16..20], b"JSON");
    json(std::str::from_utf8(&glb[20..20 + len]).unwrap().trim_end())
}

#[test]
fn interpolate_writes_its_files() {
    let dir = temp_dir("interpolate");
    let d = dir.to_str().unwrap();
    let (code, _, err) = penumbra(&["interpolate", "--scene", "cornell-box", "-o", d]);
    assert_eq!(code, 0, "{err}");
    let stats = json(&std::fs::read_to_string(dir.join("stats.json")).unwrap());
    let elements = stats["elements"].as_u64().unwrap();
    assert!(elements > 16, "{stats}");
    assert_eq!(stats["elements_by_degree"]["quadratic"], elements);
    for key in ["t_m_s", "t_bp_s", "t_tri_s", "t_int_s", "t_tot_s"] {
        assert!(stats[key].as_f64().unwrap() >= 0.0, "missing {key}");
    }
    let eps_os = stats["eps_os"]["eps_os"].as_f64().unwrap();
    assert!(eps_os > 0.0 && eps_os < 1.0, "eps_os {eps_os}");
    // Every element lists its six nodes and six values; every node with one
    // value has, in each element at it, that value.
    let file = json(&std::fs::read_to_string(dir.join("interpolant.json")).unwrap());
    let receivers = file["receivers"].as_array().unwrap();
    assert_eq!(receivers.len(), 16);
    let mut counted = 0;
    for r in receivers {
        let nodes = r["nodes"].as_array().unwrap();
        for e in r["elements"].as_array().unwrap() {
            let (ids, values) = (
                e["nodes"].as_array().unwrap(),
                e["values"].as_array().unwrap(),
            );
            assert_eq!((ids.len(), values.len()), (6, 6));
            for (id, v) in ids.iter().zip(values) {
                let node = &nodes[id.as_u64().unwrap() as usize];
                if let Some(single) = node["value"].as_f64() {
                    assert_eq!(single, v.as_f64().unwrap());
                }
            }
            counted += 1;
        }
    }
    assert_eq!(counted, elements);
    // Quadratic elements are drawn as four triangles each.
    let glb = glb_json(&std::fs::read(dir.join("interpolant.glb")).unwrap());
    assert_eq!(glb["accessors"][0]["count"], elements * 12);
    let svgs = std::fs::read_dir(dir.join("triangulation"))
        .unwrap()
        .count();
    assert_eq!(svgs, 16);
}

#[test]
fn subdivision_adds_nodes_and_linear_degree_is_honoured() {
    let dir = temp_dir("interpolate-eps");
    let d = dir.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["interpolate", "--scene", "simple-desk", "-o", d];
        args.extend(extra);
        let (code, _, err) = penumbra(&args);
        assert_eq!(code, 0, "{err}");
        json(&std::fs::read_to_string(dir.join("stats.json")).unwrap())
    };
    let plain = run(&["--degree", "linear", "--no-structured"]);
    assert_eq!(plain["added_nodes"], 0);
    assert_eq!(plain["elements_by_degree"]["linear"], plain["elements"]);
    let fine = run(&[
        "--degree",
        "linear",
        "--no-structured",
        "--eps",
        "0.01",
        "--max-passes",
        "3",
    ]);
    // Structured sampling adds nodes of its own (in light faces).
    let structured = run(&["--degree", "linear"]);
    assert!(structured["added_nodes"].as_u64().unwrap() > 0);
    assert!(structured["cells"].as_u64().unwrap() > 0);
    assert!(fine["added_nodes"].as_u64().unwrap() > 0);
    assert!(fine["elements"].as_u64() > plain["elements"].as_u64());
    assert!(
        fine["eps_os"]["eps_os"].as_f64() < plain["eps_os"]["eps_os"].as_f64(),
        "{} vs {}",
        fine["eps_os"],
        plain["eps_os"]
    );
}

#[test]
fn render_and_irradiance_through_the_interpolant_are_close_to_exact() {
    let dir = temp_dir("render-interpolant");
    let (exact, interp) = (dir.join("exact.png"), dir.join("interp.png"));
    for (method, path) in [("exact", &exact), ("interpolant", &interp)] {
        let (code, _, err) = penumbra(&[
            "render",
            "--scene",
            "simple-desk",
            "--width",
            "160",
            "--height",
            "120",
            "--method",
            method,
            "--eps",
            "0.01",
            "-o",
            path.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
    }
    let (a, b) = (
        image::open(&exact).unwrap().to_rgb8(),
        image::open(&interp).unwrap().to_rgb8(),
    );
    let diffs: Vec<i32> = a
        .pixels()
        .zip(b.pixels())
        .flat_map(|(p, q)| (0..3).map(move |c| (p[c] as i32 - q[c] as i32).abs()))
        .collect();
    let rms = (diffs.iter().map(|d| (d * d) as f64).sum::<f64>() / diffs.len() as f64).sqrt();
    // Eq. 8 with adaptive subdivision at 0.01 W/m^2: 0.8 at 640 x 480
    // (without it, the walls' large light faces miss their maxima: 10).
    assert!(rms < 2.0, "image-space error {rms}");
    assert!(a.pixels().any(|p| p[0] > 50), "the image is not black");
    let at = |method: &str| {
        let (code, out, err) = penumbra(&[
            "irradiance",
            "--scene",
            "simple-desk",
            "--at",
            "0.9,0,0.7",
            "--json",
            "--method",
            method,
        ]);
        assert_eq!(code, 0, "{err}");
        json(&out)
    };
    // A point in the penumbra of the desk (exact 6.87e-3; the interpolant
    // is off by 0.2% there).
    let (exact, interpolated) = (at("exact"), at("interpolant"));
    assert_eq!(exact["class"], "penumbra");
    let (e, i) = (
        exact["irradiance"].as_f64().unwrap(),
        interpolated["irradiance"].as_f64().unwrap(),
    );
    assert!(e > 0.0 && (e - i).abs() <= 1e-2 * e, "{e} vs {i}");
}

#[test]
fn bench_interpolate_reports_every_stage() {
    let (code, out, err) = penumbra(&[
        "bench",
        "interpolate",
        "--scene",
        "simple-desk",
        "--runs",
        "1",
        "--points",
        "1000",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    for key in [
        "t_m_s",
        "t_bp_s",
        "t_tri_s",
        "t_int_s",
        "t_tot_s",
        "elements",
        "nodes",
        "interp_points_per_s",
    ] {
        assert!(
            v[key].as_f64().is_some_and(|x| x > 0.0),
            "{key}: {}",
            v[key]
        );
    }
}

#[test]
fn bad_interpolant_arguments_name_the_parameter() {
    let cases = [
        (vec!["--eps", "-1"], "--eps"),
        (vec!["--eps", "nan"], "--eps"),
        (vec!["--max-passes", "99"], "--max-passes"),
        (vec!["--degree", "cubic"], "--degree"),
        (vec!["--area-tol", "0"], "--area-tol"),
        (vec!["--area-tol", "1.5"], "--area-tol"),
        (vec!["--linear-tol", "-0.1"], "--linear-tol"),
        (
            vec!["--linear-tol", "0.01", "--degree", "linear"],
            "--linear-tol",
        ),
        (vec!["--ss-tol", "2"], "--ss-tol"),
    ];
    assert_each_refused("interpolate", "cornell-box", &cases, "stats.json");
}

#[test]
fn evaluate_writes_table3_and_images() {
    let dir = temp_dir("evaluate");
    let d = dir.to_str().unwrap();
    let (code, out, err) = penumbra(&[
        "evaluate",
        "--scene",
        "cornell-box",
        "--width",
        "80",
        "--height",
        "60",
        "-o",
        d,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("| cornell-box | 1 |"), "{out}");
    let record = json(&std::fs::read_to_string(dir.join("evaluation.json")).unwrap());
    let views = record["runs"][0]["eps_is"].as_array().unwrap();
    assert_eq!(views.len(), 3);
    for v in views {
        let e = v["eps_is"].as_f64().unwrap();
        assert!((0.0..255.0).contains(&e), "{v}");
        let name = v["view"].as_str().unwrap();
        for kind in ["exact", "interpolant", "difference-x20"] {
            let png = dir.join(format!("images/cornell-box-{name}-{kind}.png"));
            let img = image::open(&png).unwrap();
            assert_eq!((img.width(), img.height()), (80, 60));
        }
    }
    let csv = std::fs::read_to_string(dir.join("table3.csv")).unwrap();
    assert_eq!(csv.lines().count(), 2);
    // Tables IV-VIII, each a header and the scene's row, and the images of
    // the reduced and degree-selected variants (Figs. 18b, 19).
    for k in 4..=8 {
        let csv = std::fs::read_to_string(dir.join(format!("table{k}.csv"))).unwrap();
        assert_eq!(csv.lines().count(), 2, "table{k}: {csv}");
        assert!(out.contains(&format!(
            "Table {}",
            ["IV", "V", "VI", "VII", "VIII"][k - 4]
        )));
    }
    let name = views[0]["view"].as_str().unwrap();
    for slug in ["reduced-0.09", "degrees-0.008"] {
        let png = dir.join(format!(
            "images/cornell-box-{name}-{slug}-difference-x20.png"
        ));
        assert!(image::open(&png).is_ok(), "{}", png.display());
    }
    let variants = record["runs"][0]["variants"].as_array().unwrap();
    assert_eq!(variants.len(), 5);
}

#[test]
fn reduction_and_degree_selection_are_recorded_and_keep_the_mesh_exact() {
    // interpolate --area-tol --linear-tol: fewer faces, linear sides, in
    // stats.json; irradiance --method mesh on the reduced mesh stays exact.
    let dir = temp_dir("interpolate-reduced");
    let d = dir.to_str().unwrap();
    let (code, _, err) = penumbra(&[
        "interpolate",
        "--scene",
        "simple-desk",
        "--area-tol",
        "0.09",
        "--linear-tol",
        "0.008",
        "-o",
        d,
    ]);
    assert_eq!(code, 0, "{err}");
    let stats = json(&std::fs::read_to_string(dir.join("stats.json")).unwrap());
    let (before, after) = (
        stats["faces_before"].as_u64().unwrap(),
        stats["faces_after"].as_u64().unwrap(),
    );
    assert!(after < before, "{before} -> {after}");
    assert!(stats["t_r_s"].as_f64().unwrap() > 0.0);
    let (n_eq, n_el) = (
        stats["sides"]["n_eq"].as_u64().unwrap(),
        stats["sides"]["n_el"].as_u64().unwrap(),
    );
    assert!(n_eq > 0 && n_el > 0, "{}", stats["sides"]);
    let at = |extra: &[&str]| {
        let mut args = vec![
            "irradiance",
            "--scene",
            "simple-desk",
            "--at",
            "0.9,0,0.7",
            "--json",
            "--method",
            "mesh",
        ];
        args.extend(extra);
        let (code, out, err) = penumbra(&args);
        assert_eq!(code, 0, "{err}");
        json(&out)["irradiance"].as_f64().unwrap()
    };
    let (exact, reduced) = (at(&[]), at(&["--area-tol", "0.09"]));
    assert!(exact > 0.0);
    assert!(
        (exact - reduced).abs() <= 1e-12 * exact,
        "{exact} vs {reduced}"
    );
}

#[test]
fn max_error_reports_its_bound_in_stats() {
    let dir = temp_dir("interpolate-bounded");
    let d = dir.to_str().unwrap();
    let (code, _, err) = penumbra(&[
        "interpolate",
        "--scene",
        "cornell-box",
        "--max-error",
        "0.001",
        "-o",
        d,
    ]);
    assert_eq!(code, 0, "{err}");
    let stats = json(&std::fs::read_to_string(dir.join("stats.json")).unwrap());
    assert_eq!(stats["options"]["max_error"], 0.001);
    let bound = &stats["bound"];
    assert_eq!(bound["max_error"], 0.001, "{bound}");
    // Every element's samples are within the bound (it checks at a share of it).
    let worst = bound["worst"].as_f64().unwrap();
    assert!(worst <= 0.001, "{bound}");
    assert!(bound["checks"].as_u64().unwrap() > 0, "{bound}");
}
