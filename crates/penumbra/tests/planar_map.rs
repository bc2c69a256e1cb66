//! The receiver mesh as a planar map: shared nodes, edges that know both of
//! their faces, faces as closed cycles of half-edges, and the one face
//! evaluation, checked on built-in scenes and a random-scene sample.

use glam::DVec2;
use penumbra::backprojection::from_point;
use penumbra::geometry::polygon2d::signed_area;
use penumbra::irradiance::{self, real::Dual3};
use penumbra::mesh::{self, HalfEdge, ReceiverMesh};
use penumbra::scene::{builtin, Scene};

/// Every structural invariant of the map of one receiver.
fn check_map(m: &ReceiverMesh, what: &str) {
    let mut used = vec![false; m.nodes.len()];
    for e in &m.edges {
        assert_ne!(e.nodes[0], e.nodes[1], "{what}: an edge is a loop");
        used[e.nodes[0] as usize] = true;
        used[e.nodes[1] as usize] = true;
    }
    assert!(used.iter().all(|&u| u), "{what}: a node no edge uses");
    // Each side of an edge bordering a face appears exactly once among that
    // face's cycles, and nowhere else.
    let mut seen = vec![[0u32; 2]; m.edges.len()];
    for (f, face) in m.faces.iter().enumerate() {
        for cycle in std::iter::once(&face.outer).chain(&face.holes) {
            assert!(!cycle.is_empty(), "{what}: face {f} has an empty cycle");
            let n = cycle.len();
            for k in 0..n {
                let (h, next): (HalfEdge, HalfEdge) = (cycle[k], cycle[(k + 1) % n]);
                assert_eq!(
                    h.face(&m.edges),
                    Some(f as u32),
                    "{what}: face {f} not left of {h:?}"
                );
                assert_eq!(
                    h.destination(&m.edges),
                    next.origin(&m.edges),
                    "{what}: face {f}'s cycle is not closed at {k}"
                );
                seen[h.edge as usize][usize::from(!h.forward)] += 1;
            }
        }
        // The cycles bound the face's area: outer positive, holes negative.
        // Areas about each ring's first point: no cancellation on small faces.
        let rings: Vec<Vec<DVec2>> = m
            .face_rings(f)
            .into_iter()
            .map(|r| r.iter().map(|&p| p - r[0]).collect())
            .collect();
        let area: f64 = rings.iter().map(|r| signed_area(r)).sum();
        assert!(
            (area - face.area).abs() <= 1e-9 * face.area.max(1e-12),
            "{what}: face {f} cycles enclose {area}, face area {}",
            face.area
        );
        assert!(
            signed_area(&rings[0]) > 0.0,
            "{what}: face {f} outer cycle is clockwise"
        );
        assert!(
            m.face_contains(f, face.sample),
            "{what}: face {f} sample outside it"
        );
    }
    for (k, (e, seen)) in m.edges.iter().zip(&seen).enumerate() {
        for (side, (face, count)) in e.faces.iter().zip(seen).enumerate() {
            let expected = u32::from(face.is_some());
            assert_eq!(
                *count, expected,
                "{what}: edge {k} side {side} in {count} cycles"
            );
        }
    }
}

#[test]
fn every_builtin_receiver_is_a_planar_map() {
    for info in builtin::list() {
        let scene = builtin::load(info.name, info.light_positions / 2).unwrap();
        let sm = mesh::mesh_scene(&scene);
        for (r, m) in sm.receivers.iter().enumerate() {
            check_map(m, &format!("{} receiver {r}", info.name));
        }
    }
}

#[test]
fn generated_scenes_are_planar_maps() {
    for name in ["tables-2", "clutter-30", "sphere-50"] {
        let scene = builtin::load(name, 0).unwrap();
        let sm = mesh::mesh_scene(&scene);
        assert!(sm.failures.is_empty(), "{name}: {:?}", sm.failures);
        for (r, m) in sm.receivers.iter().enumerate() {
            check_map(m, &format!("{name} receiver {r}"));
        }
    }
}

/// The face evaluation agrees with the from-point evaluation at every face's
/// sample, its two number types agree, and its gradient matches central
/// differences along the receiver's two axes.
#[test]
fn face_irradiance_is_exact_and_differentiates() {
    let scene: Scene = builtin::load("simple-desk", 0).unwrap();
    let sm = mesh::mesh_scene(&scene);
    let size = scene.tolerance().diameter;
    let mut penumbra_faces = 0;
    for (m, f, face) in sm.receivers.iter().flat_map(|m| {
        m.faces
            .iter()
            .enumerate()
            .map(move |(f, face)| (m, f, face))
    }) {
        let p = face.sample;
        let value: f64 = m.face_irradiance(&scene, f, p);
        let dual: Dual3 = m.face_irradiance(&scene, f, p);
        let exact = irradiance::value_at_point(&scene, &m.receiver.query(p));
        let scale = irradiance::unoccluded(&scene, &m.receiver.query(p)).max(1e-300);
        assert!(
            (value - dual.v).abs() <= 1e-12 * scale,
            "face {f}: f64 {value} vs dual {}",
            dual.v
        );
        assert!(
            (value - exact).abs() <= 1e-9 * scale,
            "face {f}: face {value} vs from-point {exact}"
        );
        assert_eq!(
            from_point(&scene, &m.receiver.query(p)).structure(),
            face.structure,
            "face {f}: its sample's structure"
        );
        if face.class != penumbra::backprojection::FaceClass::Penumbra {
            continue;
        }
        penumbra_faces += 1;
        let frame = &m.receiver.frame;
        for (axis, dir3) in [(DVec2::X, frame.u), (DVec2::Y, frame.v)] {
            // Small enough for the curvature of small faces' irradiance,
            // large enough for round-off (relative 1e-16 / 1e-8).
            let h = 1e-8 * size;
            let fd = (m.face_irradiance::<f64>(&scene, f, p + axis * h)
                - m.face_irradiance::<f64>(&scene, f, p - axis * h))
                / (2.0 * h);
            let analytic = dual.d.dot(dir3);
            assert!(
                (fd - analytic).abs() <= 1e-6 * scale / size + 1e-5 * analytic.abs(),
                "face {f}: d/d{axis} analytic {analytic}, central difference {fd}"
            );
        }
    }
    assert!(
        penumbra_faces > 50,
        "the desk scene has {penumbra_faces} penumbra faces"
    );
}
