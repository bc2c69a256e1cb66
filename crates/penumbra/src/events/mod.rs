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

pub use critical::{trace, TraceError, CURVE_TOLERANCE};
pub use discover::{
    candidate_events, candidate_events_with_carriers,
};

use glam::{DVec2, DVec3};
use serde::Serialize;

use crate::backprojection::{EffectiveSource, Query, SourceVertex};
use crate::geometry::predicates::parallel;
use crate::geometry::tolerance::{COLLINEAR_SINE2, STRICT_MARGIN, TRACE_BOX_PAD};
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
    /// The light clipped by the receiver's plane (`None`: no light reaches it).
    pub source: Option<EffectiveSource>,
}

impl Receiver {
    /// The receiving side of polygon `id` that faces the light's centroid.
    pub fn new(scene: &Scene, id: PolygonId) -> Receiver {
        let g = scene.geometry(id as usize);
        let q = Query::on_polygon(scene, id, g.frame.origin);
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
        let source = EffectiveSource::for_query(scene, &Query { point: probe, ..q });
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
    /// Removed by shaft, silhouette or ordering culling (or with no trace on the receiver).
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

/// A fixed point of the light that edges can sweep over.
#[derive(Clone, Copy)]
enum LightFeature {
    /// Vertex of the effective source.
    Vertex(u32),
    /// End `point` of the trace of a piercing polygon.
    TracePoint(PolygonId, u32),
}

impl LightFeature {
    fn family(self) -> &'static str {
        match self {
            LightFeature::Vertex(_) => "EV(source vertex, edge)",
            LightFeature::TracePoint(..) => "EV(trace point, edge)",
        }
    }
    fn with_edge(self, edge: EdgeId) -> Event {
        match self {
            LightFeature::Vertex(i) => Event::SourceVertexEdge {
                source_vertex: i,
                edge,
            },
            LightFeature::TracePoint(polygon, point) => Event::TracePointEdge {
                polygon,
                point,
                edge,
            },
        }
    }
}

/// Centre-projection of `x` from `c` onto the plane (distances `dc`, `dx` from it).
#[inline]
fn project_from(c: DVec3, dc: f64, x: DVec3, dx: f64) -> DVec3 {
    c + (x - c) * (dc / (dc - dx))
}

/// Whether scene edge `e` is a silhouette (its two polygons project on the same
/// side of it) seen from `w`; edges of one polygon, or of more than two, always are.
fn silhouette_from(scene: &Scene, e: EdgeId, w: DVec3) -> bool {
    match edge_sides(scene, e) {
        EdgeSides::Free => true,
        EdgeSides::FlatSeam => false,
        EdgeSides::Fold(a, n1, n2) => ((w - a).dot(n1) > 0.0) != ((w - a).dot(n2) > 0.0),
    }
}

/// How the polygons around a scene edge lie, for silhouette culling.
enum EdgeSides {
    /// One polygon, more than two, or two coplanar ones on the same side of the
    /// edge (a duplicated or overlapping polygon): the edge bounds what they
    /// hide from every point, so it is a silhouette from everywhere.
    Free,
    /// Two coplanar polygons on opposite sides: the edge is inside their union
    /// seen from everywhere, never a silhouette.
    FlatSeam,
    /// Two polygons at an angle: a point of the edge and each polygon's normal
    /// oriented towards the other polygon.
    Fold(DVec3, DVec3, DVec3),
}

/// Classify the polygons around edge `e` ([`EdgeSides`]).
fn edge_sides(scene: &Scene, e: EdgeId) -> EdgeSides {
    let topo = scene.topology();
    let polys = topo.edge_polygons(e);
    if polys.len() != 2 {
        return EdgeSides::Free;
    }
    let a = topo.vertex(topo.edge(e)[0]);
    let (g1, g2) = (
        scene.geometry(polys[0] as usize),
        scene.geometry(polys[1] as usize),
    );
    let (c1, c2) = (g1.frame.origin, g2.frame.origin);
    let planarity = scene.tolerance().planarity;
    if g1.plane.signed_distance(c2).abs() <= planarity
        && g2.plane.signed_distance(c1).abs() <= planarity
    {
        // Coplanar: which side of the edge each polygon lies on follows from
        // its vertex order (its interior is left of its edges about its normal).
        let inward = |p: PolygonId| {
            let (vs, es) = (topo.polygon_vertices(p), topo.polygon_edges(p));
            let k = es
                .iter()
                .position(|&x| x == e)
                .expect("the edge is the polygon's");
            let (from, to) = (topo.vertex(vs[k]), topo.vertex(vs[(k + 1) % vs.len()]));
            scene.geometry(p as usize).plane.normal.cross(to - from)
        };
        return if inward(polys[0]).dot(inward(polys[1])) > 0.0 {
            EdgeSides::Free
        } else {
            EdgeSides::FlatSeam
        };
    }
    let orient = |n: DVec3, towards: DVec3| if n.dot(towards - a) >= 0.0 { n } else { -n };
    EdgeSides::Fold(a, orient(g1.plane.normal, c2), orient(g2.plane.normal, c1))
}

/// Whether edge `e` is a silhouette from some point of the convex polygon `ws`.
fn silhouette_from_some(scene: &Scene, e: EdgeId, ws: &[DVec3]) -> bool {
    let (a, n1, n2) = match edge_sides(scene, e) {
        EdgeSides::Free => return true,
        EdgeSides::FlatSeam => return false,
        EdgeSides::Fold(a, n1, n2) => (a, n1, n2),
    };
    let (mut both_front, mut both_back) = (false, false);
    for &w in ws {
        let (s1, s2) = ((w - a).dot(n1) > 0.0, (w - a).dot(n2) > 0.0);
        if s1 != s2 {
            return true;
        }
        both_front |= s1;
        both_back |= !s1;
    }
    both_front && both_back
}

/// The polygons that may stand between the receiver and the effective source:
/// in the bounding box of both, in front of the light and above the receiver.
fn shaft_polygons(scene: &Scene, r: &Receiver, source: &EffectiveSource) -> Vec<PolygonId> {
    let mut pts: Vec<DVec3> = source.vertices.clone();
    pts.extend(
        scene.polygons()[r.polygon as usize]
            .vertices
            .iter()
            .copied(),
    );
    let bounds = crate::accel::Aabb::from_points(&pts);
    let slack = scene.tolerance().weld;
    let light = scene.light().plane;
    let mut out = Vec::new();
    scene.bvh().for_each_candidate(
        |b| {
            b.max.cmpge(bounds.min - slack).all()
                && b.min.cmple(bounds.max + slack).all()
                && !b.below_plane(light.normal, light.offset, slack)
                && !b.below_plane(r.plane.normal, r.plane.offset, slack)
        },
        |id| {
            let b = &scene.geometry(id as usize).bounds;
            if id != r.polygon
                && b.max.cmpge(bounds.min - slack).all()
                && b.min.cmple(bounds.max + slack).all()
                && !b.below_plane(light.normal, light.offset, slack)
                && !b.below_plane(r.plane.normal, r.plane.offset, slack)
            {
                out.push(id);
            }
        },
    );
    out.sort_unstable();
    out
}

/// Traces of every event involving the source on receiver `r`, plus contact,
/// intersection, source-plane and boundary traces, with counts.
pub fn source_traces(scene: &Scene, r: &Receiver) -> (Vec<Trace>, EventCounts) {
    let mut traces = Vec::new();
    let mut counts = EventCounts::default();
    let topo = scene.topology();
    let tol = scene.tolerance();
    let n_r = r.local.len();
    let redges = topo.polygon_edges(r.polygon);
    for (k, &edge) in redges.iter().enumerate() {
        traces.push(Trace {
            event: Event::Boundary { edge },
            a: r.local[k],
            b: r.local[(k + 1) % n_r],
        });
    }
    let Some(source) = &r.source else {
        return (traces, counts);
    };
    // Height above the receiver's plane, of light points (`d`) and of scene
    // points (`h`): a scene point within the weld distance lies in it, so
    // that an edge touching the receiver at a vertex has traces ending
    // exactly there. The from-point backprojection clips occluders at the
    // same distance, so that a point a little further off (an occluder
    // overhanging the receiver by less than the planarity tolerance) casts
    // the events that bound the slivers it hides from there.
    let d = |x: DVec3| r.plane.signed_distance(x);
    let h = |x: DVec3| {
        let height = d(x);
        if height.abs() <= tol.weld {
            0.0
        } else {
            height
        }
    };
    let polys = shaft_polygons(scene, r, source);
    let mut edges: Vec<EdgeId> = polys
        .iter()
        .flat_map(|&p| topo.polygon_edges(p).iter().copied())
        .collect();
    edges.sort_unstable();
    edges.dedup();
    let mut vertices: Vec<VertexId> = polys
        .iter()
        .flat_map(|&p| topo.polygon_vertices(p).iter().copied())
        .collect();
    vertices.sort_unstable();
    vertices.dedup();
    let light_plane = scene.light().plane;
    let local = |x: DVec3| r.frame.to_local(x);
    let bbox = receiver_box(r);
    // Source vertices strictly above the receiver (horizon vertices lie on it).
    // Fixed points of the light that edges can sweep over: the effective
    // source's vertices above the receiver (horizon vertices lie on it), and
    // the ends of the traces of polygons piercing the light.
    let pierced: Vec<(PolygonId, Vec<(DVec3, DVec3)>)> = polys
        .iter()
        .map(|&f| (f, trace_pieces(scene, source, f)))
        .filter(|(_, pieces)| !pieces.is_empty())
        .collect();
    let mut src: Vec<(LightFeature, DVec3, f64)> = source
        .kinds
        .iter()
        .zip(&source.vertices)
        .enumerate()
        .filter(|(_, (k, _))| matches!(k, SourceVertex::Light(_)))
        .map(|(i, (_, &w))| (LightFeature::Vertex(i as u32), w, d(w)))
        .collect();
    for (f, pieces) in &pierced {
        for (k, (a, b)) in pieces.iter().enumerate() {
            for (end, w) in [(0, *a), (1, *b)] {
                if d(w) > tol.weld {
                    src.push((LightFeature::TracePoint(*f, 2 * k as u32 + end), w, d(w)));
                }
            }
        }
    }
    for &e in &edges {
        let [va, vb] = topo.edge(e);
        let (a, b) = (topo.vertex(va), topo.vertex(vb));
        let (da, db) = (d(a), d(b));
        if da.abs() <= tol.weld && db.abs() <= tol.weld {
            counts.of("D0(contact)").enumerated += 1;
            counts.of("D0(contact)").traced += 1;
            traces.push(Trace {
                event: Event::Contact { edge: e },
                a: local(a),
                b: local(b),
            });
            continue;
        }
        // The part of the edge above the receiver and in front of the light.
        let Some((a, b)) =
            clip_segment(a, b, h).and_then(|(a, b)| clip_segment(a, b, |x| scene.light_height(x)))
        else {
            counts.of("EV(source vertex, edge)").enumerated += src.len();
            counts.of("EV(source vertex, edge)").culled += src.len();
            continue;
        };
        for &(feature, w, dw) in &src {
            let family = feature.family();
            counts.of(family).enumerated += 1;
            if !silhouette_from(scene, e, w) {
                counts.of(family).culled += 1;
                continue;
            }
            // Keep the part of the edge strictly between the source point and the receiver.
            let below = |x: DVec3| dw * (1.0 - STRICT_MARGIN) - h(x);
            let Some((pa, pb)) =
                clip_segment(a, b, below).and_then(|(a, b)| clip_to_cone(a, b, w, &bbox, false))
            else {
                counts.of(family).culled += 1;
                continue;
            };
            counts.of(family).traced += 1;
            let (qa, qb) = (
                project_from(w, dw, pa, h(pa)),
                project_from(w, dw, pb, h(pb)),
            );
            traces.push(Trace {
                event: feature.with_edge(e),
                a: local(qa),
                b: local(qb),
            });
        }
    }
    // A horizon vertex of the effective source lies in the receiver's plane:
    // its EV events are with edges piercing that plane, traced as the ray from
    // the piercing point away from the vertex.
    let reach = (bbox[0] - bbox[2]).length();
    for (i, (kind, &s_h)) in source.kinds.iter().zip(&source.vertices).enumerate() {
        if !matches!(kind, SourceVertex::Horizon(_)) {
            continue;
        }
        for &e in &edges {
            counts.of("EV(source vertex, edge)").enumerated += 1;
            let Some(z) = receiver_plane_point(scene, r, e) else {
                counts.of("EV(source vertex, edge)").culled += 1;
                continue;
            };
            let u =
                (z - s_h).normalize_or_zero() * (reach + z.distance(bbox[0]) + z.distance(bbox[2]));
            counts.of("EV(source vertex, edge)").traced += 1;
            traces.push(Trace {
                event: Event::SourceVertexEdge {
                    source_vertex: i as u32,
                    edge: e,
                },
                a: local(z),
                b: local(z + u),
            });
        }
    }
    let ns = source.vertices.len();
    for &v in &vertices {
        let x = topo.vertex(v);
        let dx = h(x);
        let relevant = dx >= -tol.weld
            && scene.light_height(x) >= 0.0
            && topo
                .vertex_edges(v)
                .iter()
                .any(|&e| silhouette_from_some(scene, e, &source.vertices));
        for j in 0..ns {
            counts.of("EV(source edge, vertex)").enumerated += 1;
            let (k0, k1) = (source.kinds[j], source.kinds[(j + 1) % ns]);
            let horizon_edge =
                matches!(k0, SourceVertex::Horizon(_)) && matches!(k1, SourceVertex::Horizon(_));
            if !relevant || horizon_edge {
                counts.of("EV(source edge, vertex)").culled += 1;
                continue;
            }
            let (w0, w1) = (source.vertices[j], source.vertices[(j + 1) % ns]);
            // The part of the source edge higher above the receiver than the vertex.
            let Some((w0, w1)) = clip_segment(w0, w1, |w| {
                d(w) - dx.max(0.0) * (1.0 + STRICT_MARGIN) - tol.weld
            })
            .and_then(|(w0, w1)| clip_to_cone(w0, w1, x, &bbox, true)) else {
                counts.of("EV(source edge, vertex)").culled += 1;
                continue;
            };
            counts.of("EV(source edge, vertex)").traced += 1;
            let (qa, qb) = (
                project_from(w0, d(w0), x, dx),
                project_from(w1, d(w1), x, dx),
            );
            traces.push(Trace {
                event: Event::SourceEdgeVertex {
                    source_edge: j as u32,
                    vertex: v,
                },
                a: local(qa),
                b: local(qb),
            });
        }
    }
    for (f, pieces) in &pierced {
        for (k, &(w0, w1)) in pieces.iter().enumerate() {
            for &v in &vertices {
                let x = topo.vertex(v);
                let dx = h(x);
                let c = counts.of("EV(trace, vertex)");
                c.enumerated += 1;
                let piece = clip_segment(w0, w1, |w| {
                    d(w) - dx.max(0.0) * (1.0 + STRICT_MARGIN) - tol.weld
                })
                .and_then(|(w0, w1)| clip_to_cone(w0, w1, x, &bbox, true));
                let Some((w0, w1)) =
                    piece.filter(|_| dx >= -tol.weld && scene.light_height(x) >= 0.0)
                else {
                    c.culled += 1;
                    continue;
                };
                c.traced += 1;
                let (qa, qb) = (
                    project_from(w0, d(w0), x, dx),
                    project_from(w1, d(w1), x, dx),
                );
                traces.push(Trace {
                    event: Event::TraceEdgeVertex {
                        polygon: *f,
                        segment: k as u32,
                        vertex: v,
                    },
                    a: local(qa),
                    b: local(qb),
                });
            }
        }
    }
    for &p in &polys {
        counts.of("EV(face plane)").enumerated += 1;
        let plane = scene.geometry(p as usize).plane;
        let sides = source.vertices.iter().map(|&w| plane.signed_distance(w));
        let (above, below) = sides.fold((false, false), |(a, b), x| {
            (a || x > tol.weld, b || x < -tol.weld)
        });
        match (above && below)
            .then(|| plane_line_in_box(&r.plane, &plane, &r.frame, &bbox))
            .flatten()
        {
            Some((a, b)) => {
                counts.of("EV(face plane)").traced += 1;
                traces.push(Trace {
                    event: Event::FacePlane { polygon: p },
                    a,
                    b,
                });
            }
            None => counts.of("EV(face plane)").culled += 1,
        }
        for (a, b) in plane_section(scene, p, &r.plane, tol.weld) {
            traces.push(Trace {
                event: Event::Intersection { polygon: p },
                a: local(a),
                b: local(b),
            });
        }
    }
    // Cut in the receiver's plane, where its queries are: its polygon's own
    // vertices lie off it by up to the planarity tolerance, which moves the
    // line far where the light's plane is nearly parallel to the receiver's.
    let corners: Vec<DVec3> = r.local.iter().map(|&p| r.frame.to_world(p)).collect();
    for (a, b) in polygon_plane_section(&corners, &light_plane, 0.0) {
        traces.push(Trace {
            event: Event::SourcePlane,
            a: local(a),
            b: local(b),
        });
    }
    (traces, counts)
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

/// Clip segment `ab` to the cone with apex `c` over the rectangle `corners`
/// (`reflected`: the opposite cone, the points whose line through `c` hits the
/// rectangle beyond `c`). Projections of what remains stay inside the
/// rectangle, so no trace carries far-away coordinates.
fn clip_to_cone(
    a: DVec3,
    b: DVec3,
    c: DVec3,
    corners: &[DVec3; 4],
    reflected: bool,
) -> Option<(DVec3, DVec3)> {
    let centre = corners.iter().copied().sum::<DVec3>() / 4.0;
    let mut seg = (a, b);
    for k in 0..4 {
        let mut n = (corners[k] - c).cross(corners[(k + 1) % 4] - c);
        if n.dot(centre - c) < 0.0 {
            n = -n;
        }
        if reflected {
            n = -n;
        }
        seg = clip_segment(seg.0, seg.1, |x| n.dot(x - c))?;
    }
    Some(seg)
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

/// The part of segment `ab` where `f >= 0` (`f` affine along the segment).
fn clip_segment(a: DVec3, b: DVec3, f: impl Fn(DVec3) -> f64) -> Option<(DVec3, DVec3)> {
    let (fa, fb) = (f(a), f(b));
    match (fa >= 0.0, fb >= 0.0) {
        (true, true) => Some((a, b)),
        (false, false) => None,
        (true, false) => Some((a, a + (b - a) * (fa / (fa - fb)))),
        (false, true) => Some((a + (b - a) * (fa / (fa - fb)), b)),
    }
}

/// Segments where polygon `p` cuts through `plane` (vertices strictly on both
/// sides beyond `tol`); touching polygons are handled as contact edges.
fn plane_section(scene: &Scene, p: PolygonId, plane: &Plane, tol: f64) -> Vec<(DVec3, DVec3)> {
    let vs = &scene.polygons()[p as usize].vertices;
    let ds: Vec<f64> = vs.iter().map(|&v| plane.signed_distance(v)).collect();
    if !(ds.iter().any(|&x| x > tol) && ds.iter().any(|&x| x < -tol)) {
        return Vec::new();
    }
    polygon_plane_section(vs, plane, tol)
}

/// The segments of `plane` inside the polygon `vs` (crossings paired along the line).
fn polygon_plane_section(vs: &[DVec3], plane: &Plane, tol: f64) -> Vec<(DVec3, DVec3)> {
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

/// The segments of the plane with normal `normal` inside the polygon `vs`,
/// given its vertices' (snapped) heights `ds` above the plane: a height of
/// zero lies in the plane, on its positive side (as a vertex kept by the
/// from-point clipping), so that a crossing at such a vertex is the vertex
/// itself.
fn section_by_heights(vs: &[DVec3], ds: &[f64], normal: DVec3) -> Vec<(DVec3, DVec3)> {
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
    let dir = normal.cross(crate::geometry::newell_normal(vs));
    pts.sort_by(|a, b| a.dot(dir).total_cmp(&b.dot(dir)));
    pts.chunks_exact(2).map(|c| (c[0], c[1])).collect()
}
