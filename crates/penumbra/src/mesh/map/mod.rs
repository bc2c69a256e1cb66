//! The mesh of a receiver as a planar map (paper Sec. II-B): nodes with
//! ids, edges that know their two faces, their events and their
//! discontinuity order, and faces as cycles of half-edges (holes included),
//! each with the backprojection structure it keeps constant. Every later
//! stage (the study, export, interpolants) walks this map; one function,
//! [`ReceiverMesh::face_irradiance`], evaluates a face anywhere.
//!
//! ```
//! use penumbra::{mesh, scene::builtin};
//! let scene = builtin::load("simple-desk", 4).unwrap();
//! let m = mesh::mesh_receiver(&scene, 0);
//! // Every side of every face cycle has that face on its left.
//! for (f, face) in m.faces.iter().enumerate() {
//!     for h in face.outer.iter().chain(face.holes.iter().flatten()) {
//!         assert_eq!(h.face(&m.edges), Some(f as u32));
//!     }
//! }
//! ```

//!
//! The map's types are here; how it is assembled from an arrangement is in
//! `assembly`, point location in `location`, the evaluation of a face in
//! `evaluation`, and its singular vertices in `singular`.

mod assembly;
mod evaluation;
mod location;
mod singular;

use glam::DVec2;
use serde::Serialize;

use crate::backprojection::{BackprojectionType, FaceClass, Structure};
use crate::events::{Event, EventCounts, Receiver};
use crate::geometry::polygon2d::{distance_to_boundary, project_on_segment, winding_number};

pub(crate) use assembly::compact_nodes;
pub(super) use assembly::{planar_map, FaceData};
pub(crate) use location::containment_rings;
pub(super) use location::{face_index, FaceIndex};

/// A face of a receiver's mesh.
#[derive(Clone, Debug)]
pub struct MeshFace {
    /// Outer boundary: a counter-clockwise cycle of half-edges, the face on
    /// the left of each.
    pub outer: Vec<HalfEdge>,
    /// Holes: clockwise cycles of half-edges, the face on the left of each.
    pub holes: Vec<Vec<HalfEdge>>,
    /// Area.
    pub area: f64,
    /// The backprojection structure, constant over the face.
    pub structure: Structure,
    /// Umbra, penumbra or light.
    pub class: FaceClass,
    /// Shape of a penumbral backprojection.
    pub backprojection_type: Option<BackprojectionType>,
    /// A point well inside the face.
    pub sample: DVec2,
    /// The exact faces a merged face is made of (mesh reduction, paper
    /// Sec. V-B.1: "it is necessary to maintain the backprojection
    /// information, together with the geometry of the deleted faces"),
    /// the surviving one included; empty for a face of the exact mesh. A
    /// point of a merged face is evaluated by the part containing it, so
    /// that evaluation stays exact on a reduced mesh.
    pub parts: Vec<FacePart>,
}

/// One exact face inside a merged face ([`MeshFace::parts`]): its geometry
/// and everything its evaluation needs.
#[derive(Clone, Debug)]
pub struct FacePart {
    /// Its rings as points: the counter-clockwise outer boundary first, then
    /// the clockwise holes (straight-through nodes left out, as in point
    /// location).
    pub rings: Vec<Vec<DVec2>>,
    /// The backprojection structure, constant over the part.
    pub structure: Structure,
    /// Umbra, penumbra or light.
    pub class: FaceClass,
    /// Shape of a penumbral backprojection.
    pub backprojection_type: Option<BackprojectionType>,
    /// Area.
    pub area: f64,
    /// A point well inside the part.
    pub sample: DVec2,
    /// Bounding box of the outer ring (lower and upper corners), to reject
    /// parts cheaply in [`ReceiverMesh::part_at`].
    pub bounds: (DVec2, DVec2),
}

impl FacePart {
    /// Whether `p` is inside the part (inside its outer ring, outside its holes).
    pub fn contains(&self, p: DVec2) -> bool {
        let (lo, hi) = self.bounds;
        p.cmpge(lo).all()
            && p.cmple(hi).all()
            && winding_number(&self.rings[0], p) != 0
            && self.rings[1..].iter().all(|h| winding_number(h, p) == 0)
    }

    /// Distance from `p` to the part's boundary, zero inside.
    pub fn distance(&self, p: DVec2) -> f64 {
        if self.contains(p) {
            return 0.0;
        }
        self.rings
            .iter()
            .map(|r| distance_to_boundary(r, p))
            .fold(f64::INFINITY, f64::min)
    }
}

/// An edge of a receiver's mesh.
#[derive(Clone, Debug)]
pub struct MeshEdge {
    /// End nodes.
    pub nodes: [u32; 2],
    /// The events whose traces cover it.
    pub events: Vec<Event>,
    /// Discontinuity order (0, 1, 2; the smallest of its events'), `None` on
    /// the receiver's boundary or the light's plane.
    pub order: Option<u8>,
    /// Faces on its left and right, going from `nodes[0]` to `nodes[1]`
    /// (`None`: outside the receiver).
    pub faces: [Option<u32>; 2],
}

/// The mesh of one receiver.
#[derive(Clone, Debug)]
pub struct ReceiverMesh {
    /// The receiver.
    pub receiver: Receiver,
    /// Node positions (receiver frame).
    pub nodes: Vec<DVec2>,
    /// Edges.
    pub edges: Vec<MeshEdge>,
    /// Faces.
    pub faces: Vec<MeshFace>,
    /// Events considered for this receiver.
    pub counts: EventCounts,
    /// Faces of the arrangement before merging equal structures.
    pub arrangement_faces: usize,
    /// Spatial index of the faces, for point location.
    pub(super) index: FaceIndex,
}

/// One side of a mesh edge: the edge walked from `nodes[0]` to `nodes[1]`
/// (`forward`) or back; the face on its left is `faces[0]` or `faces[1]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct HalfEdge {
    /// The edge (index into [`ReceiverMesh::edges`]).
    pub edge: u32,
    /// Whether it is walked from `nodes[0]` to `nodes[1]`.
    pub forward: bool,
}

impl HalfEdge {
    /// The node it starts from.
    pub fn origin(self, edges: &[MeshEdge]) -> u32 {
        edges[self.edge as usize].nodes[usize::from(!self.forward)]
    }
    /// The node it ends at.
    pub fn destination(self, edges: &[MeshEdge]) -> u32 {
        edges[self.edge as usize].nodes[usize::from(self.forward)]
    }
    /// The face on its left.
    pub fn face(self, edges: &[MeshEdge]) -> Option<u32> {
        edges[self.edge as usize].faces[usize::from(!self.forward)]
    }
    /// The other side of the same edge.
    pub fn twin(self) -> HalfEdge {
        HalfEdge {
            edge: self.edge,
            forward: !self.forward,
        }
    }
}

impl ReceiverMesh {
    /// The mesh of a receiver that could not be meshed: no faces.
    pub(super) fn empty(receiver: Receiver) -> ReceiverMesh {
        ReceiverMesh {
            receiver,
            nodes: Vec::new(),
            edges: Vec::new(),
            faces: Vec::new(),
            counts: EventCounts::default(),
            arrangement_faces: 0,
            index: FaceIndex::default(),
        }
    }

    /// This receiver's mesh with other nodes, edges and faces (a reduced
    /// mesh), its point location rebuilt for them.
    pub(crate) fn with_map(
        &self,
        nodes: Vec<DVec2>,
        edges: Vec<MeshEdge>,
        faces: Vec<MeshFace>,
    ) -> ReceiverMesh {
        ReceiverMesh {
            receiver: self.receiver.clone(),
            index: face_index(&nodes, &edges, &faces),
            nodes,
            edges,
            faces,
            counts: self.counts.clone(),
            arrangement_faces: self.arrangement_faces,
        }
    }

    /// The points of a cycle of half-edges, in order (the origin of each).
    pub fn ring(&self, cycle: &[HalfEdge]) -> Vec<DVec2> {
        cycle
            .iter()
            .map(|h| self.nodes[h.origin(&self.edges) as usize])
            .collect()
    }

    /// The rings of face `f` as points: its outer boundary first, then its holes.
    pub fn face_rings(&self, f: usize) -> Vec<Vec<DVec2>> {
        let face = &self.faces[f];
        std::iter::once(&face.outer)
            .chain(&face.holes)
            .map(|c| self.ring(c))
            .collect()
    }

    /// Distance from `p` to the nearest mesh edge.
    pub fn distance_to_edges(&self, p: DVec2) -> f64 {
        self.edges
            .iter()
            .map(|e| {
                project_on_segment(
                    p,
                    self.nodes[e.nodes[0] as usize],
                    self.nodes[e.nodes[1] as usize],
                )
                .1
            })
            .fold(f64::INFINITY, f64::min)
    }
}
