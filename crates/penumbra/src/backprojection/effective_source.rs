use glam::{DVec2, DVec3};

use super::Query;
use crate::geometry::polygon2d;
use crate::scene::LightGeometry;

/// Where a vertex of the effective source comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceVertex {
    /// Vertex `i` of the light.
    Light(u32),
    /// Light edge `i` (from light vertex `i` to `i + 1`) cut by the receiver's plane.
    Horizon(u32),
}

/// The light clipped by the receiver's plane: the only part that can reach the
/// receiver (CONCEPTS.md section 2). Constant over a receiver polygon.
#[derive(Clone, Debug, PartialEq)]
pub struct EffectiveSource {
    /// Vertices, counter-clockwise seen from the lit side.
    pub vertices: Vec<DVec3>,
    /// Origin of each vertex.
    pub kinds: Vec<SourceVertex>,
    /// Vertices in the light's frame.
    pub local: Vec<DVec2>,
    /// Area.
    pub area: f64,
    /// Signed distance of the receiver point from the light's plane (> 0).
    pub height: f64,
}

impl EffectiveSource {
    /// The effective source for a query point, or `None` when no light reaches
    /// it: the point is not strictly on the lit side of the light, or the light
    /// lies entirely below the receiver's horizon.
    pub fn new(light: &LightGeometry, q: &Query) -> Option<EffectiveSource> {
        let height = light.plane.signed_distance(q.point);
        if !(height > 0.0) {
            return None;
        }
        let above = |w: DVec3| (w - q.point).dot(q.normal);
        let n = light.vertices.len();
        let mut vertices = Vec::with_capacity(n + 2);
        let mut kinds = Vec::with_capacity(n + 2);
        for i in 0..n {
            let (a, b) = (light.vertices[i], light.vertices[(i + 1) % n]);
            let (da, db) = (above(a), above(b));
            if da > 0.0 {
                vertices.push(a);
                kinds.push(SourceVertex::Light(i as u32));
            }
            if (da > 0.0) != (db > 0.0) && da != db {
                vertices.push(horizon_point(a, b, q.point, q.normal));
                kinds.push(SourceVertex::Horizon(i as u32));
            }
        }
        if vertices.len() < 3 {
            return None;
        }
        let local: Vec<DVec2> = vertices.iter().map(|&w| light.frame.to_local(w)).collect();
        let area = polygon2d::signed_area(&local);
        if !(area > 0.0) {
            return None;
        }
        Some(EffectiveSource {
            vertices,
            kinds,
            local,
            area,
            height,
        })
    }

    /// Whether the whole light is above the receiver's horizon.
    pub fn is_whole_light(&self) -> bool {
        self.kinds
            .iter()
            .all(|k| matches!(k, SourceVertex::Light(_)))
    }
}

/// Where light edge `ab` meets the receiver plane through `p` with normal `n`.
pub(crate) fn horizon_point(a: DVec3, b: DVec3, p: DVec3, n: DVec3) -> DVec3 {
    let t = (p - a).dot(n) / (b - a).dot(n);
    a + (b - a) * t
}
