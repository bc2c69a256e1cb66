//! Geometric primitives and predicates shared by every pipeline stage.
//!
//! * [`Tolerance`]: the one tolerance policy of the project, scaled to the scene.
//! * [`Plane`], [`Frame`]: planes of polygons and 2D coordinate frames on them.
//! * [`polygon2d`]: area, containment, convexity and simplicity of 2D polygons,
//!   with orientation decided by the adaptive exact predicates of `robust`.
//! * [`convex_split`]: convex pieces of a simple polygon (non-convex emitters).

pub mod box_index;
pub mod clip;
pub mod convex_split;
pub mod plane;
pub mod polygon2d;
pub mod predicates;
pub mod real;
pub mod tolerance;

pub use plane::{Frame, Plane};
pub use tolerance::{DiameterError, Tolerance, MAX_COORDINATE, MAX_DIAMETER, MIN_DIAMETER};

/// Newell's normal of a (possibly non-convex) 3D polygon: twice its vector area.
///
/// Its direction is the polygon's normal by the right-hand rule over the vertex
/// order, its length twice the area; it is robust for nearly-degenerate input.
/// The sum runs over positions relative to the first vertex (the same sum in
/// exact arithmetic): far from the origin the absolute cross products are
/// `|p|^2` large and their rounding, not the polygon, would set the area.
///
/// ```
/// use glam::DVec3;
/// let square = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
/// assert_eq!(penumbra::geometry::newell_normal(&square), DVec3::new(0.0, 0.0, 2.0));
/// // The same right triangle of legs 0.8 far from the origin keeps its area
/// // (the absolute cross products would leave it only 1e-4 accurate).
/// let o = DVec3::new(1203102.564260061, -541716.1187335751, -857680.0221918166);
/// let far = [o, o + DVec3::new(0.8, 0.0, 0.0), o + DVec3::new(0.8, 0.0, -0.8)];
/// assert!((penumbra::geometry::newell_normal(&far).length() - 0.64).abs() < 1e-9);
/// ```
pub fn newell_normal(vertices: &[glam::DVec3]) -> glam::DVec3 {
    let Some(&origin) = vertices.first() else {
        return glam::DVec3::ZERO;
    };
    let n = vertices.len();
    let mut normal = glam::DVec3::ZERO;
    for i in 1..n.saturating_sub(1) {
        normal += (vertices[i] - origin).cross(vertices[i + 1] - origin);
    }
    normal
}

/// Centroid of the vertices (not of the area): a point guaranteed on a planar polygon's plane.
pub fn vertex_centroid(vertices: &[glam::DVec3]) -> glam::DVec3 {
    vertices.iter().copied().sum::<glam::DVec3>() / vertices.len() as f64
}

/// The point at parameter `t` of segment `ab`, computed from the nearer end
/// (less cancellation on long segments); the ends themselves are returned bitwise.
///
/// ```
/// use glam::DVec2;
/// let (a, b) = (DVec2::new(1e9, 0.0), DVec2::new(1.0, 1.0));
/// assert_eq!(penumbra::geometry::point_on_segment(a, b, 1.0), b);
/// ```
#[inline]
pub fn point_on_segment(a: glam::DVec2, b: glam::DVec2, t: f64) -> glam::DVec2 {
    if t <= 0.0 {
        a
    } else if t >= 1.0 {
        b
    } else if t <= 0.5 {
        a + (b - a) * t
    } else {
        b - (b - a) * (1.0 - t)
    }
}

/// `v` scaled to unit length, robust to huge and tiny components: it is first
/// divided by its largest absolute component, so its squared length neither
/// overflows nor underflows. `None` for a zero or non-finite vector, and for
/// one whose components are all subnormal (too small to give a reliable direction).
///
/// ```
/// use glam::DVec3;
/// use penumbra::geometry::normalize_robust;
/// assert_eq!(normalize_robust(DVec3::new(0.0, 1e155, 0.0)), Some(DVec3::Y));
/// assert_eq!(normalize_robust(DVec3::new(0.0, 0.0, -1e-300)), Some(DVec3::NEG_Z));
/// assert_eq!(normalize_robust(DVec3::new(0.0, 1e-310, 0.0)), None);
/// assert_eq!(normalize_robust(DVec3::ZERO), None);
/// ```
pub fn normalize_robust(v: glam::DVec3) -> Option<glam::DVec3> {
    if !v.is_finite() {
        return None;
    }
    let largest = v.abs().max_element();
    if largest < f64::MIN_POSITIVE {
        return None;
    }
    let u = v / largest;
    Some(u / u.length())
}
