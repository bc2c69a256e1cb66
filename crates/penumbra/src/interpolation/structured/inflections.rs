//! The inflection points of the unoccluded irradiance along the frame's axes
//! through its maximum (Sec. IV, step 2): where the second derivative along
//! the axis changes sign.

use glam::DVec2;

use super::field::UnoccludedField;
use super::polygon::line_intervals;
use super::roots::sign_changes;

/// Samples of the second derivative per receiver size along an axis
/// (brackets of the inflection points; two closer than this may be missed:
/// on every built-in receiver they are far further apart, the tests' scan at
/// 4000 per size finds no other).
const AXIS_SAMPLES_PER_SIZE: f64 = 256.0;

/// The inflection points on the line through `maximum` along the frame axis
/// `dir` (`DVec2::X` or `DVec2::Y`), as that coordinate: where the second
/// derivative along `dir` changes sign on the parts of the line inside the
/// closed receiver and in front of the light's plane. Sign changes are
/// bracketed on `AXIS_SAMPLES_PER_SIZE` samples per receiver size and refined
/// by bisection.
pub(super) fn axis_inflections(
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
    let height = |t: f64| field.height(origin + dir * t);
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
