//! Scale invariance.

use crate::support::*;

struct ScaleCase {
    what: &'static str,
    polygons: Vec<Polygon>,
    light: Light,
    point: DVec3,
    /// The receiver polygon (the floor, polygon 0, by default).
    receiver: u32,
}

fn scale_cases() -> Vec<ScaleCase> {
    let mut boxed = vec![floor()];
    boxed.extend(closed_box(v(-0.15, 0.4, -0.15), v(0.15, 0.6, 0.15)));
    let mut standing = vec![floor()];
    standing.extend(common::boxed(v(0.2, 0.0, -0.2), v(0.6, 0.4, 0.2)));
    let wall = poly(&[
        v(0.0, 1.0, -1.0),
        v(0.0, 1.0, 1.0),
        v(0.0, 0.0, 1.0),
        v(0.0, 0.0, -1.0),
    ]);
    let pierce = poly(&[
        v(0.1, 0.5, -0.2),
        v(0.1, 0.5, 0.2),
        v(0.1, 1.5, 0.2),
        v(0.1, 1.5, -0.2),
    ]);
    let u = poly(&long_u(0.5));
    let diamond = diamond_light();
    let case = |what, polygons, light, point, receiver| ScaleCase {
        what,
        polygons,
        light,
        point,
        receiver,
    };
    vec![
        case("closed box", boxed, square_light(), v(0.6, 0.0, 0.1), 0),
        case(
            "pinch",
            vec![
                floor(),
                hplate(-0.1, 0.0, -0.1, 0.0, 0.5),
                hplate(0.0, 0.05, 0.0, 0.05, 0.25),
            ],
            square_light(),
            DVec3::ZERO,
            0,
        ),
        case(
            "trace inside the light",
            vec![floor(), pierce],
            square_light(),
            v(0.5, 0.0, 0.0),
            0,
        ),
        case(
            "next to a box on the floor",
            standing.clone(),
            square_light(),
            v(0.4, 0.0, 0.201),
            0,
        ),
        case(
            "at a box's base corner",
            standing,
            square_light(),
            v(0.6, 0.0, 0.2),
            0,
        ),
        case(
            "shelf on a wall",
            vec![floor(), wall.clone(), hplate(0.0, 0.2, -0.1, 0.1, 0.7)],
            square_light(),
            v(0.0, 0.5, 0.0),
            1,
        ),
        case(
            "horizon through light vertices",
            vec![
                floor(),
                wall,
                poly(&[v(0.0, 0.75, 0.25), v(0.1, 0.75, 0.1), v(0.1, 0.75, 0.25)]),
            ],
            diamond,
            v(0.0, 0.5, 0.0),
            1,
        ),
        case(
            "12-gon halved",
            vec![
                floor(),
                poly(&hpoly(
                    &[(0.0, -2.0), (2.0, -2.0), (2.0, 2.0), (0.0, 2.0)],
                    0.5,
                )),
            ],
            ngon_light(12, 0.5, 1.0, 0.0),
            DVec3::ZERO,
            0,
        ),
        case(
            "U with a bridge",
            vec![floor(), u],
            square_light(),
            v(0.13, 0.0, -0.07),
            0,
        ),
    ]
}

#[test]
fn irradiance_is_scale_invariant() {
    for case in scale_cases() {
        let base = build_scaled(&case.polygons, &case.light, 1.0);
        let q = Query::on_polygon(&base, case.receiver, case.point);
        let reference = check_instance(&base, &q, case.what);
        assert_eq!(
            reference.e.instance.class,
            FaceClass::Penumbra,
            "{}",
            case.what
        );
        for scale in [1e-3, 1e3] {
            let s = build_scaled(&case.polygons, &case.light, scale);
            let q = Query::on_polygon(&s, case.receiver, case.point * scale);
            let c = check_instance(&s, &q, case.what);
            let (a, b) = (&reference.e, &c.e);
            assert!(
                (a.irradiance - b.irradiance).abs() <= 1e-12 * a.irradiance,
                "{} at scale {scale}: {} vs {}",
                case.what,
                b.irradiance,
                a.irradiance
            );
            assert_eq!(
                a.instance.structure(),
                b.instance.structure(),
                "{} at scale {scale}",
                case.what
            );
            assert_eq!(a.instance.class, b.instance.class);
            for (la, lb) in a.instance.loops.iter().zip(&b.instance.loops) {
                for (&pa, &pb) in la.positions.iter().zip(&lb.positions) {
                    assert!(
                        (pa * scale - pb).length() <= 1e-12 * scale,
                        "{} at scale {scale}: {pb} vs {}",
                        case.what,
                        pa * scale
                    );
                }
            }
            // The gradient scales as 1 / length.
            assert!(
                (a.gradient / scale - b.gradient).length() <= 1e-9 * a.gradient.length() / scale,
                "{} at scale {scale}: gradient {} vs {}",
                case.what,
                b.gradient,
                a.gradient / scale
            );
        }
    }
}
