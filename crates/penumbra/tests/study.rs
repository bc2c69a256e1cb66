//! The study's monotonicity tests on configurations whose answer is known.

mod common;

use common::quad;
use glam::{DVec2, DVec3};
use penumbra::backprojection::{BackprojectionType, FaceClass};
use penumbra::mesh::{self, ReceiverMesh};
use penumbra::scene::{Light, Polygon, Scene, SceneDescription};
use penumbra::study;

fn scene(polygons: Vec<Polygon>) -> Scene {
    let light = Light::new(
        vec![
            DVec3::new(-0.5, -0.5, 2.0),
            DVec3::new(-0.5, 0.5, 2.0),
            DVec3::new(0.5, 0.5, 2.0),
            DVec3::new(0.5, -0.5, 2.0),
        ],
        1.0,
    );
    Scene::build(
        SceneDescription {
            name: "study".into(),
            polygons,
            lights: vec![light],
            views: vec![],
        },
        "study",
    )
    .unwrap()
}

fn floor() -> Polygon {
    quad(-5.0, 5.0, -5.0, 5.0, 0.0)
}

/// Local coordinates on the floor of a world point (x, y, 0).
fn local(m: &ReceiverMesh, x: f64, y: f64) -> DVec2 {
    m.receiver.frame.to_local(DVec3::new(x, y, 0.0))
}

/// The analytic derivative along the segment matches central differences.
fn check_derivative(s: &Scene, m: &ReceiverMesh, f: usize, a: DVec2, b: DVec2) {
    let len = a.distance(b);
    for k in 1..10 {
        let t = k as f64 / 10.0;
        let h = 1e-6;
        let (_, d) = study::along(s, m, f, a, b, t);
        let (ep, _) = study::along(s, m, f, a, b, t + h / len);
        let (em, _) = study::along(s, m, f, a, b, t - h / len);
        let fd = (ep - em) / (2.0 * h);
        assert!(
            (d - fd).abs() <= 1e-5 * d.abs().max(1e-3 * ep.abs()),
            "t {t}: {d} vs {fd}"
        );
    }
}

#[test]
fn lit_line_under_the_light_has_an_interior_maximum() {
    let s = scene(vec![floor()]);
    let m = mesh::mesh_receiver(&s, 0);
    assert_eq!(m.faces.len(), 1);
    assert_eq!(m.faces[0].class, FaceClass::Light);
    let (a, b) = (local(&m, -2.0, 0.3), local(&m, 2.5, 0.3));
    let t = study::test_segment(&s, &m, 0, a, b);
    assert!(!t.monotonic && !t.exhaustive_monotonic && !t.zero, "{t:?}");
    // Off to one side of the light it is monotonic.
    let t = study::test_segment(&s, &m, 0, local(&m, 1.0, 0.0), local(&m, 3.0, 0.0));
    assert!(t.monotonic && t.exhaustive_monotonic, "{t:?}");
    check_derivative(&s, &m, 0, a, b);
}

#[test]
fn penumbral_strip_is_monotonic_towards_the_light() {
    // The 3 x 3 grid of the square occluder: the strip x in [0.3, 1.3], |y| < 0.3.
    let s = scene(vec![floor(), quad(-0.4, 0.4, -0.4, 0.4, 1.0)]);
    let m = mesh::mesh_receiver(&s, 0);
    let (a, b) = (local(&m, 0.32, 0.05), local(&m, 1.0, -0.05));
    let f = m.locate(0.5 * (a + b)).unwrap();
    assert_eq!(m.faces[f].class, FaceClass::Penumbra);
    assert_eq!(
        m.faces[f].backprojection_type,
        Some(BackprojectionType::SimpleConvex)
    );
    let t = study::test_segment(&s, &m, f, a, b);
    assert!(t.monotonic && t.exhaustive_monotonic, "{t:?}");
    check_derivative(&s, &m, f, a, b);
    // Across the whole strip the light's falling unoccluded irradiance wins
    // near the lit end (x = 1.3, 1.3 m off the light's centre): a maximum
    // inside, the interaction with unoccluded regions of Fig. 6 (top).
    let c = local(&m, 1.29, 0.0);
    let t = study::test_segment(&s, &m, f, a, c);
    assert!(!t.monotonic, "{t:?}");
    let (e_in, _) = study::along(&s, &m, f, a, c, 0.8);
    let (e_end, _) = study::along(&s, &m, f, a, c, 1.0);
    assert!(e_in > e_end);
    // Table I on this mesh: the 24 edges of the grid and its outer square
    // border penumbra (the floor's own boundary borders only light).
    let st = study::study_receiver(&s, &m);
    assert_eq!(st.edges.tested, 24.0);
    // Every penumbral face is a rectangle: 2 diagonals each.
    assert_eq!(st.diagonals.tested, 16.0);
}

#[test]
fn disconnected_backprojection_makes_a_trough() {
    // A long bar over x = 0 splits the light in two for |x| < 0.3: irradiance
    // dips where the bar hides the middle of the light (Fig. 5, top).
    let s = scene(vec![floor(), quad(-0.1, 0.1, -3.0, 3.0, 1.0)]);
    let m = mesh::mesh_receiver(&s, 0);
    let (a, b) = (local(&m, -0.2, 0.5), local(&m, 0.2, 0.5));
    let f = m.locate(0.5 * (a + b)).unwrap();
    assert_eq!(
        m.faces[f].backprojection_type,
        Some(BackprojectionType::Disconnected)
    );
    assert_eq!(
        m.locate(a + (b - a) * 0.01),
        Some(f),
        "the segment stays in the face"
    );
    assert_eq!(m.locate(a + (b - a) * 0.99), Some(f));
    let t = study::test_segment(&s, &m, f, a, b);
    assert!(!t.monotonic && !t.exhaustive_monotonic, "{t:?}");
    let (left, _) = study::along(&s, &m, f, a, b, 0.0);
    let (mid, _) = study::along(&s, &m, f, a, b, 0.5);
    assert!(mid < left, "a trough, not a peak: {mid} vs {left}");
    check_derivative(&s, &m, f, a, b);
    // The study counts it: a non-monotonic diagonal in a disconnected face.
    let st = study::study_receiver(&s, &m);
    assert!(st.diagonals.disconnected >= 1.0, "{st:?}");
}
