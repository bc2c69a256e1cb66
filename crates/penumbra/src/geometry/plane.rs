//! Oriented planes, frames on them, and the sections of polygons by planes.

use glam::{DVec2, DVec3};

use super::tolerance::{FRAME_HINT_SINE2, TINY};

/// An oriented plane `{x : normal . x = offset}` with a unit normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Unit normal.
    pub normal: DVec3,
    /// Signed distance of the plane from the origin along `normal`.
    pub offset: f64,
}

impl Plane {
    /// The plane through `point` with the given (not necessarily unit, non-zero) normal.
    pub fn from_point_normal(point: DVec3, normal: DVec3) -> Self {
        let normal = normal.normalize();
        Plane {
            normal,
            offset: normal.dot(point),
        }
    }

    /// Signed distance of `p` from the plane (positive on the side the normal points to).
    #[inline]
    pub fn signed_distance(&self, p: DVec3) -> f64 {
        self.normal.dot(p) - self.offset
    }

    /// The same plane with the opposite orientation.
    pub fn flipped(&self) -> Self {
        Plane {
            normal: -self.normal,
            offset: -self.offset,
        }
    }
}

/// An orthonormal 2D frame on a plane: `p = origin + x u + y v`, with `u x v = normal`.
///
/// Counter-clockwise in frame coordinates is counter-clockwise seen from the side
/// the plane's normal points to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Origin of the frame, on the plane.
    pub origin: DVec3,
    /// First axis (unit).
    pub u: DVec3,
    /// Second axis (unit), `normal x u`.
    pub v: DVec3,
    /// Unit normal, `u x v`.
    pub normal: DVec3,
}

impl Frame {
    /// A frame at `origin` on the plane with unit normal `normal`, the first axis
    /// chosen along `hint` projected on the plane when possible.
    pub fn new(origin: DVec3, normal: DVec3, hint: DVec3) -> Self {
        let normal = normal.normalize();
        let mut u = hint - normal * normal.dot(hint);
        if u.length_squared() < FRAME_HINT_SINE2 * hint.length_squared().max(TINY) {
            u = normal.any_orthonormal_vector();
        }
        let u = u.normalize();
        let v = normal.cross(u);
        Frame {
            origin,
            u,
            v,
            normal,
        }
    }

    /// Coordinates of `p` (projected orthogonally on the plane).
    #[inline]
    pub fn to_local(&self, p: DVec3) -> DVec2 {
        let d = p - self.origin;
        DVec2::new(d.dot(self.u), d.dot(self.v))
    }

    /// The 3D point of local coordinates `q`.
    #[inline]
    pub fn to_world(&self, q: DVec2) -> DVec3 {
        self.origin + self.u * q.x + self.v * q.y
    }
}

/// The segments of `plane` inside the polygon `vs` (crossings paired along the line).
pub fn polygon_plane_section(vs: &[DVec3], plane: &Plane, tol: f64) -> Vec<(DVec3, DVec3)> {
    let n = vs.len();
    let ds: Vec<f64> = vs.iter().map(|&v| plane.signed_distance(v)).collect();
    if !(ds.iter().any(|&x| x > tol) && ds.iter().any(|&x| x < -tol)) {
        return Vec::new();
    }
    let mut pts = Vec::new();
    for i in 0..n {
        let (da, db) = (ds[i], ds[(i + 1) % n]);
        if (da > 0.0) != (db > 0.0) {
            pts.push(vs[i] + (vs[(i + 1) % n] - vs[i]) * (da / (da - db)));
        }
    }
    pair_crossings(pts, vs, plane.normal)
}

/// Segments where polygon `vs` cuts through `plane` (vertices strictly on
/// both sides beyond `tol`; a polygon only touching it has none), with
/// heights within `tol` snapped to the plane.
///
/// A vertex that close lies in the plane, so the section of a polygon
/// standing on it with one foot just above and the other just below runs
/// from foot to foot; crossing at the unsnapped heights it would stop short
/// of the foot above.
///
/// ```
/// use glam::DVec3;
/// use penumbra::geometry::{plane::snapped_plane_section, Plane};
/// let floor = Plane::from_point_normal(DVec3::ZERO, DVec3::Y);
/// // A wall with its feet 1e-12 above and 1e-9 below the floor.
/// let wall = [DVec3::new(0.0, 1e-12, 0.0), DVec3::new(1.0, -1e-9, 0.0),
///             DVec3::new(1.0, 1.0, 0.0), DVec3::new(0.0, 1.0, 0.0)];
/// let section = snapped_plane_section(&wall, &floor, 1e-10);
/// assert_eq!(section.len(), 1);
/// let (a, b) = section[0];
/// assert!((a - b).length() > 1.0 - 1e-9); // from foot to foot
/// ```
pub fn snapped_plane_section(vs: &[DVec3], plane: &Plane, tol: f64) -> Vec<(DVec3, DVec3)> {
    let ds: Vec<f64> = vs
        .iter()
        .map(|&v| super::predicates::snap_to_plane(plane.signed_distance(v), tol))
        .collect();
    if !(ds.iter().any(|&x| x > 0.0) && ds.iter().any(|&x| x < 0.0)) {
        return Vec::new();
    }
    section_by_heights(vs, &ds, plane.normal)
}

/// The segments of the plane with normal `normal` inside the polygon `vs`,
/// given its vertices' (snapped) heights `ds` above the plane: a height of
/// zero lies in the plane, on its positive side (as a vertex kept by the
/// from-point clipping), so that a crossing at such a vertex is the vertex
/// itself.
pub fn section_by_heights(vs: &[DVec3], ds: &[f64], normal: DVec3) -> Vec<(DVec3, DVec3)> {
    let n = vs.len();
    let mut pts = Vec::new();
    for i in 0..n {
        let (da, db) = (ds[i], ds[(i + 1) % n]);
        if (da >= 0.0) != (db >= 0.0) {
            pts.push(vs[i] + (vs[(i + 1) % n] - vs[i]) * (da / (da - db)));
        }
    }
    pair_crossings(pts, vs, normal)
}

/// Crossings of polygon `vs` with a plane of normal `normal`, paired into
/// segments along their line.
fn pair_crossings(mut pts: Vec<DVec3>, vs: &[DVec3], normal: DVec3) -> Vec<(DVec3, DVec3)> {
    if pts.len() < 2 {
        return Vec::new();
    }
    // Order the crossings along the line where the polygon's plane meets `plane`.
    let dir = normal.cross(super::newell_normal(vs));
    pts.sort_by(|a, b| a.dot(dir).total_cmp(&b.dot(dir)));
    pts.chunks_exact(2).map(|c| (c[0], c[1])).collect()
}
