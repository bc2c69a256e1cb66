//! Planar arrangement of tagged segments: nodes, edges, faces with holes.
//!
//! The discontinuity mesh of a receiver is the arrangement of the traces of
//! visual events and the receiver's boundary (`docs/ARCHITECTURE.md`, *The mesh*). Segments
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
//! (`docs/ARCHITECTURE.md`, *Crates*); no maintained crate offers a robust 2D arrangement with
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

use crate::geometry::box_index::{bounding_box, BoxIndex};
use crate::geometry::polygon2d::{orient, signed_area, winding_number};
use crate::geometry::predicates::angular_cmp;
use crate::geometry::tolerance::HOLE_PROBE;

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

impl<T: Clone + PartialEq + Send + Sync> Arrangement<T> {
    /// Build the arrangement of `segments`; points closer than `merge` are
    /// one node. The same as one [`Builder::insert`] of them all.
    pub fn build(segments: Vec<Segment<T>>, merge: f64) -> Arrangement<T> {
        let (lo, hi) = bounding_box(
            segments
                .iter()
                .filter(|s| s.a.is_finite() && s.b.is_finite())
                .flat_map(|s| [s.a, s.b]),
        );
        let mut builder = Builder::new(lo, hi, merge, segments.len());
        builder.insert(segments);
        builder.arrangement()
    }

    /// The arrangement of snapped nodes and unique edges (faces traced).
    pub(crate) fn from_edges(nodes: Vec<DVec2>, edges: Vec<Edge<T>>) -> Arrangement<T> {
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
        // Outgoing half-edges around every node, counter-clockwise by angle,
        // in one array (node `v`'s from `start[v]` to `start[v + 1]`).
        let mut start = vec![0usize; self.nodes.len() + 1];
        for e in &self.edges {
            start[e.nodes[0] as usize + 1] += 1;
            start[e.nodes[1] as usize + 1] += 1;
        }
        for v in 0..self.nodes.len() {
            start[v + 1] += start[v];
        }
        let mut around = vec![0usize; n_half];
        let mut fill = start.clone();
        for h in 0..n_half {
            let v = origin(h, &self.edges) as usize;
            around[fill[v]] = h;
            fill[v] += 1;
        }
        {
            let (edges, nodes) = (&self.edges, &self.nodes);
            let mut lists: Vec<(usize, &mut [usize])> = Vec::with_capacity(nodes.len());
            let mut rest: &mut [usize] = &mut around;
            for v in 0..nodes.len() {
                let (list, tail) = rest.split_at_mut(start[v + 1] - start[v]);
                lists.push((v, list));
                rest = tail;
            }
            lists.par_iter_mut().for_each(|(v, list)| {
                let head = |h: usize| nodes[dest(h, edges) as usize];
                list.sort_by(|&a, &b| angular_cmp(nodes[*v], head(a), head(b)));
            });
        }
        let mut position = vec![0usize; n_half];
        for (k, &h) in around.iter().enumerate() {
            position[h] = k;
        }
        // next(h): at h's destination, the outgoing half-edge just clockwise of twin(h).
        let next = |h: usize| {
            let twin = h ^ 1;
            let v = origin(twin, &self.edges) as usize;
            let k = position[twin];
            if k == start[v] {
                around[start[v + 1] - 1]
            } else {
                around[k - 1]
            }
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
                let (lo, hi) = bounding_box(p.iter().copied());
                (c, p, lo, hi)
            })
            .collect();
        let holes: Vec<usize> = (0..cycles.len()).filter(|&c| areas[c] <= 0.0).collect();
        let index = BoxIndex::new(&outers.iter().map(|o| (o.2, o.3)).collect::<Vec<_>>());
        let containers: Vec<Option<usize>> = holes
            .par_iter()
            .map(|&c| {
                // A point just left of the hole cycle's first edge lies in the containing face.
                let probe = hole_probe(&poly(&cycles[c]));
                index
                    .candidates(probe)
                    .iter()
                    .map(|&o| &outers[o as usize])
                    .filter(|(oc, p, lo, hi)| {
                        *oc != c
                            && probe.cmpge(*lo).all()
                            && probe.cmple(*hi).all()
                            && winding_number(p, probe) != 0
                    })
                    .min_by(|a, b| areas[a.0].total_cmp(&areas[b.0]).then(a.0.cmp(&b.0)))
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

mod builder;
mod clusters;
mod grid;
#[cfg(test)]
mod tests;

pub use self::builder::Builder;
