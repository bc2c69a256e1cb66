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

use glam::DVec2;
use serde::Serialize;

use crate::arrangement::Arrangement;
use crate::backprojection::{BackprojectionType, FaceClass, Structure};
use crate::events::{Event, EventCounts, Receiver};
use crate::geometry::box_index::{bounding_box, BoxIndex};
use crate::geometry::polygon2d::{distance_to_boundary, project_on_segment, winding_number};
use crate::geometry::predicates::straight_through;
use crate::irradiance::{
    self,
    real::{Dual3, Real},
};
use crate::scene::Scene;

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

/// Point location among a receiver's faces: a grid over their bounding
/// boxes, and their rings as points.
#[derive(Clone, Debug, Default)]
pub(super) struct FaceIndex {
    /// The faces' rings as points (outer first), for the containment test
    /// of point location: walking half-edges costs two indirections a side,
    /// and images locate millions of points. Empty in a pass's index.
    rings: Vec<Vec<Vec<DVec2>>>,
    boxes: BoxIndex,
}

impl FaceIndex {
    /// The index of faces with bounding boxes `boxes`.
    pub(super) fn from_boxes(boxes: &[(DVec2, DVec2)]) -> FaceIndex {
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
    pub(super) fn candidates(&self, p: DVec2) -> &[u32] {
        self.boxes.candidates(p)
    }
}

/// What a face of the merged arrangement becomes in the mesh.
pub(super) struct FaceData {
    pub(super) structure: Structure,
    pub(super) class: FaceClass,
    pub(super) backprojection_type: Option<BackprojectionType>,
    pub(super) sample: DVec2,
}

/// The planar map of a receiver from its arrangement after equal
/// structures were merged: `data[f]` for every arrangement face in the
/// receiver (`None` outside it), `order` the discontinuity order of an
/// event. Collinear edges meeting at a node of degree two are joined, nodes
/// no edge uses dropped, and every face's cycles rewritten as half-edges of
/// the joined edges.
pub(super) fn planar_map(
    arr: &Arrangement<Event>,
    data: Vec<Option<FaceData>>,
    order: impl Fn(&Event) -> Option<u8>,
) -> (Vec<DVec2>, Vec<MeshEdge>, Vec<MeshFace>) {
    let mut face_index = vec![None; arr.faces.len()];
    let mut faces: Vec<(usize, FaceData)> = Vec::new();
    for (f, d) in data.into_iter().enumerate() {
        if let Some(d) = d {
            face_index[f] = Some(faces.len() as u32);
            faces.push((f, d));
        }
    }
    let edges: Vec<MeshEdge> = arr
        .edges
        .iter()
        .map(|e| MeshEdge {
            nodes: e.nodes,
            order: e.tags.iter().filter_map(&order).min(),
            events: e.tags.clone(),
            faces: e.faces.map(|f| f.and_then(|f| face_index[f as usize])),
        })
        .collect();
    let (edges, became) = merge_collinear_edges(&arr.nodes, edges, |_, _| true);
    let old_nodes: Vec<[u32; 2]> = edges.iter().map(|e| e.nodes).collect();
    let (nodes, edges) = compact_nodes(&arr.nodes, edges);
    let edge_of: rustc_hash::FxHashMap<[u32; 2], u32> = arr
        .edges
        .iter()
        .enumerate()
        .map(|(k, e)| (e.nodes, k as u32))
        .collect();
    // A piece a -> b of the arrangement walks its (straight) joined edge
    // forwards when it points the same way.
    let half_edge = |a: u32, b: u32| -> HalfEdge {
        let edge = became[edge_of[&[a.min(b), a.max(b)]] as usize];
        let [s, t] = old_nodes[edge as usize];
        let along = arr.nodes[t as usize] - arr.nodes[s as usize];
        let piece = arr.nodes[b as usize] - arr.nodes[a as usize];
        HalfEdge {
            edge,
            forward: along.dot(piece) > 0.0,
        }
    };
    let cycle = |ring: &[u32]| -> Vec<HalfEdge> {
        let n = ring.len();
        closed_cycle(
            (0..n)
                .map(|k| half_edge(ring[k], ring[(k + 1) % n]))
                .collect(),
        )
    };
    let faces = faces
        .into_iter()
        .map(|(f, d)| {
            let face = &arr.faces[f];
            MeshFace {
                outer: cycle(&face.outer),
                holes: face.holes.iter().map(|h| cycle(h)).collect(),
                area: face.area,
                structure: d.structure,
                class: d.class,
                backprojection_type: d.backprojection_type,
                sample: d.sample,
                parts: Vec::new(),
            }
        })
        .collect();
    (nodes, edges, faces)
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

/// A cycle of half-edges with the repeats of joined edges taken out: pieces
/// of one edge in a row become that edge once, also across the cycle's start.
pub(crate) fn closed_cycle(mut cycle: Vec<HalfEdge>) -> Vec<HalfEdge> {
    cycle.dedup();
    while cycle.len() > 1 && cycle.first() == cycle.last() {
        cycle.pop();
    }
    cycle
}

/// The index of a mesh's faces, from the bounding boxes of their outer cycles.
pub(super) fn face_index(nodes: &[DVec2], edges: &[MeshEdge], faces: &[MeshFace]) -> FaceIndex {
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

/// Join edges meeting at a node of degree two when they are collinear and
/// separate the same faces: split points of traces that were merged away.
/// `joinable` may refuse a pair besides. Returns the edges left and, for
/// every input edge, the one it became part of.
pub(crate) fn merge_collinear_edges(
    nodes: &[DVec2],
    mut edges: Vec<MeshEdge>,
    joinable: impl Fn(&MeshEdge, &MeshEdge) -> bool,
) -> (Vec<MeshEdge>, Vec<u32>) {
    let mut merged_into: Vec<u32> = (0..edges.len() as u32).collect();
    let mut incident: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
    for (k, e) in edges.iter().enumerate() {
        incident[e.nodes[0] as usize].push(k);
        incident[e.nodes[1] as usize].push(k);
    }
    let mut alive = vec![true; edges.len()];
    for n in 0..nodes.len() {
        let live: Vec<usize> = incident[n].iter().copied().filter(|&k| alive[k]).collect();
        let [e1, e2] = live[..] else { continue };
        // Orient e1 into n and e2 out of n.
        let into = |e: &MeshEdge| {
            if e.nodes[1] as usize == n {
                (e.nodes[0], e.faces)
            } else {
                (e.nodes[1], [e.faces[1], e.faces[0]])
            }
        };
        let (a, faces_a) = into(&edges[e1]);
        let (b, faces_b_rev) = into(&edges[e2]);
        let faces_b = [faces_b_rev[1], faces_b_rev[0]];
        let (pa, pn, pb) = (nodes[a as usize], nodes[n], nodes[b as usize]);
        let collinear = straight_through(pa, pn, pb);
        let kinds = |e: &MeshEdge| e.events.iter().any(|ev| ev.kind() == "D0");
        // Keep nodes where the kind of discontinuity changes (a D0 contact
        // ending where an EV trace continues along the same line).
        if a == b
            || faces_a != faces_b
            || !collinear
            || kinds(&edges[e1]) != kinds(&edges[e2])
            || !joinable(&edges[e1], &edges[e2])
        {
            continue;
        }
        let mut events = edges[e1].events.clone();
        for ev in &edges[e2].events {
            if !events.contains(ev) {
                events.push(*ev);
            }
        }
        let order = edges[e1].order.into_iter().chain(edges[e2].order).min();
        edges[e1] = MeshEdge {
            nodes: [a, b],
            events,
            faces: faces_a,
            order,
        };
        alive[e2] = false;
        merged_into[e2] = e1 as u32;
        incident[b as usize].retain(|&k| k != e2);
        incident[b as usize].push(e1);
    }
    // Follow the merges to the surviving edge, then number the survivors.
    let mut new_id = vec![u32::MAX; edges.len()];
    let mut kept = Vec::new();
    for (k, (e, keep)) in edges.into_iter().zip(&alive).enumerate() {
        if *keep {
            new_id[k] = kept.len() as u32;
            kept.push(e);
        }
    }
    let became = (0..merged_into.len())
        .map(|mut k| {
            while merged_into[k] as usize != k {
                k = merged_into[k] as usize;
            }
            new_id[k]
        })
        .collect();
    (kept, became)
}

/// Keep only the nodes some edge uses, renumbered in order.
pub(crate) fn compact_nodes(
    nodes: &[DVec2],
    mut edges: Vec<MeshEdge>,
) -> (Vec<DVec2>, Vec<MeshEdge>) {
    let mut new_id = vec![u32::MAX; nodes.len()];
    let mut kept = Vec::new();
    for e in &mut edges {
        for n in &mut e.nodes {
            if new_id[*n as usize] == u32::MAX {
                new_id[*n as usize] = kept.len() as u32;
                kept.push(nodes[*n as usize]);
            }
            *n = new_id[*n as usize];
        }
    }
    (kept, edges)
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

    /// Irradiance at local point `p` of face `f` from the face's
    /// backprojection structure alone, without any visibility query (paper
    /// Sec. II-B): with `T = f64` the value, with [`Dual3`] the value and its
    /// gradient with respect to the point (Sec. II-A). The one evaluation of a
    /// face that every stage uses; `p` need not lie in the face (the labels
    /// are placed for it all the same), which is how limits at the boundary
    /// are taken from one side. A merged face of a reduced mesh is
    /// evaluated by its part at `p` ([`ReceiverMesh::part_at`]).
    ///
    /// ```
    /// use penumbra::{irradiance::real::Dual3, mesh, scene::builtin};
    /// let scene = builtin::load("cornell-box", 0).unwrap();
    /// let floor = mesh::mesh_receiver(&scene, 0);
    /// let f = 0;
    /// let p = floor.faces[f].sample;
    /// let e: f64 = floor.face_irradiance(&scene, f, p);
    /// let g: Dual3 = floor.face_irradiance(&scene, f, p);
    /// assert!((e - g.v).abs() <= 1e-12 * e.abs().max(1e-300));
    /// ```
    pub fn face_irradiance<T: Real>(&self, scene: &Scene, f: usize, p: DVec2) -> T {
        let Some(source) = &self.receiver.source else {
            return T::constant(0.0);
        };
        let q = self.receiver.query(p);
        irradiance::from_structure(
            scene,
            source,
            self.structure_at(f, p),
            &T::point(q.point),
            q.normal,
        )
    }

    /// Irradiance and gradient at local point `p` from the backprojection of its
    /// face alone (no visibility query); `None` off the receiver.
    pub fn irradiance(&self, scene: &Scene, p: DVec2) -> Option<(f64, glam::DVec3)> {
        let e: Dual3 = self.face_irradiance(scene, self.locate(p)?, p);
        Some((e.v, e.d))
    }

    /// The backprojection instance of face `f` at local point `p`: the face's
    /// labels placed for that point (no visibility query).
    pub fn face_instance(
        &self,
        scene: &Scene,
        f: usize,
        p: DVec2,
    ) -> crate::backprojection::Instance {
        use crate::backprojection::{evaluate, Instance, Loop};
        let (structure, class) = match self.part_at(f, p) {
            Some(part) => (&part.structure, part.class),
            None => (&self.faces[f].structure, self.faces[f].class),
        };
        let point = self.receiver.frame.to_world(p);
        let loops = match &self.receiver.source {
            Some(source) => structure
                .iter()
                .map(|labels| Loop {
                    labels: labels.clone(),
                    positions: labels
                        .iter()
                        .map(|l| evaluate::position(scene, source, point, l))
                        .collect(),
                })
                .collect(),
            None => Vec::new(),
        };
        Instance {
            loops,
            class,
            degenerate: false,
            carriers: Vec::new(),
        }
    }

    /// Irradiance, gradient and instance at local point `p` from its face
    /// (no visibility query); `None` off the receiver.
    pub fn point_irradiance(&self, scene: &Scene, p: DVec2) -> Option<irradiance::PointIrradiance> {
        let f = self.locate(p)?;
        let e: Dual3 = self.face_irradiance(scene, f, p);
        Some(irradiance::PointIrradiance {
            irradiance: e.v,
            gradient: e.d,
            instance: self.face_instance(scene, f, p),
        })
    }

    /// The query's point in this mesh's frame, if the query looks at the
    /// side this mesh is of.
    pub fn facing(&self, q: &crate::backprojection::Query) -> Option<DVec2> {
        (q.receiver == Some(self.receiver.polygon)
            && self.receiver.plane.normal.dot(q.normal) > 0.0)
            .then(|| self.receiver.frame.to_local(q.point))
    }

    /// Irradiance only (the fast path for images).
    pub fn irradiance_value(&self, scene: &Scene, p: DVec2) -> Option<f64> {
        Some(self.face_irradiance(scene, self.locate(p)?, p))
    }

    /// Singular vertices (Sec. III, Fig. 4): nodes on a D0 edge (where surfaces
    /// touch) around which umbra, penumbra and light faces meet, so that
    /// irradiance there is multi-valued (a limit depending on the direction).
    pub fn singular_vertices(&self) -> Vec<u32> {
        let mut classes: Vec<[bool; 3]> = vec![[false; 3]; self.nodes.len()];
        let mut contact = vec![false; self.nodes.len()];
        for e in &self.edges {
            let d0 = e.order == Some(0);
            for &n in &e.nodes {
                contact[n as usize] |= d0;
                for f in e.faces.iter().flatten() {
                    for class in self.classes_at(*f as usize, self.nodes[n as usize]) {
                        let k = match class {
                            FaceClass::Umbra => 0,
                            FaceClass::Penumbra => 1,
                            FaceClass::Light => 2,
                        };
                        classes[n as usize][k] = true;
                    }
                }
            }
        }
        (0..self.nodes.len() as u32)
            .filter(|&n| contact[n as usize] && classes[n as usize] == [true; 3])
            .collect()
    }

    /// The classes face `f` has at its node at `p`: its own, or for a merged
    /// face those of the parts whose boundary passes through `p` (its own if
    /// none does).
    fn classes_at(&self, f: usize, p: DVec2) -> Vec<FaceClass> {
        let face = &self.faces[f];
        // A part's rings leave out its straight-through nodes: `p` may lie
        // on a side as well as at a corner.
        let touches = |ring: &Vec<DVec2>| {
            (0..ring.len()).any(|k| {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                a == p || straight_through(a, p, b)
            })
        };
        let at: Vec<FaceClass> = face
            .parts
            .iter()
            .filter(|part| part.rings.iter().any(touches))
            .map(|part| part.class)
            .collect();
        if at.is_empty() {
            vec![face.class]
        } else {
            at
        }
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
