//! The figures of mesh reduction (Figs. 13, 14: `mesh --area-tol`) and
//! degree selection (Fig. 15: `interpolate --linear-tol`) end to end: the
//! SVGs parse, count what they should, and their PNGs decode at the SVG's
//! size.

mod common;

use std::path::Path;

use common::{penumbra, temp_dir};

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The classes of an SVG's elements and its `width`, `height`, after
/// checking that it parses with balanced tags under one `<svg>` root.
fn parse(path: &Path) -> (Vec<String>, (u32, u32)) {
    use svg::node::element::tag::Type;
    use svg::parser::Event;
    let mut content = String::new();
    let (mut depth, mut classes, mut size) = (0i32, Vec::new(), None);
    for event in svg::open(path, &mut content).unwrap() {
        match event {
            Event::Error(e) => panic!("{}: does not parse: {e}", path.display()),
            Event::Tag(tag, kind, attributes) => {
                match kind {
                    Type::Start => depth += 1,
                    Type::End => depth -= 1,
                    Type::Empty => {}
                }
                assert!(depth >= 0, "{}: unbalanced </{tag}>", path.display());
                if tag == "svg" && kind == Type::Start {
                    let get = |k: &str| attributes[k].to_string().parse::<u32>().unwrap();
                    assert!(size.is_none(), "{}: two roots", path.display());
                    size = Some((get("width"), get("height")));
                }
                if let Some(c) = attributes.get("class") {
                    classes.push(c.to_string());
                }
            }
            _ => {}
        }
    }
    assert_eq!(depth, 0, "{}: unbalanced tags", path.display());
    (classes, size.expect("an <svg> root"))
}

fn count(classes: &[String], class: &str) -> usize {
    classes.iter().filter(|c| *c == class).count()
}

/// The SVG at `stem.svg` parses and `stem.png` decodes at its size; its classes.
fn figure(stem: &Path) -> Vec<String> {
    let (classes, size) = parse(&stem.with_extension("svg"));
    let png = image::open(stem.with_extension("png")).unwrap();
    assert_eq!((png.width(), png.height()), size, "{}", stem.display());
    classes
}

#[test]
fn mesh_draws_the_exact_and_reduced_meshes_and_their_details() {
    let dir = temp_dir("figures-mesh");
    let d = dir.to_str().unwrap();
    let (code, _, err) = penumbra(&[
        "mesh",
        "--scene",
        "simple-desk",
        "--area-tol",
        "0.09",
        "--png",
        "-o",
        d,
    ]);
    assert_eq!(code, 0, "{err}");
    let stats = json(&dir.join("stats.json"));
    assert!(
        stats["reduction"]["faces_after"].as_u64() < stats["reduction"]["faces_before"].as_u64()
    );
    assert_eq!(stats["reduction"]["faces_before"], stats["faces"]);
    // The detail is of the receiver with the most faces.
    let receivers = stats["receivers"].as_array().unwrap();
    let most = receivers.iter().map(|r| r[1].as_u64()).max().unwrap();
    let polygon = stats["detail"]["receiver"].as_u64().unwrap();
    let faces = receivers.iter().find(|r| r[0] == polygon).unwrap()[1].as_u64();
    assert_eq!(faces, most);
    let stem = format!("receiver-{polygon:04}");
    let exact = figure(&dir.join("receivers").join(&stem));
    let reduced = figure(&dir.join("reduced").join(&stem));
    assert_eq!(count(&exact, "face") as u64, faces.unwrap());
    assert!(count(&reduced, "face") < count(&exact, "face"));
    assert!(count(&reduced, "merged-face") > 0);
    assert_eq!(count(&exact, "detail-window"), 1);
    let (detail, reduced_detail) = (
        figure(&dir.join("detail").join(&stem)),
        figure(&dir.join("reduced-detail").join(&stem)),
    );
    assert!(count(&reduced_detail, "face") < count(&detail, "face"));
    // Every receiver, both meshes, as SVG and PNG; details of the floor only.
    for sub in ["receivers", "reduced"] {
        assert_eq!(std::fs::read_dir(dir.join(sub)).unwrap().count(), 2 * 73);
    }
    for sub in ["detail", "reduced-detail"] {
        assert_eq!(std::fs::read_dir(dir.join(sub)).unwrap().count(), 2);
    }
    // A window of one's own; the command replaces its own output.
    let (code, _, err) = penumbra(&[
        "mesh",
        "--scene",
        "simple-desk",
        "--detail",
        "-0.5,-0.5,0.5,0.5",
        "--detail-receiver",
        "0",
        "-o",
        d,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!dir.join("reduced").exists() && !dir.join("detail/receiver-0000.png").exists());
    let stats = json(&dir.join("stats.json"));
    assert_eq!(
        stats["detail"]["window"],
        serde_json::json!([-0.5, -0.5, 0.5, 0.5])
    );
    parse(&dir.join("detail/receiver-0000.svg"));
    for (args, needle) in [
        (["--area-tol", "1"], "--area-tol"),
        (["--detail", "1,2,3"], "--detail"),
        (["--detail", "1,1,0,2"], "--detail"),
        (["--detail-receiver", "9999"], "--detail-receiver"),
    ] {
        let mut a = vec!["mesh", "--scene", "simple-desk", "-o", d];
        a.extend(args);
        let (code, _, err) = penumbra(&a);
        assert_ne!(code, 0, "{a:?}");
        assert!(err.contains(needle) && !err.contains("panicked"), "{err}");
    }
}

#[test]
fn interpolate_draws_linear_sides_red_and_quadratic_ones_green() {
    let dir = temp_dir("figures-degrees");
    let d = dir.to_str().unwrap();
    let (code, _, err) = penumbra(&[
        "interpolate",
        "--scene",
        "simple-desk",
        "--linear-tol",
        "0.008",
        "--png",
        "-o",
        d,
    ]);
    assert_eq!(code, 0, "{err}");
    let sides = &json(&dir.join("stats.json"))["sides"];
    let (mut linear, mut quadratic, mut files) = (0, 0, 0);
    for entry in std::fs::read_dir(dir.join("degrees")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "svg") {
            let classes = figure(&path.with_extension(""));
            linear += count(&classes, "side-linear");
            quadratic += count(&classes, "side-quadratic");
            files += 1;
        }
    }
    assert_eq!(files, 73);
    assert!(linear > 0 && quadratic > 0);
    assert_eq!(linear as u64, sides["n_el"].as_u64().unwrap());
    assert_eq!(quadratic as u64, sides["n_eq"].as_u64().unwrap());
    let detail: Vec<_> = std::fs::read_dir(dir.join("degrees-detail"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(detail.len(), 2, "{detail:?}");
    figure(&detail[0].with_extension(""));
    figure(&dir.join("triangulation/receiver-0000"));
    // Without --linear-tol there is nothing to draw.
    let (code, _, err) = penumbra(&["interpolate", "--scene", "simple-desk", "-o", d]);
    assert_eq!(code, 0, "{err}");
    assert!(!dir.join("degrees").exists());
}
