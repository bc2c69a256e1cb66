//! Occluders clipped to the pyramid between a receiver point and the effective
//! source, then projected through the point onto the source plane.

use glam::{DVec2, DVec3};

use super::{EffectiveSource, Query};
use crate::geometry::predicates::snap_to_plane;
use crate::geometry::tolerance::{PYRAMID_DEPTH, SLIVER_AREA};
use crate::scene::{LightGeometry, Scene};
use crate::topology::{EdgeId, PolygonId, VertexId};

/// The line an edge of a projected occluder lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(super) enum Carrier {
    /// Edge `j` of the effective source.
    Source(u32),
    /// The projection of scene edge `e`.
    Edge(EdgeId),
    /// The trace of polygon `f` on the source plane (the polygon crosses it).
    Trace(PolygonId),
    /// A side of the (enlarged) pyramid: always outside the source.
    Clip,
}

/// Identity of an endpoint of a projected occluder edge, so that the same
/// geometric point reached from two polygons is one node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum EndKey {
    /// Projection of scene vertex `v`.
    Vertex(VertexId),
    /// Scene edge `e` meets the source plane.
    Pierce(EdgeId),
    /// A point made by clipping against a pyramid side (outside the source).
    Unique,
}

/// One occluder, clipped and projected: a closed polygon in the light's frame.
#[derive(Clone, Debug)]
pub(super) struct ProjectedOccluder {
    /// Vertices in the light's frame.
    pub points: Vec<DVec2>,
    /// Carrier of edge `k` (from vertex `k` to `k + 1`).
    pub carriers: Vec<Carrier>,
    /// Identity of vertex `k`.
    pub keys: Vec<EndKey>,
    /// Whether edge `k` is seen from the query point as no silhouette: a
    /// fold whose two polygons are both occluders and face the point the
    /// same way, so its projection is covered on both sides (by this
    /// polygon and the other) and is never part of the visible boundary.
    pub inner: Vec<bool>,
    /// The scene polygon.
    pub polygon: PolygonId,
    /// Bounding box (min, max).
    pub lo: DVec2,
    /// Bounding box max.
    pub hi: DVec2,
}

#[derive(Clone, Copy)]
struct ClipPlane {
    normal: DVec3,
    offset: f64,
    carrier: Carrier,
}

impl ClipPlane {
    #[inline]
    fn distance(&self, x: DVec3) -> f64 {
        self.normal.dot(x) - self.offset
    }
}

#[derive(Clone, Copy)]
struct ClipVertex {
    pos: DVec3,
    key: EndKey,
    /// Carrier of the edge that starts at this vertex.
    next: Carrier,
}

/// Enlargement of the effective source for the pyramid sides: the clip edges
/// then project strictly outside the source and never become boundary.
const PYRAMID_ENLARGEMENT: f64 = 1.25;

/// The pyramid's bounding planes: enlarged sides through the point, and the
/// source plane (occluders behind the light cannot hide it).
fn pyramid(scene: &Scene, q: &Query, source: &EffectiveSource) -> Vec<ClipPlane> {
    let light = scene.light();
    let n = source.vertices.len();
    let centre = source.vertices.iter().copied().sum::<DVec3>() / n as f64;
    let enlarged: Vec<DVec3> = source
        .vertices
        .iter()
        .map(|&w| centre + (w - centre) * PYRAMID_ENLARGEMENT)
        .collect();
    let mut planes = Vec::with_capacity(n + 1);
    for j in 0..n {
        let mut normal = (enlarged[j] - q.point)
            .cross(enlarged[(j + 1) % n] - q.point)
            .normalize_or_zero();
        if normal.dot(centre - q.point) < 0.0 {
            normal = -normal;
        }
        planes.push(ClipPlane {
            normal,
            offset: normal.dot(q.point),
            carrier: Carrier::Clip,
        });
    }
    planes.push(ClipPlane {
        normal: light.plane.normal,
        offset: light.plane.offset,
        carrier: Carrier::Clip,
    });
    planes
}

/// Every polygon that may hide part of the source from the query point,
/// clipped to the pyramid and projected onto the source plane.
pub(super) fn occluders_in_pyramid(
    scene: &Scene,
    q: &Query,
    source: &EffectiveSource,
) -> Vec<ProjectedOccluder> {
    let planes = pyramid(scene, q, source);
    let slack = scene.tolerance().weld;
    // Only polygons lying in these planes (to the welding tolerance), or on
    // their far sides, are skipped: one a hair in front of the light or above
    // the receiver still hides.
    let in_receiver_plane = scene.tolerance().weld;
    let mut out = Vec::new();
    let (mut poly, mut scratch) = (Vec::new(), Vec::new());
    scene.bvh().for_each_candidate(
        |b| {
            !planes
                .iter()
                .any(|pl| b.below_plane(pl.normal, pl.offset, slack))
        },
        |id| {
            // Cheapest first: half of a closed solid's polygons face the
            // point, and a polygon buried in a solid hides nothing more.
            let receiver_itself = q
                .receiver
                .is_some_and(|r| scene.topology().coincident(r, id));
            if receiver_itself || faces_point_on_closed_solid(scene, q, id) || scene.buried(id) {
                return;
            }
            let g = scene.geometry(id as usize);
            if planes
                .iter()
                .any(|pl| g.bounds.below_plane(pl.normal, pl.offset, slack))
            {
                return;
            }
            let verts = &scene.polygons()[id as usize].vertices;
            if verts
                .iter()
                .all(|&v| (v - q.point).dot(q.normal) <= in_receiver_plane)
            {
                // Lies in the receiver's plane or below it: it only touches
                // the horizon. (A polygon below the plane but for a vertex or
                // edge within the weld distance above it, such as a box face
                // next to the receiver with a welded corner, would otherwise
                // hide exactly a sliver at the horizon that the events, for
                // which those heights are in the plane, do not bound.)
                return;
            }
            if scene.lies_in_light_plane(id) {
                return; // lies in the light's plane (a ceiling around the light): touches it from the side
            }
            if let Some(p) =
                clip_and_project(scene, q, source, id, &planes, (&mut poly, &mut scratch))
            {
                out.push(p);
            }
        },
    );
    mark_inner_edges(scene, q, &mut out);
    out
}

/// Whether polygon `id` belongs to a closed solid ([`crate::topology::Topology::solid`])
/// lying wholly on the lit side of the light's plane, and faces the query
/// point (the point strictly on the side its outward normal points to,
/// [`crate::topology::Topology::solid_faces_out`]). Such a polygon need not
/// be projected: every segment from the point to the light that meets the
/// solid leaves it through a polygon facing away from the point (it ends
/// outside the solid; if it starts outside it also enters through one
/// facing the point), so the polygons facing away hide exactly what the
/// whole solid hides, with the same silhouette edges as their boundary. A
/// tessellated smooth object loses about half its occluders. (From a point
/// inside the solid no polygon faces it, and all are projected.)
fn faces_point_on_closed_solid(scene: &Scene, q: &Query, id: PolygonId) -> bool {
    let Some((solid, sign)) = scene.solid_side(id) else {
        return false;
    };
    let margin = scene.tolerance().point_on_polygon;
    let outside = scene.geometry(id as usize).plane.signed_distance(q.point) * sign;
    outside > margin && scene.solid_before_light(solid)
}

/// Marks the occluder edges seen from the query point as no silhouette
/// ([`ProjectedOccluder::inner`]): folds ([`crate::topology::Topology::fold`])
/// with both polygons among the occluders and the point strictly on one side
/// of both their planes. Near such an edge the two projected polygons lie on
/// either side of its projection, so only silhouette edges (and boundary
/// edges) can bound the visible part; a smooth tessellated object seen from
/// behind has thousands of edges in the pyramid and only a ring of
/// silhouettes among them.
fn mark_inner_edges(scene: &Scene, q: &Query, occluders: &mut [ProjectedOccluder]) {
    let mut present: Vec<PolygonId> = occluders.iter().map(|o| o.polygon).collect();
    present.sort_unstable();
    let topo = scene.topology();
    let margin = scene.tolerance().point_on_polygon;
    let side = |p: PolygonId| {
        let d = scene.geometry(p as usize).plane.signed_distance(q.point);
        if d > margin {
            1
        } else if d < -margin {
            -1
        } else {
            0
        }
    };
    for occ in occluders.iter_mut() {
        for (k, carrier) in occ.carriers.iter().enumerate() {
            let Carrier::Edge(e) = *carrier else {
                continue;
            };
            let Some([a, b]) = topo.fold(e) else {
                continue;
            };
            let both = present.binary_search(&a).is_ok() && present.binary_search(&b).is_ok();
            occ.inner[k] = both && side(a) != 0 && side(a) == side(b);
        }
    }
}

/// Polygon `id` clipped to the pyramid's `planes` and projected from the
/// query point onto the source plane; `None` if too little of it is left.
/// `buffers` are reused from polygon to polygon.
fn clip_and_project(
    scene: &Scene,
    q: &Query,
    source: &EffectiveSource,
    id: PolygonId,
    planes: &[ClipPlane],
    buffers: (&mut Vec<ClipVertex>, &mut Vec<ClipVertex>),
) -> Option<ProjectedOccluder> {
    let topo = scene.topology();
    let vids = topo.polygon_vertices(id);
    let eids = topo.polygon_edges(id);
    let (poly, scratch) = buffers;
    poly.clear();
    // Seen from a receiver polygon, vertices within the weld distance of its
    // plane lie in it, as event tracing takes them: an occluder edge shared
    // with the receiver (a box's top edge seen from its side face) then
    // projects onto the horizon itself, not a rounding error beside it, where
    // it would leave (or hide) a sliver of the source whose side flips from
    // point to point with no event to bound it. (A free query point has no
    // mesh to agree with, and its occluders stay exact.)
    // Vertices in the light's plane (`Scene::light_height`) are moved into
    // it too, so that the points the pyramid's sides cut on their edges lie
    // in it as well, like their ends.
    let in_receiver_plane = q.receiver.map(|_| scene.tolerance().weld);
    let light_plane = &scene.light().plane;
    poly.extend(vids.iter().zip(eids).map(|(&v, &e)| {
        let mut pos = topo.vertex(v);
        let d = (pos - q.point).dot(q.normal);
        if in_receiver_plane.is_some_and(|weld| d.abs() <= weld) {
            pos -= q.normal * d;
        }
        if scene.light_height(pos) == 0.0 {
            pos -= light_plane.normal * light_plane.signed_distance(pos);
        }
        ClipVertex {
            pos,
            key: EndKey::Vertex(v),
            next: Carrier::Edge(e),
        }
    }));
    let last = planes.len() - 1;
    // Scene points within the weld distance of the light's plane lie in it
    // (`Scene::light_height`, the rule event tracing uses too): a polygon
    // touching the light from the front (a vertex a rounding error behind its
    // plane) keeps those vertices, and pierces it only with vertices beyond
    // that behind it. Points the sides made are no scene points: one a
    // rounding error behind the plane is cut off like any other.
    let in_light_plane = scene.tolerance().weld;
    for (k, plane) in planes.iter().enumerate() {
        let mut plane = *plane;
        let mut snap = 0.0;
        if k == last {
            plane.carrier = Carrier::Trace(id);
            snap = in_light_plane;
        }
        clip_by_plane(poly, scratch, &plane, k == last, snap);
        if poly.len() < 3 {
            return None;
        }
    }
    let light = scene.light();
    let h = source.height;
    let mut points = Vec::with_capacity(poly.len());
    let mut carriers = Vec::with_capacity(poly.len());
    let mut keys = Vec::with_capacity(poly.len());
    for cv in poly.iter() {
        // Only scene points are fixed on the light's plane: a point made by a
        // pyramid side lies on that side's plane through the query point
        // and a source edge, and projects onto the edge's line exactly.
        // Its foot on the plane would be off that line by its height times
        // the slope of the view, metres for a point seen at a grazing angle
        // from far away (a blade through the light hid nothing from there).
        // But from a query point in the light's plane (within the weld
        // distance) the pyramid is flat and every point of it is within the
        // weld distance of the plane: all are taken at their feet.
        let in_plane = match cv.key {
            EndKey::Unique if h > in_light_plane => 0.0,
            _ => in_light_plane,
        };
        let Some(projected) = project_on_light(light, q.point, h, in_plane, cv.pos) else {
            continue; // the vertex is at the receiver point itself
        };
        points.push(light.frame.to_local(projected));
        carriers.push(cv.next);
        keys.push(cv.key);
    }
    if points.len() < 3 {
        return None;
    }
    let area = crate::geometry::polygon2d::signed_area(&points);
    if !(area.abs() > SLIVER_AREA * source.area) {
        return None;
    }
    let lo = points.iter().fold(DVec2::INFINITY, |a, &p| a.min(p));
    let hi = points.iter().fold(DVec2::NEG_INFINITY, |a, &p| a.max(p));
    let inner = vec![false; points.len()];
    Some(ProjectedOccluder {
        points,
        carriers,
        keys,
        inner,
        polygon: id,
        lo,
        hi,
    })
}

/// Scene point `x` projected from the query point `q` (at height `h` above
/// the light's plane) onto that plane; `None` at the query point itself.
///
/// A point within `in_plane` of the plane lies in it (the rule of
/// [`clip_and_project`]) and is a fixed point on it, as event tracing takes
/// it: its projection must not move with the query point (by up to the weld
/// distance, far above the boundary's node merge, which made the labels
/// around it flicker from point to point).
fn project_on_light(
    light: &LightGeometry,
    q: DVec3,
    h: f64,
    in_plane: f64,
    x: DVec3,
) -> Option<DVec3> {
    let above = light.plane.signed_distance(x);
    if above.abs() <= in_plane {
        return Some(x - light.plane.normal * above);
    }
    let depth = h - above;
    (depth > h * PYRAMID_DEPTH).then(|| q + (x - q) * (h / depth))
}

/// Sutherland-Hodgman against one half-space `distance >= 0`, tracking the
/// carrier of every output edge: pieces of input edges keep theirs, the new
/// edge along the plane gets the plane's. Scene vertices within `snap` of the
/// plane lie in it; points made by clipping are no scene points and do not.
/// The polygon is clipped in place, `scratch` holding the output while it is
/// built: most polygons of a pyramid lie wholly inside most of its planes,
/// and those pass without an allocation.
fn clip_by_plane(
    poly: &mut Vec<ClipVertex>,
    scratch: &mut Vec<ClipVertex>,
    plane: &ClipPlane,
    source_plane: bool,
    snap: f64,
) {
    let dist = |v: &ClipVertex| match v.key {
        EndKey::Unique => plane.distance(v.pos),
        _ => snap_to_plane(plane.distance(v.pos), snap),
    };
    if poly.iter().all(|v| dist(v) >= 0.0) {
        return;
    }
    let n = poly.len();
    let out = scratch;
    out.clear();
    for i in 0..n {
        let j = (i + 1) % n;
        let (cur, nxt) = (&poly[i], &poly[j]);
        let (dc, dn) = (dist(cur), dist(nxt));
        let key = match (source_plane, cur.next) {
            (true, Carrier::Edge(e)) => EndKey::Pierce(e),
            _ => EndKey::Unique,
        };
        if dc >= 0.0 {
            if dn >= 0.0 {
                out.push(*cur);
            } else {
                out.push(*cur);
                let pos = crossing(cur.pos, dc, nxt.pos, dn);
                out.push(ClipVertex {
                    pos,
                    key,
                    next: plane.carrier,
                });
            }
        } else if dn >= 0.0 {
            let pos = crossing(cur.pos, dc, nxt.pos, dn);
            out.push(ClipVertex {
                pos,
                key,
                next: cur.next,
            });
        }
    }
    std::mem::swap(poly, out);
}

/// Where segment `ab` crosses the plane, computed from the lexicographically
/// smaller endpoint so that an edge shared by two polygons is cut at bitwise
/// the same point from both.
#[inline]
fn crossing(a: DVec3, da: f64, b: DVec3, db: f64) -> DVec3 {
    let (a, da, b, db) = if (a.x, a.y, a.z) <= (b.x, b.y, b.z) {
        (a, da, b, db)
    } else {
        (b, db, a, da)
    };
    a + (b - a) * (da / (da - db))
}
