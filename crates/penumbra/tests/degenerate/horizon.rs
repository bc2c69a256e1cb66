//! The receiver's horizon; points almost in the light's plane.

use crate::support::*;

#[test]
fn wall_receiver_next_to_a_ceiling_light() {
    // A wall in the plane x = 0 under the light's centre line, facing +x: its
    // horizon halves the light. A shelf sticks out of it (touching it).
    let wall = poly(&[
        v(0.0, 1.0, -1.0),
        v(0.0, 1.0, 1.0),
        v(0.0, 0.0, 1.0),
        v(0.0, 0.0, -1.0),
    ]);
    let shelf = hplate(0.0, 0.2, -0.1, 0.1, 0.7);
    // A plate behind the wall, under the light's other half, is below the
    // horizon of every point of the wall and hides nothing.
    let behind = hplate(-0.4, -0.1, -0.3, 0.3, 0.8);
    let s = build(vec![floor(), wall, shelf.clone(), behind], square_light());
    let q = Query::on_polygon(&s, 1, v(0.0, 0.5, 0.0));
    assert_eq!(q.normal, v(1.0, 0.0, 0.0));
    // The shelf's edge x = 0 projects onto the horizon, its edge x = 0.2 onto
    // the source edge x = 0.5: two components remain.
    let expected = exact_disjoint(&s, &q, &[&shelf.vertices]);
    let c = check_exact(&s, &q, expected, 1200, "shelf on the wall");
    assert_eq!(c.e.instance.loops.len(), 2, "{}", describe(&c.e.instance));
    assert_eq!(
        c.e.instance.backprojection_type(&s),
        Some(BackprojectionType::Disconnected)
    );
    for (k, p) in [
        v(0.0, 0.3, 0.2),
        v(0.0, 0.6, -0.3),
        v(0.0, 0.69, 0.05),
        v(0.0, 0.2, 0.9),
    ]
    .into_iter()
    .enumerate()
    {
        let q = Query::on_polygon(&s, 1, p);
        let expected = exact_disjoint(&s, &q, &[&shelf.vertices]);
        check_exact(&s, &q, expected, 1201 + k as u64, "shelf on the wall");
    }
}

#[test]
fn horizon_through_light_vertices() {
    // A diamond light; the wall x = 0 (facing +x) passes through two of its vertices.
    let diamond = diamond_light();
    let wall = poly(&[
        v(0.0, 1.0, -1.0),
        v(0.0, 1.0, 1.0),
        v(0.0, 0.0, 1.0),
        v(0.0, 0.0, -1.0),
    ]);
    // From (0, 0.5, 0) this triangle's vertex (0, 0.75, 0.25) projects onto
    // the horizon vertex (0, 1, 0.5).
    let tri = vec![v(0.0, 0.75, 0.25), v(0.1, 0.75, 0.1), v(0.1, 0.75, 0.25)];
    let s = build(vec![floor(), wall.clone()], diamond.clone());
    let so = build(vec![floor(), wall, poly(&tri)], diamond);
    for (k, p) in [v(0.0, 0.5, 0.0), v(0.0, 0.5, 0.1), v(0.0, 0.9, -0.3)]
        .into_iter()
        .enumerate()
    {
        let q = Query::on_polygon(&s, 1, p);
        let source = EffectiveSource::new(s.light(), &q, s.tolerance()).unwrap();
        assert_eq!(
            source.vertices.len(),
            3,
            "the horizon cuts through two vertices"
        );
        let expected = exact_minus_holes(&s, &q, &[]);
        let c = check_exact(
            &s,
            &q,
            expected,
            1300 + k as u64,
            "horizon through vertices",
        );
        assert_eq!(c.e.instance.class, FaceClass::Light);
        let q = Query::on_polygon(&so, 1, p);
        let expected = exact_disjoint(&so, &q, &[&tri]);
        check_exact(
            &so,
            &q,
            expected,
            1310 + k as u64,
            "vertex onto a horizon vertex",
        );
        // Just off the wall's plane the horizon cuts the two edges next to the vertices.
        for (j, dx) in [1e-12, 1e-9, 1e-6, 1e-4].into_iter().enumerate() {
            let q = Query::new(p + v(dx, 0.0, 0.0), v(1.0, 0.0, 0.0), None).unwrap();
            let expected = exact_disjoint(&so, &q, &[&tri]);
            check_exact(
                &so,
                &q,
                expected,
                1320 + 10 * k as u64 + j as u64,
                "horizon next to vertices",
            );
        }
    }
}

#[test]
fn points_almost_in_the_light_plane() {
    // A wall in the plane x = 0.5 that contains a light edge (the light is
    // flush against it); points on it just below the light's plane.
    let wall = poly(&[
        v(0.5, 0.0, -1.0),
        v(0.5, 0.0, 1.0),
        v(0.5, 1.0, 1.0),
        v(0.5, 1.0, -1.0),
    ]);
    let ceiling = vec![
        hplate(0.5, 1.0, -1.0, 1.0, 1.0),
        hplate(-1.0, -0.5, -1.0, 1.0, 1.0),
        hplate(-0.5, 0.5, 0.5, 1.0, 1.0),
        hplate(-0.5, 0.5, -1.0, -0.5, 1.0),
    ];
    let mut polys = vec![floor(), wall];
    polys.extend(ceiling);
    let s = build(polys, square_light());
    for (k, h) in [0.5, 1e-3, 1e-6, 1e-9].into_iter().enumerate() {
        let q = Query::on_polygon(&s, 1, v(0.5, 1.0 - h, 0.1));
        assert_eq!(q.normal, v(-1.0, 0.0, 0.0));
        // Within 1e-3 of the light the integrand is too peaked for the Monte
        // Carlo estimator's error bars: closed forms only.
        let mc = |seed: u64| (h >= 1e-3).then_some(seed);
        let expected = exact_minus_holes(&s, &q, &[]);
        let what = "on the wall under the light's edge";
        let c = compare_exact(&s, &q, expected, mc(1400 + k as u64), what);
        assert_eq!(c.e.instance.class, FaceClass::Light);
        if h == 1e-9 {
            // The light fills a quarter of the sphere around the point: E -> pi / 2.
            assert!((c.e.irradiance - std::f64::consts::FRAC_PI_2).abs() < 1e-7);
        }
        // Under the light's centre, facing it, at height h: E -> pi.
        let q = Query::new(v(0.0, 1.0 - h, 0.0), v(0.0, 1.0, 0.0), None).unwrap();
        let expected = exact_minus_holes(&s, &q, &[]);
        let what = "under the light's centre";
        let c = compare_exact(&s, &q, expected, mc(1410 + k as u64), what);
        assert!(c.e.irradiance <= std::f64::consts::PI);
        if h == 1e-9 {
            assert!((c.e.irradiance - std::f64::consts::PI).abs() < 1e-7);
        }
        // Beside the light, facing up: grazing.
        let q = Query::new(v(0.0, 1.0 - h, 0.8), v(0.0, 1.0, 0.0), None).unwrap();
        let expected = exact_minus_holes(&s, &q, &[]);
        compare_exact(&s, &q, expected, mc(1420 + k as u64), "beside the light");
    }
    // In the light's plane (on the ceiling) and above it: nothing.
    for p in [v(0.8, 1.0, 0.0), v(0.0, 1.0, 0.0), v(0.0, 1.0 + 1e-12, 0.0)] {
        let q = Query::new(p, v(0.0, 1.0, 0.0), None).unwrap();
        let c = check_instance(&s, &q, "in the light's plane");
        assert_eq!(c.e.instance.class, FaceClass::Umbra);
        assert_eq!(c.e.irradiance, 0.0);
    }
    // A plate just under the light (beyond the planarity tolerance, see
    // `bug_polygon_just_in_front_of_the_light_is_ignored`), seen from the floor.
    let plate = hplate(-0.1, 0.1, -0.1, 0.1, 1.0 - 1e-4);
    let s = build(vec![floor(), plate.clone()], square_light());
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.3, 0.0, 0.2), v(1.2, 0.0, -0.7)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
        check_exact(
            &s,
            &q,
            expected,
            1430 + k as u64,
            "plate just under the light",
        );
    }
}

#[test]
fn a_blade_through_the_light_seen_at_a_grazing_angle_from_afar_hides_the_light_beyond_it() {
    // A blade in the plane x = 0.1 crosses the light's plane (y = 1) along
    // the whole light. Points of a floor strip 0.5 below the light, up to
    // 25 km away: the blade's lower part hides the light beyond its trace.
    // Seen from that far, the pyramid is thinner than the weld distance
    // (3e-5 here) where it meets the blade, and the pyramid's clip points
    // there used to be taken at their feet on the light's plane, metres off
    // the pyramid's sides: umbra or full light instead of half (fuzz
    // regressions `pyramid-cut-grazing-purity-*`).
    let blade = poly(&[
        v(0.1, 0.8, -0.6),
        v(0.1, 1.3, -0.6),
        v(0.1, 1.3, 0.6),
        v(0.1, 0.8, 0.6),
    ]);
    let strip = hplate(-25_000.0, 0.05, -0.5, 0.5, 0.5);
    let s = build(vec![strip, blade], square_light());
    assert!(s.tolerance().weld > 2e-5, "{:?}", s.tolerance());
    let beyond = vec![
        v(0.1, 1.0, -0.5),
        v(0.5, 1.0, -0.5),
        v(0.5, 1.0, 0.5),
        v(0.1, 1.0, 0.5),
    ];
    for x in [-10.0, -1e3, -1e4, -2e4, -2.5e4 + 1.0] {
        let q = Query::on_polygon(&s, 0, v(x, 0.5, 0.0));
        let expected = exact_minus_holes(&s, &q, std::slice::from_ref(&beyond));
        let c = compare_exact(&s, &q, expected, None, "floor strip far from a blade");
        assert_eq!(c.e.instance.class, FaceClass::Penumbra, "at x = {x}");
        assert!(
            (c.area - 0.6).abs() < 1e-9,
            "at x = {x}: visible area {}",
            c.area
        );
    }
}
