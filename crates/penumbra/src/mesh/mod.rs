//! The discontinuity mesh of every receiver: its partition into faces of
//! constant backprojection structure (paper Sec. II-B; `docs/ARCHITECTURE.md`, *The mesh*).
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
//! arrangement rebuilt until no new event turns up; then both sides of the
//! edges between different structures are probed, and the events of what
//! the probes find are traced too. Parts of traces surely hidden behind
//! other polygons are cut off before they are arranged
//! ([`crate::events::visible_parts`]); what is left of the occluded parts
//! separates equal structures and is merged away.

mod discovery;
mod lights;
mod map;
mod verify;

use std::time::Instant;

use glam::DVec2;
use rayon::prelude::*;
use rustc_hash::FxHashSet as HashSet;
use serde::Serialize;

use self::discovery::discover;
pub use self::lights::{mesh_lights, LightsMesh, Overlay, OverlayEdge, OverlayFace};
use self::map::FaceData;
pub(crate) use self::map::{compact_nodes, containment_rings};
pub use self::map::{FacePart, HalfEdge, MeshEdge, MeshFace, ReceiverMesh};
pub use self::verify::{verify, verify_lights, FailureEntry, LightsVerification, Verification};
use crate::arrangement::Arrangement;
use crate::backprojection::Instance;
use crate::events::{self, Event, Receiver};
use crate::geometry::tolerance::COVERAGE_CHECK;
use crate::irradiance;
use crate::scene::Scene;
use crate::topology::PolygonId;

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

struct Timed<T> {
    value: T,
    t_mesh: f64,
    t_bp: f64,
}

/// Mesh every polygon of the scene (in parallel).
pub fn mesh_scene(scene: &Scene) -> SceneMesh {
    mesh_scene_with_progress(scene, &|| {})
}

/// [`mesh_scene`], calling `receiver_done` as each receiver is meshed (from
/// any thread), so that a caller can show progress.
///
/// ```
/// use std::sync::atomic::{AtomicUsize, Ordering};
/// let scene = penumbra::scene::builtin::load("simple-desk", 0).unwrap();
/// let done = AtomicUsize::new(0);
/// let m = penumbra::mesh::mesh_scene_with_progress(&scene, &|| {
///     done.fetch_add(1, Ordering::Relaxed);
/// });
/// assert_eq!(done.into_inner(), m.receivers.len());
/// ```
pub fn mesh_scene_with_progress(scene: &Scene, receiver_done: &(dyn Fn() + Sync)) -> SceneMesh {
    let timed: Vec<(Timed<ReceiverMesh>, Vec<MeshFailure>)> = (0..scene.polygons().len()
        as PolygonId)
        .into_par_iter()
        .map(|id| {
            let meshed = mesh_receiver_checked(scene, id);
            receiver_done();
            meshed
        })
        .collect();
    assemble(timed)
}

/// The scene mesh of every receiver's timed mesh and failures, in polygon order.
fn assemble(timed: Vec<(Timed<ReceiverMesh>, Vec<MeshFailure>)>) -> SceneMesh {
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
    mesh_side_checked(scene, Receiver::new(scene, id))
}

/// Mesh one side of a receiver and check that its faces cover it.
fn mesh_side_checked(scene: &Scene, receiver: Receiver) -> (Timed<ReceiverMesh>, Vec<MeshFailure>) {
    let id = receiver.polygon;
    let (timed, mut failures) = mesh_side_timed(scene, receiver);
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
        if let Some((rm, p)) = self.lit_receiver(q) {
            if let Some(e) = rm.irradiance_value(scene, p) {
                return e;
            }
        }
        irradiance::value_at_point(scene, q)
    }

    /// Irradiance, gradient and backprojection at a query through the mesh
    /// (the face's labels placed for the point), falling back to the
    /// from-point evaluation as [`SceneMesh::irradiance_value`] does.
    ///
    /// ```
    /// use penumbra::{backprojection::Query, irradiance, mesh, scene::builtin};
    /// let scene = builtin::load("simple-desk", 0).unwrap();
    /// let m = mesh::mesh_scene(&scene);
    /// let q = Query::on_polygon(&scene, 0, scene.geometry(0).frame.origin);
    /// let (through_mesh, exact) = (m.at_point(&scene, &q), irradiance::at_point(&scene, &q));
    /// assert!((through_mesh.irradiance - exact.irradiance).abs() <= 1e-9 * exact.irradiance.max(1e-9));
    /// ```
    pub fn at_point(
        &self,
        scene: &Scene,
        q: &crate::backprojection::Query,
    ) -> irradiance::PointIrradiance {
        self.lit_receiver(q)
            .and_then(|(rm, p)| rm.point_irradiance(scene, p))
            .unwrap_or_else(|| irradiance::at_point(scene, q))
    }

    /// The query's receiver mesh and its local point, if the query looks at
    /// the receiver's lit side (the side the mesh is of).
    pub fn lit_receiver(&self, q: &crate::backprojection::Query) -> Option<(&ReceiverMesh, DVec2)> {
        let rm = &self.receivers[q.receiver? as usize];
        rm.facing(q).map(|p| (rm, p))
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
    mesh_side_timed(scene, Receiver::new(scene, id))
}

/// Mesh one side of a receiver (the side [`Receiver::new`] chooses, or its
/// [`Receiver::back`]) and check that its faces cover it, with the
/// numerical failures met on the way.
pub(crate) fn mesh_side(scene: &Scene, receiver: Receiver) -> (ReceiverMesh, Vec<MeshFailure>) {
    let (t, f) = mesh_side_checked(scene, receiver);
    (t.value, f)
}

fn mesh_side_timed(scene: &Scene, receiver: Receiver) -> (Timed<ReceiverMesh>, Vec<MeshFailure>) {
    let start = Instant::now();
    let (traces, counts) = events::source_traces(scene, &receiver);
    let mut d = discover(scene, &receiver, traces, counts, start);
    let Some((arr, instances)) = d.found.take() else {
        let value = ReceiverMesh::empty(receiver.clone());
        let (t_mesh, t_bp) = (d.t_mesh, d.t_bp);
        return (
            Timed {
                value,
                t_mesh,
                t_bp,
            },
            d.failures,
        );
    };
    let start = Instant::now();
    let arrangement_faces = instances.iter().filter(|i| i.is_some()).count();
    let (nodes, edges, faces) = merged_map(scene, &receiver, arr, &instances);
    let mut kept: HashSet<Event> = HashSet::default();
    for e in &edges {
        kept.extend(e.events.iter().copied());
    }
    for e in kept {
        d.counts.of(e.family()).kept += 1;
    }
    d.t_mesh += start.elapsed().as_secs_f64();
    let timed = Timed {
        value: ReceiverMesh {
            index: map::face_index(&nodes, &edges, &faces),
            receiver,
            nodes,
            edges,
            faces,
            counts: d.counts,
            arrangement_faces,
        },
        t_mesh: d.t_mesh,
        t_bp: d.t_bp,
    };
    (timed, d.failures)
}

/// Whether the faces on the two sides of an arrangement edge (their
/// backprojections; `None` outside the receiver) have the same structure:
/// an edge between them separates nothing.
pub(super) fn same_sides(a: Option<&Instance>, b: Option<&Instance>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => a.same_structure(b),
        (a, b) => a.is_none() && b.is_none(),
    }
}

/// The planar map of the final arrangement once edges between equal
/// structures (and outside the receiver) are removed.
fn merged_map(
    scene: &Scene,
    receiver: &Receiver,
    mut arr: Arrangement<Event>,
    instances: &[Option<Instance>],
) -> (Vec<DVec2>, Vec<MeshEdge>, Vec<MeshFace>) {
    let side = |f: Option<u32>| f.and_then(|f| instances[f as usize].as_ref());
    let witness = arr.remove_edges(|e| same_sides(side(e.faces[0]), side(e.faces[1])));
    let data: Vec<Option<FaceData>> = witness
        .iter()
        .enumerate()
        .map(|(new, old)| {
            let instance = instances[(*old)? as usize].as_ref()?;
            Some(FaceData {
                structure: instance.structure(),
                class: instance.class,
                backprojection_type: instance.backprojection_type(scene),
                sample: arr.interior_point(new),
            })
        })
        .collect();
    map::planar_map(&arr, data, |ev| ev.order(scene, receiver.source.as_ref()))
}
