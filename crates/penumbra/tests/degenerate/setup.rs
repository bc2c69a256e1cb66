//! The set-up itself.

use crate::support::*;

#[test]
fn oracle_and_light_orientation_are_as_assumed() {
    let s = build(vec![floor()], square_light());
    assert!((s.light().plane.normal - v(0.0, -1.0, 0.0)).length() < 1e-15);
    let q = on(&s, DVec3::ZERO);
    let (e, area) = exact_minus_holes(&s, &q, &[]);
    assert!((e - 0.7522747).abs() < 1e-6, "{e}");
    assert!((area - 1.0).abs() < 1e-15);
    let c = check_exact(&s, &q, (e, area), 1, "bare light");
    assert_eq!(c.e.instance.class, FaceClass::Light);
}
