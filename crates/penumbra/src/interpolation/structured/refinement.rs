//! Refinement of the subdivision lines (Sec. IV, after \[11\]): strips of
//! the grid halved until the tensor-product quadratic of the unoccluded
//! irradiance is within a tolerance of it on every cell (Fig. 10(b)).

use glam::DVec2;

use super::field::UnoccludedField;
use super::polygon::in_closed;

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
pub(super) fn refine(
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
