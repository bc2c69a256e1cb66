//! Structured sampling of the unoccluded irradiance of a receiver (paper
//! Sec. IV, after Drettakis & Fiume \[11\]; see also Sec. II-A and Fig. 10(a);
//! `docs/ARCHITECTURE.md`, *Interpolants*).
//!
//! Before the discontinuity mesh is taken into account, the receiver is
//! treated as if nothing occluded it: its irradiance is Lambert's formula over
//! its effective source alone (the light clipped by the receiver's plane).
//! That function is conjectured unimodal for a convex light (Sec. II-A), so
//! it is segmented by
//!
//! 1. its **maximum** over the receiver polygon: the critical point where the
//!    gradient vanishes if it lies inside, else the maximum on the boundary;
//! 2. its **inflection points** along the two axes of the receiver's frame
//!    through the maximum: where the second derivative along the axis
//!    changes sign, so that the function is convex or concave between them;
//! 3. the **subdivision lines**: `u = const` and `v = const` through the
//!    maximum and through every inflection point, clipped to the receiver
//!    (Fig. 10(a)).
//!
//! Gradient and Hessian are exact: the same Lambert evaluation as
//! [`crate::irradiance`], in second-order dual numbers
//! ([`Hyper3`], `geometry::real`), the analytic derivatives the
//! paper takes from the irradiance Jacobian (Sec. II-C) instead of \[11\]'s
//! numerical ones.
//!
//! Lengths are relative to the **receiver size**, the larger side of the
//! receiver's bounding box in its frame ([`receiver_size`]).
//!
//! ```
//! use penumbra::events::Receiver;
//! use penumbra::interpolation::structured::structured_sampling;
//! use penumbra::scene::builtin;
//! let scene = builtin::load("simple-desk", 0).unwrap();
//! let r = Receiver::new(&scene, 0);
//! let s = structured_sampling(&scene, &r).unwrap();
//! assert!(s.max_value > 0.0);
//! assert!(s.u_lines.contains(&s.maximum.x) && s.v_lines.contains(&s.maximum.y));
//! assert!(s.u_lines.windows(2).all(|w| w[0] < w[1]));
//! ```

use glam::{DMat2, DVec2};

use crate::backprojection::EffectiveSource;
use crate::events::Receiver;
use crate::geometry::polygon2d::{distance_to_boundary, winding_number};
use crate::geometry::real::{Hyper3, Real, V3};
use crate::irradiance::lambert;
use crate::scene::Scene;

/// Cells per side of the coarse grid whose best point starts the search for
/// the interior maximum (a unimodal function needs no more than a start in
/// the right basin).
const START_GRID: usize = 24;
/// Newton iterations before the interior search gives up.
const NEWTON_ITERATIONS: usize = 100;
/// Largest step of the interior search, in receiver sizes: keeps a step from
/// a nearly flat start from leaving for infinity.
const MAX_STEP: f64 = 0.25;
/// Converged when the step is below this, in receiver sizes (far below the
/// precision asked, above the rounding of the gradient near the maximum).
const STEP_CONVERGED: f64 = 1e-11;
/// The interior search gives up beyond this distance from the receiver, in
/// receiver sizes (the critical point of the plane is far off it).
const MAX_WANDER: f64 = 4.0;
/// Samples of the tangential derivative per receiver edge (brackets of the
/// boundary maximum).
const EDGE_SAMPLES: usize = 64;
/// Samples of the second derivative per receiver size along an axis
/// (brackets of the inflection points; two closer than this may be missed:
/// on every built-in receiver they are far further apart, the tests' scan at
/// 4000 per size finds no other).
const AXIS_SAMPLES_PER_SIZE: f64 = 256.0;
/// Bisection steps on a bracket: enough to reach rounding from any bracket.
const BISECTIONS: usize = 80;
/// Distance, in receiver sizes, within which a point counts as on the
/// receiver's boundary (an axis running along an edge stays on it).
const ON_BOUNDARY: f64 = 1e-9;

/// The structured sampling of one receiver (paper Sec. IV, Fig. 10(a)):
/// the maximum of its unoccluded irradiance, the inflection points along the
/// frame's axes through it, and the subdivision lines. Everything is in the
/// receiver's 2D frame ([`Receiver::frame`]).
///
/// ```
/// use penumbra::events::Receiver;
/// use penumbra::interpolation::structured::structured_sampling;
/// use penumbra::scene::builtin;
/// let scene = builtin::load("cornell-box", 0).unwrap();
/// let floor = Receiver::new(&scene, 0);
/// let s = structured_sampling(&scene, &floor).unwrap();
/// // The lines through the maximum are among the subdivision lines.
/// assert!(s.u_lines.contains(&s.maximum.x));
/// assert_eq!(s.u_lines.len(), s.u_inflections.len() + 1);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct StructuredSampling {
    /// Where the unoccluded irradiance is largest over the receiver polygon.
    pub maximum: DVec2,
    /// The unoccluded irradiance there.
    pub max_value: f64,
    /// Whether the maximum is the interior critical point (the gradient
    /// vanishes there) rather than a point of the boundary.
    pub interior_maximum: bool,
    /// `u` of the inflection points on the line `v = maximum.y`, sorted.
    pub u_inflections: Vec<f64>,
    /// `v` of the inflection points on the line `u = maximum.x`, sorted.
    pub v_inflections: Vec<f64>,
    /// `u` of the lines added by refinement ([`refined_structured_sampling`]), sorted.
    pub u_refined: Vec<f64>,
    /// `v` of the lines added by refinement, sorted.
    pub v_refined: Vec<f64>,
    /// The subdivision lines `u = const`: `maximum.x`,
    /// [`Self::u_inflections`] and [`Self::u_refined`], sorted.
    pub u_lines: Vec<f64>,
    /// The subdivision lines `v = const`: `maximum.y`,
    /// [`Self::v_inflections`] and [`Self::v_refined`], sorted.
    pub v_lines: Vec<f64>,
}

impl StructuredSampling {
    /// The subdivision lines clipped to the receiver polygon (Fig. 10(a)):
    /// the `u = const` lines first, then the `v = const` ones, each as the
    /// segments of it inside the polygon (several where it is not convex).
    ///
    /// ```
    /// use penumbra::events::Receiver;
    /// use penumbra::interpolation::structured::structured_sampling;
    /// use penumbra::scene::builtin;
    /// let scene = builtin::load("simple-desk", 0).unwrap();
    /// let r = Receiver::new(&scene, 0);
    /// let s = structured_sampling(&scene, &r).unwrap();
    /// let segments = s.segments(&r);
    /// assert!(segments.len() >= s.u_lines.len() + s.v_lines.len());
    /// ```
    pub fn segments(&self, receiver: &Receiver) -> Vec<(DVec2, DVec2)> {
        let poly = &receiver.local;
        let along = |origin: DVec2, dir: DVec2| {
            line_intervals(poly, origin, dir)
                .into_iter()
                .map(move |(t0, t1)| (origin + dir * t0, origin + dir * t1))
        };
        let verticals = self
            .u_lines
            .iter()
            .flat_map(|&u| along(DVec2::new(u, 0.0), DVec2::Y));
        let horizontals = self
            .v_lines
            .iter()
            .flat_map(|&v| along(DVec2::new(0.0, v), DVec2::X));
        verticals.chain(horizontals).collect()
    }
}

/// The unoccluded irradiance of a receiver as a function of its frame's 2D
/// coordinates: Lambert's formula over the effective source, no occluders
/// (zero behind the light's plane, as [`crate::irradiance::unoccluded`]).
///
/// ```
/// use glam::DVec2;
/// use penumbra::events::Receiver;
/// use penumbra::interpolation::structured::UnoccludedField;
/// use penumbra::{irradiance, scene::builtin};
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let r = Receiver::new(&scene, 0);
/// let f = UnoccludedField::new(&scene, &r).unwrap();
/// let p = r.local[0].lerp(r.local[2], 0.5);
/// let e = irradiance::unoccluded(&scene, &r.query(p));
/// assert!((f.value(p) - e).abs() <= 1e-12 * e);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct UnoccludedField<'a> {
    receiver: &'a Receiver,
    source: &'a EffectiveSource,
    radiance: f64,
    light_plane: crate::geometry::Plane,
}

/// Value, gradient and Hessian of a function of the receiver's 2D frame.
///
/// ```
/// use glam::{DMat2, DVec2};
/// use penumbra::interpolation::structured::Local2;
/// // f(u, v) = u^2 + u v at (1, 2).
/// let j = Local2 {
///     value: 3.0,
///     gradient: DVec2::new(4.0, 1.0),
///     hessian: DMat2::from_cols(DVec2::new(2.0, 1.0), DVec2::new(1.0, 0.0)),
/// };
/// assert_eq!(j.hessian * DVec2::X, DVec2::new(2.0, 1.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Local2 {
    /// Value.
    pub value: f64,
    /// Gradient (`d/du`, `d/dv`).
    pub gradient: DVec2,
    /// Hessian (symmetric).
    pub hessian: DMat2,
}

impl<'a> UnoccludedField<'a> {
    /// The field of `receiver`, `None` when no light reaches its plane.
    ///
    /// ```
    /// use penumbra::events::Receiver;
    /// use penumbra::interpolation::structured::UnoccludedField;
    /// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
    /// assert!(UnoccludedField::new(&scene, &Receiver::new(&scene, 0)).is_some());
    /// ```
    pub fn new(scene: &Scene, receiver: &'a Receiver) -> Option<Self> {
        let source = receiver.source.as_ref()?;
        Some(UnoccludedField {
            receiver,
            source,
            radiance: scene.light().radiance,
            light_plane: scene.light().plane,
        })
    }

    /// Whether local point `p` is strictly in front of the light's plane
    /// (elsewhere no light reaches it).
    ///
    /// ```
    /// use penumbra::events::Receiver;
    /// use penumbra::interpolation::structured::UnoccludedField;
    /// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
    /// let r = Receiver::new(&scene, 0);
    /// assert!(UnoccludedField::new(&scene, &r).unwrap().lit(r.local[0]));
    /// ```
    pub fn lit(&self, p: DVec2) -> bool {
        self.light_plane
            .signed_distance(self.receiver.frame.to_world(p))
            > 0.0
    }

    /// Lambert's formula at `p` in number type `T`, with the point as `T`'s
    /// differentiation variable.
    fn lambert_at<T: Real>(&self, p: DVec2) -> T {
        let x = T::point(self.receiver.frame.to_world(p));
        let dirs: Vec<V3<T>> = self
            .source
            .vertices
            .iter()
            .map(|&w| V3::constant(w) - x)
            .collect();
        lambert(&[dirs], self.receiver.plane.normal, self.radiance)
    }

    /// The unoccluded irradiance at local point `p`.
    ///
    /// ```
    /// use penumbra::events::Receiver;
    /// use penumbra::interpolation::structured::UnoccludedField;
    /// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
    /// let r = Receiver::new(&scene, 0);
    /// assert!(UnoccludedField::new(&scene, &r).unwrap().value(r.local[0]) > 0.0);
    /// ```
    pub fn value(&self, p: DVec2) -> f64 {
        if self.lit(p) {
            self.lambert_at::<f64>(p)
        } else {
            0.0
        }
    }

    /// Value, exact gradient and exact Hessian at local point `p`, with
    /// respect to the frame's coordinates (all zero where unlit).
    ///
    /// ```
    /// use penumbra::events::Receiver;
    /// use penumbra::interpolation::structured::UnoccludedField;
    /// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
    /// let r = Receiver::new(&scene, 0);
    /// let f = UnoccludedField::new(&scene, &r).unwrap();
    /// let j = f.derivatives(r.local[0]);
    /// assert_eq!(j.value, f.value(r.local[0]));
    /// assert_eq!(j.hessian.x_axis.y, j.hessian.y_axis.x);
    /// ```
    pub fn derivatives(&self, p: DVec2) -> Local2 {
        if !self.lit(p) {
            return Local2 {
                value: 0.0,
                gradient: DVec2::ZERO,
                hessian: DMat2::ZERO,
            };
        }
        let e: Hyper3 = self.lambert_at(p);
        let (u, v) = (self.receiver.frame.u, self.receiver.frame.v);
        let (hu, hv) = (e.h * u, e.h * v);
        // The Hessian is symmetric up to rounding; its two mixed entries are
        // averaged so that the 2D one is exactly symmetric.
        let uv = 0.5 * (u.dot(hv) + v.dot(hu));
        Local2 {
            value: e.v,
            gradient: DVec2::new(e.d.dot(u), e.d.dot(v)),
            hessian: DMat2::from_cols(DVec2::new(u.dot(hu), uv), DVec2::new(uv, v.dot(hv))),
        }
    }

    /// The second derivative at `p` along the unit direction `dir`.
    fn curvature(&self, p: DVec2, dir: DVec2) -> f64 {
        dir.dot(self.derivatives(p).hessian * dir)
    }
}

/// The receiver size lengths are measured in: the larger side of the
/// bounding box of its polygon in its frame.
///
/// ```
/// use glam::DVec2;
/// let square = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(2.0, 1.0), DVec2::Y];
/// assert_eq!(penumbra::interpolation::structured::receiver_size(&square), 2.0);
/// ```
pub fn receiver_size(polygon: &[DVec2]) -> f64 {
    let (lo, hi) = bounds(polygon);
    (hi - lo).max_element()
}

/// Bounding box of a polygon.
fn bounds(polygon: &[DVec2]) -> (DVec2, DVec2) {
    polygon.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// Whether `p` is in the closed polygon: inside, or on its boundary within
/// `ON_BOUNDARY` receiver sizes.
fn in_closed(polygon: &[DVec2], p: DVec2, size: f64) -> bool {
    winding_number(polygon, p) != 0 || distance_to_boundary(polygon, p) <= ON_BOUNDARY * size
}

/// The parameter intervals `[t0, t1]` of the line `origin + t dir` inside the
/// closed polygon (boundary included, so that a line along an edge keeps
/// it), sorted; a line only touching the polygon gives none.
///
/// ```
/// use glam::DVec2;
/// use penumbra::interpolation::structured::line_intervals;
/// let square = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
/// assert_eq!(line_intervals(&square, DVec2::new(0.0, 0.5), DVec2::X), vec![(0.0, 1.0)]);
/// // Along the bottom edge.
/// assert_eq!(line_intervals(&square, DVec2::ZERO, DVec2::X), vec![(0.0, 1.0)]);
/// ```
pub fn line_intervals(polygon: &[DVec2], origin: DVec2, dir: DVec2) -> Vec<(f64, f64)> {
    let size = receiver_size(polygon);
    let eps = ON_BOUNDARY * size;
    let n = polygon.len();
    let mut ts = Vec::with_capacity(2 * n);
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        let e = b - a;
        let denom = dir.perp_dot(e);
        // Distances of the edge's ends from the line (dir need not be unit).
        let (da, db) = (dir.perp_dot(a - origin), dir.perp_dot(b - origin));
        let scale = dir.length();
        if da.abs() <= eps * scale && db.abs() <= eps * scale {
            // Along the line: both ends bound an interval.
            ts.push((a - origin).dot(dir) / (scale * scale));
            ts.push((b - origin).dot(dir) / (scale * scale));
        } else if denom != 0.0 {
            let s = (origin - a).perp_dot(dir) / e.perp_dot(dir);
            if (-1e-12..=1.0 + 1e-12).contains(&s) {
                ts.push((a + e * s.clamp(0.0, 1.0) - origin).dot(dir) / (scale * scale));
            }
        }
    }
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    let mut out: Vec<(f64, f64)> = Vec::new();
    for w in ts.windows(2) {
        if !in_closed(polygon, origin + dir * (0.5 * (w[0] + w[1])), size) {
            continue;
        }
        match out.last_mut() {
            Some(last) if last.1 == w[0] => last.1 = w[1],
            _ => out.push((w[0], w[1])),
        }
    }
    out
}

/// The structured sampling of `receiver` (paper Sec. IV, Fig. 10(a)): the
/// maximum of its unoccluded irradiance, the inflection points along the
/// frame's axes through it and the subdivision lines; `None` when no light
/// reaches the receiver.
///
/// ```
/// use penumbra::events::Receiver;
/// use penumbra::interpolation::structured::{structured_sampling, UnoccludedField};
/// use penumbra::scene::builtin;
/// let scene = builtin::load("simple-desk", 4).unwrap();
/// let top = Receiver::new(&scene, 0);
/// let s = structured_sampling(&scene, &top).unwrap();
/// if s.interior_maximum {
///     // The gradient vanishes at the interior maximum.
///     let f = UnoccludedField::new(&scene, &top).unwrap();
///     let g = f.derivatives(s.maximum).gradient;
///     assert!(g.length() <= 1e-9 * s.max_value);
/// }
/// ```
pub fn structured_sampling(scene: &Scene, receiver: &Receiver) -> Option<StructuredSampling> {
    refined_structured_sampling(scene, receiver, None)
}

/// The largest unoccluded irradiance over every receiver of the scene (the
/// maximum of [`structured_sampling`] without its inflections and lines):
/// the scene's irradiance scale, of which the tolerances of degree
/// selection are shares (Sec. VI-A; the paper's irradiance unit is its own).
///
/// ```
/// use penumbra::interpolation::structured::irradiance_scale;
/// let scene = penumbra::scene::builtin::load("simple-desk", 0).unwrap();
/// let scale = irradiance_scale(&scene);
/// assert!(scale > 0.0 && scale < 1.0); // W/m^2, a light of radiance 1
/// ```
pub fn irradiance_scale(scene: &Scene) -> f64 {
    use rayon::prelude::*;
    (0..scene.polygons().len() as u32)
        .into_par_iter()
        .filter_map(|id| {
            let receiver = Receiver::new(scene, id);
            let field = UnoccludedField::new(scene, &receiver)?;
            let size = receiver_size(&receiver.local);
            (size > 0.0).then(|| maximum(&field, &receiver.local, size).1)
        })
        .filter(|v| v.is_finite())
        .fold(|| 0.0, f64::max)
        .reduce(|| 0.0, f64::max)
}

/// [`structured_sampling`], with the lines refined (if `tol` is given)
/// until the bi-quadratic interpolant of the unoccluded irradiance over
/// every cell of the grid is within `tol` times its maximum
/// ([`StructuredSampling::max_value`]) of it, as \[11\]'s structured
/// sampling refines its cells until an error bound holds. The refinement
/// halves the intervals between lines that fail (the lines of the maximum
/// and inflections stay), at most 8 times, never below `1/512` of the
/// receiver size.
///
/// ```
/// use penumbra::events::Receiver;
/// use penumbra::interpolation::structured::refined_structured_sampling;
/// use penumbra::scene::builtin;
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let floor = Receiver::new(&scene, 0);
/// let coarse = refined_structured_sampling(&scene, &floor, None).unwrap();
/// let fine = refined_structured_sampling(&scene, &floor, Some(1e-3)).unwrap();
/// assert!(coarse.u_refined.is_empty());
/// assert!(fine.u_lines.len() > coarse.u_lines.len());
/// // The lines of the maximum and inflections are all kept.
/// assert!(coarse.u_lines.iter().all(|u| fine.u_lines.contains(u)));
/// ```
pub fn refined_structured_sampling(
    scene: &Scene,
    receiver: &Receiver,
    tol: Option<f64>,
) -> Option<StructuredSampling> {
    let field = UnoccludedField::new(scene, receiver)?;
    let poly = &receiver.local;
    let size = receiver_size(poly);
    if !(size > 0.0) {
        return None;
    }
    let (maximum, max_value, interior_maximum) = maximum(&field, poly, size);
    if !(max_value > 0.0) {
        return None;
    }
    let u_inflections = axis_inflections(&field, poly, maximum, DVec2::X, size);
    let v_inflections = axis_inflections(&field, poly, maximum, DVec2::Y, size);
    let lines = |through: f64, inflections: &[f64], refined: &[f64]| {
        let mut l = inflections.to_vec();
        l.extend_from_slice(refined);
        l.push(through);
        l.sort_by(f64::total_cmp);
        l.dedup();
        l
    };
    let [u_refined, v_refined] = match tol {
        Some(tol) => {
            let (u, v) = (
                lines(maximum.x, &u_inflections, &[]),
                lines(maximum.y, &v_inflections, &[]),
            );
            refine(&field, poly, [&u, &v], tol * max_value, size)
        }
        None => [Vec::new(), Vec::new()],
    };
    Some(StructuredSampling {
        maximum,
        max_value,
        interior_maximum,
        u_lines: lines(maximum.x, &u_inflections, &u_refined),
        v_lines: lines(maximum.y, &v_inflections, &v_refined),
        u_inflections,
        v_inflections,
        u_refined,
        v_refined,
    })
}

/// The maximum over the closed polygon: the interior critical point if there
/// is one and nothing on the boundary is higher, else the best boundary
/// point. Returns the point, the value and whether it is interior.
fn maximum(field: &UnoccludedField, poly: &[DVec2], size: f64) -> (DVec2, f64, bool) {
    let (bp, bv) = boundary_maximum(field, poly);
    // A receiver too thin for the grid to have a point inside starts from
    // its boundary maximum (the search runs over the whole plane).
    let start = start_point(field, poly).unwrap_or(bp);
    let interior = critical_point(field, start, poly, size)
        .filter(|&p| winding_number(poly, p) != 0 && field.lit(p));
    match interior {
        Some(p) if field.value(p) >= bv => (p, field.value(p), true),
        _ => (bp, bv, false),
    }
}

/// The best lit point of a coarse grid inside the polygon: a start in the
/// basin of the maximum (the function is unimodal, Sec. II-A).
fn start_point(field: &UnoccludedField, poly: &[DVec2]) -> Option<DVec2> {
    let (lo, hi) = bounds(poly);
    let cell = (hi - lo) / START_GRID as f64;
    (0..START_GRID * START_GRID)
        .map(|k| {
            lo + cell * DVec2::new((k % START_GRID) as f64 + 0.5, (k / START_GRID) as f64 + 0.5)
        })
        .filter(|&p| winding_number(poly, p) != 0 && field.lit(p))
        .map(|p| (p, field.value(p)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(p, _)| p)
}

/// Newton's method on the gradient from `start`, over the whole lit plane
/// (a non-convex receiver may be left and re-entered on the way): the
/// critical point of the maximum, or `None` if the search does not converge
/// near the receiver. A step is Newton's where the Hessian is negative
/// definite, else along the gradient; it is halved until it ascends, so the
/// iteration cannot run to a saddle or a minimum.
fn critical_point(
    field: &UnoccludedField,
    start: DVec2,
    poly: &[DVec2],
    size: f64,
) -> Option<DVec2> {
    let (lo, hi) = bounds(poly);
    let centre = 0.5 * (lo + hi);
    let mut x = start;
    for _ in 0..NEWTON_ITERATIONS {
        let j = field.derivatives(x);
        let mut step = ascent_step(&j, size);
        if step.length() <= STEP_CONVERGED * size {
            return negative_definite(j.hessian).then_some(x);
        }
        // Backtrack until the value does not decrease; near convergence a
        // full Newton step changes it only by rounding, so equality passes.
        let mut accepted = false;
        for _ in 0..60 {
            if field.value(x + step) >= j.value {
                accepted = true;
                break;
            }
            step *= 0.5;
        }
        if !accepted || x + step == x {
            // No ascent at all, or none that moves x: x is the maximum to
            // the rounding of the gradient.
            return negative_definite(j.hessian).then_some(x);
        }
        x += step;
        if (x - centre).length() > MAX_WANDER * size {
            return None;
        }
    }
    None
}

/// The search step at a point: Newton's `-H^-1 g` where `H` is negative
/// definite, else a gradient step, at most `MAX_STEP` receiver sizes long.
fn ascent_step(j: &Local2, size: f64) -> DVec2 {
    let g = j.gradient;
    let step = if negative_definite(j.hessian) {
        -(j.hessian.inverse() * g)
    } else if g.length() > 0.0 {
        g * (MAX_STEP * size / g.length())
    } else {
        DVec2::ZERO
    };
    let limit = MAX_STEP * size;
    if step.length() > limit {
        step * (limit / step.length())
    } else {
        step
    }
}

/// Whether a symmetric 2x2 matrix is negative definite.
fn negative_definite(h: DMat2) -> bool {
    h.x_axis.x < 0.0 && h.determinant() > 0.0
}

/// The highest point of the polygon's boundary: on every edge, its ends and
/// the points where the derivative along it falls through zero (bracketed on
/// `EDGE_SAMPLES` samples, refined by bisection).
fn boundary_maximum(field: &UnoccludedField, poly: &[DVec2]) -> (DVec2, f64) {
    let n = poly.len();
    let mut best = (poly[0], field.value(poly[0]));
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        for p in edge_candidates(field, a, b) {
            let v = field.value(p);
            if v > best.1 {
                best = (p, v);
            }
        }
    }
    best
}

/// The candidates for the maximum on edge `ab`: its ends and the local maxima
/// of the value along it (the derivative along the edge falling through zero).
fn edge_candidates(field: &UnoccludedField, a: DVec2, b: DVec2) -> Vec<DVec2> {
    let e = b - a;
    let slope = |t: f64| field.derivatives(a + e * t).gradient.dot(e);
    let mut out = vec![a, b];
    for (t, falling) in sign_changes(&slope, 0.0, 1.0, EDGE_SAMPLES) {
        if falling {
            out.push(a + e * t);
        }
    }
    out
}

/// The zeros where `f` changes sign on `[t0, t1]`, bracketed on `samples`
/// equal steps and refined by bisection, each with whether `f` falls through
/// it. A sample where `f` is exactly zero has no sign: the bracket runs
/// between the nonzero samples around it (a symmetric receiver can put the
/// zero exactly on a sample).
fn sign_changes(f: &impl Fn(f64) -> f64, t0: f64, t1: f64, samples: usize) -> Vec<(f64, bool)> {
    let mut out = Vec::new();
    let mut last: Option<(f64, f64)> = None;
    for k in 0..=samples {
        let t = t0 + (t1 - t0) * (k as f64 / samples as f64);
        let y = f(t);
        if y == 0.0 || y.is_nan() {
            continue;
        }
        if let Some((tp, yp)) = last {
            if (yp > 0.0) != (y > 0.0) {
                out.push((bisect(f, tp, t), yp > 0.0));
            }
        }
        last = Some((t, y));
    }
    out
}

/// A zero of `f` in `[a, b]` where `f(a)` and `f(b)` have opposite signs, by
/// bisection to rounding.
fn bisect(f: &impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa_positive = f(a) > 0.0;
    for _ in 0..BISECTIONS {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if (f(m) > 0.0) == fa_positive {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// The inflection points on the line through `maximum` along the frame axis
/// `dir` (`DVec2::X` or `DVec2::Y`), as that coordinate: where the second
/// derivative along `dir` changes sign on the parts of the line inside the
/// closed receiver and in front of the light's plane. Sign changes are
/// bracketed on `AXIS_SAMPLES_PER_SIZE` samples per receiver size and refined
/// by bisection.
fn axis_inflections(
    field: &UnoccludedField,
    poly: &[DVec2],
    maximum: DVec2,
    dir: DVec2,
    size: f64,
) -> Vec<f64> {
    let second = |t: f64| field.curvature(maximum + dir * t, dir);
    let mut out = Vec::new();
    for (t0, t1) in line_intervals(poly, maximum, dir) {
        let Some((t0, t1)) = lit_part(field, maximum, dir, t0, t1) else {
            continue;
        };
        let samples = (((t1 - t0) / size) * AXIS_SAMPLES_PER_SIZE)
            .ceil()
            .max(16.0) as usize;
        let base = maximum.dot(dir);
        out.extend(
            sign_changes(&second, t0, t1, samples)
                .into_iter()
                .map(|(t, _)| base + t),
        );
    }
    out.sort_by(f64::total_cmp);
    out
}

/// The part of `[t0, t1]` of the line `origin + t dir` strictly in front of
/// the light's plane (the height is linear along the line), if any.
fn lit_part(
    field: &UnoccludedField,
    origin: DVec2,
    dir: DVec2,
    t0: f64,
    t1: f64,
) -> Option<(f64, f64)> {
    let height = |t: f64| {
        field
            .light_plane
            .signed_distance(field.receiver.frame.to_world(origin + dir * t))
    };
    let (h0, h1) = (height(t0), height(t1));
    // Where the line crosses the light's plane, moved a little to its lit
    // side so that every sample of the part is lit.
    let crossing = t0 + (t1 - t0) * (h0 / (h0 - h1));
    let nudge = (t1 - t0) * 1e-12;
    let part = match (h0 > 0.0, h1 > 0.0) {
        (true, true) => (t0, t1),
        (false, false) => return None,
        (false, true) => ((crossing + nudge).min(t1), t1),
        (true, false) => (t0, (crossing - nudge).max(t0)),
    };
    let lit = |t: f64| field.lit(origin + dir * t);
    (part.1 > part.0 && lit(part.0) && lit(part.1)).then_some(part)
}

/// Most refinement rounds of [`refine`]: each halves the intervals that
/// fail, so a line spacing of `size / 2^8` is the finest it reaches from
/// one interval.
const REFINE_ROUNDS: usize = 8;
/// Intervals narrower than this, in receiver sizes, are not split again.
const REFINE_MIN_WIDTH: f64 = 1.0 / 512.0;

/// Refine the subdivision lines as the structured sampling of \[11\] does:
/// until the tensor-product quadratic of the unoccluded irradiance over
/// every cell of the grid (the rectangles between consecutive lines or
/// receiver-vertex coordinates, Fig. 10b) is within `tol` of it. The error
/// of a cell is split by direction: along `u`, the 1D quadratic through the
/// cell's three `u` nodes against the value at its quarter points, on the
/// cell's three `v` node rows (and along `v` alike); where the error along
/// an axis exceeds half of `tol` the cell's interval of that axis is
/// halved, for the whole strip, since the lines run across the receiver.
/// Only points inside the receiver and lit are tested.
///
/// Returns the lines added along `u` and along `v`.
fn refine(
    field: &UnoccludedField,
    poly: &[DVec2],
    lines: [&[f64]; 2],
    tol: f64,
    size: f64,
) -> [Vec<f64>; 2] {
    let mut added: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let axis_coordinates = |k: usize, added: &[Vec<f64>; 2]| -> Vec<f64> {
        let mut c: Vec<f64> = lines[k].iter().chain(&added[k]).copied().collect();
        c.extend(poly.iter().map(|p| if k == 0 { p.x } else { p.y }));
        c.sort_by(f64::total_cmp);
        c.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * size);
        c
    };
    // A cell no split touched is the same cell in the next round.
    let mut known: rustc_hash::FxHashMap<[u64; 4], [f64; 2]> = Default::default();
    for _ in 0..REFINE_ROUNDS {
        let (us, vs) = (axis_coordinates(0, &added), axis_coordinates(1, &added));
        let mut split = [vec![false; us.len()], vec![false; vs.len()]];
        for i in 0..us.len().saturating_sub(1) {
            for j in 0..vs.len().saturating_sub(1) {
                let cell = [us[i], us[i + 1], vs[j], vs[j + 1]];
                let [eu, ev] = *known
                    .entry(cell.map(f64::to_bits))
                    .or_insert_with(|| cell_errors(field, poly, cell, size));
                split[0][i] |= eu > 0.5 * tol;
                split[1][j] |= ev > 0.5 * tol;
            }
        }
        let mut any = false;
        for (k, c) in [us, vs].iter().enumerate() {
            for i in 0..c.len().saturating_sub(1) {
                if split[k][i] && c[i + 1] - c[i] > 2.0 * REFINE_MIN_WIDTH * size {
                    added[k].push(0.5 * (c[i] + c[i + 1]));
                    any = true;
                }
            }
        }
        if !any {
            break;
        }
    }
    for a in &mut added {
        a.sort_by(f64::total_cmp);
    }
    added
}

/// The largest errors along `u` and along `v` of the tensor-product
/// quadratic of the unoccluded irradiance over the cell `[u0, u1] x [v0,
/// v1]` (see [`refine`]); 0 along an axis where no test is possible (a node
/// or test point outside the receiver or unlit).
fn cell_errors(
    field: &UnoccludedField,
    poly: &[DVec2],
    [u0, u1, v0, v1]: [f64; 4],
    size: f64,
) -> [f64; 2] {
    // The 1D quadratic through the values at 0, 1/2, 1, at 1/4 and 3/4.
    const QUARTER: [f64; 3] = [0.375, 0.75, -0.125];
    let value = |u: f64, v: f64| {
        let p = DVec2::new(u, v);
        (in_closed(poly, p, size) && field.lit(p)).then(|| field.value(p))
    };
    let error_along = |along: &dyn Fn(f64, f64) -> Option<f64>| -> Option<f64> {
        let mut worst = 0.0f64;
        for s in [0.0, 0.5, 1.0] {
            let nodes = [along(0.0, s)?, along(0.5, s)?, along(1.0, s)?];
            for (t, w) in [(0.25, QUARTER), (0.75, [-0.125, 0.75, 0.375])] {
                let q = w[0] * nodes[0] + w[1] * nodes[1] + w[2] * nodes[2];
                worst = worst.max((along(t, s)? - q).abs());
            }
        }
        Some(worst)
    };
    let at = |t: f64, s: f64| value(u0 + (u1 - u0) * t, v0 + (v1 - v0) * s);
    let eu = error_along(&|t, s| at(t, s)).unwrap_or(0.0);
    let ev = error_along(&|t, s| at(s, t)).unwrap_or(0.0);
    [eu, ev]
}
