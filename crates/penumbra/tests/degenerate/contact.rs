//! Occluders touching the receiver; receiver corners.

use crate::support::*;

#[test]
fn box_standing_on_the_floor() {
    // The box [0.2, 0.6] x [0, 0.4] x [-0.2, 0.2] rests on the floor (no bottom face).
    let mut polys = vec![floor()];
    polys.extend(common::boxed(v(0.2, 0.0, -0.2), v(0.6, 0.4, 0.2)));
    let s = build(polys, square_light());
    // At (0.4, 0, 0.2 + d), just outside the face z = 0.2, the box hides
    // everything below the projections of its top edge (z' = 0.2 - 1.5 d,
    // parallel to the source edge) and of its vertical edge at x = 0.2.
    for (k, d) in [0.0, 1e-12, 1e-9, 1e-6, 1e-3].into_iter().enumerate() {
        let q = on(&s, v(0.4, 0.0, 0.2 + d));
        assert_eq!(q.receiver, Some(0), "on the floor");
        let visible = on_light(
            &s,
            &[
                (-0.5, 0.2 - 3.5 * d),
                (-0.1, 0.2 - 1.5 * d),
                (0.5, 0.2 - 1.5 * d),
                (0.5, 0.5),
                (-0.5, 0.5),
            ],
        );
        let e = polygon_irradiance(q.point, q.normal, &visible);
        let area = area2(
            &visible
                .iter()
                .map(|&w| s.light().frame.to_local(w))
                .collect::<Vec<_>>(),
        )
        .abs();
        let what = "next to a box on the floor";
        let c = if d < 1e-8 {
            check_exact_only(&s, &q, (e, area), what)
        } else {
            check_exact(&s, &q, (e, area), 900 + k as u64, what)
        };
        assert_eq!(
            c.e.instance.loops.len(),
            1,
            "d = {d}: {}",
            describe(&c.e.instance)
        );
    }
    // Inside the box's footprint the floor sees only the box's inside: umbra,
    // also right next to a wall.
    for (k, p) in [
        v(0.4, 0.0, 0.0),
        v(0.4, 0.0, 0.2 - 1e-6),
        v(0.2 + 1e-7, 0.0, 0.0),
    ]
    .into_iter()
    .enumerate()
    {
        let c = check(&s, &on(&s, p), 910 + k as u64, "under the box");
        assert_eq!(
            c.e.instance.class,
            FaceClass::Umbra,
            "{p}: {}",
            describe(&c.e.instance)
        );
    }
    // At the base corner (0.6, 0, 0.2) the point lies in the planes of two
    // faces; the top edge and the vertical edge at (0.2, y, 0.2) both project
    // onto z' = 0.2: everything below it is hidden.
    for (k, d) in [0.0, 1e-9, 1e-6].into_iter().enumerate() {
        let q = on(&s, v(0.6 + d, 0.0, 0.2 + d));
        let c = if d < 1e-8 {
            check_instance(&s, &q, "at the box's corner")
        } else {
            check(&s, &q, 920 + k as u64, "at the box's corner")
        };
        if d == 0.0 {
            let visible = on_light(&s, &[(-0.5, 0.2), (0.5, 0.2), (0.5, 0.5), (-0.5, 0.5)]);
            let e = polygon_irradiance(q.point, q.normal, &visible);
            assert!(
                (c.e.irradiance - e).abs() < 1e-12,
                "{} vs {e}; {}",
                c.e.irradiance,
                describe(&c.e.instance)
            );
        }
    }
    // On the box's top face, at its corner: nothing above.
    let q = on(&s, v(0.6, 0.4, 0.2));
    let c = check(&s, &q, 930, "top corner");
    assert_eq!(c.e.instance.class, FaceClass::Light);
    // Elsewhere around the box.
    let mut r = common::rng(931);
    for k in 0..12 {
        let p = v(r.random_range(-0.2..1.2), 0.0, r.random_range(-0.6..0.6));
        check(&s, &on(&s, p), 932 + k, "around the box");
    }
}

#[test]
fn wall_meeting_the_floor() {
    // A wall in the plane z = 0.3, from the floor up to y = 0.6.
    let wall = poly(&[
        v(-1.0, 0.0, 0.3),
        v(1.0, 0.0, 0.3),
        v(1.0, 0.6, 0.3),
        v(-1.0, 0.6, 0.3),
    ]);
    let s = build(vec![floor(), wall], square_light());
    for (k, d) in [1e-12, 1e-9, 1e-6, 1e-3, 0.1].into_iter().enumerate() {
        // Behind the wall: its top edge hides z' < 0.3 - 2d/3.
        let q = on(&s, v(0.1, 0.0, 0.3 + d));
        let visible = on_light(
            &s,
            &[
                (-0.5, 0.3 - 2.0 * d / 3.0),
                (0.5, 0.3 - 2.0 * d / 3.0),
                (0.5, 0.5),
                (-0.5, 0.5),
            ],
        );
        let expected = exact_minus_holes(&s, &q, &[]);
        let hidden = expected.1
            - area2(
                &visible
                    .iter()
                    .map(|&w| s.light().frame.to_local(w))
                    .collect::<Vec<_>>(),
            );
        let e = polygon_irradiance(q.point, q.normal, &visible);
        let what = "behind the wall";
        if d < 1e-8 {
            check_exact_only(&s, &q, (e, expected.1 - hidden), what);
        } else {
            check_exact(&s, &q, (e, expected.1 - hidden), 1000 + k as u64, what);
        }
        // In front of it: it hides z' > 0.3 + 2d/3.
        let q = on(&s, v(0.1, 0.0, 0.3 - d));
        let visible = on_light(
            &s,
            &[
                (-0.5, -0.5),
                (0.5, -0.5),
                (0.5, 0.3 + 2.0 * d / 3.0),
                (-0.5, 0.3 + 2.0 * d / 3.0),
            ],
        );
        let e = polygon_irradiance(q.point, q.normal, &visible);
        let area = area2(
            &visible
                .iter()
                .map(|&w| s.light().frame.to_local(w))
                .collect::<Vec<_>>(),
        );
        let what = "in front of the wall";
        if d < 1e-8 {
            check_exact_only(&s, &q, (e, area), what);
        } else {
            check_exact(&s, &q, (e, area), 1010 + k as u64, what);
        }
        // On the wall, near its foot, facing the light: the horizon keeps z' < 0.3.
        let q = Query::on_polygon(&s, 1, v(0.1, d, 0.3));
        assert_eq!(q.normal, v(0.0, 0.0, -1.0));
        let expected = exact_minus_holes(&s, &q, &[]);
        let c = check_exact(&s, &q, expected, 1020 + k as u64, "on the wall");
        assert_eq!(c.e.instance.class, FaceClass::Light);
    }
    // Exactly at the foot, on the floor: the wall is seen edge-on and hides
    // nothing (the irradiance jumps there).
    let q = on(&s, v(0.1, 0.0, 0.3));
    let c = check(&s, &q, 1030, "at the wall's foot");
    assert_eq!(c.e.instance.class, FaceClass::Light);
}

#[test]
fn receiver_points_at_polygon_corners() {
    let small_floor = hplate(-1.0, 1.0, -1.0, 1.0, 0.0);
    let walls = vec![
        poly(&[
            v(1.0, 0.0, -1.0),
            v(1.0, 0.0, 1.0),
            v(1.0, 2.0, 1.0),
            v(1.0, 2.0, -1.0),
        ]),
        poly(&[
            v(-1.0, 0.0, 1.0),
            v(1.0, 0.0, 1.0),
            v(1.0, 2.0, 1.0),
            v(-1.0, 2.0, 1.0),
        ]),
    ];
    let mut polys = vec![small_floor];
    polys.extend(walls);
    let s = build(polys, square_light());
    for (k, p) in [
        v(1.0, 0.0, 1.0),
        v(1.0 - 1e-9, 0.0, 1.0 - 1e-9),
        v(-1.0, 0.0, -1.0),
        v(1.0, 0.0, 0.0),
    ]
    .into_iter()
    .enumerate()
    {
        let q = on(&s, p);
        let c = check(&s, &q, 1100 + k as u64, "floor corner");
        assert_eq!(c.e.instance.class, FaceClass::Light, "{p}");
    }
    // On a wall, at the room's corners.
    for (k, p) in [
        v(1.0, 0.0, 1.0),
        v(1.0, 2.0, 1.0),
        v(1.0, 0.5, 1.0),
        v(1.0, 1e-9, -1.0),
    ]
    .into_iter()
    .enumerate()
    {
        let q = Query::on_polygon(&s, 1, p);
        let expected = exact_minus_holes(&s, &q, &[]);
        check_exact(&s, &q, expected, 1110 + k as u64, "wall corner");
    }
}
