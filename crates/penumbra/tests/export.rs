//! Mesh files: the glTF binary reads back with an independent reader and
//! covers every receiver; SVG, JSON and statistics agree with the mesh; the
//! drawings of reduction and degree selection (Figs. 13-15) parse, count
//! what they show, and their PNGs decode at the drawing's size.

mod common;

use penumbra::export::{self, drawing::Drawing, interpolant, View};
use penumbra::interpolation::{DegreeSelection, Options, ReceiverInterpolant};
use penumbra::{mesh, reduction, scene::builtin};

/// The elements of an SVG, as (tag, class), after checking that it parses
/// with balanced tags under one `<svg>` root.
fn elements(text: &str) -> Vec<(String, Option<String>)> {
    use svg::node::element::tag::Type;
    use svg::parser::Event;
    let (mut depth, mut out, mut roots) = (0i32, Vec::new(), 0);
    for event in svg::read(text).expect("readable") {
        match event {
            Event::Error(e) => panic!("SVG does not parse: {e}"),
            Event::Tag(tag, kind, attributes) => {
                match kind {
                    Type::Start => depth += 1,
                    Type::End => depth -= 1,
                    Type::Empty => {}
                }
                assert!(depth >= 0, "unbalanced </{tag}>");
                if kind != Type::End {
                    roots += usize::from(tag == "svg");
                    let class = attributes.get("class").map(|c| c.to_string());
                    out.push((tag.to_string(), class));
                }
            }
            _ => {}
        }
    }
    assert_eq!((depth, roots), (0, 1), "unbalanced tags or roots");
    out
}

/// How many elements of `class` an SVG has.
fn count(elements: &[(String, Option<String>)], class: &str) -> usize {
    elements
        .iter()
        .filter(|(_, c)| c.as_deref() == Some(class))
        .count()
}

/// The PNG of a drawing decodes at its pixel size.
fn png_decodes(d: &Drawing) {
    let img = image::load_from_memory(&d.png().unwrap()).unwrap();
    assert_eq!((img.width(), img.height()), d.pixel_size());
}

#[test]
fn glb_reads_back_and_covers_every_receiver() {
    let scene = builtin::load("desk-drawers", 2).unwrap();
    let m = mesh::mesh_scene(&scene);
    let glb = export::scene_glb(&scene, &m);
    let (positions, colours) = common::glb_triangles(&glb);
    // The triangles cover every receiver exactly once: their areas add up.
    let area: f64 = positions
        .chunks_exact(3)
        .map(|t| {
            let p = t
                .iter()
                .map(|v| glam::DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64))
                .collect::<Vec<_>>();
            0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length()
        })
        .sum();
    let total: f64 = scene.geometries().iter().map(|g| g.area).sum();
    assert!(
        (area - total).abs() < 1e-4 * total,
        "triangles {area} vs polygons {total}"
    );
    // Umbra is black, lit faces are not.
    assert!(colours.iter().any(|c| c.iter().all(|&x| x == 0.0)));
    assert!(colours.iter().any(|c| c.iter().any(|&x| x > 0.5)));
}

#[test]
fn svg_json_and_stats_agree_with_the_mesh() {
    let scene = builtin::load("simple-desk", 1).unwrap();
    let m = mesh::mesh_scene(&scene);
    let floor = &m.receivers[0];
    let svg = export::receiver_svg(&scene, floor);
    assert_eq!(svg.matches("<path").count(), floor.faces.len());
    assert_eq!(svg.matches("<line").count(), floor.edges.len());
    let json = export::mesh_json(&scene, &m);
    let receivers = json["receivers"].as_array().unwrap();
    assert_eq!(receivers.len(), scene.polygons().len());
    let faces: usize = receivers
        .iter()
        .map(|r| r["faces"].as_array().unwrap().len())
        .sum();
    let stats = export::mesh_stats(&scene, &m);
    assert_eq!(faces, stats.faces);
    assert_eq!(stats.faces_by_class.values().sum::<usize>(), stats.faces);
    assert_eq!(stats.edges_by_order.values().sum::<usize>(), stats.edges);
    let penumbra = stats.faces_by_class.get("penumbra").copied().unwrap_or(0);
    assert_eq!(
        stats.faces_by_backprojection_type.values().sum::<usize>(),
        penumbra
    );
    // Every penumbral face lists its backprojection's labels.
    for r in receivers {
        for f in r["faces"].as_array().unwrap() {
            if f["class"] == "penumbra" {
                assert!(!f["backprojection"].as_array().unwrap().is_empty());
            }
        }
    }
    let kept: usize = stats.events.0.values().map(|c| c.kept).sum();
    assert!(kept > 0);
    for (family, c) in stats.events.0.iter().filter(|(_, c)| c.enumerated > 0) {
        assert_eq!(c.enumerated, c.culled + c.traced, "{family}");
        assert!(c.kept <= c.traced, "{family}: kept events were traced");
    }
}

#[test]
fn reduced_mesh_drawings_show_fewer_faces_and_the_merged_ones() {
    let scene = builtin::load("desk-drawers", 4).unwrap();
    let m = mesh::mesh_scene(&scene);
    let (reduced, _) = reduction::reduce_scene(&m, 0.09);
    let (exact, small) = (&m.receivers[0], &reduced.receivers[0]);
    let window = export::detail_window(exact);
    let whole = export::mesh_drawing(&scene, exact, View::Whole, Some(window));
    let e = elements(&whole.svg());
    assert_eq!(count(&e, "face"), exact.faces.len());
    assert_eq!(count(&e, "edge"), exact.edges.len());
    assert_eq!(count(&e, "detail-window"), 1);
    let r = elements(
        &export::reduced_drawing(&scene, small, exact.faces.len(), 0.09, View::Whole, None).svg(),
    );
    assert!(count(&r, "face") < count(&e, "face"));
    assert_eq!(count(&r, "face"), small.faces.len());
    let merged = small.faces.iter().filter(|f| f.parts.len() > 1).count();
    assert!(merged > 0);
    assert_eq!(count(&r, "merged-face"), merged);
    // The detail keeps only what meets its window, and fewer faces after reduction.
    let detail = elements(&export::mesh_drawing(&scene, exact, View::Detail(window), None).svg());
    let reduced_detail = export::reduced_drawing(
        &scene,
        small,
        exact.faces.len(),
        0.09,
        View::Detail(window),
        None,
    );
    let rd = elements(&reduced_detail.svg());
    assert!(count(&detail, "face") < exact.faces.len());
    assert!(count(&rd, "face") < count(&detail, "face"));
    png_decodes(&whole);
    png_decodes(&reduced_detail);
}

#[test]
fn degree_drawing_draws_every_side_by_its_class() {
    let scene = builtin::load("simple-desk", 4).unwrap();
    let m = mesh::mesh_scene(&scene);
    let options = Options {
        degree_selection: Some(DegreeSelection { linear_tol: 2e-4 }),
        ..Options::default()
    };
    let mut linear_sides = 0;
    for rm in &m.receivers[..3] {
        let i = ReceiverInterpolant::with_options(&scene, rm, &options);
        let d = interpolant::degree_drawing(&scene, rm, &i, View::Whole);
        let e = elements(&d.svg());
        let linear = i.sides.iter().filter(|s| !s.class.is_quadratic()).count();
        assert_eq!(count(&e, "side-linear"), linear);
        assert_eq!(count(&e, "side-quadratic"), i.sides.len() - linear);
        assert_eq!(count(&e, "side-linear"), i.degree_stats().n_el);
        assert_eq!(count(&e, "edge"), 0, "the sides show the edges");
        png_decodes(&d);
        linear_sides += linear;
    }
    assert!(linear_sides > 0, "some sides are linear at this tolerance");
}
