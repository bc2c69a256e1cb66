//! The discontinuity mesh of every receiver: its partition into faces of
//! constant backprojection structure (paper Sec. II-B; CONCEPTS.md section 4).
//!
//! Per receiver: the traces of the visual events ([`crate::events`]) and the
//! receiver's boundary are arranged ([`crate::arrangement`]); every face of the
//! arrangement gets the structure of the backprojection at an interior point;
//! edges between faces of equal structure (traces of occluded or non-critical
//! events) are removed, so adjacent faces always differ. Each remaining face
//! keeps its structure, from which irradiance and its gradient anywhere in it
//! follow without any visibility query ([`crate::irradiance::from_structure`]).
//!
//! **Which events.** Traced from the start: EV events with a source vertex
//! or a source edge (culled to the shaft and to silhouettes), face planes
//! that cut the source, contact (D0), intersection and source-plane traces.
//! The others (EV between a scene vertex and edge, EEE with a source edge or
//! three scene edges, parallel-edge planes) are *discovered*: every face's
//! structure names the events its boundary can meet, with its own features
//! and with the hidden edges whose projections reach the source
//! ([`crate::events::candidate_events`]); those are traced exactly and the
//! arrangement rebuilt until no new event turns up. Occluded parts of traces
//! need no separate trimming: they separate equal structures and are merged
//! away.

use rustc_hash::FxHashSet as HashSet;
use std::time::Instant;

use glam::DVec2;
use rand::SeedableRng;
use rayon::prelude::*;
use serde::Serialize;

use crate::arrangement::{Arrangement, Segment};
use crate::backprojection::{from_point, BackprojectionType, FaceClass, Instance, Structure};
use crate::events::{self, Event, EventCounts, Receiver};
use crate::geometry::polygon2d::{project_on_segment, winding_number};
use crate::geometry::predicates::straight_through;
use crate::geometry::tolerance::{
    ARRANGEMENT_MERGE, CLIP_BOX_PAD, COVERAGE_CHECK, TINY, VERIFY, VERIFY_PURITY,
};
use crate::irradiance;
use crate::scene::Scene;
use crate::topology::PolygonId;

/// A face of a receiver's mesh.
#[derive(Clone, Debug)]
pub struct MeshFace {
    /// Outer boundary (receiver frame), counter-clockwise.
    pub outer: Vec<DVec2>,
    /// Holes, clockwise.
    pub holes: Vec<Vec<DVec2>>,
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
    /// Faces on its two sides (`None`: outside the receiver).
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
    index: FaceIndex,
}

/// A uniform grid over the receiver: each cell lists the faces whose bounding
/// boxes overlap it.
#[derive(Clone, Debug, Default)]
struct FaceIndex {
    lo: DVec2,
    cell: DVec2,
    n: usize,
    cells: Vec<Vec<u32>>,
}

/// The bounding box of a ring of points.
fn ring_box(ring: impl IntoIterator<Item = DVec2>) -> (DVec2, DVec2) {
    ring.into_iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p), hi.max(p))
        })
}

impl FaceIndex {
    fn new(faces: &[MeshFace]) -> FaceIndex {
        let boxes: Vec<(DVec2, DVec2)> = faces
            .iter()
            .map(|f| ring_box(f.outer.iter().copied()))
            .collect();
        FaceIndex::from_boxes(&boxes)
    }

    /// The index of faces with bounding boxes `boxes`.
    fn from_boxes(boxes: &[(DVec2, DVec2)]) -> FaceIndex {
        let lo = boxes.iter().fold(DVec2::INFINITY, |a, b| a.min(b.0));
        let hi = boxes.iter().fold(DVec2::NEG_INFINITY, |a, b| a.max(b.1));
        let n = ((boxes.len() as f64).sqrt().ceil() as usize).clamp(1, 256);
        let cell = ((hi - lo) / n as f64).max(DVec2::splat(TINY));
        let mut index = FaceIndex {
            lo,
            cell,
            n,
            cells: vec![Vec::new(); n * n],
        };
        for (f, (a, b)) in boxes.iter().enumerate() {
            let (x0, y0) = index.cell_of(*a);
            let (x1, y1) = index.cell_of(*b);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    index.cells[y * n + x].push(f as u32);
                }
            }
        }
        index
    }
    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.lo) / self.cell;
        (
            (q.x.max(0.0) as usize).min(self.n - 1),
            (q.y.max(0.0) as usize).min(self.n - 1),
        )
    }
    fn candidates(&self, p: DVec2) -> &[u32] {
        if self.cells.is_empty() {
            return &[];
        }
        let (x, y) = self.cell_of(p);
        &self.cells[y * self.n + x]
    }
}

/// The meshes of all receivers with timings.
#[derive(Clone, Debug)]
pub struct SceneMesh {
    /// One mesh per polygon, in polygon order (empty for failed receivers).
    pub receivers: Vec<ReceiverMesh>,
    /// Receivers whose meshing met a numerical failure; every other receiver's
    /// mesh is complete.
    pub failures: Vec<MeshFailure>,
    /// Seconds spent building arrangements (`t_m`, Table VIII).
    pub t_mesh: f64,
    /// Seconds spent computing backprojections of faces (`t_bp`).
    pub t_backprojection: f64,
}

/// A numerical failure while meshing one receiver.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshFailure {
    /// The receiver polygon.
    pub polygon: PolygonId,
    /// The event being traced when it failed, if it was tracing one.
    pub event: Option<Event>,
    /// What went wrong.
    pub message: String,
}

impl std::fmt::Display for MeshFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "receiver polygon {}: ", self.polygon)?;
        if let Some(e) = &self.event {
            write!(
                f,
                "event {} {}: ",
                e.family(),
                serde_json::to_string(e).unwrap_or_default()
            )?;
        }
        write!(f, "{}", self.message)
    }
}

/// Polygon whose meshing fails on purpose (`PENUMBRA_FAULT_RECEIVER`), so
/// that the reporting of numerical failures can be tested end to end.
fn injected_fault() -> Option<PolygonId> {
    static FAULT: std::sync::OnceLock<Option<PolygonId>> = std::sync::OnceLock::new();
    *FAULT.get_or_init(|| {
        std::env::var("PENUMBRA_FAULT_RECEIVER")
            .ok()
            .and_then(|v| v.parse().ok())
    })
}

/// Whether every source label of a structure indexes a vertex of an effective
/// source with `n` vertices (the one per receiver that its faces are evaluated with).
fn fits_source(structure: &Structure, n: usize) -> bool {
    use crate::backprojection::Label;
    structure.iter().flatten().all(|l| match *l {
        Label::S(i) | Label::SE(i, _) | Label::ST(i, _) => (i as usize) < n,
        _ => true,
    })
}

/// Safety bound on events discovered per receiver.
const MAX_DISCOVERED_EVENTS: usize = 200_000;

struct Timed<T> {
    value: T,
    t_mesh: f64,
    t_bp: f64,
}

/// Mesh every polygon of the scene (in parallel).
pub fn mesh_scene(scene: &Scene) -> SceneMesh {
    let timed: Vec<(Timed<ReceiverMesh>, Vec<MeshFailure>)> = (0..scene.polygons().len()
        as PolygonId)
        .into_par_iter()
        .map(|id| mesh_receiver_checked(scene, id))
        .collect();
    let (t_mesh, t_bp) = timed
        .iter()
        .fold((0.0, 0.0), |acc, t| (acc.0 + t.0.t_mesh, acc.1 + t.0.t_bp));
    let mut failures = Vec::new();
    let mut receivers = Vec::with_capacity(timed.len());
    for (t, f) in timed {
        receivers.push(t.value);
        failures.extend(f);
    }
    SceneMesh {
        receivers,
        failures,
        t_mesh,
        t_backprojection: t_bp,
    }
}

/// Mesh one receiver and check that its faces cover it.
fn mesh_receiver_checked(scene: &Scene, id: PolygonId) -> (Timed<ReceiverMesh>, Vec<MeshFailure>) {
    let (timed, mut failures) = mesh_receiver_timed(scene, id);
    let area = scene.geometry(id as usize).area;
    let covered: f64 = timed.value.faces.iter().map(|f| f.area).sum();
    if !((covered / area - 1.0).abs() <= COVERAGE_CHECK) {
        failures.push(MeshFailure {
            polygon: id,
            event: None,
            message: format!(
                "the mesh faces cover {:.9} of the receiver's area",
                covered / area
            ),
        });
    }
    (timed, failures)
}

impl SceneMesh {
    /// Exact irradiance at a query through the mesh: the face containing the
    /// point is found by the receiver's index and evaluated from its
    /// backprojection. Points seen from the receiver's unlit side, or not on
    /// their receiver's mesh, fall back to the from-point evaluation.
    pub fn irradiance_value(&self, scene: &Scene, q: &crate::backprojection::Query) -> f64 {
        if let Some(rm) = q.receiver.map(|id| &self.receivers[id as usize]) {
            if rm.receiver.plane.normal.dot(q.normal) > 0.0 {
                if let Some(e) = rm.irradiance_value(scene, rm.receiver.frame.to_local(q.point)) {
                    return e;
                }
            }
        }
        irradiance::value_at_point(scene, q)
    }
}

/// Mesh one receiver polygon (events whose tracing fails numerically are left out).
pub fn mesh_receiver(scene: &Scene, id: PolygonId) -> ReceiverMesh {
    mesh_receiver_timed(scene, id).0.value
}

/// Mesh one receiver polygon with the numerical failures met on the way
/// (events whose tracing failed are left out of the mesh).
pub fn mesh_receiver_reporting(scene: &Scene, id: PolygonId) -> (ReceiverMesh, Vec<MeshFailure>) {
    let (t, f) = mesh_receiver_timed(scene, id);
    (t.value, f)
}

fn mesh_receiver_timed(scene: &Scene, id: PolygonId) -> (Timed<ReceiverMesh>, Vec<MeshFailure>) {
    let mut failures = Vec::new();
    let start = Instant::now();
    let receiver = Receiver::new(scene, id);
    let (mut traces, mut counts) = events::source_traces(scene, &receiver);
    traces.retain(|t| {
        let finite = t.a.is_finite() && t.b.is_finite();
        if !finite {
            failures.push(MeshFailure {
                polygon: id,
                event: Some(t.event),
                message: "a point of its trace is not finite".into(),
            });
        }
        finite
    });
    let lo = receiver
        .local
        .iter()
        .fold(DVec2::INFINITY, |a, &p| a.min(p));
    let hi = receiver
        .local
        .iter()
        .fold(DVec2::NEG_INFINITY, |a, &p| a.max(p));
    // Points closer than this are one node: a tiny fraction of the receiver's
    // size, far above the round-off of trace crossings.
    let merge = ARRANGEMENT_MERGE * (hi - lo).length();
    let mut traced: HashSet<Event> = HashSet::default();
    let (mut t_mesh, mut t_bp) = (0.0, 0.0);
    // Arrange, read the structure of every face, and trace the events those
    // structures can meet in; repeat until no new event turns up.
    let mut start_arr = start;
    // The previous pass's faces, whose backprojections are reused where no
    // newly traced event touches a face (such a face is an old one, up to
    // snapping), and the events traced since.
    let mut previous: Option<PassFaces> = None;
    let mut fresh: HashSet<Event> = HashSet::default();
    let (mut arr, inside, instances) = loop {
        let segments: Vec<Segment<Event>> = traces
            .iter()
            .flat_map(|t| {
                match t.event {
                    Event::Boundary { .. } => vec![(t.a, t.b)],
                    _ => clip_to_polygon(t.a, t.b, &receiver.local),
                }
                .into_iter()
                .map(|(a, b)| Segment { a, b, tag: t.event })
            })
            .collect();
        let arr = Arrangement::build(segments, merge);
        t_mesh += start_arr.elapsed().as_secs_f64();
        let start_bp = Instant::now();
        let samples: Vec<DVec2> = (0..arr.faces.len())
            .into_par_iter()
            .map(|f| arr.interior_point(f))
            .collect();
        let inside: Vec<bool> = samples
            .iter()
            .map(|&p| winding_number(&receiver.local, p) != 0)
            .collect();
        let dirty = match &previous {
            None => vec![true; arr.faces.len()],
            Some(_) => faces_touched_by(&arr, &fresh),
        };
        let instances: Vec<Option<Instance>> = (0..arr.faces.len())
            .into_par_iter()
            .map(|f| {
                if !inside[f] {
                    return None;
                }
                let reused = previous
                    .as_ref()
                    .filter(|_| !dirty[f])
                    .and_then(|prev| prev.instance_at(samples[f]));
                Some(reused.unwrap_or_else(|| from_point(scene, &receiver.query(samples[f]))))
            })
            .collect();
        t_bp += start_bp.elapsed().as_secs_f64();
        let source_len = receiver.source.as_ref().map_or(0, |s| s.vertices.len());
        if let Some(f) = (0..arr.faces.len()).find(|&f| {
            instances[f]
                .as_ref()
                .is_some_and(|inst| !fits_source(&inst.structure(), source_len))
        }) {
            failures.push(MeshFailure {
                polygon: id,
                event: None,
                message: format!(
                    "the backprojection at {} names a source vertex the receiver's \
                     effective source ({source_len} vertices) lacks",
                    samples[f]
                ),
            });
            return (
                Timed {
                    value: ReceiverMesh::empty(scene, id),
                    t_mesh,
                    t_bp,
                },
                failures,
            );
        }
        // Every event a face's boundary can meet: with its own features, and
        // with the hidden edges whose projections reach the source.
        // Faces no new event touches were asked already, as the old faces they are.
        let mut candidates: Vec<Event> = instances
            .par_iter()
            .zip(&dirty)
            .filter_map(|(inst, &d)| inst.as_ref().filter(|_| d))
            .flat_map_iter(|inst| {
                let st = inst.structure();
                let mut out = Vec::new();
                events::candidate_events(scene.topology(), &st, &mut out);
                events::candidate_events_with_carriers(
                    scene.topology(),
                    &st,
                    &inst.carriers,
                    &mut out,
                );
                out
            })
            .collect();
        candidates.sort_unstable();
        candidates.dedup();
        candidates.retain(|e| traced.insert(*e));
        if candidates.is_empty() {
            break (arr, inside, instances);
        }

        if traced.len() > MAX_DISCOVERED_EVENTS {
            failures.push(MeshFailure {
                polygon: id,
                event: None,
                message: format!(
                    "more than {MAX_DISCOVERED_EVENTS} events discovered; the mesh may miss some"
                ),
            });
            break (arr, inside, instances);
        }
        previous = Some(PassFaces::new(arr, instances));
        let start_tr = Instant::now();
        fresh.clear();
        let fault = injected_fault() == Some(id);
        let new: Vec<Result<Vec<events::Trace>, String>> = candidates
            .par_iter()
            .enumerate()
            .map(|(k, e)| {
                if fault && k == 0 {
                    return Err("injected numerical failure (PENUMBRA_FAULT_RECEIVER)".into());
                }
                events::trace(scene, &receiver, e).map_err(|err| err.to_string())
            })
            .collect();
        for (e, t) in candidates.iter().zip(new) {
            let t = t.unwrap_or_else(|message| {
                failures.push(MeshFailure {
                    polygon: id,
                    event: Some(*e),
                    message,
                });
                Vec::new()
            });
            let c = counts.of(e.family());
            c.enumerated += 1;
            if t.is_empty() {
                c.culled += 1;
            } else {
                c.traced += 1;
                fresh.insert(*e);
            }
            traces.extend(t);
        }
        t_mesh += start_tr.elapsed().as_secs_f64();
        start_arr = Instant::now();
    };
    let start = Instant::now();
    let structures: Vec<Option<Structure>> = instances
        .iter()
        .map(|i| i.as_ref().map(Instance::structure))
        .collect();
    let arrangement_faces = inside.iter().filter(|&&i| i).count();
    let side = |f: Option<u32>| f.and_then(|f| structures[f as usize].as_ref());
    let witness = arr.remove_edges(|e| match (side(e.faces[0]), side(e.faces[1])) {
        (Some(a), Some(b)) => a == b,
        (None, None) => true,
        _ => false,
    });
    let mut face_index = vec![None; arr.faces.len()];
    let mut faces: Vec<MeshFace> = Vec::new();
    for (new, old) in witness.iter().enumerate() {
        let Some(old) = old.map(|o| o as usize) else {
            continue;
        };
        let Some(instance) = &instances[old] else {
            continue;
        };
        face_index[new] = Some(faces.len() as u32);
        let f = &arr.faces[new];
        let ring = |c: &Vec<u32>| c.iter().map(|&n| arr.nodes[n as usize]).collect::<Vec<_>>();
        faces.push(MeshFace {
            outer: ring(&f.outer),
            holes: f.holes.iter().map(ring).collect(),
            area: f.area,
            structure: instance.structure(),
            class: instance.class,
            backprojection_type: instance.backprojection_type(scene),
            sample: arr.interior_point(new),
        });
    }
    let edges = arr
        .edges
        .iter()
        .map(|e| MeshEdge {
            nodes: e.nodes,
            order: e
                .tags
                .iter()
                .filter_map(|ev| ev.order(scene, receiver.source.as_ref()))
                .min(),
            events: e.tags.clone(),
            faces: [
                e.faces[0].and_then(|f| face_index[f as usize]),
                e.faces[1].and_then(|f| face_index[f as usize]),
            ],
        })
        .collect();
    let edges = merge_collinear_edges(&arr.nodes, edges);
    let (nodes, edges) = compact_nodes(&arr.nodes, edges);
    for f in &mut faces {
        f.outer = drop_collinear(&f.outer);
        f.holes = f.holes.iter().map(|h| drop_collinear(h)).collect();
    }
    let mut kept: HashSet<Event> = HashSet::default();
    for e in &edges {
        kept.extend(e.events.iter().copied());
    }
    for e in kept {
        counts.of(e.family()).kept += 1;
    }
    t_mesh += start.elapsed().as_secs_f64();
    let faces_for_index = faces.clone();
    let timed = Timed {
        value: ReceiverMesh {
            receiver,
            nodes,
            edges,
            faces,
            counts,
            arrangement_faces,
            index: FaceIndex::new(&faces_for_index),
        },
        t_mesh,
        t_bp,
    };
    (timed, failures)
}

/// One discovery pass's faces with their backprojections and an index to
/// find the face containing a point.
struct PassFaces {
    arr: Arrangement<Event>,
    instances: Vec<Option<Instance>>,
    index: FaceIndex,
}

impl PassFaces {
    fn new(arr: Arrangement<Event>, instances: Vec<Option<Instance>>) -> PassFaces {
        let boxes: Vec<(DVec2, DVec2)> = (0..arr.faces.len())
            .map(|f| ring_box(arr.faces[f].outer.iter().map(|&n| arr.nodes[n as usize])))
            .collect();
        PassFaces {
            index: FaceIndex::from_boxes(&boxes),
            arr,
            instances,
        }
    }

    /// The backprojection of the face containing `p`, if it has one.
    fn instance_at(&self, p: DVec2) -> Option<Instance> {
        let f = self
            .index
            .candidates(p)
            .iter()
            .map(|&f| f as usize)
            .find(|&f| self.arr.face_contains(f, p))?;
        self.instances[f].clone()
    }
}

/// Faces with an edge carrying one of `events`.
fn faces_touched_by(arr: &Arrangement<Event>, events: &HashSet<Event>) -> Vec<bool> {
    let mut touched = vec![false; arr.faces.len()];
    for e in &arr.edges {
        if e.tags.iter().any(|t| events.contains(t)) {
            for f in e.faces.iter().flatten() {
                touched[*f as usize] = true;
            }
        }
    }
    touched
}

/// Join edges meeting at a node of degree two when they are collinear and
/// separate the same faces: split points of traces that were merged away.
fn merge_collinear_edges(nodes: &[DVec2], mut edges: Vec<MeshEdge>) -> Vec<MeshEdge> {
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
        if a == b || faces_a != faces_b || !collinear || kinds(&edges[e1]) != kinds(&edges[e2]) {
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
        incident[b as usize].retain(|&k| k != e2);
        incident[b as usize].push(e1);
    }
    edges
        .into_iter()
        .zip(alive)
        .filter_map(|(e, keep)| keep.then_some(e))
        .collect()
}

/// Keep only the nodes some edge uses, renumbered in order.
fn compact_nodes(nodes: &[DVec2], mut edges: Vec<MeshEdge>) -> (Vec<DVec2>, Vec<MeshEdge>) {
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

/// A ring without its straight-angle vertices (split points of merged edges).
fn drop_collinear(ring: &[DVec2]) -> Vec<DVec2> {
    let n = ring.len();
    let out: Vec<DVec2> = (0..n)
        .filter(|&k| {
            let (a, p, b) = (ring[(k + n - 1) % n], ring[k], ring[(k + 1) % n]);
            !straight_through(a, p, b)
        })
        .map(|k| ring[k])
        .collect();
    if out.len() >= 3 {
        out
    } else {
        ring.to_vec()
    }
}

/// The pieces of segment `ab` inside the polygon (split where it crosses the
/// boundary, kept where the middle of a piece is inside).
fn clip_to_polygon(a: DVec2, b: DVec2, poly: &[DVec2]) -> Vec<(DVec2, DVec2)> {
    use crate::geometry::polygon2d::orient;
    let n = poly.len();
    let d = b - a;
    let mut ts = vec![0.0, 1.0];
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        let (o1, o2) = (orient(a, b, p), orient(a, b, q));
        let (o3, o4) = (orient(p, q, a), orient(p, q, b));
        if o1 * o2 <= 0.0 && o3 * o4 < 0.0 && (o1 != 0.0 || o2 != 0.0) {
            let e = q - p;
            let denom = d.perp_dot(e);
            if denom != 0.0 {
                ts.push(((p - a).perp_dot(e) / denom).clamp(0.0, 1.0));
            }
        }
    }
    ts.sort_by(|x, y| x.total_cmp(y));
    let at = |t: f64| crate::geometry::point_on_segment(a, b, t);
    ts.windows(2)
        .filter(|w| w[1] > w[0] && winding_number(poly, at(0.5 * (w[0] + w[1]))) != 0)
        .map(|w| (at(w[0]), at(w[1])))
        .collect()
}

/// Liang-Barsky clip of a segment to an axis-aligned box (slightly enlarged).
pub fn clip_to_box(a: DVec2, b: DVec2, lo: DVec2, hi: DVec2) -> Option<(DVec2, DVec2)> {
    let pad = (hi - lo).max_element() * CLIP_BOX_PAD;
    let (lo, hi) = (lo - pad, hi + pad);
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x - lo.x),
        (d.x, hi.x - a.x),
        (-d.y, a.y - lo.y),
        (d.y, hi.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    let at = |t: f64| crate::geometry::point_on_segment(a, b, t);
    (t0 < t1).then(|| (at(t0), at(t1)))
}

impl ReceiverMesh {
    /// The mesh of a receiver that could not be meshed: no faces.
    fn empty(scene: &Scene, id: PolygonId) -> ReceiverMesh {
        ReceiverMesh {
            receiver: Receiver::new(scene, id),
            nodes: Vec::new(),
            edges: Vec::new(),
            faces: Vec::new(),
            counts: EventCounts::default(),
            arrangement_faces: 0,
            index: FaceIndex::default(),
        }
    }

    /// The face containing local point `p` (receiver frame), if any, through
    /// the receiver's grid index.
    pub fn locate(&self, p: DVec2) -> Option<usize> {
        let inside = |f: &MeshFace| {
            winding_number(&f.outer, p) != 0 && f.holes.iter().all(|h| winding_number(h, p) == 0)
        };
        self.index
            .candidates(p)
            .iter()
            .map(|&f| f as usize)
            .find(|&f| inside(&self.faces[f]))
    }

    /// Irradiance and gradient at local point `p` from the backprojection of its
    /// face alone (no visibility query); `None` off the receiver.
    pub fn irradiance(&self, scene: &Scene, p: DVec2) -> Option<(f64, glam::DVec3)> {
        let f = self.locate(p)?;
        let Some(source) = &self.receiver.source else {
            return Some((0.0, glam::DVec3::ZERO));
        };
        let q = self.receiver.query(p);
        let e = irradiance::from_structure(
            scene,
            source,
            &self.faces[f].structure,
            &crate::irradiance::real::point_variable(q.point),
            q.normal,
        );
        Some((e.v, e.d))
    }

    /// Irradiance only (the fast path for images).
    pub fn irradiance_value(&self, scene: &Scene, p: DVec2) -> Option<f64> {
        let f = self.locate(p)?;
        let Some(source) = &self.receiver.source else {
            return Some(0.0);
        };
        let q = self.receiver.query(p);
        let pv = crate::irradiance::real::V3::<f64>::constant(q.point);
        Some(irradiance::from_structure(
            scene,
            source,
            &self.faces[f].structure,
            &pv,
            q.normal,
        ))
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
                    let k = match self.faces[*f as usize].class {
                        FaceClass::Umbra => 0,
                        FaceClass::Penumbra => 1,
                        FaceClass::Light => 2,
                    };
                    classes[n as usize][k] = true;
                }
            }
        }
        (0..self.nodes.len() as u32)
            .filter(|&n| contact[n as usize] && classes[n as usize] == [true; 3])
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

/// The invariants of CONCEPTS.md section 4, measured on a scene's mesh.
#[derive(Clone, Debug, Serialize)]
pub struct Verification {
    /// Share of random interior points whose from-point structure is their face's.
    pub purity: f64,
    /// Points sampled.
    pub samples: usize,
    /// Points closer to a mesh edge than the tolerance (not counted in purity).
    pub excluded_near_edges: usize,
    /// Edges between two faces of equal structure.
    pub spurious_edges: usize,
    /// Smallest sum of face areas over receiver area.
    pub coverage_min: f64,
    /// Largest sum of face areas over receiver area.
    pub coverage_max: f64,
    /// Largest relative difference of face-evaluated and from-point irradiance.
    pub exactness_max_rel: f64,
    /// Faces in the mesh.
    pub faces: usize,
    /// Receivers whose meshing failed numerically (each fails the verification).
    pub meshing_failures: Vec<FailureEntry>,
    /// Whether every invariant holds and no receiver failed to mesh.
    pub passed: bool,
}

/// A receiver's meshing failure as listed by [`Verification`].
#[derive(Clone, Debug, Serialize)]
pub struct FailureEntry {
    /// The receiver polygon.
    pub receiver: PolygonId,
    /// The family of the event being traced (`EV(source vertex, edge)`, ...), if any.
    pub family: Option<&'static str>,
    /// The event being traced when it failed, if it was tracing one.
    pub event: Option<Event>,
    /// What went wrong.
    pub message: String,
}

/// Check purity, spurious edges, coverage and exactness with `samples` random
/// points (area-uniform over all receivers). Fails only if the scene's surfaces
/// cannot be sampled ([`crate::scene::SurfaceSampler::new`]).
pub fn verify(
    scene: &Scene,
    mesh: &SceneMesh,
    samples: usize,
    seed: u64,
) -> Result<Verification, crate::scene::SceneError> {
    let sampler = crate::scene::SurfaceSampler::new(scene)?;
    let tol = scene.tolerance().point_on_polygon;
    let chunks = 64usize;
    let results: Vec<(usize, usize, usize, f64)> = (0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut rng =
                rand_pcg::Pcg64::seed_from_u64(seed.wrapping_mul(1_000_003).wrapping_add(c as u64));
            let (mut n, mut pure, mut excluded, mut worst) = (0, 0, 0, 0.0f64);
            // Exactly `samples` points in all, spread over the chunks.
            let per = samples / chunks + usize::from(c < samples % chunks);
            for _ in 0..per {
                let (id, p) = sampler.sample(&mut rng);
                let rm = &mesh.receivers[id as usize];
                let local = rm.receiver.frame.to_local(p);
                if rm.distance_to_edges(local) <= tol {
                    excluded += 1;
                    continue;
                }
                n += 1;
                let q = rm.receiver.query(local);
                let Some(f) = rm.locate(local) else { continue };
                let face = &rm.faces[f];
                let instance = from_point(scene, &q);
                if instance.structure() == face.structure {
                    pure += 1;
                    if let Some(source) = &rm.receiver.source {
                        let p3 = crate::irradiance::real::V3::<f64>::constant(q.point);
                        let e_face: f64 = irradiance::from_structure(
                            scene,
                            source,
                            &face.structure,
                            &p3,
                            q.normal,
                        );
                        let e_point = irradiance::value_at_point(scene, &q);
                        let scale = irradiance::unoccluded(scene, &q).max(TINY);
                        worst = worst.max((e_face - e_point).abs() / scale);
                    }
                }
            }
            (n, pure, excluded, worst)
        })
        .collect();
    let (n, pure, excluded, worst) = results.iter().fold((0, 0, 0, 0.0f64), |a, r| {
        (a.0 + r.0, a.1 + r.1, a.2 + r.2, a.3.max(r.3))
    });
    let spurious = mesh
        .receivers
        .iter()
        .map(|rm| {
            rm.edges
                .iter()
                .filter(|e| matches!(e.faces, [Some(a), Some(b)] if a != b && rm.faces[a as usize].structure == rm.faces[b as usize].structure))
                .count()
        })
        .sum();
    let (mut cmin, mut cmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for (rm, g) in mesh.receivers.iter().zip(scene.geometries()) {
        let c = rm.faces.iter().map(|f| f.area).sum::<f64>() / g.area;
        cmin = cmin.min(c);
        cmax = cmax.max(c);
    }
    let purity = if n > 0 { pure as f64 / n as f64 } else { 1.0 };
    let faces = mesh.receivers.iter().map(|r| r.faces.len()).sum();
    let passed = purity >= VERIFY_PURITY
        && spurious == 0
        && (cmin - 1.0).abs() <= VERIFY
        && (cmax - 1.0).abs() <= VERIFY
        && worst <= VERIFY
        && mesh.failures.is_empty();
    let meshing_failures = mesh
        .failures
        .iter()
        .map(|f| FailureEntry {
            receiver: f.polygon,
            family: f.event.map(|e| e.family()),
            event: f.event,
            message: f.message.clone(),
        })
        .collect();
    Ok(Verification {
        purity,
        samples: n + excluded,
        excluded_near_edges: excluded,
        spurious_edges: spurious,
        coverage_min: cmin,
        coverage_max: cmax,
        exactness_max_rel: worst,
        faces,
        meshing_failures,
        passed,
    })
}
