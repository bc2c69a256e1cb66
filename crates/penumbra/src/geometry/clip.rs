//! Clipping 2D segments to polygons and boxes: the traces of visual events
//! on a receiver are cut to the receiver polygon before they are arranged.
//!
//! ```
//! use glam::DVec2;
//! use penumbra::geometry::clip::clip_to_polygon;
//! let square = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
//! let pieces = clip_to_polygon(DVec2::new(-1.0, 0.5), DVec2::new(2.0, 0.5), &square);
//! assert_eq!(pieces.len(), 1);
//! assert!((pieces[0].0.x - 0.0).abs() < 1e-12 && (pieces[0].1.x - 1.0).abs() < 1e-12);
//! ```

use glam::DVec2;

use super::polygon2d::{orient, winding_number};
use super::tolerance::CLIP_BOX_PAD;

/// The pieces of segment `ab` inside the polygon (split where it crosses the
/// boundary, kept where the middle of a piece is inside).
pub fn clip_to_polygon(a: DVec2, b: DVec2, poly: &[DVec2]) -> Vec<(DVec2, DVec2)> {
    let n = poly.len();
    let d = b - a;
    let mut ts = vec![0.0, 1.0];
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        let (o1, o2) = (orient(a, b, p), orient(a, b, q));
        let (o3, o4) = (orient(p, q, a), orient(p, q, b));
        if o1 * o2 <= 0.0 && o3 * o4 < 0.0 && (o1 != 0.0 || o2 != 0.0) {
            let e = q - p;
            let denom = d.perp_dot(e);
            if denom != 0.0 {
                ts.push(((p - a).perp_dot(e) / denom).clamp(0.0, 1.0));
            }
        }
    }
    ts.sort_by(|x, y| x.total_cmp(y));
    let at = |t: f64| super::point_on_segment(a, b, t);
    ts.windows(2)
        .filter(|w| w[1] > w[0] && winding_number(poly, at(0.5 * (w[0] + w[1]))) != 0)
        .map(|w| (at(w[0]), at(w[1])))
        .collect()
}

/// Liang-Barsky clip of a segment to an axis-aligned box (slightly enlarged).
pub fn clip_to_box(a: DVec2, b: DVec2, lo: DVec2, hi: DVec2) -> Option<(DVec2, DVec2)> {
    let pad = (hi - lo).max_element() * CLIP_BOX_PAD;
    let (lo, hi) = (lo - pad, hi + pad);
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x - lo.x),
        (d.x, hi.x - a.x),
        (-d.y, a.y - lo.y),
        (d.y, hi.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    let at = |t: f64| super::point_on_segment(a, b, t);
    (t0 < t1).then(|| (at(t0), at(t1)))
}
