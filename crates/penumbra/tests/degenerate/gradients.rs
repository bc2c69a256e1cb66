//! Gradients of the degenerate labels.

use crate::support::*;

#[test]
fn gradients_of_degenerate_labels() {
    let pierce = |z0: f64, z1: f64| {
        poly(&[
            v(0.1, 0.5, z0),
            v(0.1, 0.5, z1),
            v(0.1, 1.5, z1),
            v(0.1, 1.5, z0),
        ])
    };
    let wall = poly(&[
        v(0.0, 1.0, -1.0),
        v(0.0, 1.0, 1.0),
        v(0.0, 0.0, 1.0),
        v(0.0, 0.0, -1.0),
    ]);
    let cross = poly(&[
        v(-0.3, 0.6, 0.1),
        v(0.3, 0.6, 0.1),
        v(0.3, 1.4, 0.1),
        v(-0.3, 1.4, 0.1),
    ]);
    let housing = poly(&[
        v(0.5, 0.8, -0.5),
        v(0.5, 0.8, 0.5),
        v(0.5, 1.0, 0.5),
        v(0.5, 1.0, -0.5),
    ]);
    let cases: Vec<(&str, Scene, u32, DVec3, &'static str)> = vec![
        (
            "X",
            build(vec![floor(), pierce(-0.2, 0.2)], square_light()),
            0,
            v(0.43, 0.0, 0.07),
            "X",
        ),
        (
            "ST",
            build(vec![floor(), pierce(-0.8, 0.8)], square_light()),
            0,
            v(0.43, 0.0, 0.07),
            "ST",
        ),
        (
            "FE",
            build(
                vec![
                    floor(),
                    pierce(-0.8, 0.8),
                    hplate(0.2, 0.4, -0.05, 0.05, 0.5),
                ],
                square_light(),
            ),
            0,
            v(0.47, 0.0, 0.03),
            "FE",
        ),
        (
            "FF",
            build(vec![floor(), pierce(-0.3, 0.3), cross], square_light()),
            0,
            v(0.41, 0.0, 0.53),
            "FF",
        ),
        (
            "horizon",
            // A detached shelf: the one touching the wall projects onto the
            // horizon from every point of it, a structure no displacement keeps.
            build(
                vec![floor(), wall.clone(), hplate(0.05, 0.25, -0.1, 0.1, 0.7)],
                square_light(),
            ),
            1,
            v(0.0, 0.31, 0.17),
            "S", // horizon vertices move with the point
        ),
        (
            "touching the light",
            build(vec![floor(), housing], square_light()),
            0,
            v(1.03, 0.0, 0.11),
            "SE",
        ),
    ];
    for (what, s, receiver, p, kind) in cases {
        let q = Query::on_polygon(&s, receiver, p);
        let c = check(&s, &q, 1800, what);
        assert!(
            kinds(&c.e.instance).contains(kind),
            "{what}: {}",
            describe(&c.e.instance)
        );
        assert!(
            check_gradient(&s, &q, &c.e, what),
            "{what}: the gradient could not be checked"
        );
    }
}
