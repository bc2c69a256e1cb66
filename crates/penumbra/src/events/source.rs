//! The traces of the events whose generators involve the source (paper Sec.
//! II-B), enumerated once per receiver: EV events of source vertices and
//! edges (and of the fixed points and pieces of the traces of polygons
//! piercing the light) with scene edges and vertices, culled to the shaft
//! between the receiver and the light and to silhouette edges; the planes of
//! polygons seen edge-on; and the degenerate D0 traces where occluders touch
//! or cut the receiver, with the receiver's boundary and the light's plane.
//! The events that involve no source feature are found later, from the
//! structures of faces (`super::discover`).

use glam::DVec3;

use super::{plane_line_in_box, receiver_box, receiver_plane_point, trace_pieces};
use super::{Event, EventCounts, Receiver, Trace};
use crate::backprojection::{EffectiveSource, SourceVertex};
use crate::geometry::plane::{polygon_plane_section, snapped_plane_section};
use crate::geometry::tolerance::STRICT_MARGIN;
use crate::scene::Scene;
use crate::topology::{EdgeId, PolygonId, VertexId};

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
/// in the bounding box of both, in front of the light and above the receiver,
/// and not buried in a solid (whose events are all hidden, [`Scene::buried`]).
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
            if !scene.topology().coincident(id, r.polygon)
                && !scene.buried(id)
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
    let mut out = Traced::default();
    boundary(scene, r, &mut out);
    let Some(source) = &r.source else {
        return (out.traces, out.counts);
    };
    let shaft = Shaft::new(scene, r, source);
    shaft.edges_from_light_points(&mut out);
    shaft.edges_from_horizon_vertices(&mut out);
    shaft.vertices_from_source_edges(&mut out);
    shaft.vertices_from_trace_pieces(&mut out);
    shaft.face_planes_and_intersections(&mut out);
    source_plane(scene, r, &mut out);
    (out.traces, out.counts)
}

/// The traces found so far and the counts of their families.
#[derive(Default)]
struct Traced {
    traces: Vec<Trace>,
    counts: EventCounts,
}

impl Traced {
    fn push(&mut self, event: Event, a: glam::DVec2, b: glam::DVec2) {
        self.traces.push(Trace { event, a, b });
    }
}

/// The receiver polygon's own boundary.
fn boundary(scene: &Scene, r: &Receiver, out: &mut Traced) {
    let n = r.local.len();
    for (k, &edge) in scene.topology().polygon_edges(r.polygon).iter().enumerate() {
        out.push(Event::Boundary { edge }, r.local[k], r.local[(k + 1) % n]);
    }
}

/// The light's plane crossing the receiver, cut in the receiver's plane, where
/// its queries are: its polygon's own vertices lie off it by up to the
/// planarity tolerance, which moves the line far where the light's plane is
/// nearly parallel to the receiver's.
fn source_plane(scene: &Scene, r: &Receiver, out: &mut Traced) {
    let corners: Vec<DVec3> = r.local.iter().map(|&p| r.frame.to_world(p)).collect();
    for (a, b) in polygon_plane_section(&corners, &scene.light().plane, 0.0) {
        out.push(Event::SourcePlane, r.frame.to_local(a), r.frame.to_local(b));
    }
}

/// What the events with the source on one receiver are made of: the
/// polygons, edges and vertices in the shaft between the receiver and the
/// effective source, and the fixed points of the light that edges sweep over.
struct Shaft<'a> {
    scene: &'a Scene,
    r: &'a Receiver,
    source: &'a EffectiveSource,
    polys: Vec<PolygonId>,
    edges: Vec<EdgeId>,
    vertices: Vec<VertexId>,
    /// The pieces, inside the source, of the traces of polygons piercing the light.
    pierced: Vec<(PolygonId, Vec<(DVec3, DVec3)>)>,
    /// Fixed points of the light: the effective source's vertices above the
    /// receiver (horizon vertices lie on it) and the ends of the traces of
    /// piercing polygons, with their heights above the receiver.
    light_points: Vec<(LightFeature, DVec3, f64)>,
    bbox: [DVec3; 4],
}

impl<'a> Shaft<'a> {
    fn new(scene: &'a Scene, r: &'a Receiver, source: &'a EffectiveSource) -> Shaft<'a> {
        let topo = scene.topology();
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
        let pierced: Vec<(PolygonId, Vec<(DVec3, DVec3)>)> = polys
            .iter()
            .map(|&f| (f, trace_pieces(scene, source, f)))
            .filter(|(_, pieces)| !pieces.is_empty())
            .collect();
        let d = |x: DVec3| r.plane.signed_distance(x);
        let mut light_points: Vec<(LightFeature, DVec3, f64)> = source
            .kinds
            .iter()
            .zip(&source.vertices)
            .enumerate()
            .filter(|(_, (k, _))| matches!(k, SourceVertex::Light(_)))
            .map(|(i, (_, &w))| (LightFeature::Vertex(i as u32), w, d(w)))
            .collect();
        let weld = scene.tolerance().weld;
        for (f, pieces) in &pierced {
            for (k, (a, b)) in pieces.iter().enumerate() {
                for (end, w) in [(0, *a), (1, *b)] {
                    if d(w) > weld {
                        light_points.push((
                            LightFeature::TracePoint(*f, 2 * k as u32 + end),
                            w,
                            d(w),
                        ));
                    }
                }
            }
        }
        Shaft {
            scene,
            r,
            source,
            polys,
            edges,
            vertices,
            pierced,
            light_points,
            bbox: receiver_box(r),
        }
    }

    /// Height above the receiver's plane of a light point.
    fn d(&self, x: DVec3) -> f64 {
        self.r.plane.signed_distance(x)
    }

    /// Height above the receiver's plane of a scene point: a scene point
    /// within the weld distance lies in it, so that an edge touching the
    /// receiver at a vertex has traces ending exactly there. The from-point
    /// backprojection clips occluders at the same distance, so that a point a
    /// little further off (an occluder overhanging the receiver by less than
    /// the planarity tolerance) casts the events that bound the slivers it
    /// hides from there.
    fn h(&self, x: DVec3) -> f64 {
        self.r.scene_height(self.scene, x)
    }

    fn local(&self, x: DVec3) -> glam::DVec2 {
        self.r.frame.to_local(x)
    }

    /// D0 contacts of edges lying on the receiver, and the EV events of every
    /// fixed light point with every other edge in the shaft.
    fn edges_from_light_points(&self, out: &mut Traced) {
        let (scene, topo) = (self.scene, self.scene.topology());
        let weld = scene.tolerance().weld;
        for &e in &self.edges {
            let [va, vb] = topo.edge(e);
            let (a, b) = (topo.vertex(va), topo.vertex(vb));
            if self.d(a).abs() <= weld && self.d(b).abs() <= weld {
                out.counts.of("D0(contact)").enumerated += 1;
                out.counts.of("D0(contact)").traced += 1;
                out.push(Event::Contact { edge: e }, self.local(a), self.local(b));
                continue;
            }
            // The part of the edge above the receiver and in front of the light.
            let Some((a, b)) = clip_segment(a, b, |x| self.h(x))
                .and_then(|(a, b)| clip_segment(a, b, |x| scene.light_height(x)))
            else {
                let c = out.counts.of("EV(source vertex, edge)");
                c.enumerated += self.light_points.len();
                c.culled += self.light_points.len();
                continue;
            };
            for &(feature, w, dw) in &self.light_points {
                self.light_point_with_edge(feature, w, dw, e, (a, b), out);
            }
        }
    }

    /// The EV event of light point `w` (height `dw`) and edge `e`, whose part
    /// above the receiver and in front of the light is `ab`.
    fn light_point_with_edge(
        &self,
        feature: LightFeature,
        w: DVec3,
        dw: f64,
        e: EdgeId,
        (a, b): (DVec3, DVec3),
        out: &mut Traced,
    ) {
        let family = feature.family();
        out.counts.of(family).enumerated += 1;
        if !silhouette_from(self.scene, e, w) {
            out.counts.of(family).culled += 1;
            return;
        }
        // Keep the part of the edge strictly between the source point and the receiver.
        let below = |x: DVec3| dw * (1.0 - STRICT_MARGIN) - self.h(x);
        let Some((pa, pb)) =
            clip_segment(a, b, below).and_then(|(a, b)| clip_to_cone(a, b, w, &self.bbox, false))
        else {
            out.counts.of(family).culled += 1;
            return;
        };
        out.counts.of(family).traced += 1;
        let (qa, qb) = (
            project_from(w, dw, pa, self.h(pa)),
            project_from(w, dw, pb, self.h(pb)),
        );
        out.push(feature.with_edge(e), self.local(qa), self.local(qb));
    }

    /// A horizon vertex of the effective source lies in the receiver's plane:
    /// its EV events are with edges piercing that plane, traced as the ray
    /// from the piercing point away from the vertex.
    fn edges_from_horizon_vertices(&self, out: &mut Traced) {
        let bbox = &self.bbox;
        let reach = (bbox[0] - bbox[2]).length();
        let horizon = self
            .source
            .kinds
            .iter()
            .zip(&self.source.vertices)
            .enumerate();
        for (i, (kind, &s_h)) in horizon {
            if !matches!(kind, SourceVertex::Horizon(_)) {
                continue;
            }
            for &e in &self.edges {
                let c = out.counts.of("EV(source vertex, edge)");
                c.enumerated += 1;
                let Some(z) = receiver_plane_point(self.scene, self.r, e) else {
                    c.culled += 1;
                    continue;
                };
                c.traced += 1;
                let u = (z - s_h).normalize_or_zero()
                    * (reach + z.distance(bbox[0]) + z.distance(bbox[2]));
                let event = Event::SourceVertexEdge {
                    source_vertex: i as u32,
                    edge: e,
                };
                out.push(event, self.local(z), self.local(z + u));
            }
        }
    }

    /// [`segment_through_point`] on this shaft's receiver.
    fn segment_through_point(
        &self,
        w0: DVec3,
        w1: DVec3,
        x: DVec3,
        dx: f64,
    ) -> Option<(DVec3, DVec3)> {
        segment_through_point(self.scene, self.r, &self.bbox, (w0, w1), x, dx)
    }

    /// EV events of every source edge (but horizon edges) with every vertex
    /// in front of the light whose edges are silhouettes from some source point.
    fn vertices_from_source_edges(&self, out: &mut Traced) {
        let (scene, topo, source) = (self.scene, self.scene.topology(), self.source);
        let weld = scene.tolerance().weld;
        let ns = source.vertices.len();
        for &v in &self.vertices {
            let x = topo.vertex(v);
            let dx = self.h(x);
            let relevant = dx >= -weld
                && scene.light_height(x) >= 0.0
                && topo
                    .vertex_edges(v)
                    .iter()
                    .any(|&e| silhouette_from_some(scene, e, &source.vertices));
            for j in 0..ns {
                let c = out.counts.of("EV(source edge, vertex)");
                c.enumerated += 1;
                let (k0, k1) = (source.kinds[j], source.kinds[(j + 1) % ns]);
                let horizon_edge = matches!(k0, SourceVertex::Horizon(_))
                    && matches!(k1, SourceVertex::Horizon(_));
                let (w0, w1) = (source.vertices[j], source.vertices[(j + 1) % ns]);
                let Some((qa, qb)) = (relevant && !horizon_edge)
                    .then(|| self.segment_through_point(w0, w1, x, dx))
                    .flatten()
                else {
                    c.culled += 1;
                    continue;
                };
                c.traced += 1;
                let event = Event::SourceEdgeVertex {
                    source_edge: j as u32,
                    vertex: v,
                };
                out.push(event, self.local(qa), self.local(qb));
            }
        }
    }

    /// EV events of every piece of the trace of a polygon piercing the light
    /// (a fixed segment of the light, like a source edge) with every vertex.
    fn vertices_from_trace_pieces(&self, out: &mut Traced) {
        let (scene, topo) = (self.scene, self.scene.topology());
        let weld = scene.tolerance().weld;
        for (f, pieces) in &self.pierced {
            for (k, &(w0, w1)) in pieces.iter().enumerate() {
                for &v in &self.vertices {
                    let x = topo.vertex(v);
                    let dx = self.h(x);
                    let c = out.counts.of("EV(trace, vertex)");
                    c.enumerated += 1;
                    let Some((qa, qb)) = self
                        .segment_through_point(w0, w1, x, dx)
                        .filter(|_| dx >= -weld && scene.light_height(x) >= 0.0)
                    else {
                        c.culled += 1;
                        continue;
                    };
                    c.traced += 1;
                    let event = Event::TraceEdgeVertex {
                        polygon: *f,
                        segment: k as u32,
                        vertex: v,
                    };
                    out.push(event, self.local(qa), self.local(qb));
                }
            }
        }
    }

    /// The plane of every polygon in the shaft that cuts the source (the
    /// polygon seen edge-on: its silhouette switches between its own edges),
    /// and the D0 section of every polygon cutting the receiver.
    fn face_planes_and_intersections(&self, out: &mut Traced) {
        let weld = self.scene.tolerance().weld;
        for &p in &self.polys {
            out.counts.of("EV(face plane)").enumerated += 1;
            let plane = self.scene.geometry(p as usize).plane;
            let sides = self
                .source
                .vertices
                .iter()
                .map(|&w| plane.signed_distance(w));
            let (above, below) =
                sides.fold((false, false), |(a, b), x| (a || x > weld, b || x < -weld));
            match (above && below)
                .then(|| plane_line_in_box(&self.r.plane, &plane, &self.r.frame, &self.bbox))
                .flatten()
            {
                Some((a, b)) => {
                    out.counts.of("EV(face plane)").traced += 1;
                    out.push(Event::FacePlane { polygon: p }, a, b);
                }
                None => out.counts.of("EV(face plane)").culled += 1,
            }
            let vs = &self.scene.polygons()[p as usize].vertices;
            for (a, b) in snapped_plane_section(vs, &self.r.plane, weld) {
                out.push(
                    Event::Intersection { polygon: p },
                    self.local(a),
                    self.local(b),
                );
            }
        }
    }
}

/// The part of light segment `w0 w1` higher above receiver `r` than the
/// scene point `x` (height `dx`), within the cone from `x` over the
/// receiver's box `bbox`, projected through `x` onto the receiver: the
/// trace of the EV event of that segment and point.
pub(super) fn segment_through_point(
    scene: &Scene,
    r: &Receiver,
    bbox: &[DVec3; 4],
    (w0, w1): (DVec3, DVec3),
    x: DVec3,
    dx: f64,
) -> Option<(DVec3, DVec3)> {
    let weld = scene.tolerance().weld;
    let d = |w: DVec3| r.plane.signed_distance(w);
    let (w0, w1) = clip_segment(w0, w1, |w| {
        d(w) - dx.max(0.0) * (1.0 + STRICT_MARGIN) - weld
    })
    .and_then(|(w0, w1)| clip_to_cone(w0, w1, x, bbox, true))?;
    Some((
        project_from(w0, d(w0), x, dx),
        project_from(w1, d(w1), x, dx),
    ))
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
