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
//! ([`super::node_values::NodeValues`]); each element is checked against its own face,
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

use std::time::Instant;

use rayon::prelude::*;
use rustc_hash::{FxHashMap, FxHashSet};
use serde::Serialize;

use super::domain::Domain;
use super::receiver::SideDegrees;
use super::singular::Apex;
use super::stages::{staged, structured_sampling, subdivided_domain};
use super::triangulation::{self, Triangle};
use super::{
    grid, structured, DegreeSelection, Interpolant, Options, ReceiverInterpolant, Timings,
};
use crate::backprojection::FaceClass;
use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::scene::Scene;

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

/// What an element's check found.
#[derive(Clone, Copy, Debug)]
struct Check {
    error: f64,
    /// Barycentric coordinates of the worst sample.
    worst: [f64; 3],
    points: usize,
    nonfinite: usize,
    /// On a singular element: the largest error next to the vertex (from
    /// the interpolation of its limits in `t`), and along its sides from
    /// the vertex (from the interpolation in `r`).
    apex: f64,
    radial: f64,
}

/// The largest difference between element `e` of `i` and the exact
/// irradiance of its face over its check samples, the barycentric
/// coordinates of the worst sample, the number of samples, and of those
/// whose exact value is not finite (left out). The samples: the lattice of
/// [`CHECK_LATTICE`] pulled towards the centroid by a millionth (so that a
/// corner sample is the limit from inside the element where irradiance is
/// multi-valued); on a singular element (Sec. VI-C) the grid of `t = k /
/// 8` by `r` in `{10^-6, 1/16, 1/8, 2/8, .., 1}`.
///
/// ```
/// use penumbra::interpolation::{bounded, Options, ReceiverInterpolant};
/// use penumbra::{mesh, scene::builtin};
/// let scene = builtin::load("cornell-box", 0).unwrap();
/// let m = mesh::mesh_receiver(&scene, 0);
/// let i = ReceiverInterpolant::with_options(&scene, &m, &Options::default());
/// let (error, points) = bounded::check_element(&scene, &m, &i, 0);
/// assert!(error >= 0.0 && points == 45);
/// ```
pub fn check_element(
    scene: &Scene,
    mesh: &ReceiverMesh,
    i: &ReceiverInterpolant,
    e: usize,
) -> (f64, usize) {
    let c = check(scene, mesh, i, e);
    (c.error, c.points)
}

fn check(scene: &Scene, mesh: &ReceiverMesh, i: &ReceiverInterpolant, e: usize) -> Check {
    let el = &i.elements[e];
    let f = el.triangle.face as usize;
    let corners = i.corners(e);
    let at_vertex = el
        .singular
        .map(|k| i.singular[k as usize].corners.map(usize::from));
    let samples = match at_vertex {
        Some(corners) => singular_samples(corners),
        None => lattice(),
    };
    let mut c = Check {
        error: 0.0,
        worst: [1.0 / 3.0; 3],
        points: 0,
        nonfinite: 0,
        apex: 0.0,
        radial: 0.0,
    };
    for l in samples {
        let p = corners[0] * l[0] + corners[1] * l[1] + corners[2] * l[2];
        let exact: f64 = mesh.face_irradiance(scene, f, p);
        c.points += 1;
        if !exact.is_finite() {
            c.nonfinite += 1;
            continue;
        }
        let d = (i.element_value_at(e, l) - exact).abs();
        // A NaN interpolated value fails.
        let d = if d.is_nan() { f64::INFINITY } else { d };
        if d > c.error {
            c.error = d;
            c.worst = l;
        }
        if let Some([ks, ka, kb]) = at_vertex {
            // The row next to the vertex (r = 10^-6), and the sides s-a, s-b.
            if l[ks] >= 1.0 - 2e-6 {
                c.apex = c.apex.max(d);
            }
            if l[ka] == 0.0 || l[kb] == 0.0 {
                c.radial = c.radial.max(d);
            }
        }
    }
    c
}

/// The check lattice, pulled towards the centroid by a millionth.
fn lattice() -> Vec<[f64; 3]> {
    let n = CHECK_LATTICE;
    let pull = 1e-6;
    let mut out = Vec::with_capacity((n + 1) * (n + 2) / 2);
    for a in 0..=n {
        for b in 0..=n - a {
            let l = [a, b, n - a - b].map(|k| k as f64 / n as f64);
            out.push(l.map(|x| x * (1.0 - pull) + pull / 3.0));
        }
    }
    out
}

/// The samples of a singular element with its corners `s`, `a`, `b` at
/// positions `corners` of the triangle: barycentric coordinates of the
/// points `(r, t)`.
fn singular_samples(corners: [usize; 3]) -> Vec<[f64; 3]> {
    let n = CHECK_LATTICE;
    let mut rs = vec![1e-6, 0.5 / n as f64];
    rs.extend((1..=n).map(|k| k as f64 / n as f64));
    let mut out = Vec::with_capacity(rs.len() * (n + 1));
    for &r in &rs {
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let mut l = [0.0; 3];
            l[corners[0]] = 1.0 - r;
            l[corners[1]] = r * (1.0 - t);
            l[corners[2]] = r * t;
            out.push(l);
        }
    }
    out
}

/// An element as checked: face, corners, kind and the bits of the values it
/// evaluates from. An element of the same key evaluates identically.
type Key = (u32, [u32; 3], u8, [u64; 9]);

fn key(i: &ReceiverInterpolant, e: usize) -> Key {
    let el = &i.elements[e];
    let mut values = [0u64; 9];
    let tag = match (el.cell, el.singular) {
        (Some(c), _) => {
            values = i.cells[c as usize].values.map(f64::to_bits);
            8
        }
        (None, Some(s)) => {
            values = i.singular[s as usize].values.map(f64::to_bits);
            16
        }
        (None, None) => {
            for (v, x) in values.iter_mut().zip(&el.values) {
                *v = x.to_bits();
            }
            el.quadratic_sides
                .iter()
                .enumerate()
                .map(|(k, &q)| (q as u8) << k)
                .sum()
        }
    };
    (el.triangle.face, el.triangle.nodes, tag, values)
}

/// The side of failing element `e` to split: the longest side; on a
/// singular element (Sec. VI-C) the side opposite the vertex (refining the
/// fan in angle, which keeps the elements next to the vertex singular)
/// unless the error along the sides from the vertex, which only refining
/// in `r` reduces, is the larger. `None` if no side is longer than
/// `min_side`.
fn side_to_split(i: &ReceiverInterpolant, e: usize, c: &Check, min_side: f64) -> Option<[u32; 2]> {
    let el = &i.elements[e];
    let n = el.triangle.nodes;
    let p = |k: u32| i.domain.nodes[k as usize];
    let length = |s: [u32; 2]| p(s[0]).distance(p(s[1]));
    let longest = |sides: &[[u32; 2]]| {
        sides
            .iter()
            .copied()
            .filter(|&s| length(s) > min_side)
            .max_by(|&x, &y| length(x).total_cmp(&length(y)))
    };
    if let Some(k) = el.singular {
        let [ks, ka, kb] = i.singular[k as usize].corners.map(usize::from);
        let opposite = [n[ka], n[kb]];
        let radial = [[n[ks], n[ka]], [n[ks], n[kb]]];
        let first = if c.radial > c.apex {
            longest(&radial)
        } else {
            longest(&[opposite])
        };
        if first.is_some() {
            return first;
        }
    }
    longest(&[[n[0], n[1]], [n[1], n[2]], [n[2], n[0]]])
}

/// Whether element `e` has no area to rounding (three nodes collinear to
/// rounding where the triangulation kept them: no point is inside it).
fn degenerate(i: &ReceiverInterpolant, e: usize) -> bool {
    let [a, b, c] = i.corners(e);
    let longest = a.distance(b).max(b.distance(c)).max(c.distance(a));
    (b - a).perp_dot(c - a).abs() <= DEGENERATE * longest * longest
}

/// A sample is at a corner when its barycentric coordinate there exceeds this.
const CORNER: f64 = 0.9999;

/// An element is degenerate, and not checked, when twice its area is at
/// most this share of its longest side squared.
const DEGENERATE: f64 = 1e-10;

/// Build, check and refine one receiver's interpolant until its elements
/// pass (module documentation).
fn refine(
    scene: &Scene,
    mesh: &ReceiverMesh,
    sampling: Option<structured::StructuredSampling>,
    (mut domain, mut triangles, grid): (Domain, Vec<Vec<Triangle>>, Option<grid::Grid>),
    options: &Options,
    max_error: f64,
) -> (ReceiverInterpolant, BoundReport) {
    let tol = CHECK_SHARE * max_error;
    let min_side = MIN_SIDE * scene.tolerance().diameter;
    let contacts: FxHashSet<u32> = mesh
        .edges
        .iter()
        .filter(|e| e.order == Some(0))
        .flat_map(|e| e.nodes)
        .collect();
    // Vertices on D0 edges treated as singular (beyond the map's singular
    // vertices): those where an element failed nearest to them.
    let mut touching: Vec<u32> = Vec::new();
    let singular_vertices: FxHashSet<u32> = mesh.singular_vertices().into_iter().collect();
    let singular_elements = options.singular && options.degree == super::Degree::Quadratic;
    let mut passed: FxHashMap<Key, f64> = FxHashMap::default();
    let mut report = BoundReport::default();
    let mut pass = 0;
    loop {
        let cells = grid
            .as_ref()
            .map_or_else(Vec::new, |g| grid::cells(mesh, &domain, g, &triangles));
        let i = ReceiverInterpolant::from_domain(
            scene,
            mesh,
            (domain.clone(), triangles.clone(), cells),
            sampling.clone(),
            options,
            SideDegrees::Options,
            Apex::Limits(&touching),
        );
        let keys: Vec<Key> = (0..i.elements.len()).map(|e| key(&i, e)).collect();
        let todo: Vec<usize> = (0..i.elements.len())
            .filter(|&e| {
                mesh.faces[i.elements[e].triangle.face as usize].class != FaceClass::Umbra
                    && !passed.contains_key(&keys[e])
                    && !degenerate(&i, e)
            })
            .collect();
        let checks: Vec<Check> = todo
            .par_iter()
            .map(|&e| check(scene, mesh, &i, e))
            .collect();
        let mut failed: Vec<(usize, Check)> = Vec::new();
        for (&e, c) in todo.iter().zip(checks) {
            report.checks += 1;
            report.points += c.points;
            report.nonfinite += c.nonfinite;
            if c.error <= tol {
                passed.insert(keys[e], c.error);
            } else {
                failed.push((e, c));
            }
        }
        let mut dirty: Vec<usize> = Vec::new();
        let mut added = false;
        if !failed.is_empty() && pass < MAX_REFINEMENTS {
            let edge_sides = domain.edge_sides(mesh);
            let mut decided: FxHashSet<[u32; 2]> = FxHashSet::default();
            for (e, c) in &failed {
                let el = &i.elements[*e];
                // Worst next to a corner where objects touch, not yet singular:
                // irradiance may be multi-valued there (Sec. III).
                let near = (0..3)
                    .find(|&k| c.worst[k] > 0.5)
                    .map(|k| el.triangle.nodes[k]);
                if let Some(v) = near.filter(|v| {
                    singular_elements
                        && el.singular.is_none()
                        && contacts.contains(v)
                        && !singular_vertices.contains(v)
                        && !touching.contains(v)
                }) {
                    touching.push(v);
                    added = true;
                    continue;
                }
                // Worst at a corner: the node's value (shared with the faces
                // around it) is not this face's there, and no split moves
                // the node.
                if el.singular.is_none() && c.worst.iter().any(|&x| x > CORNER) {
                    continue;
                }
                let Some([a, b]) = side_to_split(&i, *e, c, min_side) else {
                    continue;
                };
                if !decided.insert([a.min(b), a.max(b)]) {
                    continue;
                }
                report.split_sides += 1;
                match edge_sides.get(&[a.min(b), a.max(b)]) {
                    Some(&k) => {
                        domain.split_side(mesh, k as usize, a, b);
                        let faces = mesh.edges[k as usize].faces;
                        dirty.extend(faces.into_iter().flatten().map(|g| g as usize));
                    }
                    None => {
                        let f = i.elements[*e].triangle.face as usize;
                        domain.split_inner_side(f, a, b);
                        dirty.push(f);
                    }
                }
            }
        }
        if dirty.is_empty() && !added {
            report.passes = pass;
            report.worst = (0..i.elements.len())
                .filter_map(|e| passed.get(&keys[e]).copied())
                .chain(failed.iter().map(|(_, c)| c.error))
                .fold(0.0, f64::max);
            report.unresolved = failed.len();
            for (e, c) in &failed {
                let el = &i.elements[*e];
                if el.singular.is_none() && c.worst.iter().any(|&x| x > CORNER) {
                    report.mismatched += 1;
                }
                if el.triangle.nodes.iter().any(|n| contacts.contains(n)) {
                    report.unresolved_at_contacts += 1;
                }
                report.unresolved_area += triangulation::area(&i.domain.nodes, &el.triangle).abs();
            }
            report.degenerate = (0..i.elements.len()).filter(|&e| degenerate(&i, e)).count();
            report.nodes = i.degree_stats().node_values;
            report.elements = i.elements.len();
            return (i, report);
        }
        dirty.sort_unstable();
        dirty.dedup();
        for f in dirty {
            triangles[f] = triangulation::triangulate_face(mesh, &domain, f).0;
        }
        pass += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lattice_covers_the_triangle_and_the_singular_grid_reaches_the_vertex() {
        let l = lattice();
        assert_eq!(l.len(), 45);
        assert!(l
            .iter()
            .all(|b| (b.iter().sum::<f64>() - 1.0).abs() < 1e-12));
        assert!(l.iter().any(|b| b[0] > 0.999_99));
        let s = singular_samples([1, 2, 0]);
        assert!(s.iter().any(|b| b[1] > 1.0 - 2e-6));
        assert!(s
            .iter()
            .all(|b| b.iter().all(|&x| (0.0..=1.0).contains(&x))));
    }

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
