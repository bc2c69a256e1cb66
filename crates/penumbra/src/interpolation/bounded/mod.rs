//! Interpolants with a bound on their error (paper Secs. IV-A, VI-C, VI-D;
//! `docs/ARCHITECTURE.md`, *Interpolants*).
//!
//! The paper's error estimates (Eqs. 2, 4 and 6, Sec. VI-D) are heuristics:
//! Eq. 6 holds only where irradiance is monotonic, which is not guaranteed,
//! and Eqs. 2 and 4 need derivative bounds no stage computes. A bounded
//! build instead *checks* every element against the exact irradiance and
//! refines where the check fails:
//!
//! 1. the interpolant the options describe is built ([`super::build`]'s
//!    stages), with the tolerances [`tolerances`] chooses for the bound `E`;
//! 2. every element not in umbra is sampled ([`check_element`]: a
//!    barycentric lattice, or at a singular vertex a grid in the element's
//!    `(r, t)` parameters reaching `r = 10^-6`) against its own face's exact
//!    irradiance ([`ReceiverMesh::face_irradiance`], the value the mesh
//!    stores for the points of that face);
//! 3. the elements whose largest sampled error exceeds [`CHECK_SHARE`]
//!    times `E` (the margin covers the error between samples) get a side
//!    split at its midpoint, through the machinery of adaptive subdivision
//!    (Sec. IV-A: on a map edge both faces get the node; inside a face the
//!    face does), their faces are triangulated again and the elements
//!    rebuilt; elements that passed and did not change are not checked
//!    again;
//! 4. until every element passes, or the failing ones have no side longer
//!    than [`MIN_SIDE`] (relative to the scene's diameter), or
//!    [`MAX_REFINEMENTS`] passes were made. What is left is reported
//!    ([`BoundReport::unresolved`]), never hidden.
//!
//! The side split is the longest one of the element (longest-side
//! bisection keeps the triangles' angles bounded away from 0, which Eq. 2's
//! `1 / sin theta` asks for); at a singular vertex, where the worst sample
//! lies near the vertex, the side opposite it (refining the fan in angle).
//!
//! **Singular vertices** (Sec. III, Fig. 4): irradiance there is
//! multi-valued, a limit that depends on the direction of approach. The
//! degenerate tensor-product elements of Sec. VI-C take their values at the
//! vertex from Eq. 5, which spreads `[0, L_max]` over the fan by angle;
//! "this is an approximation, since it would be necessary to compute the
//! limit values of irradiance along each edge". No refinement can make
//! Eq. 5's values converge, so a bounded build computes those limits: along
//! each side `s-a`, `s-b` of a fan triangle (shared by the two triangles on
//! it, each its own on a D0 edge) and along its middle direction
//! (`singular::limit`). The element's value at `s` then interpolates the
//! exact limit quadratically in `t`, and splitting the side opposite `s`
//! refines it; splitting `s-a`, `s-b` refines the rest. The umbra and light
//! triangles at `s` keep their own face's value there, which the fan's
//! limits along the shared sides equal to rounding (irradiance is
//! continuous across the penumbra's D1 and D2 edges).
//!
//! **D0 edges** (where objects touch): irradiance jumps across them, and
//! the elements on either side use their own face's values there
//! (`NodeValues`); each element is checked against its own face,
//! so the bound holds on both sides up to the edge.
//!
//! **What is bounded.** The check samples; it does not prove. Between
//! samples the error can exceed the largest sampled one; the margin
//! `1 - CHECK_SHARE` and the lattice's density make that unlikely for the
//! smooth irradiance inside a face, and the acceptance tests measure the
//! largest error at 100,000 random receiver points against the from-point
//! exact irradiance. Where point location puts a point in the element
//! across a shared side (within rounding of it), both elements are bounded
//! there.
//!
//! The check of an element is `check`'s ([`check_element`]), the
//! refinement of a receiver `refinement`'s; this module chooses the
//! tolerances, runs both over the receivers and reports.
//!
//! ```
//! use penumbra::interpolation::{self, structured, Options};
//! use penumbra::{mesh, scene::builtin};
//! let scene = builtin::load("cornell-box", 0).unwrap();
//! let m = mesh::mesh_scene(&scene);
//! let e = 1e-3 * structured::irradiance_scale(&scene);
//! let (i, _, report) = interpolation::build_bounded(&scene, &m, &Options::default(), e);
//! assert_eq!(report.unresolved, 0);
//! assert!(report.worst <= e && report.nodes == i.degree_stats().node_values);
//! ```

mod check;
mod refinement;

use std::time::Instant;

use serde::Serialize;

use super::stages::{staged, structured_sampling, subdivided_domain};
use super::{DegreeSelection, Interpolant, Options, ReceiverInterpolant, Timings};
use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::scene::Scene;
pub use check::check_element;
use refinement::refine;

/// An element passes its check when its largest sampled error is at most
/// this share of the bound: the rest is the margin for the error between
/// samples.
pub const CHECK_SHARE: f64 = 0.8;

/// Samples per side of the check lattice: a triangle is sampled at the
/// `(n + 1)(n + 2) / 2` points of barycentric coordinates `k / n`.
pub const CHECK_LATTICE: usize = 8;

/// Refinement passes, at most.
pub const MAX_REFINEMENTS: u32 = 40;

/// No side shorter than this (relative to the scene's diameter) is split:
/// an element failing with every side that short is left unresolved.
pub const MIN_SIDE: f64 = 2e-6;

/// What a bounded build chose and found ([`build_bounded`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct BoundReport {
    /// The bound asked for, `E` (W/m^2).
    pub max_error: f64,
    /// Elements pass when their largest sampled error is at most this
    /// ([`CHECK_SHARE`] times `E`).
    pub check_tol: f64,
    /// The degree selection's linear tolerance it used (W/m^2; Sec. VI-A).
    pub linear_tol: Option<f64>,
    /// The structured sampling's refinement tolerance it used (a share of
    /// each receiver's unoccluded maximum; Sec. IV).
    pub structured_tol: Option<f64>,
    /// The adaptive subdivision's `eps` it started from (W/m^2; Sec. IV-A).
    pub eps: Option<f64>,
    /// Refinement passes (the most over the receivers).
    pub passes: u32,
    /// Sides split by the refinement.
    pub split_sides: usize,
    /// Element checks made (over every pass).
    pub checks: usize,
    /// Sample points evaluated by the checks.
    pub points: usize,
    /// Sample points whose exact value was not finite (left out).
    pub nonfinite: usize,
    /// The largest sampled error of the final interpolant (W/m^2).
    pub worst: f64,
    /// Elements of the final interpolant still above `check_tol`: their
    /// sides were all shorter than [`MIN_SIDE`], or the passes ran out.
    pub unresolved: usize,
    /// Of those, the elements with a corner at a vertex on a D0 edge
    /// (where objects touch, singular vertices among them).
    pub unresolved_at_contacts: usize,
    /// Of those, the elements failing at a corner that is no contact
    /// vertex: there the node's value, shared by the faces around it, is
    /// not the element's own face's (the mesh's faces disagree at the node,
    /// by more than the tolerance: a curved edge's polyline, or a jump the
    /// mesh does not mark D0), which no split changes.
    pub mismatched: usize,
    /// Their total area (m^2).
    pub unresolved_area: f64,
    /// Elements of no area to rounding (their corners collinear), not
    /// checked: no point is inside them.
    pub degenerate: usize,
    /// Exact values the final interpolant stores.
    pub nodes: usize,
    /// Its elements.
    pub elements: usize,
    /// Wall-clock seconds of the whole build.
    pub seconds: f64,
}

impl BoundReport {
    /// The report of two sets of receivers of one build.
    fn add(self, o: BoundReport) -> BoundReport {
        BoundReport {
            passes: self.passes.max(o.passes),
            split_sides: self.split_sides + o.split_sides,
            checks: self.checks + o.checks,
            points: self.points + o.points,
            nonfinite: self.nonfinite + o.nonfinite,
            worst: self.worst.max(o.worst),
            unresolved: self.unresolved + o.unresolved,
            unresolved_at_contacts: self.unresolved_at_contacts + o.unresolved_at_contacts,
            mismatched: self.mismatched + o.mismatched,
            unresolved_area: self.unresolved_area + o.unresolved_area,
            degenerate: self.degenerate + o.degenerate,
            nodes: self.nodes + o.nodes,
            elements: self.elements + o.elements,
            ..self
        }
    }

    /// One line for a terminal: what was chosen and found.
    ///
    /// ```
    /// let r = penumbra::interpolation::BoundReport { max_error: 1e-3, ..Default::default() };
    /// assert!(r.summary().starts_with("max error 1.000e-3"));
    /// ```
    pub fn summary(&self) -> String {
        let tol = |t: Option<f64>| t.map_or_else(|| "none".to_string(), |t| format!("{t:.3e}"));
        let mut s = format!(
            "max error {:.3e} W/m^2: {} nodes, {} elements after {} passes ({} sides split); \
             linear-tol {} W/m^2, ss-tol {}, eps {}; worst sampled error {:.3e} over {} points",
            self.max_error,
            self.nodes,
            self.elements,
            self.passes,
            self.split_sides,
            tol(self.linear_tol),
            tol(self.structured_tol),
            tol(self.eps),
            self.worst,
            self.points,
        );
        if self.unresolved > 0 {
            s.push_str(&format!(
                "; {} elements unresolved ({} at contact vertices, {} where faces disagree at a node; {:.3e} m^2)",
                self.unresolved, self.unresolved_at_contacts, self.mismatched, self.unresolved_area
            ));
        }
        s
    }
}

/// The linear tolerance of degree selection (Sec. VI-A) a bounded build
/// uses when none is given, as a multiple of the bound: a side whose end
/// values differ by less than this is linear. Measured on the built-in
/// scenes, 4 gives the fewest nodes (from 0.5 to 10, and none); the checks
/// refine the elements a linear side makes fail.
pub const LINEAR_TOL_SHARE: f64 = 4.0;

/// The options a bounded build uses for bound `max_error` (W/m^2): the
/// caller's, with the degree selection (Sec. VI-A) at [`LINEAR_TOL_SHARE`]
/// times the bound where the caller gave none (quadratic elements only).
/// The rest is kept: the refinement makes any choice meet the bound, the
/// choice decides the size. (Measured: tying the structured sampling's
/// tolerance, or adaptive subdivision's `eps`, to the bound only adds nodes
/// the checks did not ask for.)
///
/// ```
/// use penumbra::interpolation::{bounded, Options};
/// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
/// let o = bounded::tolerances(&scene, &Options::default(), 1e-4);
/// assert_eq!(o.degree_selection.unwrap().linear_tol, 4e-4);
/// assert_eq!(o.max_error, Some(1e-4));
/// ```
pub fn tolerances(_scene: &Scene, options: &Options, max_error: f64) -> Options {
    let degree_selection = match options.degree_selection {
        None if options.degree == super::Degree::Quadratic => Some(DegreeSelection {
            linear_tol: LINEAR_TOL_SHARE * max_error,
        }),
        given => given,
    };
    Options {
        degree_selection,
        max_error: Some(max_error),
        ..*options
    }
}

/// Interpolate every receiver of `mesh` with an error of at most
/// `max_error` (W/m^2) at every sample point of every element (module
/// documentation): the tolerances from [`tolerances`], then
/// [`build_refined`]. `options.max_error` is not read.
///
/// # Panics
///
/// If `max_error` is not positive and finite.
pub fn build_bounded(
    scene: &Scene,
    mesh: &SceneMesh,
    options: &Options,
    max_error: f64,
) -> (Interpolant, Timings, BoundReport) {
    build_refined(
        scene,
        mesh,
        &tolerances(scene, options, max_error),
        max_error,
    )
}

/// The refinement of the module documentation on the interpolant `options`
/// describe, as they are (see [`build_bounded`] for the tolerances chosen
/// for the bound). Receivers in parallel; the timings are the wall clock of
/// the structured sampling, the initial domains, and the elements with
/// their checks and refinement.
///
/// # Panics
///
/// If `max_error` is not positive and finite.
pub fn build_refined(
    scene: &Scene,
    mesh: &SceneMesh,
    options: &Options,
    max_error: f64,
) -> (Interpolant, Timings, BoundReport) {
    assert!(
        max_error > 0.0 && max_error.is_finite(),
        "max_error must be positive and finite, got {max_error}"
    );
    let all = Instant::now();
    let (built, timings) = staged(
        scene,
        mesh,
        options,
        |m, s| subdivided_domain(scene, m, s, options),
        |m, domain, sampling| refine(scene, m, sampling, domain, options, max_error),
    );
    let (receivers, reports): (Vec<ReceiverInterpolant>, Vec<BoundReport>) =
        built.into_iter().unzip();
    let mut report = reports
        .into_iter()
        .fold(base_report(options, max_error), BoundReport::add);
    report.seconds = all.elapsed().as_secs_f64();
    (Interpolant { receivers }, timings, report)
}

/// The bounded interpolant of one receiver ([`build_bounded`]'s, for
/// [`ReceiverInterpolant::with_options`]).
pub fn receiver(
    scene: &Scene,
    mesh: &ReceiverMesh,
    options: &Options,
    max_error: f64,
) -> (ReceiverInterpolant, BoundReport) {
    let start = Instant::now();
    let options = tolerances(scene, options, max_error);
    let sampling = structured_sampling(scene, mesh, &options);
    let domain = subdivided_domain(scene, mesh, sampling.as_ref(), &options);
    let (i, r) = refine(scene, mesh, sampling, domain, &options, max_error);
    let mut report = base_report(&options, max_error).add(r);
    report.seconds = start.elapsed().as_secs_f64();
    (i, report)
}

fn base_report(options: &Options, max_error: f64) -> BoundReport {
    BoundReport {
        max_error,
        check_tol: CHECK_SHARE * max_error,
        linear_tol: options
            .degree_selection
            .map(|d: DegreeSelection| d.linear_tol),
        structured_tol: options
            .structured
            .then_some(options.structured_tol)
            .flatten(),
        eps: options.subdivision.map(|s| s.eps),
        ..BoundReport::default()
    }
}

#[cfg(test)]
mod tests {
    use super::check::check;
    use super::*;
    use crate::interpolation::structured;

    #[test]
    fn a_bounded_receiver_passes_its_own_check() {
        let scene = crate::scene::builtin::load("cornell-box", 0).unwrap();
        let m = crate::mesh::mesh_receiver(&scene, 0);
        let e = 2e-4 * structured::irradiance_scale(&scene);
        let (i, r) = receiver(&scene, &m, &Options::default(), e);
        assert_eq!(r.unresolved, 0);
        assert!(!i.elements.is_empty());
        for k in 0..i.elements.len() {
            assert!(check(&scene, &m, &i, k).error <= CHECK_SHARE * e);
        }
    }
}
