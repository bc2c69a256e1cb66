//! The maximum of the unoccluded irradiance over the receiver polygon (Sec.
//! IV, step 1): the interior critical point, found by a safeguarded Newton
//! search from a coarse grid's best point, or the best point of the
//! boundary.

use glam::{DMat2, DVec2};

use super::field::{Local2, UnoccludedField};
use super::polygon::bounds;
use super::roots::sign_changes;
use crate::geometry::polygon2d::winding_number;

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

/// The maximum over the closed polygon: the interior critical point if there
/// is one and nothing on the boundary is higher, else the best boundary
/// point. Returns the point, the value and whether it is interior.
pub(super) fn over_polygon(
    field: &UnoccludedField,
    poly: &[DVec2],
    size: f64,
) -> (DVec2, f64, bool) {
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
