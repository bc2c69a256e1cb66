use glam::{DVec2, DVec3};

use super::Query;
use crate::geometry::{polygon2d, Tolerance};
use crate::scene::{LightGeometry, Scene};

/// Where a vertex of the effective source comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceVertex {
    /// Vertex `i` of the light.
    Light(u32),
    /// Light edge `i` (from light vertex `i` to `i + 1`) cut by the receiver's plane.
    Horizon(u32),
}

/// The light clipped by the receiver's plane: the only part that can reach the
/// receiver (`docs/ARCHITECTURE.md`, *Scene and topology*). Constant over a receiver
/// polygon.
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
    ///
    /// A light vertex within `tol.horizon` of the receiver's plane counts as
    /// lying *in* it (the horizon passes through it). Without this, rounding
    /// would put such a vertex above the plane at some points of a receiver and
    /// below it at others, and the effective source would not be the one
    /// constant polygon per receiver that the labels of its faces index; a
    /// receiver whose plane holds the whole light within the tolerance gets no
    /// light anywhere (the light grazes it).
    pub fn new(light: &LightGeometry, q: &Query, tol: &Tolerance) -> Option<EffectiveSource> {
        let height = light.plane.signed_distance(q.point);
        if !(height > 0.0) {
            return None;
        }
        let above = |w: DVec3| {
            let d = (w - q.point).dot(q.normal);
            if d.abs() <= tol.horizon {
                0.0
            } else {
                d
            }
        };
        let n = light.vertices.len();
        let mut vertices = Vec::with_capacity(n + 2);
        let mut kinds = Vec::with_capacity(n + 2);
        // The light's part above the plane: its vertices there, and the
        // horizon points where its edges leave or enter the plane. A vertex in
        // the plane is its own horizon point, counted once where the light only
        // touches the plane there.
        for i in 0..n {
            let (a, b) = (light.vertices[i], light.vertices[(i + 1) % n]);
            let (da, db) = (above(a), above(b));
            if da > 0.0 {
                vertices.push(a);
                kinds.push(SourceVertex::Light(i as u32));
            }
            let before = above(light.vertices[(i + n - 1) % n]);
            let touching = da == 0.0 && db > 0.0 && before > 0.0;
            if (da > 0.0) != (db > 0.0) && da != db && !touching {
                let w = match (da == 0.0, db == 0.0) {
                    (true, _) => a,
                    (_, true) => b,
                    _ => horizon_point(a, b, q.point, q.normal),
                };
                vertices.push(w);
                kinds.push(SourceVertex::Horizon(i as u32));
            }
        }
        if !light.vertices.iter().any(|&w| above(w) > 0.0) {
            return None;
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

    /// The effective source for a query point of a scene: as [`Self::new`],
    /// but `None` on a receiver polygon lying in the light's plane (every
    /// vertex within the weld distance of it: `Scene::lies_in_light_plane`),
    /// which sees the light edge-on, as it hides nothing as an occluder.
    /// Event tracing and the from-point path both take the source from here.
    pub fn for_query(scene: &Scene, q: &Query) -> Option<EffectiveSource> {
        if q.receiver.is_some_and(|id| scene.lies_in_light_plane(id)) {
            return None;
        }
        Self::new(scene.light(), q, scene.tolerance())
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
