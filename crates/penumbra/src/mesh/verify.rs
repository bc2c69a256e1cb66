//! Checking a mesh against its definition by sampling: purity (every
//! sample's from-point structure is its face's), no spurious edges, faces
//! covering every receiver, and face evaluation equal to the from-point
//! irradiance (paper Sec. II-B).

use rand::SeedableRng;
use rayon::prelude::*;
use serde::Serialize;

use super::SceneMesh;
use crate::backprojection::from_point;
use crate::events::Event;
use crate::geometry::tolerance::{TINY, VERIFY, VERIFY_PURITY};
use crate::irradiance;
use crate::scene::Scene;
use crate::topology::PolygonId;

/// The invariants of a discontinuity mesh, measured on a scene's mesh.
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
    let sampled = sample_purity(scene, mesh, samples, seed)?;
    let spurious = spurious_edges(mesh);
    let (coverage_min, coverage_max) = coverage(scene, mesh);
    let purity = if sampled.counted > 0 {
        sampled.pure as f64 / sampled.counted as f64
    } else {
        1.0
    };
    let passed = purity >= VERIFY_PURITY
        && spurious == 0
        && (coverage_min - 1.0).abs() <= VERIFY
        && (coverage_max - 1.0).abs() <= VERIFY
        && sampled.worst <= VERIFY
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
        samples: sampled.counted + sampled.excluded,
        excluded_near_edges: sampled.excluded,
        spurious_edges: spurious,
        coverage_min,
        coverage_max,
        exactness_max_rel: sampled.worst,
        faces: mesh.receivers.iter().map(|r| r.faces.len()).sum(),
        meshing_failures,
        passed,
    })
}

/// What the sample points found.
#[derive(Clone, Copy, Default)]
struct Sampled {
    /// Points counted (not near an edge).
    counted: usize,
    /// Counted points whose from-point structure is their face's.
    pure: usize,
    /// Points within the tolerance of a mesh edge.
    excluded: usize,
    /// Largest relative difference of face and from-point irradiance.
    worst: f64,
}

impl Sampled {
    fn add(self, o: Sampled) -> Sampled {
        Sampled {
            counted: self.counted + o.counted,
            pure: self.pure + o.pure,
            excluded: self.excluded + o.excluded,
            worst: self.worst.max(o.worst),
        }
    }
}

/// Purity and exactness at `samples` area-uniform points, in 64 seeded
/// chunks run in parallel (the same points on any number of threads).
fn sample_purity(
    scene: &Scene,
    mesh: &SceneMesh,
    samples: usize,
    seed: u64,
) -> Result<Sampled, crate::scene::SceneError> {
    let sampler = crate::scene::SurfaceSampler::new(scene)?;
    let chunks = 64usize;
    Ok((0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut rng =
                rand_pcg::Pcg64::seed_from_u64(seed.wrapping_mul(1_000_003).wrapping_add(c as u64));
            // Exactly `samples` points in all, spread over the chunks.
            let per = samples / chunks + usize::from(c < samples % chunks);
            (0..per).fold(Sampled::default(), |acc, _| {
                let (id, p) = sampler.sample(&mut rng);
                acc.add(sample_point(scene, &mesh.receivers[id as usize], p))
            })
        })
        .reduce(Sampled::default, Sampled::add))
}

/// One sample point `p` (world) on receiver mesh `rm`.
fn sample_point(scene: &Scene, rm: &super::ReceiverMesh, p: glam::DVec3) -> Sampled {
    let local = rm.receiver.frame.to_local(p);
    if rm.distance_to_edges(local) <= scene.tolerance().point_on_polygon {
        return Sampled {
            excluded: 1,
            ..Default::default()
        };
    }
    let mut out = Sampled {
        counted: 1,
        ..Default::default()
    };
    let q = rm.receiver.query(local);
    let Some(f) = rm.locate(local) else {
        return out;
    };
    if from_point(scene, &q).structure() != *rm.structure_at(f, local) {
        return out;
    }
    out.pure = 1;
    if rm.receiver.source.is_some() {
        let e_face: f64 = rm.face_irradiance(scene, f, local);
        let e_point = irradiance::value_at_point(scene, &q);
        let scale = irradiance::unoccluded(scene, &q).max(TINY);
        out.worst = (e_face - e_point).abs() / scale;
    }
    out
}

/// Edges between two faces of equal structure.
fn spurious_edges(mesh: &SceneMesh) -> usize {
    mesh.receivers
        .iter()
        .map(|rm| {
            rm.edges
                .iter()
                .filter(|e| matches!(e.faces, [Some(a), Some(b)] if a != b && rm.faces[a as usize].structure == rm.faces[b as usize].structure))
                .count()
        })
        .sum()
}

/// Smallest and largest sum of face areas over receiver area.
fn coverage(scene: &Scene, mesh: &SceneMesh) -> (f64, f64) {
    mesh.receivers
        .iter()
        .zip(scene.geometries())
        .map(|(rm, g)| rm.faces.iter().map(|f| f.area).sum::<f64>() / g.area)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
            (lo.min(c), hi.max(c))
        })
}

/// The invariants of the meshes of a scene with several lights: each
/// light's mesh verified alone ([`verify`] of the scene lit by it), and
/// every overlay checked for coverage and for its faces' total irradiance
/// (at each face's sample) against the from-point total.
#[derive(Clone, Debug, Serialize)]
pub struct LightsVerification {
    /// Per light, in light order.
    pub lights: Vec<Verification>,
    /// Overlays checked (one per lit side of each receiver).
    pub overlays: usize,
    /// Faces over all overlays.
    pub overlay_faces: usize,
    /// Edges marked as artefacts of splitting non-convex emitters.
    pub artefact_edges: usize,
    /// Smallest sum of overlay face areas over receiver area.
    pub overlay_coverage_min: f64,
    /// Largest sum of overlay face areas over receiver area.
    pub overlay_coverage_max: f64,
    /// Largest relative difference of an overlay face's total and the
    /// from-point total at the face's sample (relative to the unoccluded total).
    pub overlay_exactness_max_rel: f64,
    /// (Overlay face, light) pairs whose light's from-point structure at the
    /// face's sample is not that of the light's mesh face there: back sides
    /// are checked here, and every face once.
    pub overlay_impure: usize,
    /// Whether every light's mesh and every overlay passed.
    pub passed: bool,
}

/// Verify the meshes of every light and their overlays, with `samples`
/// random points per light.
///
/// ```
/// use penumbra::{mesh, scene::{builtin, Scene}};
/// let mut desc = builtin::description("simple-desk", 0).unwrap();
/// desc.lights.extend(builtin::description("simple-desk", 4).unwrap().lights);
/// let scene = Scene::build(desc, "two lights").unwrap();
/// let m = mesh::mesh_lights(&scene, &|| {});
/// let v = mesh::verify_lights(&scene, &m, 2000, 1).unwrap();
/// assert!(v.passed, "{v:?}");
/// assert_eq!(v.lights.len(), 2);
/// ```
pub fn verify_lights(
    scene: &Scene,
    meshes: &super::LightsMesh,
    samples: usize,
    seed: u64,
) -> Result<LightsVerification, crate::scene::SceneError> {
    let lights = scene
        .each_light()
        .zip(&meshes.lights)
        .map(|(lit, m)| verify(&lit, m, samples, seed))
        .collect::<Result<Vec<_>, _>>()?;
    let overlays = meshes.overlays(scene);
    let (mut lo, mut hi, mut worst) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    let mut impure = 0;
    for o in &overlays {
        let area: f64 = o.faces.iter().map(|f| f.area).sum();
        let c = area / scene.geometry(o.polygon as usize).area;
        (lo, hi) = (lo.min(c), hi.max(c));
        for (f, face) in o.faces.iter().enumerate() {
            let q = o.receiver.query(face.sample);
            let through = o.face_irradiance(scene, meshes, f, face.sample);
            let exact = irradiance::total_value_at_point(scene, &q);
            let scale = irradiance::total_unoccluded(scene, &q).max(TINY);
            worst = worst.max((through - exact).abs() / scale);
            impure += o.impure_lights(scene, meshes, f);
        }
    }
    if overlays.is_empty() {
        (lo, hi) = (1.0, 1.0);
    }
    let passed = lights.iter().all(|v| v.passed)
        && (lo - 1.0).abs() <= VERIFY
        && (hi - 1.0).abs() <= VERIFY
        && worst <= VERIFY
        && impure == 0;
    Ok(LightsVerification {
        lights,
        overlays: overlays.len(),
        overlay_faces: overlays.iter().map(|o| o.faces.len()).sum(),
        artefact_edges: overlays
            .iter()
            .map(|o| o.edges.iter().filter(|e| e.artefact).count())
            .sum(),
        overlay_coverage_min: lo,
        overlay_coverage_max: hi,
        overlay_exactness_max_rel: worst,
        overlay_impure: impure,
        passed,
    })
}
