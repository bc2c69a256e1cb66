//! Named geometric predicates: every parallel, collinear and angular-order
//! test of the project, with its tolerance from [`super::tolerance`].
//!
//! Sides (orientation) are exact ([`super::polygon2d::orient`]); the tests
//! here that need a tolerance take it from the policy, so that no stage writes
//! its own epsilon.

use std::cmp::Ordering;

use glam::{DVec2, DVec3};

use super::polygon2d::orient;
use super::tolerance::{COLLINEAR_SINE2, PARALLEL_SINE};

/// Whether directions `u` and `v` are parallel (or anti-parallel): the sine of
/// their angle is below [`PARALLEL_SINE`]. A zero vector is parallel to everything.
///
/// ```
/// use glam::DVec3;
/// use penumbra::geometry::predicates::parallel;
/// assert!(parallel(DVec3::X, DVec3::new(-2.0, 1e-12, 0.0)));
/// assert!(!parallel(DVec3::X, DVec3::new(1.0, 1e-6, 0.0)));
/// ```
#[inline]
pub fn parallel(u: DVec3, v: DVec3) -> bool {
    u.cross(v).length() <= PARALLEL_SINE * u.length() * v.length()
}

/// Whether direction `d` lies in the plane of normal `normal`: the sine of
/// the angle between `d` and the plane is below [`PARALLEL_SINE`].
///
/// ```
/// use glam::DVec3;
/// use penumbra::geometry::predicates::in_plane;
/// assert!(in_plane(DVec3::new(1.0, 1.0, 1e-12), DVec3::Z));
/// assert!(!in_plane(DVec3::new(1.0, 0.0, 1e-6), DVec3::Z));
/// ```
#[inline]
pub fn in_plane(d: DVec3, normal: DVec3) -> bool {
    d.dot(normal).abs() <= PARALLEL_SINE * d.length() * normal.length()
}

/// A signed distance from a plane, zero when within `tolerance`: the point
/// lies in the plane (scene points within the weld distance of the light's
/// plane lie in it: `crate::scene::Scene::light_height`).
///
/// ```
/// use penumbra::geometry::predicates::snap_to_plane;
/// assert_eq!(snap_to_plane(-1e-14, 1e-9), 0.0);
/// assert_eq!(snap_to_plane(2e-9, 1e-9), 2e-9);
/// ```
#[inline]
pub fn snap_to_plane(distance: f64, tolerance: f64) -> f64 {
    if distance.abs() <= tolerance {
        0.0
    } else {
        distance
    }
}

/// Whether `p` lies on the straight continuation from `a` to `b`: the turn at
/// `p` is below [`PARALLEL_SINE`] and the path goes on forwards (not back).
///
/// ```
/// use glam::DVec2;
/// use penumbra::geometry::predicates::straight_through;
/// assert!(straight_through(DVec2::ZERO, DVec2::new(1.0, 1e-12), DVec2::new(2.0, 0.0)));
/// assert!(!straight_through(DVec2::ZERO, DVec2::X, DVec2::ZERO)); // turns back
/// ```
#[inline]
pub fn straight_through(a: DVec2, p: DVec2, b: DVec2) -> bool {
    let turn = (p - a).perp_dot(b - p).abs();
    turn <= PARALLEL_SINE * (p - a).length() * (b - p).length() && (p - a).dot(b - p) > 0.0
}

/// Whether segments `ab` and `cd`, not [`parallel`], meet: their points
/// closest to each other (clamped to the segments) are closer than
/// [`PARALLEL_SINE`] times the longer segment's length, as if one segment
/// turned by that sine onto the other. A vertex of one lying on the other (a
/// T-junction) meets it too.
///
/// ```
/// use glam::DVec3;
/// use penumbra::geometry::predicates::segments_meet;
/// let (a, b) = (DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0));
/// assert!(segments_meet(a, b, DVec3::new(1.0, 0.0, 0.0), DVec3::new(1.0, 1.0, 0.0)));
/// assert!(!segments_meet(a, b, DVec3::new(1.0, 0.0, 1e-6), DVec3::new(1.0, 1.0, 0.0)));
/// assert!(!segments_meet(a, b, DVec3::new(3.0, 0.0, 0.0), DVec3::new(3.0, 1.0, 0.0)));
/// ```
pub fn segments_meet(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> bool {
    let (u, v, w) = (b - a, d - c, a - c);
    let (uu, vv) = (u.dot(u), v.dot(v));
    let tol = PARALLEL_SINE * uu.max(vv).sqrt();
    // Points of the two within `tol` of each other put their bounding boxes
    // within `tol` too: most pairs asked (a structure's boundary edges
    // against thousands of carriers) end here.
    if (a.min(b) - tol).cmpgt(c.max(d)).any() || (c.min(d) - tol).cmpgt(a.max(b)).any() {
        return false;
    }
    if parallel(u, v) {
        return false;
    }
    let (uv, uw, vw) = (u.dot(v), u.dot(w), v.dot(w));
    let den = uu * vv - uv * uv;
    let s = ((uv * vw - vv * uw) / den).clamp(0.0, 1.0);
    let t = ((uu * vw - uv * uw) / den).clamp(0.0, 1.0);
    (a + u * s).distance(c + v * t) <= tol
}

/// Whether points `a`, `b`, `c` span no plane (squared sine below [`COLLINEAR_SINE2`]).
///
/// ```
/// use glam::DVec3;
/// use penumbra::geometry::predicates::collinear;
/// assert!(collinear(DVec3::ZERO, DVec3::X, DVec3::new(3.0, 0.0, 0.0)));
/// assert!(!collinear(DVec3::ZERO, DVec3::X, DVec3::Y));
/// ```
#[inline]
pub fn collinear(a: DVec3, b: DVec3, c: DVec3) -> bool {
    let normal = (b - a).cross(c - a);
    normal.length_squared() <= COLLINEAR_SINE2 * (b - a).length_squared() * (c - a).length_squared()
}

/// Counter-clockwise order of the directions from `origin` to `a` and to `b`,
/// starting from the positive x axis (angles in `[0, 2 pi)`), decided exactly:
/// by half-plane, then by the exact orientation of the three points. Equal
/// directions compare equal.
///
/// ```
/// use std::cmp::Ordering;
/// use glam::DVec2;
/// use penumbra::geometry::predicates::angular_cmp;
/// let o = DVec2::ZERO;
/// assert_eq!(angular_cmp(o, DVec2::X, DVec2::Y), Ordering::Less);
/// assert_eq!(angular_cmp(o, DVec2::NEG_Y, DVec2::NEG_X), Ordering::Greater);
/// assert_eq!(angular_cmp(o, DVec2::new(2.0, 2.0), DVec2::ONE), Ordering::Equal);
/// ```
pub fn angular_cmp(origin: DVec2, a: DVec2, b: DVec2) -> Ordering {
    // Upper half-plane (angles in [0, pi)) first.
    let lower = |p: DVec2| {
        let d = p - origin;
        d.y < 0.0 || (d.y == 0.0 && d.x < 0.0)
    };
    match (lower(a), lower(b)) {
        (false, true) => Ordering::Less,
        (true, false) => Ordering::Greater,
        // Same half-plane: a before b iff b is to the left of origin -> a.
        _ => 0.0
            .partial_cmp(&orient(origin, a, b))
            .unwrap_or(Ordering::Equal),
    }
}
