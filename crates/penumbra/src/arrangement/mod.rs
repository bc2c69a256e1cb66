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

use crate::geometry::box_index::bounding_box;
use crate::geometry::polygon2d::winding_number;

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

/// The tags of one edge.
pub type Tags<T> = smallvec::SmallVec<[T; 2]>;

/// The nodes of one cell of a spatial hash (most cells hold one or two:
/// inline, so a million cells make no million allocations).
type CellNodes = smallvec::SmallVec<[u32; 2]>;

/// An edge of the arrangement between two distinct nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct Edge<T> {
    /// End nodes, smaller id first.
    pub nodes: [u32; 2],
    /// Tags of every input segment covering this edge (inline up to two:
    /// an arrangement holds millions of edges, most with one or two tags).
    pub tags: Tags<T>,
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

    /// Trace the faces of the current edges (replacing any previous faces):
    /// the boundary cycles of half-edges (each turning at every node to the
    /// next edge clockwise), positive ones bounding faces, the others holes
    /// of the smallest face containing them.
    fn trace_faces(&mut self) {
        let rotation = faces::Rotation::new(&self.nodes, &self.edges);
        let (cycles, cycle_of) = rotation.cycles();
        let (faces, face_of_cycle) = faces::faces_of_cycles(&self.nodes, &self.edges, &cycles);
        for (h, &c) in cycle_of.iter().enumerate() {
            self.edges[h / 2].faces[h % 2] = face_of_cycle[c as usize];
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

mod builder;
mod clusters;
mod faces;
mod grid;
#[cfg(test)]
mod tests;

pub use self::builder::Builder;
