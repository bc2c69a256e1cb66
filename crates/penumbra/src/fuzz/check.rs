//! The checker: what every scene text must satisfy.
//!
//! A text that does not load must be refused with a *clean error*: a
//! non-empty, one-line message. A scene that loads must mesh without
//! failures, pass [`crate::mesh::verify`], give through its mesh the
//! irradiance that the from-point computation gives at random points, and
//! have a proper interpolant (its elements tile every receiver).
//! Anything else, a panic included, is a finding ([`Outcome::Finding`]).

use std::panic::{catch_unwind, AssertUnwindSafe};

use rand::SeedableRng;
use rand_pcg::Pcg64;
use serde::Serialize;

use crate::geometry::tolerance::{COVERAGE_CHECK, VERIFY, VERIFY_PURITY};
use crate::irradiance;
use crate::mesh::{self, SceneMesh};
use crate::scene::{json, Scene, SurfaceSampler};

/// The kinds of finding, by how the case failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FindingKind {
    /// Something panicked outside the meshing code's own failure reporting.
    Panic,
    /// The scene was refused with an empty or multi-line message.
    BadError,
    /// `mesh_scene` reported failures.
    MeshFailure,
    /// `verify` failed (the detail names the invariants).
    VerifyFailed,
    /// Irradiance through the mesh differs from the from-point irradiance.
    MeshVsExact,
    /// The interpolant's elements do not tile a receiver.
    Interpolant,
    /// The case took longer than the time limit.
    Slow,
}

impl FindingKind {
    /// Every kind, in report order.
    pub const ALL: [FindingKind; 7] = [
        FindingKind::Panic,
        FindingKind::BadError,
        FindingKind::MeshFailure,
        FindingKind::VerifyFailed,
        FindingKind::MeshVsExact,
        FindingKind::Interpolant,
        FindingKind::Slow,
    ];

    /// The kind's name in reports and file names (`mesh-failure`, ...).
    pub fn name(self) -> &'static str {
        match self {
            FindingKind::Panic => "panic",
            FindingKind::BadError => "bad-error",
            FindingKind::MeshFailure => "mesh-failure",
            FindingKind::VerifyFailed => "verify-failed",
            FindingKind::MeshVsExact => "mesh-vs-exact",
            FindingKind::Interpolant => "interpolant",
            FindingKind::Slow => "slow",
        }
    }
}

impl std::fmt::Display for FindingKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How one scene text fared.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Refused with a clean one-line message (the message).
    CleanError(String),
    /// Loaded, meshed and passed every check.
    Passed,
    /// Failed: the kind and a one-paragraph description.
    Finding(FindingKind, String),
}

impl Outcome {
    /// A short name of how the case failed, finer than the kind: for
    /// `verify-failed` the invariants that failed (`verify-failed:purity+coverage`),
    /// for `mesh-failure` whether it is the coverage check, the discovery cap or
    /// a failure while tracing, for `mesh-vs-exact` whether a point was in no
    /// face. Minimising keeps it.
    pub fn signature(&self) -> String {
        let (kind, detail) = match self {
            Outcome::CleanError(_) => return "clean-error".into(),
            Outcome::Passed => return "passed".into(),
            Outcome::Finding(k, d) => (*k, d.as_str()),
        };
        let what: Vec<&str> = match kind {
            FindingKind::VerifyFailed => ["purity", "spurious", "coverage", "exactness"]
                .into_iter()
                .filter(|w| detail.contains(w))
                .collect(),
            FindingKind::MeshFailure => {
                let mut w = Vec::new();
                if detail.contains("the mesh faces cover") {
                    w.push("coverage");
                }
                if detail.contains("events discovered") {
                    w.push("discovery-cap");
                }
                if detail.contains(": event ") {
                    w.push("tracing");
                }
                if w.is_empty() {
                    w.push("other");
                }
                w
            }
            FindingKind::MeshVsExact if detail.contains("in no face") => vec!["no-face"],
            _ => vec![],
        };
        if what.is_empty() {
            kind.name().into()
        } else {
            format!("{}:{}", kind.name(), what.join("+"))
        }
    }

    /// The kind of finding, if it is one.
    pub fn finding(&self) -> Option<FindingKind> {
        match self {
            Outcome::Finding(k, _) => Some(*k),
            _ => None,
        }
    }
}

/// Parameters of the checks.
#[derive(Clone, Copy, Debug)]
pub struct CheckOptions {
    /// Points sampled by `verify`.
    pub verify_samples: usize,
    /// Random points at which mesh and from-point irradiance are compared.
    pub exact_points: usize,
    /// Largest difference allowed, relative to the largest of the exact
    /// irradiance, `floor` times the unoccluded irradiance and `absolute`
    /// times the light's radiance (the round-off of Lambert's sum, whose terms
    /// are of the order of the radiance).
    pub relative: f64,
    /// See `relative`.
    pub floor: f64,
    /// See `relative`.
    pub absolute: f64,
    /// Seed of the random points.
    pub seed: u64,
}

impl Default for CheckOptions {
    fn default() -> Self {
        CheckOptions {
            verify_samples: 1000,
            exact_points: 300,
            relative: 1e-9,
            floor: 1e-3,
            absolute: 1e-6,
            seed: 1,
        }
    }
}

/// The text of a panic's payload.
pub fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic with a non-text payload".into())
}

/// Whether an error message is clean: non-empty, one line, not just blanks.
pub fn is_clean_message(message: &str) -> bool {
    !message.trim().is_empty() && !message.contains('\n') && !message.contains('\r')
}

/// Check one scene text (see the module documentation). Panics anywhere in
/// loading or checking are caught and reported as [`FindingKind::Panic`].
pub fn check(text: &str, options: &CheckOptions) -> Outcome {
    match catch_unwind(AssertUnwindSafe(|| check_unguarded(text, options))) {
        Ok(outcome) => outcome,
        Err(p) => Outcome::Finding(FindingKind::Panic, panic_message(p.as_ref())),
    }
}

/// Load a scene text as the command line does (`fuzz.json` names it).
pub fn load(text: &str) -> Result<Scene, String> {
    let desc = json::parse(text, "fuzz.json").map_err(|e| e.to_string())?;
    Scene::build(desc, "fuzz.json").map_err(|e| e.to_string())
}

fn check_unguarded(text: &str, options: &CheckOptions) -> Outcome {
    let scene = match load(text) {
        Ok(s) => s,
        Err(message) if is_clean_message(&message) => return Outcome::CleanError(message),
        Err(message) => {
            return Outcome::Finding(
                FindingKind::BadError,
                format!("the scene is refused with an unclean message: {message:?}"),
            )
        }
    };
    let mesh = mesh::mesh_scene(&scene);
    if !mesh.failures.is_empty() {
        let all: Vec<String> = mesh.failures.iter().map(|f| f.to_string()).collect();
        return Outcome::Finding(FindingKind::MeshFailure, all.join("; "));
    }
    let v = match mesh::verify(&scene, &mesh, options.verify_samples, options.seed) {
        Ok(v) => v,
        Err(e) => return Outcome::Finding(FindingKind::VerifyFailed, e.to_string()),
    };
    if !v.passed {
        let mut failed = Vec::new();
        if !(v.purity >= VERIFY_PURITY) {
            failed.push(format!(
                "purity {} of {} points",
                v.purity,
                v.samples - v.excluded_near_edges
            ));
        }
        if v.spurious_edges != 0 {
            failed.push(format!("{} spurious edges", v.spurious_edges));
        }
        if !((v.coverage_min - 1.0).abs() <= VERIFY && (v.coverage_max - 1.0).abs() <= VERIFY) {
            failed.push(format!(
                "coverage {:.12}..{:.12}",
                v.coverage_min, v.coverage_max
            ));
        }
        if !(v.exactness_max_rel <= VERIFY) {
            failed.push(format!("exactness {:.3e}", v.exactness_max_rel));
        }
        return Outcome::Finding(FindingKind::VerifyFailed, failed.join(", "));
    }
    if let Some(detail) = mesh_vs_exact(&scene, &mesh, options) {
        return Outcome::Finding(FindingKind::MeshVsExact, detail);
    }
    if let Some(detail) = interpolant_tiles(&scene, &mesh) {
        return Outcome::Finding(FindingKind::Interpolant, detail);
    }
    Outcome::Passed
}

/// Whether the default interpolant (structured sampling, quadratic
/// elements) tiles every receiver: elements of positive area whose areas
/// sum to the receiver's faces' within the relative tolerance of
/// `verify`'s coverage. Returns a description of the first receiver that
/// fails.
pub fn interpolant_tiles(scene: &Scene, mesh: &SceneMesh) -> Option<String> {
    let options = crate::interpolation::Options::default();
    let all = crate::interpolation::interpolate_with(scene, mesh, &options);
    mesh.receivers.iter().zip(&all.receivers).find_map(|(m, i)| {
        let faces: f64 = m.faces.iter().map(|f| f.area).sum();
        let areas: Vec<f64> = (0..i.elements.len())
            .map(|e| {
                let [a, b, c] = i.corners(e);
                0.5 * (b - a).perp_dot(c - a)
            })
            .collect();
        let total: f64 = areas.iter().sum();
        let flat = areas.iter().filter(|&&a| !(a > 0.0)).count();
        let off = (total - faces).abs() / faces.max(f64::MIN_POSITIVE);
        (flat > 0 || !(off <= COVERAGE_CHECK)).then(|| {
            format!(
                "the interpolant of polygon {} has {flat} flat elements of {} and covers {total:e} of its faces' {faces:e}",
                i.polygon,
                areas.len()
            )
        })
    })
}

/// Compare irradiance through the mesh with from-point irradiance at random
/// points (area-uniform; points within the point-on-polygon tolerance of a
/// mesh edge are skipped, as in `verify`). Both are evaluated at the same
/// point of the receiver's frame. Returns a description of the worst
/// disagreement beyond the tolerance.
pub fn mesh_vs_exact(scene: &Scene, mesh: &SceneMesh, options: &CheckOptions) -> Option<String> {
    let sampler = match SurfaceSampler::new(scene) {
        Ok(s) => s,
        Err(e) => return Some(e.to_string()),
    };
    let tol = scene.tolerance().point_on_polygon;
    let mut rng = Pcg64::seed_from_u64(options.seed ^ 0x9e37_79b9_7f4a_7c15);
    let mut worst: Option<(f64, String)> = None;
    for _ in 0..options.exact_points {
        let (id, p) = sampler.sample(&mut rng);
        let rm = &mesh.receivers[id as usize];
        let local = rm.receiver.frame.to_local(p);
        if rm.distance_to_edges(local) <= tol {
            continue;
        }
        let q = rm.receiver.query(local);
        let exact = irradiance::value_at_point(scene, &q);
        let Some(through_mesh) = rm.irradiance_value(scene, local) else {
            return Some(format!(
                "point {} of polygon {id} is in no face of its mesh",
                q.point
            ));
        };
        let unoccluded = irradiance::unoccluded(scene, &q);
        let scale = exact
            .abs()
            .max(options.floor * unoccluded)
            .max(options.absolute * scene.light().radiance);
        let err = (through_mesh - exact).abs();
        if !(err <= options.relative * scale) {
            let rel = err / scale;
            if worst.as_ref().is_none_or(|w| rel > w.0 || rel.is_nan()) {
                worst = Some((
                    rel,
                    format!(
                        "at {} on polygon {id}: mesh {through_mesh:e}, exact {exact:e} (relative {rel:.3e}, unoccluded {unoccluded:e})",
                        q.point
                    ),
                ));
            }
        }
    }
    worst.map(|w| w.1)
}
