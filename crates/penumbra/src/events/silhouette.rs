//! Where an event's scene generator is no silhouette seen from the trace
//! point, so the event is hidden there (paper Sec. II-B;
//! `docs/ARCHITECTURE.md`, *Visual events*).
//!
//! An event's critical line through trace point `P` passes through each of
//! its scene generators. Where a generator is a *fold* (an edge between two
//! consistently oriented polygons, [`Topology::fold`](crate::topology::Topology::fold)), the line crosses it
//! strictly inside (not at an end vertex) and `P` lies strictly on one side
//! of both polygons' planes, the line crosses the surface the two polygons
//! form there, from one side to the other: every line near it
//! crosses one of the two polygons, so the light around the critical line is
//! hidden from every point near `P` and the event cannot change the
//! backprojection. The same holds at a *disc* vertex ([`Topology::disc`](crate::topology::Topology::disc))
//! with `P` strictly on one side of every polygon around it, and the fan
//! seen from `P` wound once around the vertex (a surface the line pierces,
//! not grazes). Only a silhouette generator, seen from `P`, makes an event.
//!
//! The test is linear in `P`: along a straight trace piece each plane's
//! signed distance is linear, so the hidden parameters are found exactly,
//! as intervals, without sampling. It holds for open surfaces as for closed
//! ones (nothing beyond the generator's own polygons is assumed). A
//! tessellated smooth object gets most of its events cut this way: the
//! chords between two of its generators run inside it, and the line through
//! one generator and `P` then enters the object at the other.
//!
//! A generator point strictly inside a convex closed solid in front of the
//! light (a character's limb reaching into its body) hides the event too:
//! the critical line, and every line near it, crosses the solid's interior
//! there, so it meets the solid's surface between `P` and the light (the
//! light is outside the solid; if `P` is inside, no light reaches it at
//! all).

use glam::DVec3;

use super::{Event, Receiver, Trace};
use crate::geometry::tolerance::GENERATOR_END;
use crate::geometry::Plane;
use crate::scene::Scene;
use crate::topology::{PolygonId, VertexId};

/// One scene generator that hides the event where it is no silhouette.
enum Generator {
    /// A fold's two planes and its ends.
    Fold {
        planes: [Plane; 2],
        ends: [DVec3; 2],
    },
    /// A disc vertex, with the planes of the polygons around it and its
    /// neighbours along each polygon (to measure the fan's winding).
    Disc {
        at: DVec3,
        planes: Vec<Plane>,
        sides: Vec<[DVec3; 2]>,
    },
    /// A part `(t0, t1)` of an edge (with its ends) inside a convex closed
    /// solid in front of the light ([`Topology::edge_inside`](crate::topology::Topology::edge_inside)).
    Inside { ends: [DVec3; 2], part: (f64, f64) },
    /// A vertex inside such a solid ([`Topology::vertex_inside`](crate::topology::Topology::vertex_inside)): the
    /// event is hidden everywhere.
    Buried,
}

/// How the critical line through a trace point is found: through a fixed
/// point (a source or scene vertex), or meeting two scene edges.
enum Line {
    Apex(DVec3),
    Transversal([DVec3; 2], [DVec3; 2]),
    /// Not needed: the event has no fold generator.
    Unknown,
}

impl Line {
    /// The critical line's direction at `p`.
    fn at(&self, p: DVec3) -> Option<DVec3> {
        match *self {
            Line::Apex(w) => Some(w - p),
            Line::Transversal(l1, l2) => super::critical::transversal(p, l1, l2),
            Line::Unknown => None,
        }
    }
}

/// The scene generators of `event` that can hide it (folds and disc
/// vertices not touching the receiver polygon nor lying in its plane), and
/// its critical line.
fn generators(scene: &Scene, r: &Receiver, event: &Event) -> (Vec<Generator>, Line) {
    let topo = scene.topology();
    let seg = |e: u32| topo.edge(e).map(|v| topo.vertex(v));
    let (vertices, edges, line): (&[VertexId], &[u32], Line) = match event {
        Event::SourceVertexEdge {
            edge,
            source_vertex,
        } => {
            let Some(source) = &r.source else {
                return (Vec::new(), Line::Unknown);
            };
            let apex = Line::Apex(source.vertices[*source_vertex as usize]);
            (&[], std::slice::from_ref(edge), apex)
        }
        Event::SourceEdgeVertex { vertex, .. } | Event::TraceEdgeVertex { vertex, .. } => {
            (std::slice::from_ref(vertex), &[], Line::Unknown)
        }
        Event::VertexEdge { vertex, edge } => {
            let apex = Line::Apex(topo.vertex(*vertex));
            (
                std::slice::from_ref(vertex),
                std::slice::from_ref(edge),
                apex,
            )
        }
        Event::TraceEdgeEdge { edges, .. } | Event::SourceEdgeEdgeEdge { edges, .. } => {
            let line = Line::Transversal(seg(edges[0]), seg(edges[1]));
            (&[], edges.as_slice(), line)
        }
        Event::EdgeEdgeEdge { edges } => {
            let line = Line::Transversal(seg(edges[0]), seg(edges[1]));
            (&[], edges.as_slice(), line)
        }
        _ => return (Vec::new(), Line::Unknown),
    };
    let plane = |p: PolygonId| scene.geometry(p as usize).plane;
    let in_front = |s: u32| scene.solid_before_light(s);
    let mut out = Vec::new();
    if buried_vertex(scene, vertices) {
        return (vec![Generator::Buried], line);
    }
    for &e in edges {
        let ends = seg(e);
        for &(t0, t1, s) in topo.edge_inside(e) {
            if in_front(s) {
                out.push(Generator::Inside {
                    ends,
                    part: (t0, t1),
                });
            }
        }
        if let Some(planes) = fold_planes(scene, r, e) {
            out.push(Generator::Fold { planes, ends });
        }
    }
    for &v in vertices {
        let at = topo.vertex(v);
        let Some(fan) = topo
            .disc(v)
            .filter(|f| clear_of_receiver(scene, r, f, &[at]))
        else {
            continue;
        };
        let sides = fan
            .iter()
            .map(|&p| {
                let vs = topo.polygon_vertices(p);
                let k = vs
                    .iter()
                    .position(|&x| x == v)
                    .expect("a fan polygon holds v");
                let n = vs.len();
                [vs[(k + 1) % n], vs[(k + n - 1) % n]].map(|x| topo.vertex(x))
            })
            .collect();
        let planes = fan.iter().map(|&p| plane(p)).collect();
        out.push(Generator::Disc { at, planes, sides });
    }
    (out, line)
}

/// Whether generator polygons and points are clear of the receiver: none
/// is the receiver polygon (or [coincident](crate::topology::Topology::coincident)
/// with it) and a point lies off its plane beyond the weld
/// distance (a generator on the receiver makes contact events, not hidden ones).
fn clear_of_receiver(
    scene: &Scene,
    r: &Receiver,
    polygons: &[PolygonId],
    points: &[DVec3],
) -> bool {
    let weld = scene.tolerance().weld;
    let topo = scene.topology();
    !polygons.iter().any(|&p| topo.coincident(p, r.polygon))
        && points
            .iter()
            .any(|&x| r.plane.signed_distance(x).abs() > weld)
}

/// The planes of edge `e`'s two polygons if it is a fold clear of the
/// receiver ([`clear_of_receiver`]).
pub(super) fn fold_planes(scene: &Scene, r: &Receiver, e: u32) -> Option<[Plane; 2]> {
    let topo = scene.topology();
    let polygons = topo.fold(e)?;
    let ends = topo.edge(e).map(|v| topo.vertex(v));
    clear_of_receiver(scene, r, &polygons, &ends)
        .then(|| polygons.map(|p| scene.geometry(p as usize).plane))
}

/// Whether one of `vertices` lies strictly inside a convex closed solid in
/// front of the light (every event through it is hidden).
fn buried_vertex(scene: &Scene, vertices: &[VertexId]) -> bool {
    let topo = scene.topology();
    vertices.iter().any(|&v| {
        topo.vertex_inside(v)
            .is_some_and(|s| scene.solid_before_light(s))
    })
}

/// Whether the critical line through `p` crosses the edge `ends` strictly
/// inside, farther than [`GENERATOR_END`] of its length from either end (at
/// an end, the line passes a vertex, and a fold's two polygons need not
/// surround it there: two edges of an EEE event that meet at a vertex make
/// every line through that vertex critical).
fn crosses_inside(line: &Line, p: DVec3, ends: [DVec3; 2]) -> bool {
    let Some(d) = line.at(p) else {
        return false;
    };
    match super::critical::meet(p, d, ends[0], ends[1]) {
        Some((u, _)) => u > GENERATOR_END && u < 1.0 - GENERATOR_END,
        None => false,
    }
}

/// The parameters `s` in `[0, 1]` of the segment from `a` to `b` at which
/// the point lies beyond `margin` on one side of every plane: at most two
/// intervals (all positive, all negative).
fn one_side_of_all(planes: &[Plane], a: DVec3, b: DVec3, margin: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for sign in [1.0, -1.0] {
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for pl in planes {
            // f(s) = fa + s (fb - fa) > margin, on this side.
            let (fa, fb) = (sign * pl.signed_distance(a), sign * pl.signed_distance(b));
            let slope = fb - fa;
            if slope == 0.0 {
                if fa <= margin {
                    hi = -1.0;
                }
                continue;
            }
            let at = (margin - fa) / slope;
            if slope > 0.0 {
                lo = lo.max(at);
            } else {
                hi = hi.min(at);
            }
        }
        if lo < hi {
            out.push((lo, hi));
        }
    }
    out
}

/// Whether the fan around `at` seen along `d` winds once around it: the
/// angles its polygons make at `at`, projected across `d`, sum to one turn
/// (all polygons face one way, so each adds with the same sign).
fn winds_once(at: DVec3, sides: &[[DVec3; 2]], d: DVec3) -> bool {
    let Some(d) = d.try_normalize() else {
        return false;
    };
    let across = |x: DVec3| {
        let w = x - at;
        w - d * w.dot(d)
    };
    let turn: f64 = sides
        .iter()
        .map(|[p, q]| across(*p).angle_between(across(*q)))
        .sum();
    turn.is_finite() && turn < 3.0 * std::f64::consts::PI
}

/// The parameter intervals of trace piece `t` where a scene generator of its
/// event is no silhouette seen from the trace point (module documentation),
/// each shrunk by `keep` at both ends so that a rounding error in where a
/// plane crosses the trace never cuts off a visible stub.
pub(super) fn hidden_intervals(
    scene: &Scene,
    r: &Receiver,
    t: &Trace,
    keep: f64,
) -> Vec<(f64, f64)> {
    let (gens, line) = generators(scene, r, &t.event);
    if gens.is_empty() {
        return Vec::new();
    }
    let (a, b) = (r.frame.to_world(t.a), r.frame.to_world(t.b));
    let margin = scene.tolerance().point_on_polygon;
    let at = |s: f64| a + (b - a) * s;
    // The parts where the trace point lies beyond the margin on one side of
    // every plane (shrunk by `keep`) that `hides` confirms.
    let one_sided = |planes: &[Plane], hides: &dyn Fn(f64, f64) -> bool| {
        one_side_of_all(planes, a, b, margin)
            .into_iter()
            .map(|(lo, hi)| (lo + keep, hi - keep))
            .filter(|&(lo, hi)| lo < hi && hides(lo, hi))
            .collect::<Vec<_>>()
    };
    let mut out = Vec::new();
    for g in &gens {
        match g {
            Generator::Buried => return vec![(0.0, 1.0)],
            Generator::Inside { ends, part } => {
                out.extend(crossing_inside(&line, (a, b), *ends, *part, keep))
            }
            Generator::Disc {
                at: v,
                planes,
                sides,
            } => out.extend(one_sided(planes, &|lo, hi| {
                winds_once(*v, sides, *v - at(0.5 * (lo + hi)))
            })),
            // The crossing moves monotonically along the edge between the
            // ends of a straight piece for an apex; an EEE piece is short
            // and checked at its middle too.
            Generator::Fold { planes, ends } => out.extend(one_sided(planes, &|lo, hi| {
                [lo, 0.5 * (lo + hi), hi]
                    .iter()
                    .all(|&s| crosses_inside(&line, at(s), *ends))
            })),
        }
    }
    out
}

/// The parameters of the trace piece from `a` to `b` at which the critical
/// line crosses the edge `ends` inside its part `part` (shrunk by `keep` at
/// both ends of the result), if they form one interval.
///
/// Along a straight piece the crossing moves projectively along the edge
/// (through an apex; and for a transversal of two edges, each point of one
/// edge fixes the plane through the other, hence one point of the piece),
/// so monotonically: the interval's ends are found by bisection, and the
/// interval is kept only if its ends and middle cross inside the part.
fn crossing_inside(
    line: &Line,
    (a, b): (DVec3, DVec3),
    ends: [DVec3; 2],
    part: (f64, f64),
    keep: f64,
) -> Option<(f64, f64)> {
    let u = |s: f64| {
        let p = a + (b - a) * s;
        super::critical::meet(p, line.at(p)?, ends[0], ends[1]).map(|(u, _)| u)
    };
    let (ua, um, ub) = (u(0.0)?, u(0.5)?, u(1.0)?);
    if (um - ua) * (ub - um) < 0.0 {
        return None;
    }
    let rising = ub >= ua;
    // The first parameter at which u has passed `target` (0 or 1 at the ends).
    let reach = |target: f64| -> Option<f64> {
        let past = |x: f64| if rising { x >= target } else { x <= target };
        if past(ua) {
            return Some(0.0);
        }
        if !past(ub) {
            return Some(1.0);
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if past(u(mid)?) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(hi)
    };
    let (first, last) = if rising { part } else { (part.1, part.0) };
    let (lo, hi) = (reach(first)? + keep, reach(last)? - keep);
    let within = |s: f64| u(s).is_some_and(|x| x > part.0 && x < part.1);
    (lo < hi && [lo, 0.5 * (lo + hi), hi].into_iter().all(within)).then_some((lo, hi))
}

/// Whether a fold generator of `event` is no silhouette from any of its
/// critical lines, so the event is hidden along all of its trace on `r`
/// and need not be traced (the module documentation's test, read before
/// tracing).
///
/// A fold's two planes pass through every point of the fold, so the
/// critical line's side of them is the same at every point of the line but
/// the crossing: the side of a point every such line passes through decides.
/// For EV(`v`, `e`) that is `v`; for EEE of a source edge and two scene
/// edges, the line's point on the source edge, so the hidden part of the
/// source edge is found exactly (`one_side_of_all`) and the event is
/// hidden if those parts cover it; for EEE of three scene edges, a point of
/// the effective source, which is hidden if it lies wholly on one side of a
/// fold's two planes. Events whose edges share a vertex are never dropped
/// here: every line through that vertex is critical, and a fold says nothing
/// at its end.
///
/// ```
/// use penumbra::events::{hidden_everywhere, Event, Receiver};
/// let scene = penumbra::scene::builtin::load("ball-200", 0).unwrap();
/// let floor = Receiver::new(&scene, 0);
/// let topo = scene.topology();
/// // A vertex of the ball and a fold edge whose two polygons both face it
/// // (the vertex lies on the outer side of both planes) hide each other.
/// let hidden = (0..topo.edge_count() as u32).any(|edge| {
///     (0..topo.vertex_count() as u32)
///         .any(|vertex| hidden_everywhere(&scene, &floor, &Event::VertexEdge { vertex, edge }))
/// });
/// assert!(hidden);
/// ```
pub fn hidden_everywhere(scene: &Scene, r: &Receiver, event: &Event) -> bool {
    let topo = scene.topology();
    let edges: &[u32] = match event {
        Event::VertexEdge { vertex, edge } => {
            if topo.edge(*edge).contains(vertex) {
                return false;
            }
            std::slice::from_ref(edge)
        }
        Event::SourceEdgeEdgeEdge { edges, .. } => edges.as_slice(),
        Event::EdgeEdgeEdge { edges } => edges.as_slice(),
        _ => return false,
    };
    let share_vertex = edges
        .iter()
        .enumerate()
        .any(|(i, &a)| edges[i + 1..].iter().any(|&b| topo.edges_touch(a, b)));
    let Some(source) = r.source.as_ref().filter(|_| !share_vertex) else {
        return false;
    };
    if let Event::VertexEdge { vertex, .. } = event {
        if buried_vertex(scene, std::slice::from_ref(vertex)) {
            return true;
        }
    }
    let margin = scene.tolerance().point_on_polygon;
    let folds = || edges.iter().filter_map(|&e| fold_planes(scene, r, e));
    match *event {
        Event::VertexEdge { vertex, .. } => {
            let v = topo.vertex(vertex);
            folds().any(|planes| beyond_one_side(&planes, &[v], margin))
        }
        Event::SourceEdgeEdgeEdge { source_edge, .. } => {
            if super::critical::horizon_edge(source, source_edge) {
                return false;
            }
            let src = &source.vertices;
            let j = source_edge as usize % src.len();
            let (x0, x1) = (src[j], src[(j + 1) % src.len()]);
            let mut parts: Vec<(f64, f64)> = folds()
                .flat_map(|planes| one_side_of_all(planes.as_slice(), x0, x1, margin))
                .collect();
            parts.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
            let mut covered = 0.0;
            for (lo, hi) in parts {
                if lo > covered {
                    break;
                }
                covered = f64::max(covered, hi);
            }
            covered >= 1.0
        }
        _ => edges.iter().any(|&e| fold_hidden_from_source(scene, r, e)),
    }
}

/// Whether every one of `points` lies beyond `margin` on one common side of
/// both `planes`.
pub(super) fn beyond_one_side(planes: &[Plane; 2], points: &[DVec3], margin: f64) -> bool {
    [1.0, -1.0].into_iter().any(|sign| {
        points.iter().all(|&x| {
            planes
                .iter()
                .all(|pl| sign * pl.signed_distance(x) > margin)
        })
    })
}

/// Whether scene edge `e` is a fold (clear of the receiver) with the whole
/// effective source of `r` beyond the margin on one side of both its
/// planes. Every critical line passes through the source, so none that
/// crosses `e` strictly inside sees it as a silhouette: each event whose
/// lines do is hidden along all of its trace ([`hidden_everywhere`], whose
/// test for EEE of three scene edges this is), but for events of two edges
/// sharing a vertex, where the lines may pass through that vertex.
///
/// ```
/// use penumbra::events::{fold_hidden_from_source, Receiver};
/// let scene = penumbra::scene::builtin::load("ball-200", 0).unwrap();
/// let floor = Receiver::new(&scene, 0);
/// let topo = scene.topology();
/// // Most of the ball's edges are seen from the whole light with both
/// // polygons facing it, or both facing away; the ring between is not.
/// let hidden = (0..topo.edge_count() as u32)
///     .filter(|&e| fold_hidden_from_source(&scene, &floor, e))
///     .count();
/// assert!(hidden > topo.edge_count() / 2 && hidden < topo.edge_count());
/// ```
pub fn fold_hidden_from_source(scene: &Scene, r: &Receiver, e: u32) -> bool {
    let Some(source) = &r.source else {
        return false;
    };
    let Some(planes) = fold_planes(scene, r, e) else {
        return false;
    };
    beyond_one_side(
        &planes,
        &source.vertices,
        scene.tolerance().point_on_polygon,
    )
}
