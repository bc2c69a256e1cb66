//! Building an arrangement by batches of segments: intersection, snap
//! rounding and the chains of nodes every segment becomes. A batch costs in
//! proportion to what it changes: new segments are tested against the
//! segments near them, only the chains they cross or touch are rebuilt, and
//! only those chains and the new nodes are snapped again.

use glam::DVec2;
use rayon::prelude::*;
use rustc_hash::FxHashMap as HashMap;

use super::clusters::Clusters;
use super::grid::Grid;
use super::{Arrangement, Edge, Segment};
use crate::geometry::polygon2d::{orient, project_on_segment};
use crate::geometry::tolerance::{SNAP_REACH, TINY};

/// The state of an arrangement under construction: every segment so far
/// with its snapped endpoints, crossings and touching endpoints, the nodes
/// and their clusters, and the chain each segment has become.
///
/// ```
/// use glam::DVec2;
/// use penumbra::arrangement::{Builder, Segment};
/// let s = |a: (f64, f64), b: (f64, f64)| Segment { a: DVec2::new(a.0, a.1), b: DVec2::new(b.0, b.1), tag: () };
/// let mut builder = Builder::new(DVec2::ZERO, DVec2::ONE, 1e-9, 5);
/// builder.insert(vec![s((0.0, 0.0), (1.0, 0.0)), s((1.0, 0.0), (1.0, 1.0)),
///                     s((1.0, 1.0), (0.0, 1.0)), s((0.0, 1.0), (0.0, 0.0))]);
/// assert_eq!(builder.arrangement().faces.len(), 1);
/// builder.insert(vec![s((0.0, 0.0), (1.0, 1.0))]);
/// assert_eq!(builder.arrangement().faces.len(), 2);
/// ```
pub struct Builder<T> {
    merge: f64,
    /// The extent the grid covers, and the segment count it was sized for.
    extent: (DVec2, DVec2),
    sized_for: usize,
    grid: Grid,
    /// Per grid cell, the nodes in it that represented their cluster when
    /// added (some may have been merged into others since).
    node_cells: Vec<Vec<u32>>,
    segments: Vec<Segment<T>>,
    ends: Vec<[u32; 2]>,
    boxes: Vec<(DVec2, DVec2)>,
    /// The nodes each segment passes besides its ends: its crossings with
    /// other segments and the endpoints of others touching it. Their order
    /// along the chain is read off their positions, so no parameter is kept.
    inner: Vec<Vec<u32>>,
    nodes: Vec<DVec2>,
    /// Endpoints by cell of side `4 merge`, for snapping new endpoints.
    endpoints: HashMap<(i64, i64), super::CellNodes>,
    clusters: Clusters,
    /// The node each node is merged into (the smallest of its cluster).
    rep: Vec<u32>,
    chains: Vec<Vec<u32>>,
}

impl<T: Clone + PartialEq + Send + Sync> Builder<T> {
    /// An empty arrangement over `[lo, hi]` (segments may leave it: they
    /// are only slower to find), sized for about `expected` segments;
    /// points closer than `merge` become one node.
    pub fn new(lo: DVec2, hi: DVec2, merge: f64, expected: usize) -> Builder<T> {
        let pad = SNAP_REACH * merge;
        let grid = Grid::new(lo - pad, hi + pad, expected);
        Builder {
            merge,
            extent: (lo - pad, hi + pad),
            sized_for: expected,
            node_cells: vec![Vec::new(); grid.cells.len()],
            grid,
            segments: Vec::new(),
            ends: Vec::new(),
            boxes: Vec::new(),
            inner: Vec::new(),
            nodes: Vec::new(),
            endpoints: HashMap::default(),
            clusters: Clusters::new(merge),
            rep: Vec::new(),
            chains: Vec::new(),
        }
    }

    /// Add segments (non-finite ones are dropped): split where they cross
    /// or touch the segments so far and each other, and snap-rounded with
    /// them. Points closer than the merge distance are one node (clusters
    /// of every close pair, placed at the smallest id, an endpoint if any);
    /// each segment becomes the chain of the nodes it passes, and every node
    /// within the merge distance of a piece of a chain it does not belong
    /// to is made a split point of that piece, until no piece passes that
    /// close to a node it does not go through. Distinct nodes are then more
    /// than the merge distance apart and no edge runs by a node it does not
    /// end at, so the half-edge order around every node is exact and the
    /// face cycles are consistent.
    pub fn insert(&mut self, batch: Vec<Segment<T>>) {
        let (first_segment, first_node) = (self.segments.len(), self.nodes.len());
        // A grid sized for far fewer segments than it holds fills its cells:
        // size it anew for what it will hold.
        if first_segment + batch.len() > 4 * self.sized_for {
            self.regrid(first_segment + batch.len());
        }
        // Exact reservations: on a large receiver these arrays hold millions
        // of entries, and doubling would leave up to half of them unused
        // (and hold the old and the new buffer at once while growing).
        let n = batch.len();
        self.segments.reserve_exact(n);
        self.ends.reserve_exact(n);
        self.boxes.reserve_exact(n);
        self.inner.reserve_exact(n);
        self.chains.reserve_exact(n);
        self.nodes.reserve_exact(2 * n);
        for s in batch
            .into_iter()
            .filter(|s| s.a.is_finite() && s.b.is_finite())
        {
            self.add_segment(s);
        }
        let mut dirty = vec![false; self.segments.len()];
        dirty[first_segment..].iter_mut().for_each(|d| *d = true);
        self.intersect_new(first_segment, &mut dirty);
        let old_rep = std::mem::take(&mut self.rep);
        self.rep = self.clusters.add(&self.nodes, first_node);
        // Only representatives are looked for near chains (a crossing of m
        // traces makes m^2 / 2 nodes of one cluster).
        for n in first_node..self.nodes.len() {
            if self.rep[n] == n as u32 {
                let (x, y) = self.grid.index(self.nodes[n]);
                self.node_cells[y * self.grid.nx + x].push(n as u32);
            }
        }
        // Chains through a node whose cluster moved are rebuilt.
        let moved: Vec<bool> = (0..first_node).map(|n| self.rep[n] != old_rep[n]).collect();
        if moved.iter().any(|&m| m) {
            for (k, chain) in self.chains.iter().enumerate() {
                if chain.iter().any(|&n| moved[n as usize]) {
                    dirty[k] = true;
                }
            }
        }
        self.chains.resize(self.segments.len(), Vec::new());
        self.rebuild_chains(&dirty);
        self.snap(&dirty, first_node);
    }

    /// The arrangement of everything inserted so far.
    pub fn arrangement(&self) -> Arrangement<T> {
        Arrangement::from_edges(
            self.nodes.clone(),
            unique_edges(&self.segments, &self.chains),
        )
    }

    /// A grid sized for `expected` segments, holding every segment and
    /// representative so far.
    fn regrid(&mut self, expected: usize) {
        let pad = SNAP_REACH * self.merge;
        self.grid = Grid::new(self.extent.0, self.extent.1, expected);
        self.sized_for = expected;
        for (k, s) in self.segments.iter().enumerate() {
            self.grid.insert(k as u32, s.a, s.b, pad);
        }
        self.node_cells = vec![Vec::new(); self.grid.cells.len()];
        for (n, &r) in self.rep.iter().enumerate() {
            if r == n as u32 {
                let (x, y) = self.grid.index(self.nodes[n]);
                self.node_cells[y * self.grid.nx + x].push(n as u32);
            }
        }
    }

    /// The node of endpoint `p`: an endpoint within the merge distance, or a new one.
    fn endpoint(&mut self, p: DVec2) -> u32 {
        let cell = (self.merge * 4.0).max(TINY);
        let k = ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64);
        for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(list) = self.endpoints.get(&(k.0 + dx, k.1 + dy)) {
                    if let Some(&id) = list
                        .iter()
                        .find(|&&id| self.nodes[id as usize].distance(p) <= self.merge)
                    {
                        return id;
                    }
                }
            }
        }
        self.nodes.push(p);
        let id = self.nodes.len() as u32 - 1;
        self.endpoints.entry(k).or_default().push(id);
        id
    }

    /// Record a segment between its snapped endpoints (crossings and
    /// touches are decided on what the edges will be).
    fn add_segment(&mut self, s: Segment<T>) {
        let e = [self.endpoint(s.a), self.endpoint(s.b)];
        let (a, b) = (self.nodes[e[0] as usize], self.nodes[e[1] as usize]);
        let pad = SNAP_REACH * self.merge;
        let k = self.segments.len() as u32;
        self.grid.insert(k, a, b, pad);
        self.segments.push(Segment { a, b, tag: s.tag });
        self.ends.push(e);
        self.boxes.push((a.min(b) - pad, a.max(b) + pad));
        self.inner.push(Vec::new());
    }

    /// Test every new segment against the segments sharing a cell with it
    /// (in parallel; outcomes applied in pair order, so node ids do not
    /// depend on the thread count), marking the segments that change.
    fn intersect_new(&mut self, first: usize, dirty: &mut [bool]) {
        let pad = SNAP_REACH * self.merge;
        let (grid, boxes, segments) = (&self.grid, &self.boxes, &self.segments);
        let mut pairs: Vec<(u32, u32)> = (first..segments.len())
            .into_par_iter()
            .flat_map_iter(|j| {
                let s = &segments[j];
                let mut out: Vec<(u32, u32)> = grid
                    .cells_of(s.a, s.b, pad)
                    .flat_map(|c| grid.cells[c].iter().copied())
                    .filter(|&i| (i as usize) < j && overlap(boxes[i as usize], boxes[j]))
                    .map(|i| (i, j as u32))
                    .collect();
                out.sort_unstable();
                out.dedup();
                out
            })
            .collect();
        pairs.par_sort_unstable();
        let ab: Vec<(DVec2, DVec2)> = segments.iter().map(|s| (s.a, s.b)).collect();
        let hits: Vec<Hit> = pairs
            .into_par_iter()
            .filter_map(|(i, j)| intersect(&ab, &self.ends, (i as usize, j as usize), self.merge))
            .collect();
        let crossings = hits
            .iter()
            .filter(|h| matches!(h, Hit::Cross { .. }))
            .count();
        self.nodes.reserve_exact(crossings);
        for hit in hits {
            match hit {
                Hit::Touches(list) => {
                    for (seg, node) in list.into_iter().flatten() {
                        self.inner[seg as usize].push(node);
                        dirty[seg as usize] = true;
                    }
                }
                Hit::Cross { i, j, at } => {
                    self.nodes.push(at);
                    let node = self.nodes.len() as u32 - 1;
                    self.inner[i as usize].push(node);
                    self.inner[j as usize].push(node);
                    dirty[i as usize] = true;
                    dirty[j as usize] = true;
                }
            }
        }
    }

    /// Each dirty chain anew: from its start to its end through its
    /// crossings in order; a touching endpoint joins the piece of the chain
    /// nearest to it (its parameter along the unsnapped segment may order
    /// it wrongly: near an end it is clamped).
    fn rebuild_chains(&mut self, dirty: &[bool]) {
        let (rep, nodes, segments) = (&self.rep, &self.nodes, &self.segments);
        let (inner, ends) = (&self.inner, &self.ends);
        self.chains
            .par_iter_mut()
            .enumerate()
            .filter(|(k, _)| dirty[*k])
            .for_each(|(k, chain)| {
                // Crossings and touching endpoints in the order of their
                // nodes along the segment, not of their computed parameters:
                // at shallow angles those err by more than the nodes are
                // apart, and a chain that doubles back runs over its own nodes.
                *chain = ordered_chain(
                    segments[k].a,
                    segments[k].b,
                    ends[k].map(|e| rep[e as usize]),
                    inner[k].iter().map(|&n| rep[n as usize]),
                    nodes,
                );
            });
    }

    /// The nodes (cluster representatives) within the snapping reach of segment `k`.
    fn reps_near(&self, k: usize) -> Vec<u32> {
        let s = &self.segments[k];
        let reach = SNAP_REACH * self.merge;
        let mut out: Vec<u32> = self
            .grid
            .cells_of(s.a, s.b, reach)
            .flat_map(|c| self.node_cells[c].iter().copied())
            .filter(|&n| {
                let p = self.nodes[n as usize];
                self.rep[n as usize] == n && project_on_segment(p, s.a, s.b).1 <= reach
            })
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Snap rounding of what changed: dirty chains against every node near
    /// them, the others against the new nodes near them (and, once one of
    /// them changes, against every node near it). Chains do not interact:
    /// each settles on its own, in parallel.
    fn snap(&mut self, dirty: &[bool], first_node: usize) {
        let reach = SNAP_REACH * self.merge;
        // New representatives near clean chains.
        let mut near_new: Vec<(u32, u32)> = (first_node..self.nodes.len())
            .into_par_iter()
            .filter(|&n| self.rep[n] == n as u32)
            .flat_map_iter(|n| {
                let p = self.nodes[n];
                let (x, y) = self.grid.index(p);
                let this = &*self;
                this.grid.cells[y * this.grid.nx + x]
                    .iter()
                    .filter(move |&&k| {
                        let s = &this.segments[k as usize];
                        !dirty[k as usize] && project_on_segment(p, s.a, s.b).1 <= reach
                    })
                    .map(move |&k| (k, n as u32))
            })
            .collect();
        near_new.par_sort_unstable();
        let mut first = vec![0usize; self.segments.len() + 1];
        for &(k, _) in &near_new {
            first[k as usize + 1] += 1;
        }
        for k in 0..self.segments.len() {
            first[k + 1] += first[k];
        }
        let mut chains = std::mem::take(&mut self.chains);
        let this = &*self;
        chains.par_iter_mut().enumerate().for_each(|(k, chain)| {
            let mut widened = dirty[k];
            let mut pending: Vec<u32> = if widened {
                this.reps_near(k)
            } else {
                near_new[first[k]..first[k + 1]]
                    .iter()
                    .map(|&(_, n)| n)
                    .collect()
            };
            loop {
                pending.retain(|n| !chain.contains(n));
                let changed = this.settle(k, chain, &mut pending);
                if !changed || widened {
                    break;
                }
                widened = true;
                pending = this.reps_near(k);
            }
        });
        self.chains = chains;
    }

    /// Make chain `k` pass every pending node within the merge distance of
    /// one of its pieces, until none is; whether it changed.
    fn settle(&self, k: usize, chain: &mut Vec<u32>, pending: &mut Vec<u32>) -> bool {
        let mut changed = false;
        loop {
            let (hits, rest): (Vec<u32>, Vec<u32>) = pending.iter().partition(|&&n| {
                let p = self.nodes[n as usize];
                chain.windows(2).any(|w| {
                    let (a, b) = (self.nodes[w[0] as usize], self.nodes[w[1] as usize]);
                    project_on_segment(p, a, b).1 <= self.merge
                })
            });
            if hits.is_empty() {
                return changed;
            }
            *pending = rest;
            let ends = [chain[0], chain[chain.len() - 1]];
            let inner: Vec<u32> = chain[1..chain.len() - 1]
                .iter()
                .copied()
                .chain(hits)
                .collect();
            let s = &self.segments[k];
            *chain = ordered_chain(s.a, s.b, ends, inner, &self.nodes);
            changed = true;
        }
    }
}

/// Whether two boxes overlap.
fn overlap(a: (DVec2, DVec2), b: (DVec2, DVec2)) -> bool {
    b.1.cmpge(a.0).all() && b.0.cmple(a.1).all()
}

/// The unique undirected edges between distinct nodes of the chains, each
/// with the tags of every segment passing it (in segment order), numbered in
/// the order the chains first pass them.
fn unique_edges<T: Clone + PartialEq + Send + Sync>(
    segments: &[Segment<T>],
    chains: &[Vec<u32>],
) -> Vec<Edge<T>> {
    // Every piece with its segment and its position in chain order.
    // Positions are u32 (fewer than 2^32 pieces): on a large receiver this
    // list of every piece is the largest temporary of the arrangement.
    let mut start = Vec::with_capacity(chains.len());
    let mut total = 0u32;
    for c in chains {
        start.push(total);
        total += c.len().saturating_sub(1) as u32;
    }
    let mut pieces: Vec<([u32; 2], u32, u32)> = chains
        .par_iter()
        .enumerate()
        .flat_map_iter(|(k, chain)| {
            let at = start[k];
            chain
                .windows(2)
                .enumerate()
                .filter(|(_, w)| w[0] != w[1])
                .map(move |(i, w)| ([w[0].min(w[1]), w[0].max(w[1])], k as u32, at + i as u32))
        })
        .collect();
    pieces.par_sort_unstable_by_key(|p| (p.0, p.2));
    let mut groups: Vec<std::ops::Range<u32>> = Vec::new();
    for (i, piece) in pieces.iter().enumerate() {
        let i = i as u32;
        match groups.last_mut() {
            Some(run) if pieces[run.start as usize].0 == piece.0 => run.end = i + 1,
            _ => groups.push(i..i + 1),
        }
    }
    // Number edges by their first piece in chain order.
    groups.par_sort_unstable_by_key(|run| pieces[run.start as usize].2);
    groups
        .into_iter()
        .map(|run| {
            let mut tags = super::Tags::<T>::new();
            for &(_, k, _) in &pieces[run.start as usize..run.end as usize] {
                let tag = &segments[k as usize].tag;
                if !tags.contains(tag) {
                    tags.push(tag.clone());
                }
            }
            Edge {
                nodes: pieces[run.start as usize].0,
                tags,
                faces: [None, None],
            }
        })
        .collect()
}

/// The chain of segment `a b` from node `ends[0]` to `ends[1]` through the
/// `inner` nodes ordered by their position along the segment (repeats and
/// the ends themselves dropped). Every node is within a few merge distances
/// of the segment, so their order along it is the order along the chain.
fn ordered_chain(
    a: DVec2,
    b: DVec2,
    ends: [u32; 2],
    inner: impl IntoIterator<Item = u32>,
    nodes: &[DVec2],
) -> Vec<u32> {
    let along = |n: u32| (nodes[n as usize] - a).dot(b - a);
    let mut mid: Vec<u32> = inner.into_iter().filter(|n| !ends.contains(n)).collect();
    mid.sort_by(|&x, &y| along(x).total_cmp(&along(y)).then(x.cmp(&y)));
    mid.dedup();
    let mut chain = Vec::with_capacity(mid.len() + 2);
    chain.push(ends[0]);
    chain.extend(mid);
    if ends[1] != ends[0] {
        chain.push(ends[1]);
    }
    chain
}

/// What two segments have in common: endpoints of one touching the other
/// (segment, touching node; up to four), or a proper crossing of `i` and
/// `j` at `at`.
enum Hit {
    Touches([Option<(u32, u32)>; 4]),
    Cross { i: u32, j: u32, at: DVec2 },
}

/// Where segments `i` and `j` cross, or which endpoints of one touch the
/// other; `None` if they are apart or only share endpoints.
fn intersect(
    segments: &[(DVec2, DVec2)],
    ends: &[[u32; 2]],
    (i, j): (usize, usize),
    merge: f64,
) -> Option<Hit> {
    let ((ia, ib), (ja, jb)) = (segments[i], segments[j]);
    let mut touched = false;
    let mut touches = [None; 4];
    for (slot, (p, np, other, on)) in [
        (ja, ends[j][0], i, i),
        (jb, ends[j][1], i, i),
        (ia, ends[i][0], j, j),
        (ib, ends[i][1], j, j),
    ]
    .into_iter()
    .enumerate()
    {
        if np == ends[other][0] || np == ends[other][1] {
            touched = true;
            continue;
        }
        let (oa, ob) = segments[other];
        let (_, d) = project_on_segment(p, oa, ob);
        if d <= merge {
            touched = true;
            touches[slot] = Some((on as u32, np));
        }
    }
    if touched {
        return touches
            .iter()
            .any(Option::is_some)
            .then_some(Hit::Touches(touches));
    }
    let (o1, o2) = (orient(ia, ib, ja), orient(ia, ib, jb));
    let (o3, o4) = (orient(ja, jb, ia), orient(ja, jb, ib));
    if !(o1 * o2 < 0.0 && o3 * o4 < 0.0) {
        return None;
    }
    let (di, dj) = (ib - ia, jb - ja);
    let denom = di.perp_dot(dj);
    let ti = ((ja - ia).perp_dot(dj) / denom).clamp(0.0, 1.0);
    // From the nearer endpoint: less cancellation on long segments.
    let at = if ti <= 0.5 {
        ia + di * ti
    } else {
        ib - di * (1.0 - ti)
    };
    let (i, j) = (i as u32, j as u32);
    Some(Hit::Cross { i, j, at })
}
