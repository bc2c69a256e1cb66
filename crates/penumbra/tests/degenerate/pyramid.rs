//! Non-convex occluders, the pyramid's sides, the light's plane.

use crate::support::*;

#[test]
fn non_convex_occluders() {
    let l_inside = hpoly(
        &[
            (-0.2, -0.2),
            (0.1, -0.2),
            (0.1, -0.1),
            (-0.1, -0.1),
            (-0.1, 0.2),
            (-0.2, 0.2),
        ],
        0.5,
    );
    let l_crossing = hpoly(
        &[
            (0.0, -0.1),
            (0.4, -0.1),
            (0.4, 0.0),
            (0.1, 0.0),
            (0.1, 0.4),
            (0.0, 0.4),
        ],
        0.5,
    );
    // A U whose prongs reach far beyond the pyramid: clipping them bridges the
    // prongs along a pyramid side (outside the light).
    let u_bridged = long_u(0.5);
    let cases = [
        ("L inside", l_inside, 2, BackprojectionType::SimpleConcave),
        (
            "L crossing the source edges",
            l_crossing,
            2,
            BackprojectionType::Disconnected,
        ),
        (
            "U with a bridge",
            u_bridged,
            2,
            BackprojectionType::Disconnected,
        ),
    ];
    for (k, (what, occ, loops, kind)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], square_light());
        let q = on(&s, DVec3::ZERO);
        let expected = exact_disjoint(&s, &q, &[&occ]);
        let c = check_exact(&s, &q, expected, 500 + k as u64, what);
        assert_eq!(
            c.e.instance.loops.len(),
            loops,
            "{what}: {}",
            describe(&c.e.instance)
        );
        assert_eq!(c.e.instance.backprojection_type(&s), Some(kind), "{what}");
        for (j, p) in [v(0.13, 0.0, -0.07), v(-0.3, 0.0, 0.25), v(0.45, 0.0, 0.1)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&occ]);
            check_exact(&s, &q, expected, 510 + 10 * k as u64 + j as u64, what);
        }
    }
}

#[test]
fn occluders_crossing_the_pyramid_boundary() {
    let cases = [
        // Half of the scene, edge parallel to the light's.
        (
            "half plane",
            hpoly(&[(0.1, -2.0), (2.0, -2.0), (2.0, 2.0), (0.1, 2.0)], 0.5),
        ),
        // A long skewed bar across the shaft.
        (
            "skewed bar",
            hpoly(&[(-2.0, -0.3), (2.0, 0.1), (2.0, 0.25), (-2.0, -0.15)], 0.6),
        ),
        // A tilted quad reaching below the receiver point's level (through the floor).
        (
            "through the floor",
            vec![
                v(0.15, -0.5, -0.3),
                v(0.15, -0.5, 0.3),
                v(0.1, 0.8, 0.3),
                v(0.1, 0.8, -0.3),
            ],
        ),
    ];
    for (k, (what, occ)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], square_light());
        for (j, p) in [v(0.0, 0.0, 0.0), v(0.3, 0.0, 0.2), v(-0.4, 0.0, -0.1)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&occ]);
            check_exact(&s, &q, expected, 600 + 10 * k as u64 + j as u64, what);
        }
    }
}

#[test]
fn occluders_piercing_the_light() {
    // Vertical plates in the plane x = 0.1 crossing the light's plane y = 1.
    let pierce = |z0: f64, z1: f64| {
        vec![
            v(0.1, 0.5, z0),
            v(0.1, 0.5, z1),
            v(0.1, 1.5, z1),
            v(0.1, 1.5, z0),
        ]
    };
    let p = v(0.5, 0.0, 0.0);
    let cases: Vec<(&str, Vec<DVec3>, BTreeSet<&'static str>)> = vec![
        // The trace is inside the light: a hole bounded by two X and two V.
        ("trace inside", pierce(-0.2, 0.2), set(&["S", "V", "X"])),
        // The trace crosses two source edges: ST labels, two components.
        ("trace across", pierce(-0.8, 0.8), set(&["S", "SE", "ST"])),
        // One piercing edge meets the light's plane on source edge z = -0.5.
        (
            "pierces on a source edge",
            pierce(-0.5, 0.2),
            set(&["S", "SE", "ST", "V", "X"]),
        ),
    ];
    for (k, (what, occ, expect_kinds)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], square_light());
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&occ]);
        let c = check_exact(&s, &q, expected, 700 + k as u64, what);
        let got = kinds(&c.e.instance);
        assert!(
            got.is_subset(&expect_kinds) && got.contains(if k == 0 { "X" } else { "ST" }),
            "{what}: {}",
            describe(&c.e.instance)
        );
        for (j, p) in [
            v(0.3, 0.0, 0.1),
            v(-0.2, 0.0, -0.3),
            v(0.1 + 1e-12, 0.0, 0.0),
        ]
        .into_iter()
        .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&occ]);
            check_exact(&s, &q, expected, 710 + 10 * k as u64 + j as u64, what);
        }
    }
    // A triangle crossing the light's plane at its vertex (0, 1, 0) and
    // through its opposite edge: the trace starts at a vertex in the plane.
    let tri = vec![v(0.0, 1.0, 0.0), v(0.3, 0.7, 0.1), v(-0.1, 1.3, 0.2)];
    let s = build(vec![floor(), poly(&tri)], square_light());
    for (j, p) in [v(0.5, 0.0, 0.5), v(-0.4, 0.0, -0.2), v(0.3, 0.0, -0.6)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&tri]);
        check_exact(
            &s,
            &q,
            expected,
            730 + j as u64,
            "vertex in the light's plane",
        );
    }
    // A plate through the light's corner: its piercing edge meets the light's
    // plane exactly at source vertex (0.5, 1, 0.5).
    let corner = vec![
        v(0.5, 0.5, 0.5),
        v(0.5, 0.5, 0.1),
        v(0.5, 1.5, 0.1),
        v(0.5, 1.5, 0.5),
    ];
    let s = build(vec![floor(), poly(&corner)], square_light());
    for (j, p) in [v(0.8, 0.0, 0.2), v(0.9, 0.0, -0.1)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&corner]);
        check_exact(
            &s,
            &q,
            expected,
            740 + j as u64,
            "pierces at a source vertex",
        );
    }
    // The trace of one plate meets the projection of another's edge: FE labels.
    let wall = pierce(-0.8, 0.8);
    let shelf = hplate(0.2, 0.4, -0.05, 0.05, 0.5);
    let s = build(vec![floor(), poly(&wall), shelf.clone()], square_light());
    let q = on(&s, p);
    // The wall hides the band between its trace x = 0.1 and the projection of
    // its bottom edge x = -0.3; the shelf adds [0.1, 0.3] x [-0.1, 0.1] beyond it.
    let band = projection_of(&s, &q, &wall);
    let bump = on_light(&s, &[(0.1, -0.1), (0.3, -0.1), (0.3, 0.1), (0.1, 0.1)]);
    let expected = exact_minus_holes(&s, &q, &[band, bump]);
    let c = check_exact(&s, &q, expected, 750, "trace meets a projected edge");
    assert!(
        kinds(&c.e.instance).contains("FE"),
        "{}",
        describe(&c.e.instance)
    );
    // Two plates crossing each other and the light: their traces cross (FF).
    let cross = vec![
        v(-0.3, 0.6, 0.1),
        v(0.3, 0.6, 0.1),
        v(0.3, 1.4, 0.1),
        v(-0.3, 1.4, 0.1),
    ];
    let s = build(
        vec![floor(), poly(&pierce(-0.3, 0.3)), poly(&cross)],
        square_light(),
    );
    let mut seen = BTreeSet::new();
    for (j, p) in [
        v(0.5, 0.0, 0.6),
        v(0.4, 0.0, 0.5),
        v(-0.3, 0.0, 0.6),
        v(0.65, 0.0, -0.15),
    ]
    .into_iter()
    .enumerate()
    {
        let c = check(&s, &on(&s, p), 760 + j as u64, "crossing plates");
        seen.extend(kinds(&c.e.instance));
    }
    assert!(seen.contains("FF"), "{seen:?}");
}

#[test]
fn occluders_behind_and_touching_the_light() {
    let light = square_light();
    let cases: Vec<(&str, Vec<DVec3>)> = vec![
        (
            "behind the light",
            hpoly(&[(-0.2, -0.2), (0.2, -0.2), (0.2, 0.2), (-0.2, 0.2)], 1.5),
        ),
        (
            "touching the light's plane outside it",
            vec![v(0.7, 1.0, -0.2), v(0.7, 1.0, 0.2), v(1.0, 1.6, 0.0)],
        ),
        (
            "touching the light at its centre from behind",
            vec![v(0.0, 1.0, 0.0), v(0.3, 1.4, 0.0), v(0.0, 1.4, 0.3)],
        ),
        // In the light's plane: documented never to occlude.
        (
            "in the light's plane",
            hpoly(&[(-0.2, -0.2), (0.2, -0.2), (0.2, 0.2), (-0.2, 0.2)], 1.0),
        ),
    ];
    for (k, (what, occ)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], light.clone());
        for (j, p) in [v(0.0, 0.0, 0.0), v(0.6, 0.0, 0.3)].into_iter().enumerate() {
            let c = check(&s, &on(&s, p), 800 + 10 * k as u64 + j as u64, what);
            assert_eq!(
                c.e.instance.class,
                FaceClass::Light,
                "{what}: {}",
                describe(&c.e.instance)
            );
        }
    }
    // A lamp housing: four walls hanging from the light's edges (y in [0.8, 1]).
    let (a, y0) = (0.5, 0.8);
    let walls = [
        vec![v(-a, y0, -a), v(a, y0, -a), v(a, 1.0, -a), v(-a, 1.0, -a)],
        vec![v(a, y0, -a), v(a, y0, a), v(a, 1.0, a), v(a, 1.0, -a)],
        vec![v(a, y0, a), v(-a, y0, a), v(-a, 1.0, a), v(a, 1.0, a)],
        vec![v(-a, y0, a), v(-a, y0, -a), v(-a, 1.0, -a), v(-a, 1.0, a)],
    ];
    let mut polys = vec![floor()];
    polys.extend(walls.iter().map(|w| poly(w)));
    let s = build(polys, light.clone());
    let q = on(&s, DVec3::ZERO);
    let c = check(&s, &q, 850, "inside the housing");
    assert_eq!(c.e.instance.class, FaceClass::Light);
    // From (1, 0, 0) the wall x = 0.5 hides the strip [0.375, 0.5] x [-0.5, 0.5];
    // the others lie outside, touching the source edges along their lines.
    let q = on(&s, v(1.0, 0.0, 0.0));
    let expected = exact_disjoint(&s, &q, &[&walls[1]]);
    let c = check_exact(&s, &q, expected, 851, "housing from outside");
    assert_eq!(c.e.instance.loops.len(), 1);
    assert_eq!(
        c.e.instance.loops[0].labels.len(),
        4,
        "{}",
        describe(&c.e.instance)
    );
    for (j, p) in [v(0.8, 0.0, 0.6), v(0.0, 0.0, 1.4), v(1.6, 0.0, -1.2)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        check(&s, &q, 852 + j as u64, "housing");
    }
    // The same housing with walls reaching above the light (y in [0.8, 1.2]):
    // their traces lie on the source edges.
    let walls: Vec<Vec<DVec3>> = walls
        .iter()
        .map(|w| {
            w.iter()
                .map(|&x| if x.y == 1.0 { v(x.x, 1.2, x.z) } else { x })
                .collect()
        })
        .collect();
    let mut polys = vec![floor()];
    polys.extend(walls.iter().map(|w| poly(w)));
    let s = build(polys, light.clone());
    let q = on(&s, v(1.0, 0.0, 0.0));
    let expected = exact_disjoint(&s, &q, &[&walls[1]]);
    check_exact(&s, &q, expected, 855, "housing through the light's plane");
    for (j, p) in [
        v(0.8, 0.0, 0.6),
        v(0.0, 0.0, 1.4),
        v(1.6, 0.0, -1.2),
        v(0.3, 0.0, 0.2),
    ]
    .into_iter()
    .enumerate()
    {
        check(
            &s,
            &on(&s, p),
            856 + j as u64,
            "housing through the light's plane",
        );
    }
    // A vertical triangle standing on the light's centre: from (0, 0, 0.3) its
    // apex projects onto itself.
    let fin = vec![v(0.0, 1.0, 0.0), v(-0.1, 0.7, 0.0), v(0.1, 0.7, 0.0)];
    let s = build(vec![floor(), poly(&fin)], light);
    for (j, p) in [v(0.0, 0.0, 0.3), v(0.2, 0.0, -0.4)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&fin]);
        let c = check_exact(&s, &q, expected, 860 + j as u64, "fin touching the light");
        assert_eq!(c.e.instance.loops.len(), 2, "{}", describe(&c.e.instance));
    }
}
