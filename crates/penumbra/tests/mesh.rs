//! The discontinuity mesh: hand-derived configurations, the invariants on every
//! built-in scene (reduced sample count) and on random scenes.

mod common;

use common::{quad, scene_of as scene, square_light as light};
use glam::{DVec2, DVec3};
use penumbra::backprojection::{from_point, BackprojectionType, FaceClass};
use penumbra::events::Event;
use penumbra::mesh::{self, ReceiverMesh};
use penumbra::scene::{builtin, Polygon, Scene};

fn floor_mesh(scene: &Scene) -> ReceiverMesh {
    mesh::mesh_receiver(scene, 0)
}

fn face_at(m: &ReceiverMesh, scene: &Scene, p: DVec3) -> usize {
    let _ = scene;
    m.locate(m.receiver.frame.to_local(p))
        .expect("point on the receiver")
}

#[test]
fn square_occluder_parallel_to_the_floor() {
    // Light [-0.5, 0.5]^2 at height 2, occluder [-0.4, 0.4]^2 at height 1: from
    // each light vertex the occluder's shadow is a square of side 1.6 centred at
    // minus that vertex, so every trace lies on x, y in {-1.3, -0.3, 0.3, 1.3}:
    // a 3 x 3 grid (umbra in the middle, convex strips on the sides, concave
    // corners) inside the lit rest of the floor.
    let s = scene(
        vec![
            quad(-5.0, 5.0, -5.0, 5.0, 0.0),
            quad(-0.4, 0.4, -0.4, 0.4, 1.0),
        ],
        light(1.0, 2.0),
    );
    let m = floor_mesh(&s);
    assert_eq!(m.faces.len(), 10, "3 x 3 grid and the lit remainder");
    let count = |c: FaceClass| m.faces.iter().filter(|f| f.class == c).count();
    assert_eq!(
        (
            count(FaceClass::Umbra),
            count(FaceClass::Penumbra),
            count(FaceClass::Light)
        ),
        (1, 8, 1)
    );
    let types: Vec<_> = m
        .faces
        .iter()
        .filter_map(|f| f.backprojection_type)
        .collect();
    assert_eq!(
        types
            .iter()
            .filter(|t| **t == BackprojectionType::SimpleConvex)
            .count(),
        4
    );
    assert_eq!(
        types
            .iter()
            .filter(|t| **t == BackprojectionType::SimpleConcave)
            .count(),
        4
    );
    // 4 grid lines split in 3, the outer square's 4 sides split in 3, the floor's 4 sides.
    assert_eq!(m.edges.len(), 28);
    let umbra = &m.faces[face_at(&m, &s, DVec3::ZERO)];
    assert_eq!(umbra.class, FaceClass::Umbra);
    assert!(
        (umbra.area - 0.36).abs() < 1e-12,
        "umbra area {}",
        umbra.area
    );
    let lit = m
        .faces
        .iter()
        .find(|f| f.class == FaceClass::Light)
        .unwrap();
    assert_eq!(lit.holes.len(), 1);
    assert!((lit.area - (100.0 - 2.6 * 2.6)).abs() < 1e-9);
    // Occluder edges parallel to the light's edges: every interior edge is D1.
    assert!(m
        .edges
        .iter()
        .filter(|e| e.order.is_some())
        .all(|e| e.order == Some(1)));
    assert_eq!(
        m.edges.iter().filter(|e| e.order.is_none()).count(),
        4,
        "the floor's boundary"
    );
    let corner = &m.faces[face_at(&m, &s, DVec3::new(0.8, 0.8, 0.0))];
    assert_eq!(
        corner.backprojection_type,
        Some(BackprojectionType::SimpleConcave)
    );
}

#[test]
fn box_standing_on_the_floor_has_d0_edges_bounding_umbra() {
    let mut polygons = vec![quad(-5.0, 5.0, -5.0, 5.0, 0.0)];
    // A box from z = 0 to 0.5 over [1, 1.6] x [-0.3, 0.3], no bottom face (z up here).
    let (x0, x1, y0, y1, h) = (1.0, 1.6, -0.3, 0.3, 0.5);
    let c = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    polygons.push(Polygon::new(vec![
        c(x0, y0, h),
        c(x1, y0, h),
        c(x1, y1, h),
        c(x0, y1, h),
    ]));
    polygons.push(Polygon::new(vec![
        c(x0, y0, 0.0),
        c(x1, y0, 0.0),
        c(x1, y0, h),
        c(x0, y0, h),
    ]));
    polygons.push(Polygon::new(vec![
        c(x1, y0, 0.0),
        c(x1, y1, 0.0),
        c(x1, y1, h),
        c(x1, y0, h),
    ]));
    polygons.push(Polygon::new(vec![
        c(x1, y1, 0.0),
        c(x0, y1, 0.0),
        c(x0, y1, h),
        c(x1, y1, h),
    ]));
    polygons.push(Polygon::new(vec![
        c(x0, y1, 0.0),
        c(x0, y0, 0.0),
        c(x0, y0, h),
        c(x0, y1, h),
    ]));
    let s = scene(polygons, light(0.6, 2.0));
    let m = floor_mesh(&s);
    let under = &m.faces[face_at(&m, &s, DVec3::new(1.3, 0.0, 0.0))];
    assert_eq!(under.class, FaceClass::Umbra);
    let contact_length: f64 = m
        .edges
        .iter()
        .filter(|e| {
            e.events
                .iter()
                .any(|ev| matches!(ev, Event::Contact { .. }))
        })
        .map(|e| m.nodes[e.nodes[0] as usize].distance(m.nodes[e.nodes[1] as usize]))
        .sum();
    // Right behind the far side (x = 1.6) the floor is in umbra too, so that
    // side of the footprint separates equal structures and is merged away; the
    // other three sides (3 x 0.6) remain as D0 edges.
    assert!(
        (contact_length - 1.8).abs() < 1e-9,
        "D0 length {contact_length}"
    );
    // Every D0 edge separates the umbra under the box from lit floor: fully lit
    // on the side facing the light, penumbra beside the box.
    for e in m.edges.iter().filter(|e| {
        e.events
            .iter()
            .any(|ev| matches!(ev, Event::Contact { .. }))
    }) {
        let mut classes: Vec<_> = e
            .faces
            .iter()
            .flatten()
            .map(|&f| m.faces[f as usize].class)
            .collect();
        classes.sort_by_key(|c| *c as u8);
        assert_eq!(classes.len(), 2);
        assert_eq!(classes[0], FaceClass::Umbra);
        assert_ne!(classes[1], FaceClass::Umbra);
        let a = m.receiver.frame.to_world(m.nodes[e.nodes[0] as usize]);
        let b = m.receiver.frame.to_world(m.nodes[e.nodes[1] as usize]);
        let expect = if (a.x - 1.0).abs() < 1e-9 && (b.x - 1.0).abs() < 1e-9 {
            FaceClass::Light
        } else {
            FaceClass::Penumbra
        };
        assert_eq!(classes[1], expect, "D0 edge {a} - {b}");
    }
    // Where the D0 edge next to the light face meets the lateral ones, umbra,
    // penumbra and light touch: the two near corners of the footprint are singular.
    let singular: Vec<DVec3> = m
        .singular_vertices()
        .iter()
        .map(|&n| m.receiver.frame.to_world(m.nodes[n as usize]))
        .collect();
    for corner in [DVec3::new(1.0, -0.3, 0.0), DVec3::new(1.0, 0.3, 0.0)] {
        assert!(
            singular.iter().any(|p| p.distance(corner) < 1e-9),
            "{corner} in {singular:?}"
        );
    }
    assert!(
        singular.iter().all(|p| (p.x - 1.0).abs() < 1e-9),
        "{singular:?}"
    );
    let v = mesh::verify(&s, &mesh::mesh_scene(&s), 4000, 3).unwrap();
    assert!(v.passed, "{v:?}");
}

#[test]
fn receiver_partly_behind_the_light_plane() {
    // A wall x = 2 reaching above the light's plane (z = 2): above it, nothing is lit.
    let wall = Polygon::new(vec![
        DVec3::new(2.0, -2.0, 0.0),
        DVec3::new(2.0, 2.0, 0.0),
        DVec3::new(2.0, 2.0, 3.0),
        DVec3::new(2.0, -2.0, 3.0),
    ]);
    let s = scene(
        vec![
            quad(-5.0, 5.0, -5.0, 5.0, 0.0),
            wall,
            quad(0.5, 1.0, -0.5, 0.5, 1.0),
        ],
        light(1.0, 2.0),
    );
    let m = mesh::mesh_receiver(&s, 1);
    assert!(m
        .edges
        .iter()
        .any(|e| e.events.contains(&Event::SourcePlane)));
    let above = &m.faces[face_at(&m, &s, DVec3::new(2.0, 0.0, 2.5))];
    assert_eq!(above.class, FaceClass::Umbra);
    assert!(above.structure.is_empty());
    let covered: f64 = m.faces.iter().map(|f| f.area).sum();
    assert!((covered - 12.0).abs() < 1e-9);
    let v = mesh::verify(&s, &mesh::mesh_scene(&s), 4000, 5).unwrap();
    assert!(v.passed, "{v:?}");
}

#[test]
fn crossed_bars_need_eee_traces() {
    // Two thin bars at different heights, crossing at 90 degrees and rotated
    // against the light: the crossing of their edges' projections sweeps
    // across the light's edges, which only EEE events describe.
    let bar = |h: f64, angle: f64| {
        let (c, s) = (angle.cos(), angle.sin());
        let p = |u: f64, v: f64| DVec3::new(u * c - v * s, u * s + v * c, h);
        Polygon::new(vec![
            p(-1.5, -0.05),
            p(1.5, -0.05),
            p(1.5, 0.05),
            p(-1.5, 0.05),
        ])
    };
    let s = scene(
        vec![
            quad(-5.0, 5.0, -5.0, 5.0, 0.0),
            bar(1.0, 0.3),
            bar(1.4, 0.3 + 1.4),
        ],
        light(1.0, 2.0),
    );
    let m = floor_mesh(&s);
    let eee: Vec<_> = m
        .edges
        .iter()
        .filter(|e| e.events.iter().any(|ev| ev.kind() == "EEE"))
        .collect();
    assert!(!eee.is_empty(), "the mesh keeps EEE edges");
    assert!(
        eee.iter().all(|e| e.order == Some(2)),
        "bars rotated against the light: D2"
    );
    // On both sides of every EEE edge the structures differ, and the edge is
    // where they change: points just off its middle have the two faces' structures.
    for e in &eee {
        let (a, b) = (m.nodes[e.nodes[0] as usize], m.nodes[e.nodes[1] as usize]);
        let [Some(f0), Some(f1)] = e.faces else {
            continue;
        };
        assert_ne!(
            m.faces[f0 as usize].structure,
            m.faces[f1 as usize].structure
        );
        let len = a.distance(b);
        if len < 1e-4 {
            continue;
        }
        let mid = 0.5 * (a + b);
        let normal = DVec2::new(-(b - a).y, (b - a).x).normalize() * 1e-7;
        let left = from_point(&s, &m.receiver.query(mid + normal)).structure();
        let right = from_point(&s, &m.receiver.query(mid - normal)).structure();
        assert_ne!(
            left, right,
            "the structure changes across the EEE trace at {mid:?}"
        );
    }
    let v = mesh::verify(&s, &mesh::mesh_scene(&s), 20000, 9).unwrap();
    assert!(v.passed, "{v:?}");
}

#[test]
fn every_built_in_scene_and_light_position_verifies() {
    for info in builtin::list() {
        for k in 0..info.light_positions {
            let s = builtin::load(info.name, k).unwrap();
            let m = mesh::mesh_scene(&s);
            let v = mesh::verify(&s, &m, 3000, 11 + k as u64).unwrap();
            assert!(v.passed, "{} light {k}: {v:?}", info.name);
            assert!(v.purity >= 0.999 && v.spurious_edges == 0);
        }
    }
}

#[test]
fn random_scenes_verify() {
    if let Ok(seed) = std::env::var("DEBUG_SEED") {
        let s = common::random_scene(seed.parse().unwrap());
        let m = mesh::mesh_scene(&s);
        let sampler = penumbra::scene::SurfaceSampler::new(&s).unwrap();
        let mut r = common::rng(1);
        let mut shown = 0;
        for _ in 0..4000 {
            let (id, p) = sampler.sample(&mut r);
            let rm = &m.receivers[id as usize];
            let l = rm.receiver.frame.to_local(p);
            let Some(f) = rm.locate(l) else { continue };
            let st = from_point(&s, &rm.receiver.query(l)).structure();
            if st != rm.faces[f].structure && shown < 6 {
                shown += 1;
                let show = |x: &penumbra::backprojection::Structure| {
                    x.iter()
                        .map(|l| {
                            l.iter()
                                .map(|x| x.to_string())
                                .collect::<Vec<_>>()
                                .join(" ")
                        })
                        .collect::<Vec<_>>()
                };
                eprintln!(
                    "receiver {id}: face {:?}\n  point {:?}",
                    show(&rm.faces[f].structure),
                    show(&st)
                );
            }
        }
        return;
    }
    let mut failures = Vec::new();
    for seed in 0..24 {
        let s = common::random_scene(seed);
        let v = mesh::verify(&s, &mesh::mesh_scene(&s), 4000, seed).unwrap();
        if !v.passed {
            failures.push((seed, v));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

#[test]
fn horizon_vertices_with_an_object_standing_on_the_receiver() {
    // The light stands upright across the floor's plane: the effective source
    // has horizon vertices on the floor's plane, and a slanted post standing on
    // the floor sweeps over them (EV events of a horizon vertex and an edge
    // touching the receiver).
    let text = r#"{"polygons": [
        {"vertices": [[-3,-3,0],[3,-3,0],[3,0.5,0],[-3,0.5,0]]},
        {"vertices": [[0,-1.2,0],[0,-0.8,0],[0.15,-1.0,0.3]]}],
      "light": {"vertices": [[0.5,0,-0.3],[0.5,0,0.7],[-0.5,0,0.7],[-0.5,0,-0.3]], "radiance": 1}}"#;
    let s = Scene::build(
        penumbra::scene::json::parse(text, "horizon.json").unwrap(),
        "horizon.json",
    )
    .unwrap();
    let m = mesh::mesh_scene(&s);
    let horizon = m.receivers[0].edges.iter().any(|e| {
        e.events
            .iter()
            .any(|ev| matches!(ev, Event::SourceVertexEdge { .. }))
    });
    assert!(horizon);
    let v = mesh::verify(&s, &m, 40_000, 17).unwrap();
    assert!(v.passed && v.purity == 1.0, "{v:?}");
}

#[test]
fn a_polygon_piercing_the_light() {
    // A blade passes through the light: its trace is a fixed segment on the
    // light (labels ST, FE), whose ends and pieces generate events like the
    // light's own vertices and edges do.
    let text = r#"{"polygons": [
        {"vertices": [[-3,-3,0],[3,-3,0],[3,3,0],[-3,3,0]]},
        {"vertices": [[-0.1,-0.6,0.8],[0.1,0.6,0.8],[0.1,0.6,1.3],[-0.1,-0.6,1.3]]},
        {"vertices": [[-0.3,-0.25,0.5],[0.35,-0.3,0.5],[0.3,0.3,0.5],[-0.3,0.25,0.5]]}],
      "light": {"vertices": [[-0.5,-0.5,1],[-0.5,0.5,1],[0.5,0.5,1],[0.5,-0.5,1]], "radiance": 1}}"#;
    let s = Scene::build(
        penumbra::scene::json::parse(text, "pierce.json").unwrap(),
        "pierce.json",
    )
    .unwrap();
    let m = mesh::mesh_scene(&s);
    let trace_events = m.receivers[0]
        .edges
        .iter()
        .flat_map(|e| &e.events)
        .filter(|ev| ev.family().contains("trace"))
        .count();
    assert!(
        trace_events > 0,
        "the trace's events are on the floor's mesh"
    );
    let v = mesh::verify(&s, &m, 40_000, 19).unwrap();
    assert!(v.passed && v.purity == 1.0, "{v:?}");
}
