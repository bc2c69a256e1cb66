//! Inputs that once broke the mesher, each against an oracle: the mesh of the
//! same scene without the defect, the from-point evaluation, the invariants.

mod common;

use common::quad;
use glam::DVec3;
use penumbra::backprojection::Query;
use penumbra::irradiance;
use penumbra::mesh::{self, ReceiverMesh};
use penumbra::scene::{Light, Polygon, Scene, SceneDescription};

fn scene(polygons: Vec<Polygon>, light: Light) -> Scene {
    Scene::build(
        SceneDescription {
            name: "test".into(),
            polygons,
            light,
            views: vec![],
        },
        "test",
    )
    .unwrap()
}

/// A square light of side `side` centred above the origin at height `h` (z up), facing down.
fn light(side: f64, h: f64) -> Light {
    let s = 0.5 * side;
    Light::new(
        vec![
            DVec3::new(-s, -s, h),
            DVec3::new(-s, s, h),
            DVec3::new(s, s, h),
            DVec3::new(s, -s, h),
        ],
        1.0,
    )
}

fn reversed(mut p: Polygon) -> Polygon {
    p.vertices.reverse();
    p
}

/// Floor mesh and the irradiance through it against the from-point value at a
/// grid of floor points.
fn assert_mesh_matches_exact(s: &Scene, m: &ReceiverMesh) {
    for i in -12..=12 {
        for j in -12..=12 {
            let p = DVec3::new(0.11 * i as f64, 0.11 * j as f64, 0.0);
            let exact = irradiance::value_at_point(s, &Query::on_scene(s, p).unwrap());
            let through = m
                .irradiance_value(s, m.receiver.frame.to_local(p))
                .expect("point on the floor");
            assert!(
                (exact - through).abs() <= 1e-12 * exact.abs().max(1e-3),
                "at {p}: mesh {through}, exact {exact}"
            );
        }
    }
}

#[test]
fn a_duplicated_occluder_meshes_like_a_single_one() {
    // The same polygon twice (welded to the same vertices and edges, as OBJ
    // exports often have) once made every edge look like a flat seam between
    // coplanar neighbours, culled every event, and left the floor one umbra face.
    let plate = quad(-0.4, 0.4, -0.4, 0.4, 1.0);
    let single = scene(
        vec![quad(-5.0, 5.0, -5.0, 5.0, 0.0), plate.clone()],
        light(1.0, 2.0),
    );
    let reference = mesh::mesh_receiver(&single, 0);
    assert_eq!(reference.faces.len(), 10);
    for twin in [plate.clone(), reversed(plate.clone())] {
        let s = scene(
            vec![quad(-5.0, 5.0, -5.0, 5.0, 0.0), plate.clone(), twin],
            light(1.0, 2.0),
        );
        let m = mesh::mesh_receiver(&s, 0);
        assert_eq!(m.faces.len(), reference.faces.len());
        let area = |m: &ReceiverMesh, c| -> f64 {
            m.faces
                .iter()
                .filter(|f| f.class == c)
                .map(|f| f.area)
                .sum()
        };
        for c in [
            penumbra::backprojection::FaceClass::Umbra,
            penumbra::backprojection::FaceClass::Penumbra,
            penumbra::backprojection::FaceClass::Light,
        ] {
            assert!((area(&m, c) - area(&reference, c)).abs() < 1e-9);
        }
        assert_mesh_matches_exact(&s, &m);
        let v = mesh::verify(&s, &mesh::mesh_scene(&s), 3000, 7).unwrap();
        assert!(v.passed, "{v:?}");
    }
}

#[test]
fn a_flat_seam_between_coplanar_halves_casts_no_event() {
    // Two coplanar halves of the plate on opposite sides of a shared edge: the
    // shared edge is inside their union from every point and casts nothing.
    // (Faces still differ where the halves' collinear outer edges take over
    // from each other in the labels: their structures name different edges.)
    let halves = vec![
        quad(-5.0, 5.0, -5.0, 5.0, 0.0),
        quad(-0.4, 0.0, -0.4, 0.4, 1.0),
        quad(0.0, 0.4, -0.4, 0.4, 1.0),
    ];
    let s = scene(halves, light(1.0, 2.0));
    let m = mesh::mesh_receiver(&s, 0);
    assert_mesh_matches_exact(&s, &m);
    let v = mesh::verify(&s, &mesh::mesh_scene(&s), 3000, 7).unwrap();
    assert!(v.passed, "{v:?}");
}

#[test]
fn receivers_within_rounding_of_the_light_plane_get_one_rule() {
    // A receiver through the light's plane within rounding (once an index out
    // of bounds: the effective source had a different number of vertices at
    // different points of the receiver). Rule: light vertices within the
    // horizon tolerance of a receiver's plane lie in it, so such a receiver
    // gets no light, at every point and through the mesh alike.
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
    for case in 0..24 {
        let tilt = rng.random_range(-0.3..0.3);
        let lift = |x: f64, _y: f64| 2.0 + tilt * x;
        let light = Light::new(
            vec![
                DVec3::new(-0.5, -0.5, lift(-0.5, -0.5)),
                DVec3::new(-0.5, 0.5, lift(-0.5, 0.5)),
                DVec3::new(0.5, 0.5, lift(0.5, 0.5)),
                DVec3::new(0.5, -0.5, lift(0.5, -0.5)),
            ],
            1.0,
        );
        let jitter = |rng: &mut rand_pcg::Pcg64| rng.random_range(-4e-16..4e-16) * 2.0;
        let mut sheet: Vec<DVec3> = [(-5.0, -5.0), (5.0, -5.0), (5.0, 5.0), (-5.0, 5.0)]
            .iter()
            .map(|&(x, y)| DVec3::new(x, y, lift(x, y) + jitter(&mut rng)))
            .collect();
        if case % 2 == 1 {
            sheet.reverse();
        }
        let s = scene(
            vec![
                Polygon::new(sheet),
                quad(-5.0, 5.0, -5.0, 5.0, 0.0),
                quad(-0.1, 0.1, -1.0, 1.0, 1.0),
            ],
            light,
        );
        let m = mesh::mesh_scene(&s);
        assert!(m.failures.is_empty(), "case {case}: {:?}", m.failures);
        for f in &m.receivers[0].faces {
            assert_eq!(
                f.class,
                penumbra::backprojection::FaceClass::Umbra,
                "case {case}"
            );
        }
        let v = mesh::verify(&s, &m, 2000, case).unwrap();
        assert!(v.passed, "case {case}: {v:?}");
    }
}

#[test]
fn a_contact_vertex_off_the_receivers_plane_within_tolerance_closes_its_faces() {
    // A box side with one vertex moved 1e-6 off its plane (within the
    // planarity tolerance): the neighbouring side's top edge touches it at a
    // vertex left about 1e-7 off the receiver's plane, and its traces once
    // stopped that short of the receiver's corner, joining the umbra under the
    // edge to the lit face through the gap (purity 0.998).
    let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    let s = scene(
        vec![
            quad(-5.0, 5.0, -5.0, 5.0, 0.0),
            quad(-0.4, 0.4, -0.4, 0.4, 1.0),
            Polygon::new(vec![
                p(1.0, 1.0, 0.0),
                p(1.5, 1.0, 0.0),
                p(1.5, 1.0, 0.5),
                p(1.0, 1.0, 0.5),
            ]),
            Polygon::new(vec![
                p(1.5, 1.0, 0.0),
                p(1.5, 1.5, 0.0),
                p(1.5000010343833743, 1.4999991051821613, 0.499998816545724),
                p(1.5, 1.0, 0.5),
            ]),
        ],
        light(1.0, 2.0),
    );
    let m = mesh::mesh_scene(&s);
    assert!(m.failures.is_empty(), "{:?}", m.failures);
    let v = mesh::verify(&s, &m, 20_000, 3).unwrap();
    assert!(v.passed && v.purity == 1.0, "{v:?}");
}

/// A scene of `tests/regressions`, meshed: no receiver fails and the mesh
/// verifies at 20,000 points.
fn assert_regression_verifies(text: &str, name: &str, seed: u64) {
    let desc = penumbra::scene::json::parse(text, name).unwrap();
    let s = Scene::build(desc, name).unwrap();
    let m = mesh::mesh_scene(&s);
    assert!(m.failures.is_empty(), "{name}: {:?}", m.failures);
    let v = mesh::verify(&s, &m, 20_000, seed).unwrap();
    assert!(v.passed, "{name}: {v:?}");
}

#[test]
fn a_trace_along_the_receivers_boundary_loses_no_face() {
    // An EV trace runs along a side of the receiver, its start snapped to the
    // corner and its end 1.4e-10 from the next corner (merge distance 7e-11),
    // where another trace ends between the two. The endpoint within the merge
    // distance of both once split the boundary at a node off it, and the
    // faces traced on the inconsistent edges lost a third of the receiver.
    assert_regression_verifies(
        include_str!("regressions/trace-along-boundary-coverage.json"),
        "trace-along-boundary-coverage",
        5,
    );
}

#[test]
fn a_tilted_box_covers_its_receivers() {
    // Receiver 1's faces once covered a third of it (a face lost by the
    // arrangement on nearly collinear traces sharing an endpoint).
    assert_regression_verifies(
        include_str!("regressions/tilted-box-coverage.json"),
        "tilted-box-coverage",
        6,
    );
}

#[test]
fn a_perturbed_box_face_leaves_no_edge_between_equal_faces() {
    // Six edges between faces of equal structure once remained: nearly
    // coincident nodes split into inconsistent chains left faces whose
    // cycles could not be merged.
    assert_regression_verifies(
        include_str!("regressions/perturbed-box-face-spurious-edges.json"),
        "perturbed-box-face-spurious-edges",
        7,
    );
}

#[test]
fn an_edge_nearly_in_the_receivers_plane_traces_its_horizon_events() {
    // A wall (receiver) whose vertex is moved 3e-6 off the neighbouring
    // wall's edge: that edge touches the receiver at their shared vertex and
    // rises within the planarity tolerance to its lit side, so it is a contact
    // edge, yet it hides a sliver of the source next to the horizon from a
    // wedge of the receiver (the from-point backprojection clips occluders
    // exactly). The wedge's boundary, the EV event of the horizon vertex and
    // that edge, was once not traced (purity 0.93).
    assert_regression_verifies(
        include_str!("regressions/edge-nearly-in-receiver-plane-purity.json"),
        "edge-nearly-in-receiver-plane-purity",
        8,
    );
}
