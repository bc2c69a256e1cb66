//! The EEE events whose critical lines fill a plane, traced as one straight
//! segment or ray without a sweep (`docs/ARCHITECTURE.md`, *Visual events*):
//! a horizon edge of the effective source with two scene edges (the lines
//! lie in the receiver's plane), two parallel or meeting scene edges (the
//! lines lie in the edges' common plane), and a source edge with two scene
//! edges crossing at a point that is no vertex (the other part of that
//! surface: the plane of the source edge and the crossing).

use glam::DVec3;

use super::line::{crossing_point, meet};
use crate::backprojection::SourceVertex;
use crate::events::{Event, Receiver, Trace};
use crate::geometry::predicates::collinear;
use crate::scene::Scene;

/// Whether source edge `j` joins two horizon vertices (it lies in the receiver's plane).
pub(in crate::events) fn horizon_edge(
    source: &crate::backprojection::EffectiveSource,
    j: u32,
) -> bool {
    let n = source.kinds.len();
    let j = j as usize % n;
    [j, (j + 1) % n]
        .iter()
        .all(|&k| matches!(source.kinds[k], SourceVertex::Horizon(_)))
}

/// EEE of a horizon edge of the effective source (lying in the receiver's
/// plane) and two scene edges: its critical lines lie in the receiver's plane
/// too, on the line through the points `z1`, `z2` where the edges meet it,
/// which crosses the horizon edge at `x`. The projections of both edges pass
/// through `x` from every receiver point of that line beyond both `z` (seen
/// from `x`): the trace is that ray, like the horizon vertex's EV traces.
pub(super) fn horizon_edge_trace(
    scene: &Scene,
    r: &Receiver,
    source: &crate::backprojection::EffectiveSource,
    j: u32,
    e1: u32,
    e2: u32,
) -> Option<Trace> {
    let src = &source.vertices;
    let j = j as usize % src.len();
    let (h0, h1) = (src[j], src[(j + 1) % src.len()]);
    let z1 = crate::events::receiver_plane_point(scene, r, e1)?;
    let z2 = crate::events::receiver_plane_point(scene, r, e2)?;
    let (s, x) = meet(z1, z2 - z1, h0, h1)?;
    if !(0.0..=1.0).contains(&s) || (z1 - x).dot(z2 - x) <= 0.0 {
        return None;
    }
    let far = if z1.distance(x) >= z2.distance(x) {
        z1
    } else {
        z2
    };
    let bbox = crate::events::receiver_box(r);
    let reach = (bbox[0] - bbox[2]).length() + far.distance(bbox[0]) + far.distance(bbox[2]);
    let b = far + (far - x).normalize_or_zero() * reach;
    Some(Trace {
        event: Event::SourceEdgeEdgeEdge {
            source_edge: j as u32,
            edges: [e1.min(e2), e1.max(e2)],
        },
        a: r.frame.to_local(far),
        b: r.frame.to_local(b),
    })
}

/// The plane of two parallel or meeting edges on the receiver, if it cuts the source.
pub(super) fn parallel_edges_trace(
    scene: &Scene,
    r: &Receiver,
    source: &crate::backprojection::EffectiveSource,
    e1: u32,
    e2: u32,
) -> Option<Trace> {
    let topo = scene.topology();
    let [a, b] = topo.edge(e1);
    let (a, b) = (topo.vertex(a), topo.vertex(b));
    // The end of `e2` further from the line of `e1` (the other may lie on it).
    let c = topo
        .edge(e2)
        .map(|v| topo.vertex(v))
        .into_iter()
        .max_by(|p, q| {
            let off = |x: DVec3| (b - a).cross(x - a).length_squared();
            off(*p).total_cmp(&off(*q))
        })
        .expect("an edge has two ends");
    if collinear(a, b, c) {
        return None; // no plane
    }
    let normal = (b - a).cross(c - a);
    let plane = crate::geometry::Plane::from_point_normal(a, normal);
    let sides = source.vertices.iter().map(|&w| plane.signed_distance(w));
    let tol = scene.tolerance().weld;
    let (above, below) = sides.fold((false, false), |(p, q), x| (p || x > tol, q || x < -tol));
    if !(above && below) {
        return None;
    }
    let bbox = crate::events::receiver_box(r);
    let (pa, pb) = crate::events::plane_line_in_box(&r.plane, &plane, &r.frame, &bbox)?;
    Some(Trace {
        event: Event::ParallelEdges {
            edges: [e1.min(e2), e1.max(e2)],
        },
        a: pa,
        b: pb,
    })
}

/// EEE of source edge `j` and scene edges `e1`, `e2` that cross at a point
/// `x` that is a vertex of neither (edges of coplanar, overlapping
/// polygons): `None` if they do not cross. Their projections then cross at
/// the projection of the fixed point `x`, which behaves like a scene
/// vertex: the critical lines through the source edge and `x` fill a plane,
/// and the trace is the source edge projected through `x` onto the receiver,
/// as for EV(source edge, vertex) (the surface's other part, the edges'
/// common plane, is their parallel-edges event). A sweep would follow both
/// parts at once and lose its way where they cross on the receiver.
pub(super) fn crossing_edges_trace(
    scene: &Scene,
    r: &Receiver,
    source: &crate::backprojection::EffectiveSource,
    j: u32,
    [e1, e2]: [u32; 2],
) -> Option<Option<Trace>> {
    let topo = scene.topology();
    let ends = |e: u32| topo.edge(e).map(|v| topo.vertex(v));
    let x = crossing_point(ends(e1), ends(e2))?;
    let dx = r.scene_height(scene, x);
    if !(dx >= 0.0 && scene.light_height(x) >= 0.0) {
        return Some(None);
    }
    let src = &source.vertices;
    let j = j as usize % src.len();
    let segment = (src[j], src[(j + 1) % src.len()]);
    let bbox = crate::events::receiver_box(r);
    let (a, b) = crate::events::segment_through_point(scene, r, &bbox, segment, x, dx)?;
    Some(Some(Trace {
        event: Event::SourceEdgeEdgeEdge {
            source_edge: j as u32,
            edges: [e1.min(e2), e1.max(e2)],
        },
        a: r.frame.to_local(a),
        b: r.frame.to_local(b),
    }))
}
