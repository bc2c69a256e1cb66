//! Planar arrangement of tagged segments: nodes, edges, faces with holes.
//!
//! The discontinuity mesh of a receiver is the arrangement of the traces of
//! visual events and the receiver's boundary (CONCEPTS.md section 4). Segments
//! are split where they cross or touch (orientation signs from exact
//! predicates), points closer than a merge distance become one node, and
//! every segment is snap-rounded: it becomes the chain of nodes it passes,
//! made to go through every node that lies within the merge distance of it,
//! until no edge runs by a node it does not end at. Overlapping collinear
//! pieces become one edge carrying every tag, and faces
//! are traced on the half-edge structure (each face on the left of its
//! half-edges), with hole cycles assigned to the faces that contain them.
//!
//! We write this ourselves: `spade` builds triangulations, not arrangements of
//! crossing segments, and its constraint handling fails on the dense fans of
//! nearly concurrent traces that discontinuity meshes produce
//! (`CRATES.md`); no maintained crate offers a robust 2D arrangement with
//! per-edge payloads.
//!
//! ```
//! use glam::DVec2;
//! use penumbra::arrangement::{Arrangement, Segment};
//! let s = |a: (f64, f64), b: (f64, f64), tag: u32| Segment { a: DVec2::new(a.0, a.1), b: DVec2::new(b.0, b.1), tag };
//! // A unit square cut by one diagonal: two triangles.
//! let segments = vec![
//!     s((0.0, 0.0), (1.0, 0.0), 0), s((1.0, 0.0), (1.0, 1.0), 0),
//!     s((1.0, 1.0), (0.0, 1.0), 0), s((0.0, 1.0), (0.0, 0.0), 0),
//!     s((0.0, 0.0), (1.0, 1.0), 1),
//! ];
//! let arr = Arrangement::build(segments, 1e-9);
//! assert_eq!(arr.faces.len(), 2);
//! assert!((arr.faces.iter().map(|f| f.area).sum::<f64>() - 1.0).abs() < 1e-12);
//! ```

use glam::DVec2;
use rayon::prelude::*;
use rustc_hash::FxHashMap as HashMap;

use crate::geometry::polygon2d::{orient, project_on_segment, signed_area, winding_number};
use crate::geometry::predicates::angular_cmp;
use crate::geometry::tolerance::{HOLE_PROBE, SNAP_REACH, TINY};

/// An input segment with a payload.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment<T> {
    /// Start.
    pub a: DVec2,
    /// End.
    pub b: DVec2,
    /// Payload (e.g. the generating event).
    pub tag: T,
}

/// An edge of the arrangement between two distinct nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct Edge<T> {
    /// End nodes, smaller id first.
    pub nodes: [u32; 2],
    /// Tags of every input segment covering this edge.
    pub tags: Vec<T>,
    /// Face on the left of `nodes[0] -> nodes[1]` and on its right
    /// (`None`: the unbounded face).
    pub faces: [Option<u32>; 2],
}

/// A bounded face: an outer counter-clockwise cycle and clockwise hole cycles,
/// as node ids.
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// Outer boundary, counter-clockwise.
    pub outer: Vec<u32>,
    /// Holes, each clockwise.
    pub holes: Vec<Vec<u32>>,
    /// Area (outer minus holes).
    pub area: f64,
}

/// The arrangement.
#[derive(Clone, Debug)]
pub struct Arrangement<T> {
    /// Node positions.
    pub nodes: Vec<DVec2>,
    /// Edges.
    pub edges: Vec<Edge<T>>,
    /// Bounded faces.
    pub faces: Vec<Face>,
}

struct UnionFind(Vec<u32>);

impl UnionFind {
    fn find(&mut self, mut i: u32) -> u32 {
        while self.0[i as usize] != i {
            let g = self.0[self.0[i as usize] as usize];
            self.0[i as usize] = g;
            i = g;
        }
        i
    }
    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.0[ra.max(rb) as usize] = ra.min(rb);
        }
    }
}

/// Uniform grid over the segments: each cell lists the segments passing
/// within `pad` of it (each segment is entered row by row, in the cells its
/// padded piece in that row spans, not in every cell of its bounding box, so
/// a long diagonal trace costs cells in proportion to its length).
struct Grid {
    lo: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<u32>>,
}

impl Grid {
    fn new(segments: &[(DVec2, DVec2)], pad: f64) -> Grid {
        let lo = segments
            .iter()
            .fold(DVec2::INFINITY, |a, s| a.min(s.0.min(s.1)))
            - pad;
        let hi = segments
            .iter()
            .fold(DVec2::NEG_INFINITY, |a, s| a.max(s.0.max(s.1)))
            + pad;
        let ext = (hi - lo).max(DVec2::splat(TINY));
        let n = segments.len().max(1) as f64;
        let cell = (ext.x * ext.y / n)
            .sqrt()
            .max(ext.max_element() / 1024.0)
            .max(TINY)
            * 2.0;
        let nx = ((ext.x / cell).ceil() as usize).clamp(1, 1024);
        let ny = ((ext.y / cell).ceil() as usize).clamp(1, 1024);
        let mut grid = Grid {
            lo,
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        };
        for (i, &(a, b)) in segments.iter().enumerate() {
            let (_, y0) = grid.index(a.min(b) - pad);
            let (_, y1) = grid.index(a.max(b) + pad);
            for y in y0..=y1 {
                let (xl, xh) = grid.row_span(a, b, y, pad);
                let (x0, _) = grid.index(DVec2::new(xl, lo.y));
                let (x1, _) = grid.index(DVec2::new(xh, lo.y));
                for x in x0..=x1 {
                    grid.cells[y * nx + x].push(i as u32);
                }
            }
        }
        grid
    }

    /// The x extent of the part of segment `ab` within `pad` of row `y`'s band,
    /// widened by `pad`.
    fn row_span(&self, a: DVec2, b: DVec2, y: usize, pad: f64) -> (f64, f64) {
        let band_lo = self.lo.y + y as f64 * self.cell - pad;
        let band_hi = band_lo + self.cell + 2.0 * pad;
        let d = b - a;
        let (t0, t1) = if d.y == 0.0 {
            (0.0, 1.0)
        } else {
            let (u, v) = ((band_lo - a.y) / d.y, (band_hi - a.y) / d.y);
            (u.min(v).clamp(0.0, 1.0), u.max(v).clamp(0.0, 1.0))
        };
        let (x0, x1) = (a.x + d.x * t0, a.x + d.x * t1);
        (x0.min(x1) - pad, x0.max(x1) + pad)
    }

    fn index(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.lo) / self.cell;
        (
            (q.x.max(0.0) as usize).min(self.nx - 1),
            (q.y.max(0.0) as usize).min(self.ny - 1),
        )
    }

    /// Every pair of segments (smaller index first) sharing a cell whose
    /// padded boxes overlap, once each, in increasing order.
    fn candidate_pairs(&self, boxes: &[(DVec2, DVec2)]) -> Vec<(u32, u32)> {
        let mut pairs: Vec<(u32, u32)> = self
            .cells
            .par_iter()
            .flat_map_iter(|cell| {
                let mut out = Vec::new();
                for (x, &i) in cell.iter().enumerate() {
                    for &j in &cell[x + 1..] {
                        let (i, j) = (i.min(j), i.max(j));
                        let (bi, bj) = (boxes[i as usize], boxes[j as usize]);
                        if bj.1.cmpge(bi.0).all() && bj.0.cmple(bi.1).all() {
                            out.push((i, j));
                        }
                    }
                }
                out
            })
            .collect();
        pairs.par_sort_unstable();
        pairs.dedup();
        pairs
    }
}

impl<T: Clone + PartialEq + Send + Sync> Arrangement<T> {
    /// Build the arrangement of `segments`; points closer than `merge` are one node.
    pub fn build(segments: Vec<Segment<T>>, merge: f64) -> Arrangement<T> {
        let segments: Vec<Segment<T>> = segments
            .into_iter()
            .filter(|s| s.a.is_finite() && s.b.is_finite())
            .collect();
        let mut nodes: Vec<DVec2> = Vec::with_capacity(segments.len() * 2);
        // Endpoints: snap coincident ones (within `merge`) to one node.
        let mut snap: HashMap<(i64, i64), Vec<u32>> = HashMap::default();
        let cell = (merge * 4.0).max(TINY);
        let mut endpoint = |p: DVec2, nodes: &mut Vec<DVec2>| -> u32 {
            let k = ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    if let Some(list) = snap.get(&(k.0 + dx, k.1 + dy)) {
                        if let Some(&id) = list
                            .iter()
                            .find(|&&id| nodes[id as usize].distance(p) <= merge)
                        {
                            return id;
                        }
                    }
                }
            }
            nodes.push(p);
            let id = nodes.len() as u32 - 1;
            snap.entry(k).or_default().push(id);
            id
        };
        let ends: Vec<[u32; 2]> = segments
            .iter()
            .map(|s| [endpoint(s.a, &mut nodes), endpoint(s.b, &mut nodes)])
            .collect();
        // From here on every segment runs between its snapped endpoints, so
        // that crossings and touches are decided on what the edges will be.
        let segments: Vec<Segment<T>> = segments
            .into_iter()
            .zip(&ends)
            .map(|(s, e)| Segment {
                a: nodes[e[0] as usize],
                b: nodes[e[1] as usize],
                tag: s.tag,
            })
            .collect();
        // Crossings (with their parameter along the segment) and the
        // endpoints of other segments that touch it.
        let mut splits: Vec<Vec<(f64, u32)>> = vec![Vec::new(); segments.len()];
        let mut touches: Vec<Vec<u32>> = vec![Vec::new(); segments.len()];
        let boxes: Vec<(DVec2, DVec2)> = segments
            .iter()
            .map(|s| {
                (
                    s.a.min(s.b) - SNAP_REACH * merge,
                    s.a.max(s.b) + SNAP_REACH * merge,
                )
            })
            .collect();
        let ab: Vec<(DVec2, DVec2)> = segments.iter().map(|s| (s.a, s.b)).collect();
        let grid = Grid::new(&ab, SNAP_REACH * merge);
        // Pairs are tested in parallel and their outcomes applied in pair
        // order, so node ids do not depend on the thread count.
        let hits: Vec<Hit> = grid
            .candidate_pairs(&boxes)
            .into_par_iter()
            .filter_map(|(i, j)| intersect(&ab, &ends, (i as usize, j as usize), merge))
            .collect();
        for hit in hits {
            match hit {
                Hit::Touches(list) => {
                    for (seg, node) in list.into_iter().flatten() {
                        touches[seg as usize].push(node);
                    }
                }
                Hit::Cross { i, j, ti, tj, at } => {
                    nodes.push(at);
                    let node = nodes.len() as u32 - 1;
                    splits[i as usize].push((ti, node));
                    splits[j as usize].push((tj, node));
                }
            }
        }
        // Snap rounding. Points closer than `merge` are one node (clusters of
        // a union-find over every pair, the smallest id, an endpoint if any,
        // placing the cluster); each segment becomes the chain of the nodes it
        // passes, and every node within `merge` of a piece of a chain it does
        // not belong to is made a split point of that piece, until no piece
        // passes within `merge` of a node it does not go through. Distinct
        // nodes are then more than `merge` apart and no edge runs by a node it
        // does not end at, so the half-edge order around every node is exact
        // and the face cycles are consistent.
        let rep = cluster_nodes(&nodes, merge);
        // Each chain runs from its start to its end through its crossings in
        // order; a touching endpoint joins the piece of the chain nearest to
        // it (its parameter along the unsnapped segment may order it wrongly:
        // near an end it is clamped).
        let mut chains: Vec<Vec<u32>> = splits
            .into_par_iter()
            .zip(touches)
            .zip(&ends)
            .map(|((mut crossings, touching), end)| {
                crossings.sort_by(|x, y| x.0.total_cmp(&y.0));
                let mut ids: Vec<u32> = Vec::with_capacity(crossings.len() + 2);
                let ordered = std::iter::once(end[0])
                    .chain(crossings.into_iter().map(|c| c.1))
                    .chain(std::iter::once(end[1]));
                for n in ordered {
                    let n = rep[n as usize];
                    if ids.last() != Some(&n) {
                        ids.push(n);
                    }
                }
                for n in touching {
                    let n = rep[n as usize];
                    if !ids.contains(&n) {
                        insert_nearest(&mut ids, n, &nodes);
                    }
                }
                ids
            })
            .collect();
        let reps: Vec<u32> = (0..nodes.len() as u32)
            .filter(|&n| rep[n as usize] == n)
            .collect();
        // The nodes each chain may have to pass: within the snapping reach
        // of its segment (found from the nodes' grid cells, in parallel).
        let mut near: Vec<(u32, u32)> = reps
            .par_iter()
            .flat_map_iter(|&n| {
                let p = nodes[n as usize];
                let (x, y) = grid.index(p);
                let (boxes, segments) = (&boxes, &segments);
                grid.cells[y * grid.nx + x].iter().filter_map(move |&k| {
                    let (lo, hi) = boxes[k as usize];
                    let s = &segments[k as usize];
                    let inside = p.cmpge(lo).all() && p.cmple(hi).all();
                    (inside && project_on_segment(p, s.a, s.b).1 <= SNAP_REACH * merge)
                        .then_some((k, n))
                })
            })
            .collect();
        near.par_sort_unstable();
        let mut first = vec![0usize; segments.len() + 1];
        for &(k, _) in &near {
            first[k as usize + 1] += 1;
        }
        for k in 0..segments.len() {
            first[k + 1] += first[k];
        }
        // Chains do not interact: each settles on its own.
        chains.par_iter_mut().enumerate().for_each(|(k, chain)| {
            let mut pending: Vec<u32> = near[first[k]..first[k + 1]]
                .iter()
                .map(|&(_, n)| n)
                .filter(|n| !chain.contains(n))
                .collect();
            loop {
                let before = pending.len();
                pending.retain(|&n| {
                    let p = nodes[n as usize];
                    let hit = chain.windows(2).any(|w| {
                        project_on_segment(p, nodes[w[0] as usize], nodes[w[1] as usize]).1 <= merge
                    });
                    if hit {
                        insert_nearest(chain, n, &nodes);
                    }
                    !hit
                });
                if pending.len() == before {
                    break;
                }
            }
        });
        let edges = unique_edges(&segments, &chains);
        let mut arr = Arrangement {
            nodes,
            edges,
            faces: Vec::new(),
        };
        arr.trace_faces();
        arr
    }

    /// Trace the faces of the current edges (replacing any previous faces).
    fn trace_faces(&mut self) {
        let n_half = self.edges.len() * 2;
        let origin = |h: usize, edges: &[Edge<T>]| edges[h / 2].nodes[h % 2];
        let dest = |h: usize, edges: &[Edge<T>]| edges[h / 2].nodes[1 - h % 2];
        // Outgoing half-edges around every node, counter-clockwise by angle.
        let mut around: Vec<Vec<usize>> = vec![Vec::new(); self.nodes.len()];
        for h in 0..n_half {
            around[origin(h, &self.edges) as usize].push(h);
        }
        {
            let (edges, nodes) = (&self.edges, &self.nodes);
            around.par_iter_mut().enumerate().for_each(|(node, list)| {
                let head = |h: usize| nodes[dest(h, edges) as usize];
                list.sort_by(|&a, &b| angular_cmp(nodes[node], head(a), head(b)));
            });
        }
        let mut position = vec![0usize; n_half];
        for list in &around {
            for (k, &h) in list.iter().enumerate() {
                position[h] = k;
            }
        }
        // next(h): at h's destination, the outgoing half-edge just clockwise of twin(h).
        let next = |h: usize| {
            let twin = h ^ 1;
            let list = &around[origin(twin, &self.edges) as usize];
            let k = position[twin];
            list[(k + list.len() - 1) % list.len()]
        };
        let mut cycle_of = vec![usize::MAX; n_half];
        let mut cycles: Vec<Vec<usize>> = Vec::new();
        for start in 0..n_half {
            if cycle_of[start] != usize::MAX {
                continue;
            }
            let id = cycles.len();
            let mut cycle = Vec::new();
            let mut h = start;
            while cycle_of[h] == usize::MAX {
                cycle_of[h] = id;
                cycle.push(h);
                h = next(h);
            }
            cycles.push(cycle);
        }
        let poly = |c: &Vec<usize>| -> Vec<DVec2> {
            c.iter()
                .map(|&h| self.nodes[origin(h, &self.edges) as usize])
                .collect()
        };
        let areas: Vec<f64> = cycles.par_iter().map(|c| cycle_area(&poly(c))).collect();
        // Positive cycles bound faces; each non-positive one is a hole of the
        // smallest positive cycle containing it (or of the unbounded face).
        let mut face_of_cycle = vec![None; cycles.len()];
        let mut faces = Vec::new();
        for (c, cycle) in cycles.iter().enumerate() {
            if areas[c] > 0.0 {
                face_of_cycle[c] = Some(faces.len() as u32);
                faces.push(Face {
                    outer: cycle.iter().map(|&h| origin(h, &self.edges)).collect(),
                    holes: Vec::new(),
                    area: areas[c],
                });
            }
        }
        let outers: Vec<(usize, Vec<DVec2>, DVec2, DVec2)> = (0..cycles.len())
            .into_par_iter()
            .filter(|&c| areas[c] > 0.0)
            .map(|c| {
                let p = poly(&cycles[c]);
                let lo = p.iter().fold(DVec2::INFINITY, |a, &q| a.min(q));
                let hi = p.iter().fold(DVec2::NEG_INFINITY, |a, &q| a.max(q));
                (c, p, lo, hi)
            })
            .collect();
        let holes: Vec<usize> = (0..cycles.len()).filter(|&c| areas[c] <= 0.0).collect();
        let containers: Vec<Option<usize>> = holes
            .par_iter()
            .map(|&c| {
                // A point just left of the hole cycle's first edge lies in the containing face.
                let probe = hole_probe(&poly(&cycles[c]));
                outers
                    .iter()
                    .filter(|(oc, p, lo, hi)| {
                        *oc != c
                            && probe.cmpge(*lo).all()
                            && probe.cmple(*hi).all()
                            && winding_number(p, probe) != 0
                    })
                    .min_by(|a, b| areas[a.0].total_cmp(&areas[b.0]))
                    .map(|(oc, ..)| *oc)
            })
            .collect();
        for (&c, container) in holes.iter().zip(containers) {
            if let Some(oc) = container {
                let f = face_of_cycle[oc].expect("positive cycle");
                face_of_cycle[c] = Some(f);
                faces[f as usize]
                    .holes
                    .push(cycles[c].iter().map(|&h| origin(h, &self.edges)).collect());
                faces[f as usize].area += areas[c];
            }
        }
        for h in 0..n_half {
            self.edges[h / 2].faces[h % 2] = face_of_cycle[cycle_of[h]];
        }
        self.faces = faces;
    }

    /// Remove the edges for which `drop` is true and re-trace the faces.
    /// Returns, for every new face, one old face it contains.
    pub fn remove_edges(&mut self, mut drop: impl FnMut(&Edge<T>) -> bool) -> Vec<Option<u32>> {
        let keep: Vec<Edge<T>> = self.edges.iter().filter(|e| !drop(e)).cloned().collect();
        let witness: Vec<[Option<u32>; 2]> = keep.iter().map(|e| e.faces).collect();
        self.edges = keep;
        self.trace_faces();
        let mut old_of_new = vec![None; self.faces.len()];
        for (e, w) in self.edges.iter().zip(witness) {
            for (new, old) in e.faces.iter().zip(w) {
                if let (Some(new), Some(old)) = (*new, old) {
                    old_of_new[new as usize].get_or_insert(old);
                }
            }
        }
        old_of_new
    }

    /// Polygon of a face's outer cycle.
    pub fn outer_polygon(&self, f: usize) -> Vec<DVec2> {
        self.faces[f]
            .outer
            .iter()
            .map(|&n| self.nodes[n as usize])
            .collect()
    }

    /// Whether `p` lies in face `f` (inside its outer cycle, outside its holes).
    pub fn face_contains(&self, f: usize, p: DVec2) -> bool {
        let face = &self.faces[f];
        let ring = |c: &Vec<u32>| {
            c.iter()
                .map(|&n| self.nodes[n as usize])
                .collect::<Vec<_>>()
        };
        winding_number(&ring(&face.outer), p) != 0
            && face.holes.iter().all(|h| winding_number(&ring(h), p) == 0)
    }

    /// A point well inside face `f`: the middle of the widest span of a
    /// horizontal line through the face (between boundary crossings).
    pub fn interior_point(&self, f: usize) -> DVec2 {
        let face = &self.faces[f];
        let rings: Vec<Vec<DVec2>> = std::iter::once(&face.outer)
            .chain(face.holes.iter())
            .map(|c| c.iter().map(|&n| self.nodes[n as usize]).collect())
            .collect();
        let (ylo, yhi) = rings[0]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.y), b.max(p.y))
            });
        let mut best = (f64::NEG_INFINITY, rings[0][0]);
        // A few scan lines at irrational fractions avoid passing through vertices.
        for frac in [0.5, 0.381_966, 0.618_034, 0.236_068, 0.763_932] {
            let y = ylo + (yhi - ylo) * frac;
            let mut xs = Vec::new();
            for ring in &rings {
                let n = ring.len();
                for i in 0..n {
                    let (a, b) = (ring[i], ring[(i + 1) % n]);
                    if (a.y <= y) != (b.y <= y) {
                        xs.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
                    }
                }
            }
            xs.sort_by(|a, b| a.total_cmp(b));
            for pair in xs.chunks_exact(2) {
                let w = pair[1] - pair[0];
                if w > best.0 {
                    best = (w, DVec2::new(0.5 * (pair[0] + pair[1]), y));
                }
            }
        }
        best.1
    }
}

/// Signed area of a face cycle. The magnitude is the shoelace sum about the
/// cycle's first point (not the origin: a face far smaller than its distance
/// from the origin keeps its digits); the sign, where the cycle passes its
/// lowest-leftmost point once without a straight angle, is the exact
/// orientation of the turn there (the turn at an extreme point of a polygon
/// has the polygon's orientation), so that no sliver face is taken for a hole.
fn cycle_area(pts: &[DVec2]) -> f64 {
    let n = pts.len();
    let o = pts[0];
    let area = signed_area(&pts.iter().map(|&p| p - o).collect::<Vec<_>>());
    let lowest = (0..n)
        .min_by(|&i, &j| {
            (pts[i].x, pts[i].y)
                .partial_cmp(&(pts[j].x, pts[j].y))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .unwrap_or(0);
    if pts.iter().filter(|&&p| p == pts[lowest]).count() != 1 {
        return area;
    }
    let turn = orient(
        pts[(lowest + n - 1) % n],
        pts[lowest],
        pts[(lowest + 1) % n],
    );
    if turn == 0.0 {
        area
    } else {
        area.abs().copysign(turn)
    }
}

/// A point on the left of a cycle's first edge, close to its midpoint.
fn hole_probe(pts: &[DVec2]) -> DVec2 {
    let (a, b) = (pts[0], pts[1 % pts.len()]);
    let d = b - a;
    let mid = 0.5 * (a + b);
    mid + DVec2::new(-d.y, d.x) * HOLE_PROBE
}

/// Insert node `n` into `chain` within the piece nearest to it (a chain of
/// one node, a segment shorter than the merge distance, has no piece).
/// The clusters of nodes closer than `merge`: the connected components of
/// the graph joining every two nodes at most `merge` apart, each node
/// mapped to the smallest id of its cluster.
///
/// Crossings of many traces through one point make clusters of thousands of
/// nodes, so pairs are not enumerated: nodes are sorted into cells of side
/// `merge / 2` (any two in one cell are close: a clique, joined in one
/// sweep), and two cells at most two apart are joined by the first close
/// pair found between them, skipped once they are one cluster already.
fn cluster_nodes(nodes: &[DVec2], merge: f64) -> Vec<u32> {
    let side = (0.5 * merge).max(TINY);
    let key = |p: DVec2| ((p.x / side).floor() as i64, (p.y / side).floor() as i64);
    let mut keyed: Vec<((i64, i64), u32)> = nodes
        .par_iter()
        .enumerate()
        .map(|(id, &p)| (key(p), id as u32))
        .collect();
    keyed.par_sort_unstable();
    // Runs of equal keys: the occupied cells, in key order.
    let mut cells: Vec<((i64, i64), std::ops::Range<usize>)> = Vec::new();
    for (k, &(key, _)) in keyed.iter().enumerate() {
        match cells.last_mut() {
            Some((last, run)) if *last == key => run.end = k + 1,
            _ => cells.push((key, k..k + 1)),
        }
    }
    let mut uf = UnionFind((0..nodes.len() as u32).collect());
    for (_, run) in &cells {
        for e in &keyed[run.start + 1..run.end] {
            uf.union(keyed[run.start].1, e.1);
        }
    }
    let cell_at: HashMap<(i64, i64), usize> = cells
        .iter()
        .enumerate()
        .map(|(c, (k, _))| (*k, c))
        .collect();
    for (c, ((kx, ky), run)) in cells.iter().enumerate() {
        for dx in -2..=2 {
            for dy in -2..=2 {
                let Some(&d) = cell_at.get(&(kx + dx, ky + dy)) else {
                    continue;
                };
                // Each unordered pair of cells once.
                if d <= c {
                    continue;
                }
                let (a, b) = (keyed[run.start].1, keyed[cells[d].1.start].1);
                if uf.find(a) == uf.find(b) {
                    continue;
                }
                let other = &keyed[cells[d].1.clone()];
                let close = keyed[run.clone()].iter().any(|p| {
                    other
                        .iter()
                        .any(|q| nodes[p.1 as usize].distance(nodes[q.1 as usize]) <= merge)
                });
                if close {
                    uf.union(a, b);
                }
            }
        }
    }
    (0..nodes.len() as u32).map(|n| uf.find(n)).collect()
}

/// The unique undirected edges between distinct nodes of the chains, each
/// with the tags of every segment passing it (in segment order), numbered in
/// the order the chains first pass them.
fn unique_edges<T: Clone + PartialEq + Send + Sync>(
    segments: &[Segment<T>],
    chains: &[Vec<u32>],
) -> Vec<Edge<T>> {
    // Every piece with its segment and its position in chain order.
    let mut start = Vec::with_capacity(chains.len());
    let mut total = 0usize;
    for c in chains {
        start.push(total);
        total += c.len().saturating_sub(1);
    }
    let mut pieces: Vec<([u32; 2], u32, usize)> = chains
        .par_iter()
        .enumerate()
        .flat_map_iter(|(k, chain)| {
            let at = start[k];
            chain
                .windows(2)
                .enumerate()
                .filter(|(_, w)| w[0] != w[1])
                .map(move |(i, w)| ([w[0].min(w[1]), w[0].max(w[1])], k as u32, at + i))
        })
        .collect();
    pieces.par_sort_unstable_by_key(|p| (p.0, p.2));
    let mut groups: Vec<std::ops::Range<usize>> = Vec::new();
    for (i, piece) in pieces.iter().enumerate() {
        match groups.last_mut() {
            Some(run) if pieces[run.start].0 == piece.0 => run.end = i + 1,
            _ => groups.push(i..i + 1),
        }
    }
    // Number edges by their first piece in chain order.
    groups.par_sort_unstable_by_key(|run| pieces[run.start].2);
    groups
        .into_iter()
        .map(|run| {
            let mut tags: Vec<T> = Vec::new();
            for &(_, k, _) in &pieces[run.clone()] {
                let tag = &segments[k as usize].tag;
                if !tags.contains(tag) {
                    tags.push(tag.clone());
                }
            }
            Edge {
                nodes: pieces[run.start].0,
                tags,
                faces: [None, None],
            }
        })
        .collect()
}

fn insert_nearest(chain: &mut Vec<u32>, n: u32, nodes: &[DVec2]) {
    let p = nodes[n as usize];
    let best = chain
        .windows(2)
        .enumerate()
        .map(|(w, pair)| {
            let d = project_on_segment(p, nodes[pair[0] as usize], nodes[pair[1] as usize]).1;
            (d, w)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((_, w)) = best {
        chain.insert(w + 1, n);
    }
}

/// What two segments have in common: endpoints of one touching the other
/// (segment, touching node; up to four), or a proper crossing at `at`, at
/// parameters `ti`, `tj` along `i` and `j`.
enum Hit {
    Touches([Option<(u32, u32)>; 4]),
    Cross {
        i: u32,
        j: u32,
        ti: f64,
        tj: f64,
        at: DVec2,
    },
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
    let tj = ((ja - ia).perp_dot(di) / denom).clamp(0.0, 1.0);
    // From the nearer endpoint: less cancellation on long segments.
    let at = if ti <= 0.5 {
        ia + di * ti
    } else {
        ib - di * (1.0 - ti)
    };
    Some(Hit::Cross {
        i: i as u32,
        j: j as u32,
        ti,
        tj,
        at,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(a: (f64, f64), b: (f64, f64), tag: u32) -> Segment<u32> {
        Segment {
            a: DVec2::new(a.0, a.1),
            b: DVec2::new(b.0, b.1),
            tag,
        }
    }

    fn square(tag: u32, lo: f64, hi: f64) -> Vec<Segment<u32>> {
        vec![
            seg((lo, lo), (hi, lo), tag),
            seg((hi, lo), (hi, hi), tag),
            seg((hi, hi), (lo, hi), tag),
            seg((lo, hi), (lo, lo), tag),
        ]
    }

    #[test]
    fn grid_of_lines_makes_cells() {
        // A square cut by 3 vertical and 3 horizontal lines: 16 cells.
        let mut s = square(0, 0.0, 4.0);
        for k in 1..4 {
            s.push(seg((k as f64, 0.0), (k as f64, 4.0), 1));
            s.push(seg((0.0, k as f64), (4.0, k as f64), 2));
        }
        let arr = Arrangement::build(s, 1e-9);
        assert_eq!(arr.faces.len(), 16);
        assert!(arr.faces.iter().all(|f| (f.area - 1.0).abs() < 1e-12));
        // Euler: V - E + F = 1 + components (F counts the unbounded face).
        assert_eq!(
            arr.nodes.len() as i64 - arr.edges.len() as i64 + arr.faces.len() as i64 + 1,
            2
        );
    }

    #[test]
    fn holes_and_overlaps() {
        let mut s = square(0, 0.0, 10.0);
        s.extend(square(1, 4.0, 6.0));
        // The same inner square again, split differently: overlapping collinear pieces.
        s.push(seg((4.0, 4.0), (5.0, 4.0), 2));
        let arr = Arrangement::build(s, 1e-9);
        assert_eq!(arr.faces.len(), 2);
        let outer = arr.faces.iter().find(|f| !f.holes.is_empty()).unwrap();
        assert!((outer.area - 96.0).abs() < 1e-9);
        let shared = arr.edges.iter().find(|e| e.tags.contains(&2)).unwrap();
        assert!(
            shared.tags.contains(&1),
            "overlapping pieces are one edge with both tags"
        );
        let inner = arr.faces.iter().position(|f| f.holes.is_empty()).unwrap();
        let p = arr.interior_point(inner);
        assert!(arr.face_contains(inner, p) && p.x > 4.0 && p.x < 6.0);
    }

    #[test]
    fn concurrent_lines_meet_in_one_node() {
        // Many lines through one point, slightly perturbed: one node at the centre.
        let mut s = square(0, -1.0, 1.0);
        for k in 0..40 {
            let a = std::f64::consts::PI * k as f64 / 40.0;
            let (c, sn) = (a.cos(), a.sin());
            let eps = 1e-13 * (k as f64 - 20.0);
            s.push(seg(
                (-2.0 * c + eps, -2.0 * sn),
                (2.0 * c, 2.0 * sn + eps),
                k + 1,
            ));
        }
        let arr = Arrangement::build(s, 1e-10);
        let centre = arr
            .nodes
            .iter()
            .enumerate()
            .filter(|(_, p)| p.length() < 1e-9)
            .count();
        let area: f64 = arr.faces.iter().map(|f| f.area).sum();
        assert!((area - 4.0).abs() < 1e-9, "coverage {area}");
        assert!(centre >= 1);
        // 80 sectors around the centre; the spokes' ends outside the square dangle.
        assert_eq!(arr.faces.len(), 80);
    }

    #[test]
    fn removing_an_edge_merges_faces() {
        let mut s = square(0, 0.0, 1.0);
        s.push(seg((0.0, 0.0), (1.0, 1.0), 1));
        let mut arr = Arrangement::build(s, 1e-9);
        let witness = arr.remove_edges(|e| e.tags.contains(&1));
        assert_eq!(arr.faces.len(), 1);
        assert_eq!(witness.len(), 1);
        assert!((arr.faces[0].area - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_tiny_face_of_nearly_concurrent_chords_is_kept() {
        // Three chords through (0.1, 0.1), off by up to 1e-9 (merge 1e-10),
        // bound a triangle of area 4e-19: its shoelace sum about the origin
        // lost its sign to cancellation, and it was taken for a hole of no
        // face, leaving edges inside the square with a face on one side only.
        let mut s = square(0, 0.0, 1.0);
        s.push(seg((0.0, 0.100000001), (1.0, 0.1), 1));
        s.push(seg(
            (0.08847673750768396, -2.946831745827453e-12),
            (0.20370936266100034, 1.0),
            2,
        ));
        s.push(seg(
            (0.11756747818752468, -3.756262000862588e-11),
            (-1.3877787807814457e-17, 0.6692336584421298),
            3,
        ));
        let arr = Arrangement::build(s, 1e-10);
        assert_eq!(arr.faces.len(), 7);
        assert!(arr.faces.iter().any(|f| f.area < 1e-18));
        for e in &arr.edges {
            if !e.tags.contains(&0) {
                assert!(e.faces.iter().all(Option::is_some), "{e:?}");
            }
        }
        let area: f64 = arr.faces.iter().map(|f| f.area).sum();
        assert!((area - 1.0).abs() < 1e-9, "area {area}");
    }

    mod properties {
        use super::*;
        use proptest::prelude::*;

        /// A random segment in the unit square: free, beside an earlier one
        /// (or a side of the square), or a chord through a common centre,
        /// the last two off by tiny amounts at their ends (so that they may
        /// leave the square by as much).
        #[derive(Clone, Debug)]
        enum Piece {
            Free(DVec2, DVec2),
            Beside { of: usize, t: [f64; 2], e: [f64; 2] },
            Through { angle: f64, e: f64 },
        }

        /// A signed length in `1e-13..1e-9`, log-uniform.
        fn tiny() -> impl Strategy<Value = f64> {
            (-13.0f64..-9.0, any::<bool>()).prop_map(|(x, s)| {
                if s {
                    10f64.powf(x)
                } else {
                    -(10f64.powf(x))
                }
            })
        }

        fn point() -> impl Strategy<Value = DVec2> {
            (0.0f64..=1.0, 0.0f64..=1.0).prop_map(|(x, y)| DVec2::new(x, y))
        }

        /// A parameter along a segment: often exactly an end (a shared endpoint).
        fn param() -> impl Strategy<Value = f64> {
            prop_oneof![Just(0.0), Just(1.0), 0.0f64..1.0]
        }

        fn piece() -> impl Strategy<Value = Piece> {
            prop_oneof![
                (point(), point()).prop_map(|(a, b)| Piece::Free(a, b)),
                (0usize..64, param(), param(), tiny(), tiny()).prop_map(|(of, t0, t1, e0, e1)| {
                    Piece::Beside {
                        of,
                        t: [t0, t1],
                        e: [e0, e1],
                    }
                }),
                (0.0f64..std::f64::consts::PI, tiny())
                    .prop_map(|(angle, e)| Piece::Through { angle, e }),
            ]
        }

        /// The unit square (tag 0) and the pieces (tags from 1), in order.
        fn segments(pieces: &[Piece], centre: DVec2) -> Vec<Segment<u32>> {
            let mut s = square(0, 0.0, 1.0);
            for (k, piece) in pieces.iter().enumerate() {
                let (a, b) = match *piece {
                    Piece::Free(a, b) => (a, b),
                    Piece::Beside { of, t, e } => {
                        let base = &s[of % s.len()];
                        let d = base.b - base.a;
                        let n = d.perp().normalize_or_zero();
                        let at = |t: f64, e: f64| base.a + d * t + n * e;
                        (at(t[0], e[0]), at(t[1], e[1]))
                    }
                    Piece::Through { angle, e } => {
                        // The chord of the square through the centre.
                        let u = DVec2::new(angle.cos(), angle.sin());
                        let reach = |c: f64, u: f64| {
                            if u > 0.0 {
                                (1.0 - c) / u
                            } else if u < 0.0 {
                                -c / u
                            } else {
                                f64::INFINITY
                            }
                        };
                        let ahead = reach(centre.x, u.x).min(reach(centre.y, u.y));
                        let back = reach(centre.x, -u.x).min(reach(centre.y, -u.y));
                        (centre - back * u + u.perp() * e, centre + ahead * u)
                    }
                };
                s.push(seg((a.x, a.y), (b.x, b.y), k as u32 + 1));
            }
            s
        }

        proptest! {
            // A fixed seed: the suite must give the same verdict on every run
            // (`PROPTEST_RNG_SEED` or a longer run explores further).
            #![proptest_config(ProptestConfig {
                cases: 512,
                rng_seed: proptest::test_runner::RngSeed::Fixed(20261216),
                ..ProptestConfig::default()
            })]

            #[test]
            fn faces_tile_the_square(
                pieces in prop::collection::vec(piece(), 1..24),
                cx in 0.1f64..0.9,
                cy in 0.1f64..0.9,
            ) {
                let arr = Arrangement::build(segments(&pieces, DVec2::new(cx, cy)), 1e-10);
                // Face areas sum to the square's (nodes move by at most the
                // merge distance, a few times around the boundary).
                let area: f64 = arr.faces.iter().map(|f| f.area).sum();
                prop_assert!((area - 1.0).abs() <= 1e-8, "area {}", area);
                prop_assert!(arr.faces.iter().all(|f| f.area > 0.0));
                // Every edge inside the square has a face on both sides (no
                // face lost); edges on or outside it have at most one.
                for e in &arr.edges {
                    let (p, q) = (arr.nodes[e.nodes[0] as usize], arr.nodes[e.nodes[1] as usize]);
                    let m = 0.5 * (p + q);
                    let margin = 1e-6;
                    let inside = m.cmpgt(DVec2::splat(margin)).all()
                        && m.cmplt(DVec2::splat(1.0 - margin)).all();
                    if inside {
                        prop_assert!(
                            e.faces[0].is_some() && e.faces[1].is_some(),
                            "edge {:?} at {} has faces {:?}", e.nodes, m, e.faces
                        );
                    }
                }
            }
        }
    }
}
