//! Inputs that once broke the mesher, each against an oracle: the mesh of the
//! same scene without the defect, the from-point evaluation, the invariants.

mod common;

use common::{quad, scene_of as scene, square_light as light};
use glam::DVec3;
use penumbra::backprojection::Query;
use penumbra::irradiance;
use penumbra::mesh::{self, ReceiverMesh};
use penumbra::scene::{Light, Polygon, Scene};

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
fn a_copy_of_a_receiver_with_a_vertex_moved_a_hair_off_it_is_the_receiver_itself() {
    // A plate given twice, the copy's third vertex 3e-6 towards the light
    // (beyond the weld distance, 1.4e-8 here, within the planarity tolerance,
    // 1.4e-5): the copy is a wedge over the plate, 0 thick along two of its
    // sides. From the plate's points, the wedge used to hide the light where
    // it was thicker than a rounding error and not where it was thinner, with
    // no event between (fuzz regressions `near-twin-wedge-*`).
    let plate = quad(-0.4, 0.4, -0.4, 0.4, 1.0);
    let mut copy = plate.clone();
    copy.vertices[2].z += 3e-6;
    let floor = quad(-5.0, 5.0, -5.0, 5.0, 0.0);
    let single = scene(vec![floor.clone(), plate.clone()], light(1.0, 2.0));
    let s = scene(vec![floor, plate, copy], light(1.0, 2.0));
    let t = s.tolerance();
    assert!(3e-6 > 100.0 * t.weld && 3e-6 < t.planarity, "{t:?}");
    assert!(s.topology().coincident(1, 2));
    let m = mesh::mesh_scene(&s);
    let reference = mesh::mesh_scene(&single);
    for (r, id) in [(1, 1), (1, 2)] {
        let (a, b) = (&reference.receivers[r], &m.receivers[id]);
        assert_eq!(a.faces.len(), b.faces.len(), "receiver {id}");
        assert!(b
            .faces
            .iter()
            .all(|f| f.class == penumbra::backprojection::FaceClass::Light));
    }
    let v = mesh::verify(&s, &m, 3000, 7).unwrap();
    assert!(v.passed, "{v:?}");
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

#[test]
fn a_nearly_degenerate_eee_curve_is_traced_coarser_instead_of_exploding() {
    // Two thin touching slabs over a tilted floor: two EEE events with nearly
    // parallel generator edges have trace points noisier than the curve
    // tolerance, and were split to the depth limit everywhere (31,000 and
    // 34,000 pieces; meshing ran for minutes and grew to gigabytes).
    let text = include_str!("regressions/touching-slabs-slow.json");
    let desc = penumbra::scene::json::parse(text, "touching-slabs-slow.json").unwrap();
    let s = Scene::build(desc, "touching-slabs-slow.json").unwrap();
    let m = mesh::mesh_scene(&s);
    assert!(m.failures.is_empty(), "{:?}", m.failures);
    let edges: usize = m.receivers.iter().map(|r| r.edges.len()).sum();
    assert!(edges < 5_000, "{edges} mesh edges");
    let v = mesh::verify(&s, &m, 20_000, 5).unwrap();
    assert!(v.passed, "{v:?}");
}

/// A scene of `crates/penumbra/tests/regressions/`, from its JSON text.
fn regression_scene(name: &str, text: &str) -> Scene {
    Scene::build(penumbra::scene::json::parse(text, name).unwrap(), name).unwrap()
}

/// The scene meshes without failures, its mesh verifies, and irradiance
/// through each receiver's mesh equals the from-point value at sampled points
/// (away from mesh edges, as in `verify`).
fn assert_meshes_exactly(s: &Scene, seed: u64) -> mesh::Verification {
    use rand::SeedableRng;
    let m = mesh::mesh_scene(s);
    assert!(m.failures.is_empty(), "{:?}", m.failures);
    let v = mesh::verify(s, &m, 20_000, seed).unwrap();
    assert!(v.passed, "{v:?}");
    let sampler = penumbra::scene::SurfaceSampler::new(s).unwrap();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let tol = s.tolerance().point_on_polygon;
    for _ in 0..2000 {
        let (id, p) = sampler.sample(&mut rng);
        let rm = &m.receivers[id as usize];
        let local = rm.receiver.frame.to_local(p);
        if rm.distance_to_edges(local) <= tol {
            continue;
        }
        let q = rm.receiver.query(local);
        let exact = irradiance::value_at_point(s, &q);
        let through = rm
            .irradiance_value(s, local)
            .expect("point on its receiver");
        let scale = irradiance::unoccluded(s, &q).max(1e-300);
        assert!(
            (exact - through).abs() <= 1e-9 * scale,
            "receiver {id} at {local}: mesh {through}, exact {exact}"
        );
    }
    v
}

#[test]
fn a_receiver_nearly_in_the_light_plane_forms_its_source_and_light_line_in_its_plane() {
    // A quad whose plane holds the light within 5e-11 (above the horizon
    // tolerance, 1.2e-11), with its vertices 5e-11 off its own plane (within
    // planarity). Its effective source was formed at a vertex, where the light
    // lies below the horizon (no light, one umbral face), and its
    // light-plane line was cut on the vertices' edges, far from where it
    // crosses the plane the queries lie in (purity 0.87).
    let s = regression_scene(
        "light-plane-polygon-panic",
        include_str!("regressions/light-plane-polygon-panic.json"),
    );
    assert_meshes_exactly(&s, 5);
}

#[test]
fn a_vertex_touching_the_light_is_a_fixed_point_of_its_events() {
    // A triangle touching the light from the front at one vertex, in the
    // light's plane exactly or a rounding error behind it, over a plate. The
    // EV and EEE events of that vertex and its edges were lost: their
    // critical lines meet the source at the vertex itself, which the
    // strictly-between test rejected; and a vertex a hair behind the plane
    // was clipped away at every point, leaving pierce points no event traces
    // (purity 0.986).
    for z in [2.0, 2.0 + 4.0 * f64::EPSILON] {
        let s = scene(
            vec![
                quad(-3.0, 3.0, -3.0, 3.0, 0.0),
                Polygon::new(vec![
                    DVec3::new(0.1, 0.05, z),
                    DVec3::new(0.3, -0.1, 1.2),
                    DVec3::new(0.25, 0.3, 1.3),
                ]),
                quad(-0.2, 0.2, -0.2, 0.2, 1.0),
            ],
            light(1.0, 2.0),
        );
        assert_meshes_exactly(&s, 7);
    }
}

#[test]
fn a_blade_touching_the_light_along_an_edge_gets_the_events_of_its_vertex_there() {
    // A triangle standing on the light's plane with one edge lying in it, the
    // edge's inner vertex inside the light: that vertex is fixed on the source,
    // like a source vertex. The EV events of it and the plate's edges were
    // discovered but never traced (their critical lines were required to pass
    // strictly below the vertex), so faces on both sides of them merged
    // (purity 0.9927).
    let v = assert_meshes_exactly(
        &regression_scene(
            "blade-touching-plate-purity.json",
            include_str!("regressions/blade-touching-plate-purity.json"),
        ),
        5,
    );
    assert_eq!(v.purity, 1.0, "{v:?}");
}

#[test]
fn an_occluder_whose_vertex_lies_on_anothers_edge_gets_the_plane_of_both_edges() {
    // A wall's top corner lies on an edge of a triangle (a T-junction between
    // two objects, no shared vertex): the two edges meet, so the EEE event of
    // them and a source edge degenerates into the EV event of the corner and
    // the plane of both edges, across which the wall's edge swings from under
    // the triangle's shadow into view. Only parallel edges had that plane
    // traced, so faces on both sides of it merged (purity 0.998).
    let v = assert_meshes_exactly(
        &regression_scene(
            "touching-occluder-mesh-vs-exact.json",
            include_str!("regressions/touching-occluder-mesh-vs-exact.json"),
        ),
        7,
    );
    assert_eq!(v.purity, 1.0, "{v:?}");
}

#[test]
fn eee_events_with_a_horizon_edge_of_the_source_are_traced_in_the_receivers_plane() {
    // A receiver whose plane cuts the light: its effective source has an
    // edge on its horizon (in the receiver's plane). The EEE events of that
    // edge and two edges piercing the receiver's plane have critical lines in
    // that plane, through the two piercing points; the sweep along the source
    // edge found none of them (purity 0.9877).
    let v = assert_meshes_exactly(
        &regression_scene(
            "random-scene-purity.json",
            include_str!("regressions/random-scene-purity.json"),
        ),
        9,
    );
    assert_eq!(v.purity, 1.0, "{v:?}");
}

#[test]
fn a_trace_along_the_receivers_boundary_loses_no_face() {
    // An EV trace runs along a side of the receiver, its start snapped to the
    // corner and its end 1.4e-10 from the next corner (merge distance 7e-11),
    // where another trace ends between the two. The endpoint within the merge
    // distance of both once split the boundary at a node off it, and the
    // faces traced on the inconsistent edges lost a third of the receiver.
    assert_meshes_exactly(
        &regression_scene(
            "trace-along-boundary-coverage",
            include_str!("regressions/trace-along-boundary-coverage.json"),
        ),
        5,
    );
}

#[test]
fn a_tilted_box_covers_its_receivers() {
    // Receiver 1's faces once covered a third of it (a face lost by the
    // arrangement on nearly collinear traces sharing an endpoint). Coverage
    // and verify hold; purity is 0.9997, not 1 (a few points still get a
    // neighbouring face's structure, not yet explained), so irradiance
    // through the mesh is not compared point by point here.
    let s = regression_scene(
        "tilted-box-coverage",
        include_str!("regressions/tilted-box-coverage.json"),
    );
    let m = mesh::mesh_scene(&s);
    assert!(m.failures.is_empty(), "{:?}", m.failures);
    let v = mesh::verify(&s, &m, 20_000, 6).unwrap();
    assert!(v.passed && (v.coverage_min - 1.0).abs() < 1e-9, "{v:?}");
}

#[test]
fn a_perturbed_box_face_leaves_no_edge_between_equal_faces() {
    // Six edges between faces of equal structure once remained: nearly
    // coincident nodes split into inconsistent chains left faces whose
    // cycles could not be merged.
    assert_meshes_exactly(
        &regression_scene(
            "perturbed-box-face-spurious-edges",
            include_str!("regressions/perturbed-box-face-spurious-edges.json"),
        ),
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
    assert_meshes_exactly(
        &regression_scene(
            "edge-nearly-in-receiver-plane-purity",
            include_str!("regressions/edge-nearly-in-receiver-plane-purity.json"),
        ),
        8,
    );
}
