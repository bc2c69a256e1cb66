//! Point location on the planar map: the face containing a receiver point
//! (a grid of face bounding boxes, then winding numbers of the faces' rings),
//! and the exact part of a merged face that evaluates it (Sec. V-B.1).

use glam::DVec2;

use super::{FacePart, HalfEdge, MeshEdge, MeshFace, ReceiverMesh};
use crate::backprojection::Structure;
use crate::geometry::box_index::{bounding_box, BoxIndex};
use crate::geometry::polygon2d::winding_number;
use crate::geometry::predicates::straight_through;

/// Point location among a receiver's faces: a grid over their bounding
/// boxes, and their rings as points.
#[derive(Clone, Debug, Default)]
pub(in crate::mesh) struct FaceIndex {
    /// The faces' rings as points (outer first), for the containment test
    /// of point location: walking half-edges costs two indirections a side,
    /// and images locate millions of points. Empty in a pass's index.
    rings: Vec<Vec<Vec<DVec2>>>,
    boxes: BoxIndex,
}

impl FaceIndex {
    /// The index of faces with bounding boxes `boxes`.
    pub(in crate::mesh) fn from_boxes(boxes: &[(DVec2, DVec2)]) -> FaceIndex {
        FaceIndex {
            rings: Vec::new(),
            boxes: BoxIndex::new(boxes),
        }
    }

    /// Whether `p` is in face `f`, by the stored rings.
    fn contains(&self, f: usize, p: DVec2) -> bool {
        let rings = &self.rings[f];
        winding_number(&rings[0], p) != 0 && rings[1..].iter().all(|h| winding_number(h, p) == 0)
    }

    /// The faces whose bounding boxes contain `p`.
    pub(in crate::mesh) fn candidates(&self, p: DVec2) -> &[u32] {
        self.boxes.candidates(p)
    }
}

/// The rings of a face as points for containment tests (outer first, then
/// holes): point location and the parts of merged faces use the same ones,
/// so that both put a point in the same exact face.
pub(crate) fn containment_rings(
    nodes: &[DVec2],
    edges: &[MeshEdge],
    face: &MeshFace,
) -> Vec<Vec<DVec2>> {
    // Straight-angle nodes (where a contact edge continues an event's
    // trace) change no winding number: left out, the rings are shorter.
    let ring = |c: &Vec<HalfEdge>| -> Vec<DVec2> {
        let points: Vec<DVec2> = c.iter().map(|h| nodes[h.origin(edges) as usize]).collect();
        let n = points.len();
        let corners: Vec<DVec2> = (0..n)
            .filter(|&k| !straight_through(points[(k + n - 1) % n], points[k], points[(k + 1) % n]))
            .map(|k| points[k])
            .collect();
        if corners.len() >= 3 {
            corners
        } else {
            points
        }
    };
    std::iter::once(&face.outer)
        .chain(&face.holes)
        .map(ring)
        .collect()
}

/// The index of a mesh's faces, from the bounding boxes of their outer cycles.
pub(in crate::mesh) fn face_index(
    nodes: &[DVec2],
    edges: &[MeshEdge],
    faces: &[MeshFace],
) -> FaceIndex {
    let rings: Vec<Vec<Vec<DVec2>>> = faces
        .iter()
        .map(|f| containment_rings(nodes, edges, f))
        .collect();
    let boxes: Vec<(DVec2, DVec2)> = rings
        .iter()
        .map(|r| bounding_box(r[0].iter().copied()))
        .collect();
    let mut index = FaceIndex {
        rings,
        ..FaceIndex::from_boxes(&boxes)
    };
    // Faces with short rings first: a point in a big face (the lit rest of
    // the receiver, with its holes) is then found after cheap misses, not
    // every point after one expensive miss.
    let size: Vec<usize> = index
        .rings
        .iter()
        .map(|r| r.iter().map(Vec::len).sum())
        .collect();
    index.boxes.sort_cells_by_key(|f| (size[f as usize], f));
    index
}

impl ReceiverMesh {
    /// The part of merged face `f` that evaluates local point `p` (see
    /// [`MeshFace::parts`]), `None` for an unmerged face: the first part
    /// containing `p`, else the nearest one. Near a removed edge either side
    /// will do: only edges across which irradiance is continuous (order 1 or
    /// 2) are removed by reduction.
    ///
    /// ```
    /// use penumbra::{mesh, reduction, scene::builtin};
    /// let scene = builtin::load("simple-desk", 0).unwrap();
    /// let exact = mesh::mesh_receiver(&scene, 0);
    /// let (reduced, _) = reduction::reduce_receiver(&exact, 0.09);
    /// for face in &exact.faces {
    ///     // At an exact face's sample, its merged face is evaluated by it.
    ///     let g = reduced.locate(face.sample).unwrap();
    ///     assert_eq!(*reduced.structure_at(g, face.sample), face.structure);
    /// }
    /// ```
    pub fn part_at(&self, f: usize, p: DVec2) -> Option<&FacePart> {
        let parts = &self.faces[f].parts;
        if let Some(part) = parts.iter().find(|part| part.contains(p)) {
            return Some(part);
        }
        // The first of equally near parts, for a deterministic answer.
        let mut nearest: Option<(f64, &FacePart)> = None;
        for part in parts {
            let d = part.distance(p);
            if nearest.is_none_or(|(best, _)| d < best) {
                nearest = Some((d, part));
            }
        }
        nearest.map(|(_, part)| part)
    }

    /// The backprojection structure that evaluates local point `p` of face
    /// `f`: the face's own, or for a merged face its part's at `p`.
    pub fn structure_at(&self, f: usize, p: DVec2) -> &Structure {
        match self.part_at(f, p) {
            Some(part) => &part.structure,
            None => &self.faces[f].structure,
        }
    }

    /// The face containing local point `p` (receiver frame), if any, through
    /// the receiver's grid index.
    pub fn locate(&self, p: DVec2) -> Option<usize> {
        self.index
            .candidates(p)
            .iter()
            .map(|&f| f as usize)
            .find(|&f| self.index.contains(f, p))
    }

    /// Whether local point `p` is inside face `f` (inside its outer cycle,
    /// outside its holes).
    pub fn face_contains(&self, f: usize, p: DVec2) -> bool {
        let face = &self.faces[f];
        self.winding_number(&face.outer, p) != 0
            && face.holes.iter().all(|h| self.winding_number(h, p) == 0)
    }

    /// Winding number of a cycle of half-edges around `p` (exact orientation signs).
    fn winding_number(&self, cycle: &[HalfEdge], p: DVec2) -> i32 {
        cycle
            .iter()
            .map(|h| {
                let a = self.nodes[h.origin(&self.edges) as usize];
                let b = self.nodes[h.destination(&self.edges) as usize];
                crate::geometry::polygon2d::crossing(a, b, p)
            })
            .sum()
    }
}
