//! The receiver polygon in its frame: its size (the unit of the structured
//! sampling's lengths), its bounding box, and the lines clipped to it (Sec.
//! IV, Fig. 10(a)).

use glam::DVec2;

use crate::geometry::polygon2d::{distance_to_boundary, winding_number};

/// Distance, in receiver sizes, within which a point counts as on the
/// receiver's boundary (an axis running along an edge stays on it).
const ON_BOUNDARY: f64 = 1e-9;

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
pub(super) fn bounds(polygon: &[DVec2]) -> (DVec2, DVec2) {
    polygon.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// Whether `p` is in the closed polygon: inside, or on its boundary within
/// `ON_BOUNDARY` receiver sizes.
pub(super) fn in_closed(polygon: &[DVec2], p: DVec2, size: f64) -> bool {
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
