//! Which EV (vertex, edge) and EEE events can bound a face, read off its
//! backprojection structure.
//!
//! A structure changes where two consecutive vertices of a loop meet: they
//! share the carrier of the boundary edge between them, and their other
//! carriers become concurrent with it there. From each pair of consecutive
//! labels the event follows: `SE(j,a)` next to `SE(j,b)` along source edge `j`
//! is EEE(`j`, `a`, `b`); `SE(j,a)` next to `EE(a,b)` along `a` is EEE(`j`, `a`,
//! `b`); `EE(a,c)` next to `EE(c,b)` along `c` is EEE(`a`, `b`, `c`); `V(v)` next
//! to `EE(e,b)` with `e` at `v` is EV(`v`, `b`). (Pairs involving a source
//! vertex, or a projected vertex meeting a source edge, are EV events with the
//! source, traced from the start.) An event that makes a new feature appear is
//! seen this way on the other side of its trace, where the feature is present.

use super::Event;
use super::Receiver;
use crate::backprojection::{Label, Structure};
use crate::geometry::predicates::{parallel, segments_meet};
use crate::geometry::Plane;
use crate::scene::Scene;
use crate::topology::Topology;

fn sorted2(a: u32, b: u32) -> [u32; 2] {
    [a.min(b), a.max(b)]
}

fn sorted3(a: u32, b: u32, c: u32) -> [u32; 3] {
    let mut v = [a, b, c];
    v.sort_unstable();
    v
}

/// The event where consecutive loop vertices `a` and `b` meet, if it is one
/// that is not traced from the source's own features.
fn collision(topo: &Topology, a: Label, b: Label) -> Option<Event> {
    use Label::*;
    let at = |v: u32, e: u32| topo.edge(e).contains(&v);
    match (a, b) {
        (SE(j, x), SE(k, y)) if j == k && x != y => Some(Event::SourceEdgeEdgeEdge {
            source_edge: j,
            edges: sorted2(x, y),
        }),
        (SE(j, x), EE(p, q)) | (EE(p, q), SE(j, x)) if x == p || x == q => {
            let other = if x == p { q } else { p };
            Some(Event::SourceEdgeEdgeEdge {
                source_edge: j,
                edges: sorted2(x, other),
            })
        }
        (EE(p, q), EE(r, s)) => {
            let shared = [p, q].into_iter().find(|e| *e == r || *e == s)?;
            let first = if shared == p { q } else { p };
            let second = if shared == r { s } else { r };
            (first != second).then(|| Event::EdgeEdgeEdge {
                edges: sorted3(first, second, shared),
            })
        }
        (FE(f, x), FE(g, y)) if f == g && x != y => Some(Event::TraceEdgeEdge {
            polygon: f,
            edges: sorted2(x, y),
        }),
        (FE(f, x), EE(p, q)) | (EE(p, q), FE(f, x)) if x == p || x == q => {
            let other = if x == p { q } else { p };
            Some(Event::TraceEdgeEdge {
                polygon: f,
                edges: sorted2(x, other),
            })
        }
        (V(v), EE(p, q)) | (EE(p, q), V(v)) => {
            if at(v, p) && !at(v, q) {
                Some(Event::VertexEdge { vertex: v, edge: q })
            } else if at(v, q) && !at(v, p) {
                Some(Event::VertexEdge { vertex: v, edge: p })
            } else {
                None
            }
        }
        _ => None,
    }
}

/// Whether edges `a` and `b` bound a common polygon.
fn share_polygon(topo: &Topology, a: u32, b: u32) -> bool {
    let pb = topo.edge_polygons(b);
    topo.edge_polygons(a).iter().any(|p| pb.contains(p))
}

/// Whether the common vertex of edges `a` and `b` has a closed fan of
/// polygons around it (every edge there bounds two polygons): the silhouette
/// at such a vertex switches only across the planes of its polygons.
fn closed_fan_at(topo: &Topology, a: u32, b: u32) -> bool {
    let [a0, a1] = topo.edge(a);
    let v = if topo.edge(b).contains(&a0) { a0 } else { a1 };
    topo.vertex_edges(v)
        .iter()
        .all(|&e| topo.edge_polygons(e).len() == 2)
}

/// The scene edges a label's vertex lies on (its carriers, source edges aside).
fn scene_carriers(topo: &Topology, l: Label, out: &mut Vec<u32>) {
    match l {
        Label::SE(_, e) | Label::X(e) | Label::FE(_, e) => out.push(e),
        Label::EE(a, b) => out.extend([a, b]),
        Label::V(v) => out.extend(topo.vertex_edges(v)),
        _ => {}
    }
}

/// Every event that vertices of the structure's loops can meet in: with the
/// next vertex of their loop (see the module documentation), with any
/// boundary edge of any loop, which splits or joins loops, and, for a
/// crossing of two edges' projections, with every edge of the effective
/// source (`source_edges` of them: the crossing leaves the source there,
/// across an edge whose vertices are hidden and so not in the structure).
pub fn candidate_events(
    topo: &Topology,
    structure: &Structure,
    source_edges: u32,
    out: &mut Vec<Event>,
) {
    let mut carriers = Vec::new();
    for lp in structure {
        let n = lp.len();
        for k in 0..n {
            if let Some(e) = collision(topo, lp[k], lp[(k + 1) % n]) {
                out.push(e);
            }
            scene_carriers(topo, lp[k], &mut carriers);
        }
    }
    carriers.sort_unstable();
    carriers.dedup();
    for lp in structure {
        for &l in lp {
            let own = {
                let mut v = Vec::new();
                scene_carriers(topo, l, &mut v);
                v
            };
            if let Label::EE(a, b) = l {
                out.extend((0..source_edges).map(|j| Event::SourceEdgeEdgeEdge {
                    source_edge: j,
                    edges: [a, b],
                }));
            }
            for &c in carriers.iter().filter(|c| !own.contains(c)) {
                match l {
                    Label::V(v) => out.push(Event::VertexEdge { vertex: v, edge: c }),
                    Label::EE(a, b) => out.push(Event::EdgeEdgeEdge {
                        edges: sorted3(a, b, c),
                    }),
                    Label::SE(j, a) => out.push(Event::SourceEdgeEdgeEdge {
                        source_edge: j,
                        edges: sorted2(a, c),
                    }),
                    _ => {}
                }
            }
        }
    }
}

/// Events between the boundary of a structure and every edge whose projection
/// reaches the source (`carriers`, hidden ones included): a hidden edge
/// appears on the boundary by sweeping over one of its vertices (EV or EEE
/// with that vertex's carriers), by a projected vertex of it crossing a
/// boundary edge (EV), or, parallel to a boundary edge or meeting it (a vertex
/// of one on the other), by swinging over it in their common plane.
///
/// `hidden[k]` says that `carriers[k]` is a fold no critical line through
/// the source sees as a silhouette ([`super::fold_hidden_from_source`]):
/// the events whose lines cross it strictly inside (with a vertex or edges
/// of the structure, unless they share a vertex with it) are left out. A
/// structure seen from behind a tessellated object pairs tens of labels
/// with thousands of such carriers.
pub fn candidate_events_with_carriers(
    topo: &Topology,
    structure: &Structure,
    carriers: &[u32],
    hidden: &[bool],
    out: &mut Vec<Event>,
) {
    carrier_events(topo, structure, carriers, hidden, None, out);
}

/// What the folds of a receiver's scene say about EV events before they are
/// proposed: an EV event whose vertex lies beyond one side of both planes of
/// its edge's fold is hidden along all of its trace
/// ([`super::hidden_everywhere`]'s test for EV, without its buried-vertex
/// case), so discovery does not propose it.
#[derive(Clone, Copy)]
struct Folds<'a> {
    scene: &'a Scene,
    r: &'a Receiver,
}

impl Folds<'_> {
    /// The fold planes of `e` if they can hide anything from `r`'s source.
    fn planes(&self, e: u32) -> Option<[Plane; 2]> {
        self.r.source.as_ref()?;
        super::silhouette::fold_planes(self.scene, self.r, e)
    }
}

/// [`candidate_events_with_carriers`], leaving out, with `folds`, the EV
/// events a fold hides everywhere.
fn carrier_events(
    topo: &Topology,
    structure: &Structure,
    carriers: &[u32],
    hidden: &[bool],
    folds: Option<Folds<'_>>,
    out: &mut Vec<Event>,
) {
    let margin = folds.map_or(0.0, |f| f.scene.tolerance().point_on_polygon);
    let planes = |e: u32| folds.and_then(|f| f.planes(e));
    // Whether EV(v, e) is hidden by e's fold planes `fold`.
    let hides = |fold: &Option<[Plane; 2]>, v: u32| {
        fold.as_ref()
            .is_some_and(|p| super::silhouette::beyond_one_side(p, &[topo.vertex(v)], margin))
    };
    let carrier_planes: Vec<Option<[Plane; 2]>> = carriers.iter().map(|&c| planes(c)).collect();
    let mut boundary = Vec::new();
    for &l in structure.iter().flatten() {
        scene_carriers(topo, l, &mut boundary);
        for ((&c, &hidden), fold) in carriers.iter().zip(hidden).zip(&carrier_planes) {
            label_carrier_event(topo, l, c, hidden, &|v| hides(fold, v), out);
        }
    }
    boundary.sort_unstable();
    boundary.dedup();
    for &b in &boundary {
        let fold = planes(b);
        boundary_carrier_events(topo, b, carriers, &|v| hides(&fold, v), out);
    }
}

/// The event of label `l` of a structure with carrier `c` (`hidden`: a fold
/// the whole source sees from one side; `fold_hides(v)`: EV(v, c) is hidden
/// by `c`'s fold planes).
fn label_carrier_event(
    topo: &Topology,
    l: Label,
    c: u32,
    hidden: bool,
    fold_hides: &dyn Fn(u32) -> bool,
    out: &mut Vec<Event>,
) {
    match l {
        Label::V(v) if !hidden && !topo.edge(c).contains(&v) && !fold_hides(v) => {
            out.push(Event::VertexEdge { vertex: v, edge: c })
        }
        Label::EE(a, b)
            if c != a
                && c != b
                && (!hidden || topo.edges_touch(a, c) || topo.edges_touch(b, c)) =>
        {
            out.push(Event::EdgeEdgeEdge {
                edges: sorted3(a, b, c),
            })
        }
        Label::SE(j, a) if c != a && (!hidden || topo.edges_touch(a, c)) => {
            out.push(Event::SourceEdgeEdgeEdge {
                source_edge: j,
                edges: sorted2(a, c),
            })
        }
        _ => {}
    }
}

/// The events of boundary edge `b` of a structure with every carrier: EV
/// of the carrier's vertices and `b` (but those `fold_hides`, by `b`'s fold
/// planes) and the swing of the two edges in their common plane.
fn boundary_carrier_events(
    topo: &Topology,
    b: u32,
    carriers: &[u32],
    fold_hides: &dyn Fn(u32) -> bool,
    out: &mut Vec<Event>,
) {
    let dir = |e: u32| {
        let [p, q] = topo.edge(e);
        topo.vertex(q) - topo.vertex(p)
    };
    let db = dir(b);
    for &c in carriers.iter().filter(|&&c| c != b) {
        let [c0, c1] = topo.edge(c);
        for v in [c0, c1] {
            if !topo.edge(b).contains(&v) && !fold_hides(v) {
                out.push(Event::VertexEdge { vertex: v, edge: b });
            }
        }
        // Parallel edges, edges meeting at a point that is no common
        // vertex, and edges at a common vertex with no polygon between
        // them (an open or non-manifold surface, where no face plane
        // covers the switch) lie in one plane: crossing it, their
        // projections swap sides.
        let ends = |e: u32| topo.edge(e).map(|v| topo.vertex(v));
        let ([b0, b1], [c0p, c1p]) = (ends(b), ends(c));
        let apart = !topo.edge(b).contains(&c0) && !topo.edge(b).contains(&c1);
        let unspanned = !apart && !share_polygon(topo, b, c) && !closed_fan_at(topo, b, c);
        if parallel(db, dir(c)) || unspanned || (apart && segments_meet(b0, b1, c0p, c1p)) {
            out.push(Event::ParallelEdges {
                edges: sorted2(b, c),
            });
        }
    }
}

/// Every event discovery asks a face about (Sec. II-B): those its
/// structure's loops can meet ([`candidate_events`]) and those with its
/// hidden `carriers` ([`candidate_events_with_carriers`], leaving out the
/// folds the whole effective source of `r` sees from one side,
/// [`super::fold_hidden_from_source`], and the EV events whose vertex lies
/// beyond one side of both planes of their edge's fold), handed to `out`
/// with repeats.
pub fn proposed_events(
    scene: &Scene,
    r: &Receiver,
    structure: &Structure,
    carriers: &[u32],
    out: &mut Vec<Event>,
) {
    let topo = scene.topology();
    let source_edges = r.source.as_ref().map_or(0, |s| s.vertices.len()) as u32;
    candidate_events(topo, structure, source_edges, out);
    let hidden: Vec<bool> = carriers
        .iter()
        .map(|&c| super::fold_hidden_from_source(scene, r, c))
        .collect();
    let folds = Folds { scene, r };
    carrier_events(topo, structure, carriers, &hidden, Some(folds), out);
}
