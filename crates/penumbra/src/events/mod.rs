//! Visual events between the light and the scene, and their traces on a
//! receiver (paper Sec. II-B; `docs/ARCHITECTURE.md`, *Visual events*).
//!
//! A visual event is a critical surface where the backprojection changes: EV
//! (a plane through a vertex and an edge) or EEE (the ruled quadric of the
//! lines meeting three edges). Its trace on a receiver's plane is where the
//! structure of the backprojection may change: a segment for EV, a conic arc
//! for EEE. This module enumerates the events whose generators involve the
//! source (EV from a source vertex or a source edge), culled to the shaft
//! between the receiver and the light and to silhouette edges, plus the
//! degenerate "contact" traces where occluders touch or cut the receiver and
//! the light's plane crosses it.

mod critical;
mod discover;
mod occlusion;
mod silhouette;
mod source;

use crate::geometry::plane::section_by_heights;
pub use critical::{trace, TraceError, CURVE_TOLERANCE};
pub use discover::{candidate_events, candidate_events_with_carriers, proposed_events};
pub use occlusion::visible_parts;
pub use silhouette::{fold_hidden_from_source, hidden_everywhere};
use source::segment_through_point;
pub use source::source_traces;

use glam::{DVec2, DVec3};
use serde::Serialize;

use crate::backprojection::{EffectiveSource, Query};
use crate::geometry::predicates::parallel;
use crate::geometry::tolerance::{COLLINEAR_SINE2, TRACE_BOX_PAD};
use crate::geometry::{Frame, Plane};
use crate::scene::Scene;
use crate::topology::{EdgeId, PolygonId, VertexId};

/// The generators of a visual event, or another reason for a mesh edge.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Event {
    /// EV: effective-source vertex `source_vertex` and scene edge `edge`.
    SourceVertexEdge {
        /// Effective-source vertex index.
        source_vertex: u32,
        /// Scene edge.
        edge: EdgeId,
    },
    /// EV: effective-source edge `source_edge` and scene vertex `vertex`.
    SourceEdgeVertex {
        /// Effective-source edge index.
        source_edge: u32,
        /// Scene vertex.
        vertex: VertexId,
    },
    /// EV: scene vertex and scene edge, critical lines through the source.
    VertexEdge {
        /// Scene vertex.
        vertex: VertexId,
        /// Scene edge.
        edge: EdgeId,
    },
    /// EV between a polygon's own vertices and edges: the polygon seen edge-on,
    /// where its silhouette switches from one of its edges to another. The
    /// trace is the polygon's plane on the receiver.
    FacePlane {
        /// The polygon.
        polygon: PolygonId,
    },
    /// EV: an end of the trace of a polygon piercing the light (a fixed point
    /// inside the light, like a source vertex) and a scene edge.
    TracePointEdge {
        /// The piercing polygon.
        polygon: PolygonId,
        /// Which end of which trace piece (`2 k` or `2 k + 1`).
        point: u32,
        /// Scene edge.
        edge: EdgeId,
    },
    /// EV: a piece of the trace of a polygon piercing the light (a fixed
    /// segment inside the light, like a source edge) and a scene vertex.
    TraceEdgeVertex {
        /// The piercing polygon.
        polygon: PolygonId,
        /// Which trace piece.
        segment: u32,
        /// Scene vertex.
        vertex: VertexId,
    },
    /// EEE: the trace of a polygon piercing the light and two scene edges.
    TraceEdgeEdge {
        /// The piercing polygon.
        polygon: PolygonId,
        /// Scene edges, sorted.
        edges: [EdgeId; 2],
    },
    /// EEE degenerated to a plane: two parallel scene edges, or two meeting
    /// at a point that is no common vertex (a vertex of one on the other),
    /// whose projections coincide where the receiver point is in their common
    /// plane (the silhouette switches from one to the other). The trace is
    /// that plane.
    ParallelEdges {
        /// Scene edges, sorted.
        edges: [EdgeId; 2],
    },
    /// EEE: source edge and two scene edges.
    SourceEdgeEdgeEdge {
        /// Effective-source edge index.
        source_edge: u32,
        /// Scene edges, sorted.
        edges: [EdgeId; 2],
    },
    /// EEE: three scene edges, critical lines through the source.
    EdgeEdgeEdge {
        /// Scene edges, sorted.
        edges: [EdgeId; 3],
    },
    /// D0: a scene edge lying on the receiver (an occluder touching it).
    Contact {
        /// Scene edge.
        edge: EdgeId,
    },
    /// D0: a polygon cutting through the receiver.
    Intersection {
        /// The cutting polygon.
        polygon: PolygonId,
    },
    /// The light's plane crossing the receiver (nothing is lit behind it).
    SourcePlane,
    /// The receiver polygon's own boundary.
    Boundary {
        /// Scene edge of the receiver's boundary.
        edge: EdgeId,
    },
}

impl Event {
    /// The family of the event: its kind and which generators it has.
    pub fn family(&self) -> &'static str {
        match self {
            Event::SourceVertexEdge { .. } => "EV(source vertex, edge)",
            Event::SourceEdgeVertex { .. } => "EV(source edge, vertex)",
            Event::VertexEdge { .. } => "EV(vertex, edge)",
            Event::FacePlane { .. } => "EV(face plane)",
            Event::ParallelEdges { .. } => "EEE(parallel edges)",
            Event::TracePointEdge { .. } => "EV(trace point, edge)",
            Event::TraceEdgeVertex { .. } => "EV(trace, vertex)",
            Event::TraceEdgeEdge { .. } => "EEE(trace, edge, edge)",
            Event::SourceEdgeEdgeEdge { .. } => "EEE(source edge, edge, edge)",
            Event::EdgeEdgeEdge { .. } => "EEE(edge, edge, edge)",
            Event::Contact { .. } => "D0(contact)",
            Event::Intersection { .. } => "D0(intersection)",
            Event::SourcePlane => "source plane",
            Event::Boundary { .. } => "boundary",
        }
    }

    /// Order of the discontinuity of irradiance across this event's trace:
    /// 0 (value) where an occluder touches or cuts the receiver, 1 (first
    /// derivative) for EV events between a source feature and a scene edge
    /// parallel to a source edge there (the visible area then changes
    /// linearly), 2 for other visual events; `None` for the receiver's
    /// boundary and the light's plane, which are not visual events.
    pub fn order(&self, scene: &Scene, source: Option<&EffectiveSource>) -> Option<u8> {
        let topo = scene.topology();
        let dir = |e: EdgeId| {
            let [a, b] = topo.edge(e);
            topo.vertex(b) - topo.vertex(a)
        };
        let src_edge = |j: usize| {
            let s = &source.expect("traced with a source").vertices;
            s[(j + 1) % s.len()] - s[j]
        };
        match *self {
            Event::Contact { .. } | Event::Intersection { .. } => Some(0),
            Event::Boundary { .. } | Event::SourcePlane => None,
            Event::SourceVertexEdge {
                source_vertex,
                edge,
            } if source.is_some() => {
                let n = source.map_or(1, |s| s.vertices.len());
                let i = source_vertex as usize;
                let d1 = parallel(dir(edge), src_edge(i))
                    || parallel(dir(edge), src_edge((i + n - 1) % n));
                Some(if d1 { 1 } else { 2 })
            }
            Event::SourceEdgeVertex {
                source_edge,
                vertex,
            } if source.is_some() => {
                let d1 = topo
                    .vertex_edges(vertex)
                    .iter()
                    .any(|&e| parallel(dir(e), src_edge(source_edge as usize)));
                Some(if d1 { 1 } else { 2 })
            }
            _ => Some(2),
        }
    }

    /// Short name of the event's kind, as in the paper (`EV`, `EEE`, `D0`, ...).
    pub fn kind(&self) -> &'static str {
        match self {
            Event::SourceVertexEdge { .. }
            | Event::SourceEdgeVertex { .. }
            | Event::VertexEdge { .. }
            | Event::FacePlane { .. }
            | Event::TracePointEdge { .. }
            | Event::TraceEdgeVertex { .. } => "EV",
            Event::SourceEdgeEdgeEdge { .. }
            | Event::EdgeEdgeEdge { .. }
            | Event::ParallelEdges { .. }
            | Event::TraceEdgeEdge { .. } => "EEE",
            Event::Contact { .. } | Event::Intersection { .. } => "D0",
            Event::SourcePlane => "source-plane",
            Event::Boundary { .. } => "boundary",
        }
    }
}

/// One receiving side of a polygon: its plane oriented towards the light, a
/// frame on it, and the effective source (constant over the receiver).
#[derive(Clone, Debug)]
pub struct Receiver {
    /// The polygon.
    pub polygon: PolygonId,
    /// Plane with the normal on the light's side.
    pub plane: Plane,
    /// Frame on the plane (counter-clockwise = seen from the light's side).
    pub frame: Frame,
    /// The polygon's vertices in the frame.
    pub local: Vec<DVec2>,
    /// The light clipped by the receiver's plane (`None`: no light reaches
    /// it, the side facing away from the light or into a closed solid in
    /// front of it, [`Scene::sealed_side`]).
    pub source: Option<EffectiveSource>,
}

impl Receiver {
    /// Height of scene point `x` above the receiver's plane, zero within the
    /// weld distance (such a point lies in the plane): the height event
    /// tracing takes for scene points.
    pub(crate) fn scene_height(&self, scene: &Scene, x: glam::DVec3) -> f64 {
        crate::geometry::predicates::snap_to_plane(
            self.plane.signed_distance(x),
            scene.tolerance().weld,
        )
    }

    /// The receiving side of polygon `id` that faces the light's centroid.
    pub fn new(scene: &Scene, id: PolygonId) -> Receiver {
        let g = scene.geometry(id as usize);
        Receiver::on_side(
            scene,
            id,
            Query::on_polygon(scene, id, g.frame.origin).normal,
        )
    }

    /// The other side of this receiver: it receives light too where the
    /// receiver's plane cuts the light (then its `source` is not `None`).
    pub fn back(&self, scene: &Scene) -> Receiver {
        Receiver::on_side(scene, self.polygon, -self.plane.normal)
    }

    /// The side of polygon `id` whose normal is `normal` (its plane's, or the opposite).
    fn on_side(scene: &Scene, id: PolygonId, normal: glam::DVec3) -> Receiver {
        let g = scene.geometry(id as usize);
        let q = Query {
            point: g.frame.origin,
            normal,
            receiver: Some(id),
        };
        let plane = Plane::from_point_normal(g.frame.origin, q.normal);
        let frame = Frame::new(g.frame.origin, q.normal, g.frame.u);
        let local: Vec<DVec2> = scene.polygons()[id as usize]
            .vertices
            .iter()
            .map(|&p| frame.to_local(p))
            .collect();
        // The effective source depends on the plane only; a point of the plane
        // in front of the light is needed to form it: the frame's origin, or
        // else the corner of the receiver farthest in front. Corners are taken
        // in the plane, as every query of the receiver is ([`Receiver::query`]):
        // a polygon's own vertices lie off it by up to the planarity
        // tolerance, and a light within that of the plane would have another
        // horizon seen from there.
        let light = scene.light();
        let probe = if light.plane.signed_distance(q.point) > 0.0 {
            q.point
        } else {
            local
                .iter()
                .map(|&p| frame.to_world(p))
                .max_by(|a, b| {
                    light
                        .plane
                        .signed_distance(*a)
                        .total_cmp(&light.plane.signed_distance(*b))
                })
                .unwrap_or(q.point)
        };
        // A side facing into a closed solid sees the light only through the
        // solid: it is left unlit, without tracing the events of the solid's
        // thousands of edges (half of a tessellated ball's polygons).
        let source = EffectiveSource::for_query(scene, &Query { point: probe, ..q })
            .filter(|_| !scene.sealed_side(id, normal));
        Receiver {
            polygon: id,
            plane,
            frame,
            local,
            source,
        }
    }

    /// A query at local point `p` of this receiver.
    pub fn query(&self, p: DVec2) -> Query {
        Query {
            point: self.frame.to_world(p),
            normal: self.plane.normal,
            receiver: Some(self.polygon),
        }
    }
}

/// A trace of an event on a receiver: a segment in the receiver's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trace {
    /// What generates it.
    pub event: Event,
    /// Start (receiver frame).
    pub a: DVec2,
    /// End (receiver frame).
    pub b: DVec2,
}

/// Counts of one family of events by stage, for statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct KindCounts {
    /// Generator combinations considered (before culling).
    pub enumerated: usize,
    /// Removed by shaft, silhouette or ordering culling, with no trace on
    /// the receiver, or hidden along the whole of it.
    pub culled: usize,
    /// Traced onto the receiver's plane.
    pub traced: usize,
    /// Present on an edge of the final mesh.
    pub kept: usize,
}

/// Event counts by family ([`Event::family`]).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(transparent)]
pub struct EventCounts(pub std::collections::BTreeMap<&'static str, KindCounts>);

impl EventCounts {
    /// The counts of one family.
    pub fn of(&mut self, family: &'static str) -> &mut KindCounts {
        self.0.entry(family).or_default()
    }
    /// Add another receiver's counts.
    pub fn add(&mut self, other: &EventCounts) {
        for (k, c) in &other.0 {
            let t = self.of(k);
            t.enumerated += c.enumerated;
            t.culled += c.culled;
            t.traced += c.traced;
            t.kept += c.kept;
        }
    }
}

/// Where scene edge `e` meets the receiver's plane: crossing it, or touching
/// it with one end (an object standing on the receiver), the other end above
/// it; heights within the weld distance are on the plane (as in [`source_traces`]).
pub(crate) fn receiver_plane_point(scene: &Scene, r: &Receiver, e: EdgeId) -> Option<DVec3> {
    let topo = scene.topology();
    let on_plane = scene.tolerance().weld;
    let [va, vb] = topo.edge(e);
    let (a, b) = (topo.vertex(va), topo.vertex(vb));
    let (da, db) = (r.plane.signed_distance(a), r.plane.signed_distance(b));
    let touching = |x: f64, y: f64| x.abs() <= on_plane && y > on_plane;
    let crossing = (da > on_plane && db < -on_plane) || (da < -on_plane && db > on_plane);
    // A contact edge (both ends within the tolerance) that is not exactly in
    // the plane still hides a sliver of the source next to the horizon from
    // the points beyond it (the from-point backprojection clips occluders
    // exactly): it meets the plane where its exact heights change sign, or at
    // its lower end when it rises to the lit side (the receiver's own edges
    // lie in it).
    let contact =
        da.abs() <= on_plane && db.abs() <= on_plane && !topo.polygon_edges(r.polygon).contains(&e);
    if crossing || (contact && da * db < 0.0) {
        Some(a + (b - a) * (da / (da - db)))
    } else if touching(da, db) || (contact && db > 0.0 && da.abs() < db) {
        Some(a)
    } else if touching(db, da) || (contact && da > 0.0 && db.abs() < da) {
        Some(b)
    } else {
        None
    }
}

/// The pieces, inside the effective source, of the trace of polygon `f` on
/// the light's plane (empty unless `f` pierces the light: vertices beyond the
/// weld distance on both sides of it).
///
/// Heights are those of `Scene::light_height`, as in the from-point
/// clipping: a vertex within the weld distance lies in the light's plane, on
/// its lit side, so that the trace ends there and an edge lying in the plane
/// is not part of it (it is an edge fixed on the light).
pub fn trace_pieces(scene: &Scene, source: &EffectiveSource, f: PolygonId) -> Vec<(DVec3, DVec3)> {
    let light = scene.light();
    let vs = &scene.polygons()[f as usize].vertices;
    let ds: Vec<f64> = vs.iter().map(|&v| scene.light_height(v)).collect();
    let sections = if ds.iter().any(|&x| x > 0.0) && ds.iter().any(|&x| x < 0.0) {
        section_by_heights(vs, &ds, light.plane.normal)
    } else {
        Vec::new()
    };
    let n = source.local.len();
    let mut out = Vec::new();
    for (a, b) in sections {
        let (pa, pb) = (light.frame.to_local(a), light.frame.to_local(b));
        // Cyrus-Beck against the convex effective source (counter-clockwise).
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for j in 0..n {
            let (w0, w1) = (source.local[j], source.local[(j + 1) % n]);
            let inward = (w1 - w0).perp();
            let (fa, fb) = ((pa - w0).dot(inward), (pb - w0).dot(inward));
            if fa < 0.0 && fb < 0.0 {
                t1 = -1.0;
                break;
            }
            if fa < 0.0 {
                t0 = t0.max(fa / (fa - fb));
            } else if fb < 0.0 {
                t1 = t1.min(fa / (fa - fb));
            }
        }
        if t1 > t0 {
            out.push((a + (b - a) * t0, a + (b - a) * t1));
        }
    }
    out
}

/// The receiver's bounding rectangle (padded) as 3D corners on its plane, counter-clockwise.
pub(crate) fn receiver_box(r: &Receiver) -> [DVec3; 4] {
    let (lo, hi) = crate::geometry::box_index::bounding_box(r.local.iter().copied());
    let pad = (hi - lo).max_element() * TRACE_BOX_PAD;
    let (lo, hi) = (lo - pad, hi + pad);
    [
        r.frame.to_world(lo),
        r.frame.to_world(DVec2::new(hi.x, lo.y)),
        r.frame.to_world(hi),
        r.frame.to_world(DVec2::new(lo.x, hi.y)),
    ]
}

/// The line where `other` meets the receiver's plane, as a segment (receiver
/// frame) spanning the receiver's bounding rectangle; `None` if the planes are
/// parallel or the line misses the rectangle.
pub(crate) fn plane_line_in_box(
    receiver: &Plane,
    other: &Plane,
    frame: &Frame,
    corners: &[DVec3; 4],
) -> Option<(DVec2, DVec2)> {
    let dir = receiver.normal.cross(other.normal);
    if dir.length_squared() < COLLINEAR_SINE2 {
        return None;
    }
    // The point of the line closest to the rectangle's centre.
    let centre = corners.iter().copied().sum::<DVec3>() / 4.0;
    let n = [receiver.normal, other.normal, dir];
    let c = [receiver.offset, other.offset, dir.dot(centre)];
    let det = n[0].dot(n[1].cross(n[2]));
    let p = (n[1].cross(n[2]) * c[0] + n[2].cross(n[0]) * c[1] + n[0].cross(n[1]) * c[2]) / det;
    let reach = corners[0].distance(corners[2]);
    let d = dir.normalize() * reach;
    let (lo, hi) = (
        frame.to_local(corners[0]).min(frame.to_local(corners[2])),
        frame.to_local(corners[0]).max(frame.to_local(corners[2])),
    );
    crate::geometry::clip::clip_to_box(frame.to_local(p - d), frame.to_local(p + d), lo, hi)
}
