//! Boundary of the visible part of the source, as labelled loops.
//!
//! The source's edges and the projected occluders' edges are the *carriers*.
//! Every carrier segment is split where others cross or touch it; a piece is
//! on the boundary iff exactly one of its two sides is covered (outside the
//! source, or inside some projected occluder by the non-zero rule), and it is
//! oriented with the visible side on its left. Pieces are chained into loops at
//! their shared nodes; a vertex's label follows from the carriers of the pieces
//! meeting there. Orientation signs use exact predicates; the only tolerances
//! are the side offset and the node merge distance, fixed fractions of the
//! source's diameter (see [`crate::geometry::Tolerance`]).

use glam::DVec2;

use super::clip::{Carrier, EndKey, ProjectedOccluder};
use super::{EffectiveSource, Label};
use crate::geometry::polygon2d::{orient, project_on_segment, winding_number};
use crate::geometry::tolerance::{NODE_MERGE, SIDE_OFFSET, STRAIGHT};
use crate::scene::Scene;

/// Loops of labels in canonical form, and whether some piece could not be chained.
pub(super) struct Extracted {
    pub loops: Vec<Vec<Label>>,
    pub degenerate: bool,
    /// Scene edges whose projections reach the source (visible or not).
    pub carriers: Vec<crate::topology::EdgeId>,
}

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum NodeKey {
    Source(u32),
    End(EndKey),
}

struct Nodes {
    pos: Vec<DVec2>,
    parent: Vec<u32>,
    /// The node of each key met so far (a hash: a sphere's shadow projects
    /// hundreds of occluder vertices onto the light).
    keyed: rustc_hash::FxHashMap<NodeKey, u32>,
}

impl Nodes {
    fn add(&mut self, p: DVec2) -> u32 {
        self.pos.push(p);
        self.parent.push(self.pos.len() as u32 - 1);
        self.pos.len() as u32 - 1
    }
    fn keyed(&mut self, key: NodeKey, p: DVec2) -> u32 {
        if matches!(key, NodeKey::End(EndKey::Unique)) {
            return self.add(p);
        }
        if let Some(&id) = self.keyed.get(&key) {
            return id;
        }
        let id = self.add(p);
        self.keyed.insert(key, id);
        id
    }
    fn find(&mut self, mut i: u32) -> u32 {
        while self.parent[i as usize] != i {
            let g = self.parent[self.parent[i as usize] as usize];
            self.parent[i as usize] = g;
            i = g;
        }
        i
    }
    /// Union keeping the older (more canonical) node as the root.
    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            self.parent[hi as usize] = lo;
        }
    }
}

struct Segment {
    a: DVec2,
    b: DVec2,
    na: u32,
    nb: u32,
    carrier: Carrier,
    splits: Vec<(f64, u32)>,
}

struct Piece {
    from: u32,
    to: u32,
    carrier: Carrier,
}

/// Signed distances to the source's edge lines (positive inside).
struct SourceEdges {
    origin: Vec<DVec2>,
    inward: Vec<DVec2>,
}

impl SourceEdges {
    fn new(local: &[DVec2]) -> Self {
        let n = local.len();
        let origin = local.to_vec();
        let inward = (0..n)
            .map(|j| {
                let d = (local[(j + 1) % n] - local[j]).normalize();
                DVec2::new(-d.y, d.x)
            })
            .collect();
        SourceEdges { origin, inward }
    }
    #[inline]
    fn inside(&self, x: DVec2) -> bool {
        self.origin
            .iter()
            .zip(&self.inward)
            .all(|(o, n)| (x - *o).dot(*n) >= 0.0)
    }
    /// Whether the segment lies entirely (beyond `margin`) outside one edge line.
    fn segment_outside(&self, a: DVec2, b: DVec2, margin: f64) -> bool {
        self.origin
            .iter()
            .zip(&self.inward)
            .any(|(o, n)| (a - *o).dot(*n) < -margin && (b - *o).dot(*n) < -margin)
    }
}

/// The loops bounding the visible part of `source` given the projected occluders.
pub(super) fn visible_loops(
    scene: &Scene,
    source: &EffectiveSource,
    occluders: &[ProjectedOccluder],
) -> Extracted {
    let lo = source.local.iter().fold(DVec2::INFINITY, |a, &p| a.min(p));
    let hi = source
        .local
        .iter()
        .fold(DVec2::NEG_INFINITY, |a, &p| a.max(p));
    let diameter = (hi - lo).length();
    let merge = NODE_MERGE * diameter;
    let offset = SIDE_OFFSET * diameter;
    let edges = SourceEdges::new(&source.local);

    let mut nodes = Nodes {
        pos: Vec::new(),
        parent: Vec::new(),
        keyed: Default::default(),
    };
    let mut carriers = Vec::new();
    let mut segments =
        carrier_segments(source, occluders, &edges, merge, &mut nodes, &mut carriers);
    split_segments(&mut segments, &mut nodes, merge);
    carriers.sort_unstable();
    carriers.dedup();

    let covered = |x: DVec2| {
        !edges.inside(x)
            || occluders.iter().any(|o| {
                x.x >= o.lo.x
                    && x.x <= o.hi.x
                    && x.y >= o.lo.y
                    && x.y <= o.hi.y
                    && winding_number(&o.points, x) != 0
            })
    };
    let mut pieces = Vec::new();
    for seg in &mut segments {
        seg.splits.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut chain = Vec::with_capacity(seg.splits.len() + 2);
        chain.push((0.0, seg.na));
        chain.extend(seg.splits.iter().copied());
        chain.push((1.0, seg.nb));
        // Merge split points closer than the tolerance into one node.
        for k in 1..chain.len() {
            let (p, q) = (nodes.find(chain[k - 1].1), nodes.find(chain[k].1));
            if p != q && nodes.pos[p as usize].distance(nodes.pos[q as usize]) <= merge {
                nodes.union(p, q);
            }
        }
        let dir = seg.b - seg.a;
        let left = DVec2::new(-dir.y, dir.x).normalize() * offset;
        for w in chain.windows(2) {
            let ((t0, n0), (t1, n1)) = (w[0], w[1]);
            if nodes.find(n0) == nodes.find(n1) {
                continue;
            }
            let mid = seg.a + dir * (0.5 * (t0 + t1));
            let (cl, cr) = (covered(mid + left), covered(mid - left));
            if cl != cr {
                let (from, to) = if cr { (n0, n1) } else { (n1, n0) };
                pieces.push(Piece {
                    from,
                    to,
                    carrier: seg.carrier,
                });
            }
        }
    }
    let mut extracted = chain_loops(scene, source, pieces, &mut nodes);
    extracted.carriers = carriers;
    extracted
}

/// The source's edges and the projected occluder edges that may touch the
/// source and bound the visible part, each once; the scene edges of all
/// occluder edges that may touch it, inner ones too, go to `touching`.
fn carrier_segments(
    source: &EffectiveSource,
    occluders: &[ProjectedOccluder],
    edges: &SourceEdges,
    margin: f64,
    nodes: &mut Nodes,
    touching: &mut Vec<crate::topology::EdgeId>,
) -> Vec<Segment> {
    let n = source.local.len();
    let src: Vec<u32> = (0..n)
        .map(|i| nodes.keyed(NodeKey::Source(i as u32), source.local[i]))
        .collect();
    let mut segments: Vec<Segment> = (0..n)
        .map(|j| Segment {
            a: source.local[j],
            b: source.local[(j + 1) % n],
            na: src[j],
            nb: src[(j + 1) % n],
            carrier: Carrier::Source(j as u32),
            splits: Vec::new(),
        })
        .collect();
    // Each carrier segment once, by its carrier and end nodes.
    let mut seen: rustc_hash::FxHashSet<(Carrier, u32, u32)> = segments
        .iter()
        .map(|s| (s.carrier, s.na.min(s.nb), s.na.max(s.nb)))
        .collect();
    for occ in occluders {
        let m = occ.points.len();
        let ids: Vec<u32> = (0..m)
            .map(|k| nodes.keyed(NodeKey::End(occ.keys[k]), occ.points[k]))
            .collect();
        for k in 0..m {
            let carrier = occ.carriers[k];
            if carrier == Carrier::Clip {
                continue;
            }
            let (a, b) = (occ.points[k], occ.points[(k + 1) % m]);
            let (na, nb) = (ids[k], ids[(k + 1) % m]);
            if na == nb || a == b || edges.segment_outside(a, b, margin) {
                continue;
            }
            if let Carrier::Edge(e) = carrier {
                touching.push(e);
            }
            if occ.inner[k] {
                continue; // covered on both sides: never boundary
            }
            if seen.insert((carrier, na.min(nb), na.max(nb))) {
                segments.push(Segment {
                    a,
                    b,
                    na,
                    nb,
                    carrier,
                    splits: Vec::new(),
                });
            }
        }
    }
    segments
}

/// Record, on every segment, where the others cross or touch it.
fn split_segments(segments: &mut [Segment], nodes: &mut Nodes, merge: f64) {
    let m = segments.len();
    for i in 0..m {
        for j in (i + 1)..m {
            let (si, sj) = (&segments[i], &segments[j]);
            let (ilo, ihi) = (si.a.min(si.b) - merge, si.a.max(si.b) + merge);
            let (jlo, jhi) = (sj.a.min(sj.b), sj.a.max(sj.b));
            if jhi.x < ilo.x || jlo.x > ihi.x || jhi.y < ilo.y || jlo.y > ihi.y {
                continue;
            }
            let mut touched = false;
            let mut splits_i = Vec::new();
            let mut splits_j = Vec::new();
            for (p, np, other, on_i) in [
                (sj.a, sj.na, si, true),
                (sj.b, sj.nb, si, true),
                (si.a, si.na, sj, false),
                (si.b, si.nb, sj, false),
            ] {
                if np == other.na || np == other.nb {
                    touched = true;
                    continue;
                }
                let (t, d) = project_on_segment(p, other.a, other.b);
                if d <= merge {
                    touched = true;
                    if on_i {
                        splits_i.push((t, np))
                    } else {
                        splits_j.push((t, np))
                    }
                }
            }
            let (ai, bi, aj, bj) = (si.a, si.b, sj.a, sj.b);
            segments[i].splits.extend(splits_i);
            segments[j].splits.extend(splits_j);
            if touched {
                continue;
            }
            let (o1, o2) = (orient(ai, bi, aj), orient(ai, bi, bj));
            let (o3, o4) = (orient(aj, bj, ai), orient(aj, bj, bi));
            if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
                let (di, dj) = (bi - ai, bj - aj);
                let denom = di.perp_dot(dj);
                let ti = ((aj - ai).perp_dot(dj) / denom).clamp(0.0, 1.0);
                let tj = ((aj - ai).perp_dot(di) / denom).clamp(0.0, 1.0);
                let node = nodes.add(ai + di * ti);
                segments[i].splits.push((ti, node));
                segments[j].splits.push((tj, node));
            }
        }
    }
}

/// Chain boundary pieces into loops and label their vertices.
fn chain_loops(
    scene: &Scene,
    source: &EffectiveSource,
    pieces: Vec<Piece>,
    nodes: &mut Nodes,
) -> Extracted {
    let mut pieces: Vec<Piece> = pieces
        .into_iter()
        .filter_map(|p| {
            let (from, to) = (nodes.find(p.from), nodes.find(p.to));
            (from != to).then_some(Piece {
                from,
                to,
                carrier: p.carrier,
            })
        })
        .collect();
    // Coincident pieces of collinear carriers: keep one (source edges first).
    pieces.sort_by_key(|p| (p.from, p.to, p.carrier));
    pieces.dedup_by_key(|p| (p.from, p.to));
    let mut out: Vec<Vec<usize>> = vec![Vec::new(); nodes.pos.len()];
    for (k, p) in pieces.iter().enumerate() {
        out[p.from as usize].push(k);
    }
    let dir = |p: &Piece| nodes.pos[p.to as usize] - nodes.pos[p.from as usize];
    let mut used = vec![false; pieces.len()];
    let mut degenerate = false;
    let mut loops = Vec::new();
    for start in 0..pieces.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut chain = vec![start];
        let mut cur = start;
        let closed = loop {
            let back = -dir(&pieces[cur]);
            let candidates = out[pieces[cur].to as usize]
                .iter()
                .copied()
                .filter(|&c| !used[c] || c == start);
            // The next boundary piece with the visible side on the left is the
            // first one clockwise from the way back.
            let next = candidates.min_by(|&a, &b| {
                clockwise(back, dir(&pieces[a])).total_cmp(&clockwise(back, dir(&pieces[b])))
            });
            match next {
                None => break false,
                Some(c) if c == start => break true,
                Some(c) => {
                    used[c] = true;
                    chain.push(c);
                    cur = c;
                }
            }
        };
        if !closed {
            degenerate = true;
            continue;
        }
        let sides: Vec<(Carrier, DVec2)> = chain
            .iter()
            .map(|&k| (pieces[k].carrier, dir(&pieces[k])))
            .collect();
        let labels = label_loop(scene, source, &sides);
        if labels.len() >= 3 {
            loops.push(canonical_rotation(labels));
        } else {
            degenerate = true;
        }
    }
    loops.sort();
    Extracted {
        loops,
        degenerate,
        carriers: Vec::new(),
    }
}

/// Clockwise angle in `(0, 2 pi]` from `from` to `to`.
#[inline]
fn clockwise(from: DVec2, to: DVec2) -> f64 {
    let ccw = from.perp_dot(to).atan2(from.dot(to));
    let cw = -ccw;
    if cw <= 0.0 {
        cw + std::f64::consts::TAU
    } else {
        cw
    }
}

/// Labels of a loop's vertices from the carriers of consecutive pieces.
///
/// Where two pieces on different but collinear carriers meet (overlapping
/// coplanar occluders, an edge lying on a trace, or the point on a critical
/// plane) the boundary goes straight on: there is no vertex, and none is made
/// (the crossing of two collinear lines is undefined, while Lambert's formula
/// over the straight boundary is the same with or without it).
fn label_loop(scene: &Scene, source: &EffectiveSource, sides: &[(Carrier, DVec2)]) -> Vec<Label> {
    let n = sides.len();
    let mut labels = Vec::with_capacity(n);
    for k in 0..n {
        let ((a, da), (b, db)) = (sides[(k + n - 1) % n], sides[k]);
        let straight =
            da.perp_dot(db).abs() <= STRAIGHT * da.length() * db.length() && da.dot(db) > 0.0;
        if a != b && !straight {
            labels.push(vertex_label(scene, source, a, b));
        }
    }
    labels
}

/// The generator of the point where carriers `a` and `b` meet
/// (`docs/ARCHITECTURE.md`, *Backprojections and labels*).
fn vertex_label(scene: &Scene, source: &EffectiveSource, a: Carrier, b: Carrier) -> Label {
    use Carrier::*;
    let topo = scene.topology();
    let ns = source.vertices.len() as u32;
    match (a, b) {
        (Source(i), Source(j)) => {
            if j == (i + 1) % ns {
                Label::S(j)
            } else {
                Label::S(i)
            }
        }
        (Source(j), Edge(e)) | (Edge(e), Source(j)) => Label::SE(j, e),
        (Edge(e1), Edge(e2)) => {
            let ([a0, a1], [b0, b1]) = (topo.edge(e1), topo.edge(e2));
            if a0 == b0 || a0 == b1 {
                Label::V(a0)
            } else if a1 == b0 || a1 == b1 {
                Label::V(a1)
            } else {
                Label::EE(e1.min(e2), e1.max(e2))
            }
        }
        (Edge(e), Trace(f)) | (Trace(f), Edge(e)) => {
            if topo.edge_polygons(e).contains(&f) {
                Label::X(e)
            } else {
                Label::FE(f, e)
            }
        }
        (Source(j), Trace(f)) | (Trace(f), Source(j)) => Label::ST(j, f),
        (Trace(f), Trace(g)) => Label::FF(f.min(g), f.max(g)),
        // Pyramid sides lie outside the source and are never boundary carriers.
        (Clip, _) | (_, Clip) => unreachable!("pyramid clip edges are not boundary carriers"),
    }
}

/// Rotate a cyclic sequence to its lexicographically least rotation.
fn canonical_rotation(labels: Vec<Label>) -> Vec<Label> {
    let n = labels.len();
    let least = *labels.iter().min().expect("non-empty loop");
    (0..n)
        .filter(|&s| labels[s] == least)
        .map(|s| {
            labels[s..]
                .iter()
                .chain(&labels[..s])
                .copied()
                .collect::<Vec<_>>()
        })
        .min()
        .expect("the least label occurs")
}
