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
                    if rm.receiver.source.is_some() {
                        let e_face: f64 = rm.face_irradiance(scene, f, local);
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
