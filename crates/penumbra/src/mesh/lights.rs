//! Several lights: one discontinuity mesh per light, and per receiver side
//! the overlay of those meshes (`docs/ARCHITECTURE.md`, *Several lights*).
//!
//! Irradiance is additive over lights, and every light is meshed alone
//! ([`super::mesh_scene`] of [`Scene::lit_by`] it). The mesh of the sum is
//! their overlay: the arrangement of every light's mesh edges, each face
//! knowing, per light, the face of that light's mesh it lies in, so that
//! the total anywhere in it is the sum of those faces' backprojections. A
//! receiver is two-sided: each light meshes the side facing its centroid
//! and, where the receiver's plane cuts the light, the other side too (its
//! *back*, lit by the part of the light on that side); there is one overlay
//! per lit side.
//!
//! Edges that only a cut of a non-convex emitter causes (events of a
//! source edge, or of a horizon point on it, that is inside the emitter:
//! [`crate::scene::LightGeometry::split_edges`]) are kept in the overlay but
//! marked [`OverlayEdge::artefact`]: the two pieces' discontinuities there
//! cancel and the total is smooth across them.

use glam::{DVec2, DVec3};

use rayon::prelude::*;

use super::{assemble, mesh_receiver_checked, mesh_side, MeshFailure, ReceiverMesh, SceneMesh};
use crate::arrangement::{Arrangement, Segment};
use crate::backprojection::{from_point, EffectiveSource, Query, SourceVertex};
use crate::events::{Event, Receiver};
use crate::geometry::box_index::bounding_box;
use crate::geometry::tolerance::ARRANGEMENT_MERGE;
use crate::geometry::Frame;
use crate::irradiance::{self, TotalIrradiance};
use crate::scene::Scene;
use crate::topology::PolygonId;

/// The meshes of a scene with any number of lights.
#[derive(Clone, Debug)]
pub struct LightsMesh {
    /// `lights[k]`: the mesh of the scene lit by light `k` alone (of the
    /// side of each receiver facing the light's centroid).
    pub lights: Vec<SceneMesh>,
    /// `backs[k][r]`: for light `k`, the mesh of the other side of receiver
    /// `r`, where the receiver's plane cuts the light (`None` elsewhere).
    /// Its failures are among `lights[k].failures`.
    pub backs: Vec<Vec<Option<ReceiverMesh>>>,
}

/// Mesh the scene once per light (each in parallel over its receivers),
/// calling `receiver_done` as each receiver of each light is meshed.
///
/// ```
/// use penumbra::{irradiance, mesh, scene::{builtin, Scene}};
/// let mut desc = builtin::description("simple-desk", 0).unwrap();
/// desc.lights.extend(builtin::description("simple-desk", 4).unwrap().lights);
/// let scene = Scene::build(desc, "two lights").unwrap();
/// let m = mesh::mesh_lights(&scene, &|| {});
/// // A lit point of the floor, away from the desk.
/// let q = irradiance::Query::on_polygon(&scene, 0, glam::DVec3::new(2.0, 0.0, 1.0));
/// let (through_mesh, exact) = (m.irradiance_value(&scene, &q), irradiance::total_value_at_point(&scene, &q));
/// assert!(exact > 0.0 && (through_mesh - exact).abs() <= 1e-9 * exact);
/// ```
pub fn mesh_lights(scene: &Scene, receiver_done: &(dyn Fn() + Sync)) -> LightsMesh {
    // One pool of (light, receiver) jobs, so that no light's last receivers
    // leave a core idle; the same meshes in the same order on any number
    // of threads.
    let n = scene.polygons().len();
    let jobs: Vec<(usize, PolygonId)> = (0..scene.lights().len())
        .flat_map(|k| (0..n as PolygonId).map(move |id| (k, id)))
        .collect();
    let mut done: Vec<Job> = jobs
        .par_iter()
        .map(|&(k, id)| {
            let lit = scene.lit_by(k);
            let front = mesh_receiver_checked(&lit, id);
            let back = back_side(&lit, &front.0.value);
            receiver_done();
            (front, back)
        })
        .collect();
    let mut lights = Vec::new();
    let mut backs = Vec::new();
    for _ in 0..scene.lights().len() {
        let rest = done.split_off(n);
        let (fronts, light_backs): (Vec<_>, Vec<_>) = done.into_iter().unzip();
        let mut front = assemble(fronts);
        let mut meshes = Vec::with_capacity(n);
        for (m, failures) in light_backs {
            front.failures.extend(failures);
            meshes.push(m);
        }
        lights.push(front);
        backs.push(meshes);
        done = rest;
    }
    LightsMesh { lights, backs }
}

/// One job's result: the front side (timed, with failures) and the back side.
type Job = (
    (super::Timed<ReceiverMesh>, Vec<MeshFailure>),
    (Option<ReceiverMesh>, Vec<MeshFailure>),
);

/// The mesh of the back side of `front`'s receiver if the light reaches it
/// (its failures prefixed "back side").
fn back_side(lit: &Scene, front: &ReceiverMesh) -> (Option<ReceiverMesh>, Vec<MeshFailure>) {
    let back = front.receiver.back(lit);
    if back.source.is_none() {
        return (None, Vec::new());
    }
    let (m, failures) = mesh_side(lit, back);
    let failures = failures
        .into_iter()
        .map(|f| MeshFailure {
            message: format!("back side: {}", f.message),
            ..f
        })
        .collect();
    (Some(m), failures)
}

impl LightsMesh {
    /// Every light's numerical failures, with the light's index.
    pub fn failures(&self) -> impl Iterator<Item = (usize, &MeshFailure)> {
        self.lights
            .iter()
            .enumerate()
            .flat_map(|(k, m)| m.failures.iter().map(move |f| (k, f)))
    }

    /// Seconds spent building arrangements and backprojections, over all lights.
    pub fn timings(&self) -> (f64, f64) {
        self.lights.iter().fold((0.0, 0.0), |(m, b), l| {
            (m + l.t_mesh, b + l.t_backprojection)
        })
    }

    /// Total irradiance at a query through the meshes (each light's face
    /// backprojection, falling back to the from-point evaluation as
    /// [`SceneMesh::irradiance_value`] does).
    pub fn irradiance_value(&self, scene: &Scene, q: &Query) -> f64 {
        scene
            .each_light()
            .enumerate()
            .map(|(k, lit)| {
                self.facing(k, q)
                    .and_then(|(rm, p)| rm.irradiance_value(&lit, p))
                    .unwrap_or_else(|| irradiance::value_at_point(&lit, q))
            })
            .sum()
    }

    /// Total irradiance and gradient at a query through the meshes, with
    /// each light's share and backprojection.
    pub fn at_point(&self, scene: &Scene, q: &Query) -> TotalIrradiance {
        TotalIrradiance::of(
            scene
                .each_light()
                .enumerate()
                .map(|(k, lit)| {
                    self.facing(k, q)
                        .and_then(|(rm, p)| rm.point_irradiance(&lit, p))
                        .unwrap_or_else(|| irradiance::at_point(&lit, q))
                })
                .collect(),
        )
    }

    /// Light `k`'s mesh of the side the query looks at (front or back) and
    /// the local point, if that side is meshed.
    fn facing(&self, k: usize, q: &Query) -> Option<(&ReceiverMesh, DVec2)> {
        let id = q.receiver? as usize;
        std::iter::once(&self.lights[k].receivers[id])
            .chain(self.backs[k][id].as_ref())
            .find_map(|rm| rm.facing(q).map(|p| (rm, p)))
    }

    /// The overlays of every receiver side that some light reaches, in
    /// polygon order.
    pub fn overlays(&self, scene: &Scene) -> Vec<Overlay> {
        (0..scene.polygons().len() as PolygonId)
            .flat_map(|id| self.receiver_overlays(scene, id))
            .collect()
    }

    /// The overlays of receiver `id`: one per side that some light reaches.
    pub fn receiver_overlays(&self, scene: &Scene, id: PolygonId) -> Vec<Overlay> {
        // Every lit side mesh of this receiver, grouped by side: (light, mesh).
        let mut sides: Vec<Vec<(usize, &ReceiverMesh)>> = Vec::new();
        for k in 0..self.lights.len() {
            let front = &self.lights[k].receivers[id as usize];
            let back = self.backs[k][id as usize].as_ref();
            for rm in std::iter::once(front).chain(back) {
                if rm.receiver.source.is_none() {
                    continue;
                }
                let normal = rm.receiver.plane.normal;
                match sides
                    .iter_mut()
                    .find(|s| s[0].1.receiver.plane.normal.dot(normal) > 0.0)
                {
                    Some(side) => side.push((k, rm)),
                    None => sides.push(vec![(k, rm)]),
                }
            }
        }
        sides
            .into_iter()
            .map(|side| Overlay::build(scene, &side))
            .collect()
    }

    /// Light `k`'s mesh of the side of receiver `id` whose normal is `normal`.
    pub fn side_mesh(&self, k: usize, id: PolygonId, normal: DVec3) -> Option<&ReceiverMesh> {
        let front = &self.lights[k].receivers[id as usize];
        std::iter::once(front)
            .chain(self.backs[k][id as usize].as_ref())
            .find(|rm| rm.receiver.plane.normal.dot(normal) > 0.0)
    }
}

/// The overlay of the meshes of the lights reaching one side of a receiver.
#[derive(Clone, Debug)]
pub struct Overlay {
    /// The receiver polygon.
    pub polygon: PolygonId,
    /// The side: the receiver of the first of [`Overlay::lights`] (its frame
    /// is the overlay's).
    pub receiver: Receiver,
    /// The lights reaching this side, in light order.
    pub lights: Vec<usize>,
    /// Node positions (receiver frame).
    pub nodes: Vec<DVec2>,
    /// Edges.
    pub edges: Vec<OverlayEdge>,
    /// Faces.
    pub faces: Vec<OverlayFace>,
}

/// An edge of an overlay.
#[derive(Clone, Debug)]
pub struct OverlayEdge {
    /// End nodes.
    pub nodes: [u32; 2],
    /// Faces on its left and right going from `nodes[0]` to `nodes[1]`
    /// (`None`: outside the receiver).
    pub faces: [Option<u32>; 2],
    /// The light mesh edges it lies on: (light, edge of that light's mesh
    /// of this side).
    pub sources: Vec<(usize, u32)>,
    /// The smallest discontinuity order of its events that are no artefact
    /// (`None` on the receiver's boundary, or for an artefact).
    pub order: Option<u8>,
    /// Whether only cuts of non-convex emitters cause it (module
    /// documentation): irradiance is smooth across it.
    pub artefact: bool,
}

/// A face of an overlay.
#[derive(Clone, Debug)]
pub struct OverlayFace {
    /// Outer boundary (node ids, counter-clockwise) and holes (clockwise).
    pub rings: Vec<Vec<u32>>,
    /// Area.
    pub area: f64,
    /// A point well inside the face.
    pub sample: DVec2,
    /// Per light of [`Overlay::lights`], the face of that light's mesh
    /// containing the face (`None` where that mesh has none: it failed).
    pub light_faces: Vec<Option<u32>>,
}

/// One light's mesh edge, as a tag of the overlay's arrangement.
#[derive(Clone, Debug, PartialEq)]
struct Source {
    light: usize,
    /// Index of the mesh among the overlay's.
    side: usize,
    edge: u32,
}

impl Overlay {
    /// The overlay of the meshes `side` of one side of a receiver, each
    /// with its light.
    fn build(scene: &Scene, side: &[(usize, &ReceiverMesh)]) -> Overlay {
        let receiver = side[0].1.receiver.clone();
        let frame = receiver.frame;
        let mut segments = Vec::new();
        for (j, &(k, m)) in side.iter().enumerate() {
            let to_overlay = |p: DVec2| frame.to_local(m.receiver.frame.to_world(p));
            for (e, edge) in m.edges.iter().enumerate() {
                segments.push(Segment {
                    a: to_overlay(m.nodes[edge.nodes[0] as usize]),
                    b: to_overlay(m.nodes[edge.nodes[1] as usize]),
                    tag: Source {
                        light: k,
                        side: j,
                        edge: e as u32,
                    },
                });
            }
        }
        // The merge distance of every light's own arrangement (a tiny
        // fraction of the receiver's size), so their nodes stay apart.
        let (lo, hi) = bounding_box(receiver.local.iter().copied());
        let arr = Arrangement::build(segments, ARRANGEMENT_MERGE * (hi - lo).length());
        let faces = (0..arr.faces.len())
            .map(|f| {
                let sample = arr.interior_point(f);
                let world = frame.to_world(sample);
                let face = &arr.faces[f];
                OverlayFace {
                    rings: std::iter::once(face.outer.clone())
                        .chain(face.holes.iter().cloned())
                        .collect(),
                    area: face.area,
                    sample,
                    light_faces: side
                        .iter()
                        .map(|(_, m)| m.locate(m.receiver.frame.to_local(world)).map(|f| f as u32))
                        .collect(),
                }
            })
            .collect();
        let artefacts: Vec<Vec<bool>> = side
            .iter()
            .map(|&(k, m)| artefact_edges(&scene.lit_by(k), m))
            .collect();
        let edges = arr
            .edges
            .iter()
            .map(|e| {
                let real = |s: &&Source| !artefacts[s.side][s.edge as usize];
                OverlayEdge {
                    nodes: e.nodes,
                    faces: e.faces,
                    order: e
                        .tags
                        .iter()
                        .filter(real)
                        .filter_map(|s| side[s.side].1.edges[s.edge as usize].order)
                        .min(),
                    artefact: !e.tags.iter().any(|s| real(&s)),
                    sources: e.tags.iter().map(|s| (s.light, s.edge)).collect(),
                }
            })
            .collect();
        Overlay {
            polygon: receiver.polygon,
            receiver,
            lights: side.iter().map(|&(k, _)| k).collect(),
            nodes: arr.nodes,
            edges,
            faces,
        }
    }

    /// Total irradiance at local point `p` of face `f` from the lights of
    /// this side (each from its own mesh face's backprojection).
    pub fn face_irradiance(&self, scene: &Scene, meshes: &LightsMesh, f: usize, p: DVec2) -> f64 {
        let world = self.receiver.frame.to_world(p);
        self.lights
            .iter()
            .zip(&self.faces[f].light_faces)
            .filter_map(|(&k, lf)| {
                let m = meshes.side_mesh(k, self.polygon, self.receiver.plane.normal)?;
                let e: f64 = m.face_irradiance(
                    &scene.lit_by(k),
                    (*lf)? as usize,
                    m.receiver.frame.to_local(world),
                );
                Some(e)
            })
            .sum()
    }

    /// How many of this side's lights have, at face `f`'s sample, a
    /// from-point structure other than their mesh face's (0 for a correct
    /// overlay). A sample within the point-on-polygon tolerance of a light
    /// mesh's edges is not compared for that light (as [`super::verify`]
    /// leaves out such points): a sliver's sample may lie on an edge.
    pub fn impure_lights(&self, scene: &Scene, meshes: &LightsMesh, f: usize) -> usize {
        let face = &self.faces[f];
        let world = self.receiver.frame.to_world(face.sample);
        self.lights
            .iter()
            .zip(&face.light_faces)
            .filter(|(&k, lf)| {
                let Some(m) = meshes.side_mesh(k, self.polygon, self.receiver.plane.normal) else {
                    return true;
                };
                let Some(lf) = lf else {
                    return true;
                };
                let local = m.receiver.frame.to_local(world);
                let lit = scene.lit_by(k);
                from_point(&lit, &m.receiver.query(local)).structure()
                    != *m.structure_at(*lf as usize, local)
            })
            .count()
    }

    /// The world position of local point `p`.
    pub fn to_world(&self, p: DVec2) -> DVec3 {
        self.receiver.frame.to_world(p)
    }

    /// The overlay's frame on the receiver.
    pub fn frame(&self) -> &Frame {
        &self.receiver.frame
    }

    /// Irradiance at a face's sample: what exports colour the face with.
    pub fn sample_irradiance(&self, scene: &Scene, meshes: &LightsMesh, f: usize) -> f64 {
        self.face_irradiance(scene, meshes, f, self.faces[f].sample)
    }
}

/// Per edge of one light's mesh: whether all its events come from a cut of
/// a non-convex emitter (module documentation).
fn artefact_edges(scene: &Scene, m: &ReceiverMesh) -> Vec<bool> {
    let split = &scene.light().split_edges;
    let Some(source) = &m.receiver.source else {
        return vec![false; m.edges.len()];
    };
    let on_cut = |e: &Event| match *e {
        Event::SourceEdgeVertex { source_edge, .. }
        | Event::SourceEdgeEdgeEdge { source_edge, .. } => {
            light_edge(source, source_edge).is_some_and(|i| split[i as usize])
        }
        Event::SourceVertexEdge { source_vertex, .. } => matches!(
            source.kinds[source_vertex as usize],
            SourceVertex::Horizon(i) if split[i as usize]
        ),
        _ => false,
    };
    m.edges
        .iter()
        .map(|edge| !edge.events.is_empty() && edge.events.iter().all(on_cut))
        .collect()
}

/// The light edge effective-source edge `k` lies on, `None` for the
/// horizon chord (between two horizon points).
fn light_edge(source: &EffectiveSource, k: u32) -> Option<u32> {
    let n = source.kinds.len();
    match (source.kinds[k as usize], source.kinds[(k as usize + 1) % n]) {
        (SourceVertex::Light(i), SourceVertex::Light(_)) => Some(i),
        (SourceVertex::Light(_), SourceVertex::Horizon(j))
        | (SourceVertex::Horizon(j), SourceVertex::Light(_)) => Some(j),
        (SourceVertex::Horizon(_), SourceVertex::Horizon(_)) => None,
    }
}
