//! Many-sided and triangular lights.

use crate::support::*;

#[test]
fn twelve_sided_light() {
    let light = ngon_light(12, 0.5, 1.0, 0.0);
    // The plate's edge x = 0 projects through the light's vertices 3 and 9.
    let half = hpoly(&[(0.0, -2.0), (2.0, -2.0), (2.0, 2.0), (0.0, 2.0)], 0.5);
    let s = build(vec![floor(), poly(&half)], light.clone());
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&half]);
    let c = check_exact(&s, &q, expected, 1500, "12-gon halved through two vertices");
    assert!((c.e.irradiance - 0.5 * c.unoccluded).abs() < 1e-12 * c.unoccluded);
    assert_eq!(c.e.instance.loops.len(), 1);
    assert_eq!(
        c.e.instance.loops[0].labels.len(),
        7,
        "{}",
        describe(&c.e.instance)
    );
    // The vertices on the edge's projection may be named S or SE (same point).
    assert!(
        kinds(&c.e.instance).is_subset(&set(&["S", "SE"])),
        "{}",
        describe(&c.e.instance)
    );
    // A triangle whose edge projects onto the light's edge 0-1 (irrational
    // coordinates: collinear to round-off only).
    let (c0, c1) = (light.vertices[0] * 0.5, light.vertices[1] * 0.5);
    let tri = vec![v(c0.x, 0.5, c0.z), v(c1.x, 0.5, c1.z), v(0.1, 0.5, 0.05)];
    let s = build(vec![floor(), poly(&tri)], light.clone());
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&tri]);
    check_exact(&s, &q, expected, 1501, "12-gon, edge on a light edge");
    // A box and a plate, random points.
    let mut polys = vec![floor(), hplate(-0.3, 0.1, 0.05, 0.25, 0.6)];
    polys.extend(closed_box(v(0.1, 0.2, -0.3), v(0.3, 0.4, -0.1)));
    let s = build(polys, light);
    let mut r = common::rng(1502);
    for (k, q) in common::penumbra_points(&s, 10, 4000, &mut r)
        .iter()
        .enumerate()
    {
        check(&s, q, 1503 + k as u64, "12-gon");
    }
}

#[test]
fn light_with_collinear_vertices() {
    // The unit square given with a midpoint on every edge: the collinear
    // vertices are dropped, and everything is as for the square.
    let mut vs = Vec::new();
    let sq = square_light().vertices;
    for k in 0..4 {
        vs.push(sq[k]);
        vs.push(0.5 * (sq[k] + sq[(k + 1) % 4]));
    }
    let plate = hplate(-0.1, 0.6, -0.1, 0.1, 0.5);
    let s8 = build(vec![floor(), plate.clone()], Light::new(vs, 1.0));
    let s4 = build(vec![floor(), plate.clone()], square_light());
    assert_eq!(s8.light().vertices.len(), 4);
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.3, 0.0, -0.2)]
        .into_iter()
        .enumerate()
    {
        let (q8, q4) = (on(&s8, p), on(&s4, p));
        let expected = exact_disjoint(&s8, &q8, &[&plate.vertices]);
        let c8 = check_exact(
            &s8,
            &q8,
            expected,
            1590 + k as u64,
            "collinear light vertices",
        );
        let c4 = check_instance(&s4, &q4, "square light");
        assert_eq!(c8.e.irradiance, c4.e.irradiance);
        assert_eq!(c8.e.instance.structure(), c4.e.instance.structure());
    }
}

#[test]
fn horizon_leaving_a_thin_strip_of_the_light() {
    // Tilted receivers at the origin whose horizon keeps only x > 0.5 - t of
    // the light; a plate crosses the strip.
    let plate = hplate(0.2, 0.3, -0.05, 0.1, 0.5);
    let s = build(vec![floor(), plate.clone()], square_light());
    for (k, t) in [0.3, 1e-3, 1e-6].into_iter().enumerate() {
        let normal = v(1.0, -(0.5 - t), 0.0).normalize();
        let q = Query::new(DVec3::ZERO, normal, None).unwrap();
        let source =
            EffectiveSource::new(s.light(), &q, s.tolerance()).expect("a strip above the horizon");
        assert!((source.area - t).abs() < 1e-12, "{}", source.area);
        let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
        let what = "thin strip above the horizon";
        let c = compare_exact(
            &s,
            &q,
            expected,
            (t >= 1e-3).then_some(1580 + k as u64),
            what,
        );
        assert_eq!(c.e.instance.class, FaceClass::Penumbra, "{what} {t}");
    }
    // A strip 1e-9 wide is below the tolerance (relative to the effective
    // source's diameter): documented to give a degenerate instance; what it
    // drops is negligible.
    let q = Query::new(DVec3::ZERO, v(1.0, -(0.5 - 1e-9), 0.0).normalize(), None).unwrap();
    let e = irradiance::at_point(&s, &q);
    assert!(irradiance::unoccluded(&s, &q) < 1e-15 && e.irradiance.abs() < 1e-15);
}

#[test]
fn triangular_light() {
    let light = Light::new(
        vec![v(-0.5, 1.0, -0.4), v(0.5, 1.0, -0.4), v(0.0, 1.0, 0.5)],
        1.0,
    );
    let cases = [
        // A vertex projects onto the apex (0, 1, 0.5) from inside.
        (
            "vertex on the apex",
            vec![v(0.0, 0.5, 0.25), v(-0.1, 0.5, 0.0), v(0.1, 0.5, 0.0)],
        ),
        // An edge projects onto the light's edge from the apex to (0.5, 1, -0.4).
        (
            "edge on a light edge",
            vec![v(0.0, 0.5, 0.25), v(0.25, 0.5, -0.2), v(0.1, 0.5, 0.0)],
        ),
        // Everything but a corner hidden.
        (
            "all but a corner",
            hpoly(&[(-2.0, -2.0), (0.15, -2.0), (0.15, 2.0), (-2.0, 2.0)], 0.5),
        ),
    ];
    for (k, (what, occ)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], light.clone());
        for (j, p) in [v(0.0, 0.0, 0.0), v(0.05, 0.0, -0.1), v(-0.6, 0.0, 0.4)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&occ]);
            check_exact(&s, &q, expected, 1600 + 10 * k as u64 + j as u64, what);
        }
    }
}

#[test]
fn regression_coplanar_plates_sharing_a_corner_with_collinear_edges() {
    // A and B share the corner (-0.1, 0.5, -0.1) and overlap; their edges on
    // z = -0.1 are collinear. Along the shadow's straight side the boundary
    // switches from A's edge to B's at B's corner (0.05, 0.5, -0.1), but the
    // junction is labelled V(shared corner): the loop has the shared corner
    // twice (a zero-length edge) and a misplaced vertex. The irradiance is
    // right only because the misplaced vertex stays on the same line.
    let a = hplate(-0.1, 0.1, -0.1, 0.1, 0.5);
    let b = hplate(-0.1, 0.05, -0.1, 0.2, 0.5);
    let s = build(vec![floor(), a, b], square_light());
    let q = on(&s, DVec3::ZERO);
    let union = on_light(
        &s,
        &[
            (-0.2, -0.2),
            (0.2, -0.2),
            (0.2, 0.2),
            (0.1, 0.2),
            (0.1, 0.4),
            (-0.2, 0.4),
        ],
    );
    let expected = exact_minus_holes(&s, &q, &[union]);
    check_exact(&s, &q, expected, 250, BUG_V);
}

/// The trace of a polygon collinear with an edge lying in the light's plane.
const BUG_TRACE: &str =
    "regression (fixed): X/FE label where a trace runs along an edge lying in the light's plane evaluates to NaN";

#[test]
fn regression_x_label_of_an_edge_in_the_light_plane() {
    // A non-convex polygon in the plane x = 0.1 whose edge AB lies in the
    // light's plane y = 1 and which crosses that plane again further on: its
    // trace continues AB, and the junction at B is labelled X(AB) (0 / 0).
    // The error is not confined to critical surfaces.
    let yz = |y: f64, z: f64| v(0.1, y, z);
    let zig = vec![
        yz(1.0, -0.3),
        yz(1.0, -0.1),
        yz(1.3, 0.0),
        yz(0.7, 0.2),
        yz(0.6, -0.3),
    ];
    let s = build(vec![floor(), poly(&zig)], square_light());
    for (k, p) in [v(0.5, 0.0, 0.0), v(0.7, 0.0, 0.3), v(-0.4, 0.0, -0.1)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&zig]);
        check_exact(&s, &q, expected, 260 + k as u64, BUG_TRACE);
    }
}

#[test]
fn regression_fe_label_of_an_edge_along_a_trace() {
    // f pierces the light; g hangs from the light's plane, its top edge lying
    // on f's trace (x = 0.1, y = 1), on f's side. Where the boundary passes
    // from f's trace to g's top edge the FE(f, top edge) label solves three
    // planes through one line: NaN, and the irradiance is far off.
    let f = vec![
        v(0.1, 0.5, -0.3),
        v(0.1, 0.5, 0.3),
        v(0.1, 1.5, 0.3),
        v(0.1, 1.5, -0.3),
    ];
    let g = vec![
        v(0.1, 1.0, -0.1),
        v(0.1, 1.0, 0.1),
        v(-0.1, 0.8, 0.1),
        v(-0.1, 0.8, -0.1),
    ];
    let s = build(vec![floor(), poly(&f), poly(&g)], square_light());
    // (From (0.4, 0, -0.1) g's lower edge projects beyond f's, so the
    // f-only oracle does not apply there; the Monte Carlo estimate agrees
    // with the library: 0.46185 +- 0.00016 against 0.46198.)
    for (k, p) in [v(0.5, 0.0, 0.0), v(0.7, 0.0, 0.3)].into_iter().enumerate() {
        let q = on(&s, p);
        // g's projection lies inside f's.
        let expected = exact_disjoint(&s, &q, &[&f]);
        check_exact(&s, &q, expected, 270 + k as u64, BUG_TRACE);
    }
}

/// The receiver-plane and light-plane skips use the planarity tolerance.
const BUG_PLANE: &str =
    "regression (fixed): a polygon within 1e-6 D of the receiver's or light's plane never occludes, even over the point";

#[test]
fn regression_polygon_just_in_front_of_the_light_is_ignored() {
    // A plate parallel to the light, 4e-6 in front of it (4.7e-7 of the
    // scene's diameter: 470 times the weld and ray tolerances): a shadow on
    // the light of area 0.04 is dropped.
    let plate = hplate(-0.1, 0.1, -0.1, 0.1, 1.0 - 4e-6);
    let s = build(vec![floor(), plate.clone()], square_light());
    assert!(4e-6 > 100.0 * s.tolerance().weld && 4e-6 < s.tolerance().planarity);
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
    check_exact(&s, &q, expected, 1700, BUG_PLANE);
}

#[test]
fn regression_sheet_lying_just_above_the_receiver_is_ignored() {
    // A sheet 4e-6 above the floor (4.7e-7 of the scene's diameter, beyond the
    // point-on-polygon tolerance 1e-7 D): the floor under it is lit as if the
    // sheet were not there.
    let sheet = hplate(-0.3, 0.3, -0.3, 0.3, 4e-6);
    let s = build(vec![floor(), sheet], square_light());
    let q = Query::on_polygon(&s, 0, DVec3::ZERO);
    assert_eq!(
        containing_polygon(&s, q.point),
        Some(0),
        "the point is on the floor only"
    );
    let c = check(&s, &q, 1710, BUG_PLANE);
    assert_eq!(c.e.instance.class, FaceClass::Umbra);
}
