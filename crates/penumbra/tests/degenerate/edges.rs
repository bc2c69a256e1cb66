//! Parallel and collinear edges, points on EV critical planes.

use crate::support::*;

#[test]
fn occluder_edges_parallel_to_source_edges() {
    // Seen from the origin the plate covers [-0.2, 1.2] x [-0.2, 0.2] of the
    // light's plane: a notch cut into the source edge x = 0.5.
    let plate = hplate(-0.1, 0.6, -0.1, 0.1, 0.5);
    let s = build(vec![floor(), plate.clone()], square_light());
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.05, 0.0, 0.03), v(-0.2, 0.0, 0.1)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
        let c = check_exact(&s, &q, expected, 10 + k as u64, "parallel edges");
        let inst = &c.e.instance;
        assert_eq!(inst.class, FaceClass::Penumbra);
        assert_eq!(inst.loops.len(), 1, "{}", describe(inst));
        assert_eq!(
            inst.backprojection_type(&s),
            Some(BackprojectionType::SimpleConcave)
        );
        assert_eq!(inst.loops[0].labels.len(), 8, "{}", describe(inst));
        assert_eq!(kinds(inst), set(&["S", "SE", "V"]), "{}", describe(inst));
    }
}

#[test]
fn projected_edge_collinear_with_source_edge() {
    // (a) From the origin the plate projects to [0, 0.5] x [-0.2, 0.2]: its
    // right edge lies exactly on the source edge x = 0.5, covered from inside.
    let inner = hplate(0.0, 0.25, -0.1, 0.1, 0.5);
    let s = build(vec![floor(), inner.clone()], square_light());
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&inner.vertices]);
    let c = check_exact(&s, &q, expected, 20, "collinear from inside");
    assert_eq!(c.e.instance.loops.len(), 1);
    assert_eq!(
        c.e.instance.loops[0].labels.len(),
        8,
        "{}",
        describe(&c.e.instance)
    );

    // (b) The plate projects to [0.5, 1.2] x [-0.2, 0.2]: it touches the
    // source edge from outside along a segment and hides nothing.
    let outer = hplate(0.25, 0.6, -0.1, 0.1, 0.5);
    let s = build(vec![floor(), outer], square_light());
    let q = on(&s, DVec3::ZERO);
    let c = check(&s, &q, 21, "collinear from outside");
    assert_eq!(
        c.e.instance.class,
        FaceClass::Light,
        "{}",
        describe(&c.e.instance)
    );

    // (c) A tilted parallelogram whose edge AB lies in the plane through the
    // origin and the source edge x = 0.5: AB projects onto the whole source
    // edge (and beyond), so the source vertices on it are hidden.
    let (a, b) = (v(0.15, 0.3, -0.3), v(0.3, 0.6, 0.3));
    let shift = v(0.1, 0.0, 0.0);
    let tilted = vec![a, b, b - shift, a - shift];
    let s = build(vec![floor(), poly(&tilted)], square_light());
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&tilted]);
    let c = check_exact(&s, &q, expected, 22, "edge projecting onto a source edge");
    let inst = &c.e.instance;
    assert_eq!(inst.loops.len(), 1);
    assert_eq!(inst.loops[0].labels.len(), 4, "{}", describe(inst));
    assert_eq!(kinds(inst), set(&["S", "SE"]), "{}", describe(inst));
    // Moving off the critical plane changes the value continuously.
    for dx in [1e-12, -1e-12, 1e-7, -1e-7] {
        let q = on(&s, v(dx, 0.0, 0.0));
        let expected = exact_disjoint(&s, &q, &[&tilted]);
        check_exact(&s, &q, expected, 23, "next to the critical plane");
    }
}

#[test]
fn receiver_on_ev_critical_planes() {
    let cases: Vec<(&str, Vec<DVec3>, Option<FaceClass>)> = vec![
        // A vertex projects onto the interior of source edge z = 0.5, from inside.
        (
            "vertex on a source edge, inside",
            vec![v(0.0, 0.5, 0.25), v(-0.1, 0.5, 0.0), v(0.1, 0.5, 0.0)],
            Some(FaceClass::Penumbra),
        ),
        // ... and from outside: it touches the light at one point.
        (
            "vertex on a source edge, outside",
            vec![v(0.0, 0.5, 0.25), v(-0.1, 0.5, 0.5), v(0.1, 0.5, 0.5)],
            Some(FaceClass::Light),
        ),
        // An edge projects through source vertex (0.5, 0.5).
        (
            "edge through a source vertex",
            vec![v(0.0, 0.5, 0.0), v(0.4, 0.5, 0.4), v(0.4, 0.5, 0.0)],
            Some(FaceClass::Penumbra),
        ),
        // A vertex projects onto source vertex (0.5, 0.5), one edge along x = 0.5.
        (
            "vertex on a source vertex, edge on a source edge",
            vec![v(0.0, 0.5, 0.0), v(0.25, 0.5, 0.25), v(0.25, 0.5, 0.0)],
            Some(FaceClass::Penumbra),
        ),
        // Touching the light only at its corner, edges along the source edges' lines.
        (
            "vertex on a source vertex, outside",
            vec![v(0.25, 0.5, 0.25), v(0.4, 0.5, 0.25), v(0.25, 0.5, 0.4)],
            Some(FaceClass::Light),
        ),
        // A vertex projects onto a source vertex from inside, edges inside.
        (
            "vertex on a source vertex, inside",
            vec![v(0.25, 0.5, 0.25), v(0.1, 0.5, 0.2), v(0.2, 0.5, 0.1)],
            Some(FaceClass::Penumbra),
        ),
    ];
    for (k, (what, tri, class)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&tri)], square_light());
        for (j, p) in [
            v(0.0, 0.0, 0.0),
            v(0.0, 0.0, 1e-12),
            v(0.0, 0.0, -1e-12),
            v(1e-7, 0.0, 1e-7),
            v(-1e-7, 0.0, -1e-7),
        ]
        .into_iter()
        .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&tri]);
            let c = check_exact(&s, &q, expected, 30 + 10 * k as u64 + j as u64, what);
            if j == 0 {
                if let Some(class) = class {
                    assert_eq!(
                        c.e.instance.class,
                        class,
                        "{what}: {}",
                        describe(&c.e.instance)
                    );
                }
            }
        }
    }
}
