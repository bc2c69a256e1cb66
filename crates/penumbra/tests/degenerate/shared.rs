//! Occluders sharing edges, overlapping, containing and touching projections.

use crate::support::*;

#[test]
fn welded_closed_box() {
    let (lo, hi) = (v(-0.15, 0.4, -0.15), v(0.15, 0.6, 0.15));
    let mut polys = vec![floor()];
    polys.extend(closed_box(lo, hi));
    assert_eq!(polys.len(), 7);
    let s = build(polys, square_light());
    // Straight below, the box's shadow on the light is its bottom face's.
    let q = on(&s, DVec3::ZERO);
    let bottom = vec![
        v(lo.x, lo.y, lo.z),
        v(hi.x, lo.y, lo.z),
        v(hi.x, lo.y, hi.z),
        v(lo.x, lo.y, hi.z),
    ];
    let expected = exact_disjoint(&s, &q, &[&bottom]);
    let c = check_exact(&s, &q, expected, 100, "closed box from below");
    let inst = &c.e.instance;
    assert_eq!(inst.loops.len(), 2, "{}", describe(inst));
    let topo = s.topology();
    for lab in &inst
        .loops
        .iter()
        .find(|l| l.labels.len() == 4 && kinds_of(l) == set(&["V"]))
        .expect("the hole: four V labels")
        .labels
    {
        let Label::V(w) = *lab else { unreachable!() };
        assert_eq!(topo.vertex(w).y, lo.y, "hole vertices are bottom vertices");
    }
    // Elsewhere: the silhouette of the box is made of welded edges.
    let mut k = 0;
    for x in [0.3, 0.6, 0.9, 1.3] {
        for z in [0.0, 0.1, 0.45] {
            let q = on(&s, v(x, 0.0, z));
            let c = check(&s, &q, 110 + k, "closed box");
            assert_silhouette_labels(&s, &q, &c.e.instance, "closed box");
            k += 1;
        }
    }
}

fn kinds_of(l: &penumbra::backprojection::Loop) -> BTreeSet<&'static str> {
    kinds(&Instance {
        loops: vec![l.clone()],
        class: FaceClass::Penumbra,
        degenerate: false,
        carriers: Vec::new(),
    })
}

#[test]
fn welded_open_box() {
    // A square tube (four walls, open at both ends) above the origin: looking
    // up through it, only the top rim bounds the visible part.
    let (x, y0, y1) = (0.2, 0.3, 0.7);
    let walls = vec![
        poly(&[v(-x, y0, -x), v(x, y0, -x), v(x, y1, -x), v(-x, y1, -x)]),
        poly(&[v(x, y0, -x), v(x, y0, x), v(x, y1, x), v(x, y1, -x)]),
        poly(&[v(x, y0, x), v(-x, y0, x), v(-x, y1, x), v(x, y1, x)]),
        poly(&[v(-x, y0, x), v(-x, y0, -x), v(-x, y1, -x), v(-x, y1, x)]),
    ];
    let mut polys = vec![floor()];
    polys.extend(walls.clone());
    let s = build(polys, square_light());
    assert_eq!(s.topology().edge_count(), 4 + 12, "welded walls");
    let q = on(&s, DVec3::ZERO);
    let c = check(&s, &q, 120, "through the tube");
    let inst = &c.e.instance;
    assert_eq!(inst.loops.len(), 1, "{}", describe(inst));
    assert_eq!(kinds(inst), set(&["V"]), "{}", describe(inst));
    let rim: Vec<DVec3> = [(-x, -x), (x, -x), (x, x), (-x, x)]
        .iter()
        .map(|&(a, b)| project(&s, q.point, v(a, y1, b)))
        .collect();
    let e = polygon_irradiance(q.point, q.normal, &rim);
    assert!(
        (c.e.irradiance - e).abs() < 1e-12,
        "{} vs {e}",
        c.e.irradiance
    );
    let mut k = 0;
    for px in [0.1, 0.25, 0.5, 0.8] {
        for pz in [0.0, 0.2, 0.3] {
            let q = on(&s, v(px, 0.0, pz));
            let c = check(&s, &q, 130 + k, "open box");
            assert_silhouette_labels(&s, &q, &c.e.instance, "open box");
            k += 1;
        }
    }
}

#[test]
fn folded_pair_of_quads() {
    // A roof: two quads welded along the ridge (0, 0.6, z), eaves at x = +-0.15, y = 0.45.
    let (r, e) = (0.6, 0.45);
    let left = vec![
        v(0.0, r, -0.2),
        v(0.0, r, 0.2),
        v(-0.15, e, 0.2),
        v(-0.15, e, -0.2),
    ];
    let right = vec![
        v(0.0, r, 0.2),
        v(0.0, r, -0.2),
        v(0.15, e, -0.2),
        v(0.15, e, 0.2),
    ];
    let s = build(vec![floor(), poly(&left), poly(&right)], square_light());
    assert_eq!(s.topology().edge_count(), 4 + 7);
    let mut k = 0;
    for px in [0.0, 0.3, 0.9, 1.2] {
        for pz in [0.0, 0.25] {
            let q = on(&s, v(px, 0.0, pz));
            let c = check(&s, &q, 140 + k, "roof");
            assert_silhouette_labels(&s, &q, &c.e.instance, "roof");
            k += 1;
        }
    }
    // From below the ridge both faces are seen from beneath: the ridge is not
    // a silhouette, the two projections only share it.
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&left, &right]);
    let c = check_exact(&s, &q, expected, 150, "roof from below");
    assert_eq!(c.e.instance.loops.len(), 2);
    assert_eq!(
        kinds(&c.e.instance),
        set(&["S", "V"]),
        "{}",
        describe(&c.e.instance)
    );
    // From (0.6, 0, 0) the right face is seen edge-on (its plane contains the
    // point): only the left face hides the light, the ridge bounds it.
    let q = on(&s, v(0.6, 0.0, 0.0));
    let expected = exact_disjoint(&s, &q, &[&left]);
    check_exact(&s, &q, expected, 160, "roof face edge-on");
    for dx in [1e-12, -1e-12, 1e-7, -1e-7] {
        let q = on(&s, v(0.6 + dx, 0.0, 0.0));
        check(&s, &q, 161, "roof face nearly edge-on");
    }
}

#[test]
fn coplanar_adjacent_occluders() {
    // (a) Welded: two plates sharing an edge, one rectangle in projection.
    let a = hplate(-0.1, 0.0, -0.1, 0.1, 0.5);
    let b = hplate(0.0, 0.1, -0.1, 0.1, 0.5);
    let s = build(vec![floor(), a.clone(), b.clone()], square_light());
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.1, 0.0, 0.05), v(0.7, 0.0, 0.2)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&a.vertices, &b.vertices]);
        let c = check_exact(&s, &q, expected, 210 + k as u64, "welded coplanar plates");
        assert_silhouette_labels(&s, &q, &c.e.instance, "welded coplanar plates");
    }
    // (b) A T-junction: B's edge x = 0 is part of A's, not welded.
    let b = hplate(0.0, 0.1, -0.05, 0.05, 0.5);
    let s = build(vec![floor(), a.clone(), b.clone()], square_light());
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.1, 0.0, 0.05), v(0.7, 0.0, 0.2)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&a.vertices, &b.vertices]);
        check_exact(&s, &q, expected, 220 + k as u64, "T-junction");
    }
    // (c) The T-junction resolved: A gets B's corner as an extra vertex on
    // its edge, so that the shared part is one welded edge, and A's edge
    // x = 0 is two collinear edges meeting at a vertex.
    let a = poly(&[
        v(-0.1, 0.5, -0.1),
        v(0.0, 0.5, -0.1),
        v(0.0, 0.5, -0.05),
        v(0.0, 0.5, 0.05),
        v(0.0, 0.5, 0.1),
        v(-0.1, 0.5, 0.1),
    ]);
    let s = build(vec![floor(), a.clone(), b.clone()], square_light());
    assert_eq!(s.topology().edge_count(), 4 + 6 + 3);
    for (k, p) in [
        v(0.0, 0.0, 0.0),
        v(0.1, 0.0, 0.05),
        v(0.7, 0.0, 0.2),
        v(-0.6, 0.0, -0.1),
    ]
    .into_iter()
    .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&a.vertices, &b.vertices]);
        let c = check_exact(&s, &q, expected, 225 + k as u64, "T-vertex welded");
        assert_silhouette_labels(&s, &q, &c.e.instance, "T-vertex welded");
    }
    // (d) A rug lying on the floor (coplanar with the receiver) hides nothing.
    let s = build(
        vec![floor(), hplate(-0.5, 0.5, -0.5, 0.5, 0.0)],
        square_light(),
    );
    for p in [v(0.0, 0.0, 0.0), v(0.5, 0.0, 0.5), v(0.8, 0.0, 0.1)] {
        let c = check(&s, &on(&s, p), 229, "rug");
        assert_eq!(c.e.instance.class, FaceClass::Light);
    }
}

#[test]
fn regression_projections_overlapping_exactly_along_an_edge() {
    // From the origin plate A projects to [-0.2, 0] x [-0.2, 0.2] and plate B,
    // lower, to [0, 0.2] x [-0.2, 0.2]: they share the line x = 0, and their
    // top and bottom edges are collinear in projection (not in space).
    let a = hplate(-0.1, 0.0, -0.1, 0.1, 0.5);
    let b = hplate(0.0, 0.05, -0.05, 0.05, 0.25);
    let s = build(vec![floor(), a.clone(), b.clone()], square_light());
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&a.vertices, &b.vertices]);
    let c = check_exact(&s, &q, expected, 200, BUG_EE);
    assert_eq!(c.e.instance.loops.len(), 2);
}

#[test]
fn regression_coplanar_occluders_with_collinear_unwelded_edges() {
    // Coplanar plates overlapping on [0, 0.02] x [-0.1, 0.05]; their bottom
    // edges lie on one line z = -0.1 and share no vertex.
    let a = hplate(-0.1, 0.02, -0.1, 0.1, 0.5);
    let b = hplate(0.0, 0.1, -0.1, 0.05, 0.5);
    let s = build(vec![floor(), a, b], square_light());
    let q = on(&s, DVec3::ZERO);
    let union = on_light(
        &s,
        &[
            (-0.2, -0.2),
            (0.2, -0.2),
            (0.2, 0.1),
            (0.04, 0.1),
            (0.04, 0.2),
            (-0.2, 0.2),
        ],
    );
    let expected = exact_minus_holes(&s, &q, &[union]);
    // Collinear in space, the edges are collinear from every point: the error
    // is not confined to a critical surface. Count the damage at random
    // points whose instance uses that EE label.
    let mut r = common::rng(232);
    let (mut used, mut wrong, mut non_finite) = (0, 0, 0);
    for k in 0..300 {
        let q = on(
            &s,
            v(r.random_range(-0.6..0.6), 0.0, r.random_range(-0.6..0.6)),
        );
        let e = irradiance::at_point(&s, &q);
        if !has_collinear_junction(&s, &q, &e.instance) {
            continue;
        }
        used += 1;
        let positions = e.instance.loops.iter().flat_map(|l| l.positions.iter());
        non_finite += positions.clone().any(|x| !x.is_finite()) as usize;
        wrong += (mc_z(&s, &q, e.irradiance, 1 << 12, 233 + k).0 > Z_MAX) as usize;
    }
    assert!(
        wrong == 0 && non_finite == 0,
        "{BUG_EE}: of {used} random points using the label, {wrong} have an irradiance \
         beyond 5 standard errors and {non_finite} non-finite vertex positions"
    );
    check_exact(&s, &q, expected, 230, BUG_EE);
}

#[test]
fn regression_point_in_the_plane_of_a_box_face() {
    // The point lies in the plane z = 0.15 of the box's face: the face's top
    // and bottom edges project onto one line, and the boundary runs along both.
    let mut polys = vec![floor()];
    polys.extend(closed_box(v(-0.15, 0.4, -0.15), v(0.15, 0.6, 0.15)));
    let s = build(polys, square_light());
    let p = v(0.3, 0.0, 0.15);
    // With the floor's normal the plane of the lost edge terms is vertical and
    // they happen to contribute nothing; with a tilted normal they do.
    let q = Query::new(p, v(0.3, 1.0, 0.4), None).unwrap();
    check(&s, &q, 241, BUG_EE);
    let q = on(&s, p);
    let c = check_instance(&s, &q, BUG_EE);
    assert_silhouette_labels(&s, &q, &c.e.instance, BUG_EE);
}

#[test]
fn one_projection_containing_another() {
    let big = hplate(-0.15, 0.15, -0.15, 0.15, 0.5); // [-0.3, 0.3]^2 from the origin
    let cases = [
        ("smaller, lower", hplate(-0.05, 0.05, -0.05, 0.05, 0.25)),
        ("smaller, higher", hplate(-0.05, 0.05, -0.05, 0.05, 0.75)),
        // Exactly the same projection from the origin, from a different plate.
        (
            "same projection, lower",
            hplate(-0.075, 0.075, -0.075, 0.075, 0.25),
        ),
        (
            "same projection, higher",
            hplate(-0.225, 0.225, -0.225, 0.225, 0.75),
        ),
    ];
    for (k, (what, small)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), big.clone(), small.clone()], square_light());
        let q = on(&s, DVec3::ZERO);
        let expected = exact_disjoint(&s, &q, &[&big.vertices]);
        let c = check_exact(&s, &q, expected, 300 + k as u64, what);
        let inst = &c.e.instance;
        assert_eq!(inst.loops.len(), 2, "{what}: {}", describe(inst));
        let hole = inst
            .loops
            .iter()
            .find(|l| kinds_of(l) == set(&["V"]))
            .expect("a hole");
        assert_eq!(hole.labels.len(), 4, "{what}: {}", describe(inst));
        if k < 2 {
            // Only the big plate's vertices bound the shadow.
            let topo = s.topology();
            for lab in &hole.labels {
                let Label::V(w) = *lab else { unreachable!() };
                assert_eq!(topo.vertex(w).y, 0.5, "{what}: {}", describe(inst));
            }
        }
        // Elsewhere, both plates may bound it.
        for (j, p) in [v(0.2, 0.0, 0.1), v(0.7, 0.0, -0.3), v(1e-12, 0.0, -1e-12)]
            .into_iter()
            .enumerate()
        {
            check(&s, &on(&s, p), 310 + 10 * k as u64 + j as u64, what);
        }
    }
}

#[test]
fn projections_touching_at_a_single_vertex() {
    // (a) Two plates at different heights whose corners (0, 0.5, 0) and
    // (0, 0.25, 0) both project to the light's centre from the origin.
    let a = hplate(-0.1, 0.0, -0.1, 0.0, 0.5);
    let b = hplate(0.0, 0.05, 0.0, 0.05, 0.25);
    // (b) Two coplanar plates sharing (welding) the corner vertex.
    let c = hplate(0.0, 0.1, 0.0, 0.1, 0.5);
    for (k, (what, second)) in [("pinch, two heights", b), ("pinch, welded", c)]
        .into_iter()
        .enumerate()
    {
        let s = build(vec![floor(), a.clone(), second.clone()], square_light());
        let q = on(&s, DVec3::ZERO);
        let expected = exact_disjoint(&s, &q, &[&a.vertices, &second.vertices]);
        let ch = check_exact(&s, &q, expected, 400 + k as u64, what);
        assert_eq!(ch.e.instance.class, FaceClass::Penumbra);
        // Next to the pinch the two shadows overlap or separate.
        for (j, p) in [v(1e-7, 0.0, 1e-7), v(-1e-7, 0.0, 1e-7), v(0.05, 0.0, 0.0)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            if j == 1 || k == 1 {
                // Disjoint shadows (or welded plates): exact.
                let expected = exact_disjoint(&s, &q, &[&a.vertices, &second.vertices]);
                check_exact(&s, &q, expected, 410 + 10 * k as u64 + j as u64, what);
            } else {
                check(&s, &q, 410 + 10 * k as u64 + j as u64, what);
            }
        }
    }
}

#[test]
fn duplicated_occluders() {
    let plate = hplate(-0.1, 0.1, -0.05, 0.15, 0.5);
    let mut reversed = plate.clone();
    reversed.vertices.reverse();
    let mut rotated = plate.clone();
    rotated.vertices.rotate_left(1);
    for (k, (what, twin)) in [
        ("exact duplicate", plate.clone()),
        ("reversed duplicate", reversed),
        ("rotated duplicate", rotated),
    ]
    .into_iter()
    .enumerate()
    {
        let s = build(vec![floor(), plate.clone(), twin], square_light());
        assert_eq!(
            s.topology().edge_count(),
            8,
            "{what}: one set of welded edges"
        );
        for (j, p) in [v(0.0, 0.0, 0.0), v(0.6, 0.0, 0.0), v(-0.3, 0.0, 0.9)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
            check_exact(&s, &q, expected, 450 + 10 * k as u64 + j as u64, what);
        }
    }
    // A closed box with one face given twice.
    let mut polys = vec![floor()];
    polys.extend(closed_box(v(-0.15, 0.4, -0.15), v(0.15, 0.6, 0.15)));
    polys.push(polys[1].clone());
    let s = build(polys, square_light());
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.45, 0.0, 0.2), v(0.9, 0.0, -0.3)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let c = check(&s, &q, 480 + k as u64, "box with a duplicated face");
        assert_silhouette_labels(&s, &q, &c.e.instance, "box with a duplicated face");
    }
}

#[test]
fn projection_equal_to_the_light() {
    // From the origin the plate projects exactly onto the light: umbra, every
    // projected edge on a source edge. Slightly larger plates too; slightly
    // smaller ones leave a thin frame (below the tolerance for 1e-12).
    for (k, grow) in [0.0, 1e-12, 1e-6, -1e-12, -1e-6].into_iter().enumerate() {
        let a = 0.25 + grow;
        let plate = hplate(-a, a, -a, a, 0.5);
        let s = build(vec![floor(), plate.clone()], square_light());
        let q = on(&s, DVec3::ZERO);
        let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
        let what = format!("projection equal to the light, grown by {grow}");
        let c = compare_exact(
            &s,
            &q,
            expected,
            (grow.abs() > 1e-9).then_some(490 + k as u64),
            &what,
        );
        if grow >= 0.0 {
            assert_eq!(
                c.e.instance.class,
                FaceClass::Umbra,
                "{what}: {}",
                describe(&c.e.instance)
            );
        } else if grow < -1e-9 {
            assert_eq!(c.e.instance.loops.len(), 2, "{what}: a frame");
        }
    }
}

#[test]
fn leaning_plate_touching_the_receiver() {
    // A plate leaning on the floor along the line x = 0.3 (y = 0), rising
    // towards the light's side: at its foot the floor sees it edge-on.
    let plate = vec![
        v(0.3, 0.0, -0.3),
        v(0.3, 0.0, 0.3),
        v(0.1, 0.5, 0.3),
        v(0.1, 0.5, -0.3),
    ];
    let s = build(vec![floor(), poly(&plate)], square_light());
    for (k, d) in [0.0, 1e-6, 1e-3, -1e-6, -1e-3].into_iter().enumerate() {
        let q = on(&s, v(0.3 + d, 0.0, 0.1));
        let expected = if d == 0.0 {
            exact_minus_holes(&s, &q, &[]) // the plate's plane contains the point
        } else {
            exact_disjoint(&s, &q, &[&plate])
        };
        let c = check_exact(
            &s,
            &q,
            expected,
            495 + k as u64,
            "at the foot of a leaning plate",
        );
        if d == 0.0 {
            assert_eq!(c.e.instance.class, FaceClass::Light);
        }
    }
}

#[test]
fn tilted_light_with_parallel_and_collinear_edges() {
    // The unit square light turned by 30 degrees about the x axis, facing
    // down-ish; the occluders' edges are parallel to its edges.
    let (c, sn) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    let at = |x: f64, t: f64| v(x, 1.0 + t * sn, t * c); // t along the tilted edge
    let light = Light::new(
        vec![at(-0.5, -0.5), at(0.5, -0.5), at(0.5, 0.5), at(-0.5, 0.5)],
        1.0,
    );
    // Scaled copies of parts of the light through the origin: their edges are
    // parallel to the light's, and a scaled copy of one of the light's edges
    // projects onto it.
    let half = |k: f64, x0: f64, x1: f64, t0: f64, t1: f64| {
        vec![
            at(x0, t0) * k,
            at(x1, t0) * k,
            at(x1, t1) * k,
            at(x0, t1) * k,
        ]
    };
    let cases = [
        ("parallel, inside", half(0.5, -0.2, 0.3, -0.3, 0.1)),
        (
            "collinear with a light edge",
            half(0.6, 0.1, 0.5, -0.2, 0.2),
        ),
        ("crossing two light edges", half(0.4, -0.8, 0.3, 0.2, 0.9)),
    ];
    for (k, (what, occ)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], light.clone());
        for (j, p) in [v(0.0, 0.0, 0.0), v(0.2, 0.0, -0.3), v(-0.5, 0.0, 0.4)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&occ]);
            let ch = check_exact(&s, &q, expected, 1900 + 10 * k as u64 + j as u64, what);
            if j == 0 {
                assert_eq!(ch.e.instance.class, FaceClass::Penumbra, "{what}");
            }
        }
    }
}

#[test]
fn sweeping_across_critical_planes() {
    // Points approaching EV critical planes from both sides, from 1e-15 to
    // 1e-4: the value must follow the exact one (features below the geometric
    // tolerance may be dropped: an error of order the offset is allowed).
    let cases: Vec<(&str, Vec<DVec3>, DVec3)> = vec![
        // Moving along x, the vertex (0, 0.5, 0.25) crosses source edge z = 0.5.
        (
            "vertex across a source edge",
            vec![v(0.0, 0.5, 0.25), v(-0.1, 0.5, 0.0), v(0.1, 0.5, 0.0)],
            v(0.0, 0.0, 1.0),
        ),
        // The edge through the source vertex (0.5, 0.5) sweeps across it.
        (
            "edge across a source vertex",
            vec![v(0.0, 0.5, 0.0), v(0.4, 0.5, 0.4), v(0.4, 0.5, 0.0)],
            v(1.0, 0.0, -1.0).normalize(),
        ),
        // The edge parallel to source edge x = 0.5 sweeps onto it.
        (
            "edge onto a source edge",
            hpoly(&[(0.0, -0.1), (0.25, -0.1), (0.25, 0.1), (0.0, 0.1)], 0.5),
            v(1.0, 0.0, 0.0),
        ),
    ];
    for (k, (what, occ, dir)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], square_light());
        for (j, eps) in [
            1e-15, -1e-15, 1e-13, -1e-13, 1e-11, -1e-11, 1e-9, -1e-9, 1e-7, -1e-7, 1e-4, -1e-4,
        ]
        .into_iter()
        .enumerate()
        {
            let q = on(&s, dir * eps);
            let (e, area) = exact_disjoint(&s, &q, &[&occ]);
            // Within the tolerance band, a boundary piece shorter than the node
            // merge distance (4e-9 of the light's diameter) is merged away, and
            // the vertex that replaces it may lie that far outside the source.
            let c = check_instance_within(&s, &q, 4e-9, what);
            let tol = 1e-12 + 10.0 * eps.abs();
            assert!(
                (c.e.irradiance - e).abs() <= tol * c.unoccluded && (c.area - area).abs() <= tol,
                "{what} at offset {eps}: E = {} expected {e}, area {} expected {area}; {}",
                c.e.irradiance,
                c.area,
                describe(&c.e.instance)
            );
            if eps.abs() >= 1e-7 {
                check(&s, &q, 1950 + 20 * k as u64 + j as u64, what);
            }
        }
    }
}
