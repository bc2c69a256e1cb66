//! Geometric primitives and predicates shared by every pipeline stage.
//!
//! * [`Tolerance`]: the one tolerance policy of the project, scaled to the scene.
//! * [`Plane`], [`Frame`]: planes of polygons and 2D coordinate frames on them.
//! * [`polygon2d`]: area, containment, convexity and simplicity of 2D polygons,
//!   with orientation decided by the adaptive exact predicates of `robust`.

mod plane;
pub mod polygon2d;
mod tolerance;

pub use plane::{Frame, Plane};
pub use tolerance::Tolerance;

/// Newell's normal of a (possibly non-convex) 3D polygon: twice its vector area.
///
/// Its direction is the polygon's normal by the right-hand rule over the vertex
/// order, its length twice the area; it is robust for nearly-degenerate input.
///
/// ```
/// use glam::DVec3;
/// let square = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
/// assert_eq!(penumbra::geometry::newell_normal(&square), DVec3::new(0.0, 0.0, 2.0));
/// ```
pub fn newell_normal(vertices: &[glam::DVec3]) -> glam::DVec3 {
    let n = vertices.len();
    let mut normal = glam::DVec3::ZERO;
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        normal += a.cross(b);
    }
    normal
}

/// Centroid of the vertices (not of the area): a point guaranteed on a planar polygon's plane.
pub fn vertex_centroid(vertices: &[glam::DVec3]) -> glam::DVec3 {
    vertices.iter().copied().sum::<glam::DVec3>() / vertices.len() as f64
}
