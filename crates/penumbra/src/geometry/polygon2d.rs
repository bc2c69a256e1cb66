//! 2D polygon predicates: orientation, containment, convexity, simplicity.
//!
//! Orientation signs come from `robust::orient2d` (Shewchuk's adaptive exact
//! predicate), so convexity and self-intersection verdicts are exact for the
//! floating-point input they are given.

use glam::DVec2;

#[inline]
fn coord(p: DVec2) -> robust::Coord<f64> {
    robust::Coord { x: p.x, y: p.y }
}

/// Exact sign of the orientation of `(a, b, c)`: positive if counter-clockwise,
/// negative if clockwise, zero if collinear.
///
/// ```
/// use glam::DVec2;
/// use penumbra::geometry::polygon2d::orient;
/// assert!(orient(DVec2::ZERO, DVec2::X, DVec2::Y) > 0.0);
/// ```
#[inline]
pub fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    robust::orient2d(coord(a), coord(b), coord(c))
}

/// Closest-point parameter on segment `ab` (clamped to `[0, 1]`) and the
/// distance from `p` to the segment; a zero-length segment is its point.
///
/// ```
/// use glam::DVec2;
/// let (t, d) = penumbra::geometry::polygon2d::project_on_segment(DVec2::new(0.5, 2.0), DVec2::ZERO, DVec2::X);
/// assert_eq!((t, d), (0.5, 2.0));
/// ```
#[inline]
pub fn project_on_segment(p: DVec2, a: DVec2, b: DVec2) -> (f64, f64) {
    let ab = b - a;
    let l2 = ab.length_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (t, (a + ab * t).distance(p))
}

/// Distance from `p` to the boundary of the closed polygon.
pub fn distance_to_boundary(points: &[DVec2], p: DVec2) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| project_on_segment(p, points[i], points[(i + 1) % n]).1)
        .fold(f64::INFINITY, f64::min)
}

/// Signed area (positive for counter-clockwise vertex order), shoelace formula.
pub fn signed_area(points: &[DVec2]) -> f64 {
    let n = points.len();
    let mut twice = 0.0;
    for i in 0..n {
        let a = points[i];
        let b = points[(i + 1) % n];
        twice += a.perp_dot(b);
    }
    0.5 * twice
}

/// Winding number of the closed polygon around `p` (0 outside, +-1 inside a simple polygon).
///
/// Points exactly on the boundary get the winding number of one of the two sides.
pub fn winding_number(points: &[DVec2], p: DVec2) -> i32 {
    let n = points.len();
    (0..n)
        .map(|i| crossing(points[i], points[(i + 1) % n], p))
        .sum()
}

/// The contribution of the directed edge `a -> b` to the winding number
/// around `p`: +1 if it crosses the horizontal ray right of `p` upwards with
/// `p` on its left, -1 downwards with `p` on its right, 0 otherwise.
pub fn crossing(a: DVec2, b: DVec2, p: DVec2) -> i32 {
    if a.y <= p.y {
        i32::from(b.y > p.y && orient(a, b, p) > 0.0)
    } else {
        -i32::from(b.y <= p.y && orient(a, b, p) < 0.0)
    }
}

/// Whether the polygon is strictly convex or convex with collinear vertices,
/// in either orientation (all turns of one sign, zero turns allowed, total turning one loop).
pub fn is_convex(points: &[DVec2]) -> bool {
    let n = points.len();
    if n < 3 {
        return false;
    }
    let mut sign = 0.0f64;
    for i in 0..n {
        let o = orient(points[i], points[(i + 1) % n], points[(i + 2) % n]);
        if o != 0.0 {
            if sign == 0.0 {
                sign = o.signum();
            } else if o.signum() != sign {
                return false;
            }
        }
    }
    // Same-sign turns can still wind twice (a pentagram); a simple polygon cannot.
    sign != 0.0 && is_simple(points)
}

/// Whether segments `ab` and `cd` cross at a point inside both, exactly:
/// touching and collinear overlap do not count (see [`segments_intersect`]).
///
/// ```
/// use glam::DVec2;
/// use penumbra::geometry::polygon2d::segments_cross;
/// let (o, x, y) = (DVec2::ZERO, DVec2::X, DVec2::Y);
/// assert!(segments_cross(o, x + y, x, y));
/// assert!(!segments_cross(o, x, x, x + y)); // touching at an end
/// assert!(!segments_cross(o, 2.0 * x, x, 3.0 * x)); // collinear overlap
/// ```
pub fn segments_cross(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    orient(a, b, c) * orient(a, b, d) < 0.0 && orient(c, d, a) * orient(c, d, b) < 0.0
}

/// Whether closed segments `ab` and `cd` intersect (touching counts), exactly.
pub fn segments_intersect(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    let on = |p: DVec2, q: DVec2, r: DVec2| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    (o1 == 0.0 && on(a, b, c))
        || (o2 == 0.0 && on(a, b, d))
        || (o3 == 0.0 && on(c, d, a))
        || (o4 == 0.0 && on(c, d, b))
}

/// Whether the closed polygon is simple: no two non-adjacent edges touch, and
/// adjacent edges meet only at their shared vertex (no fold-back).
pub fn is_simple(points: &[DVec2]) -> bool {
    first_self_intersection(points).is_none()
}

/// The first pair of edge indices `(i, j)` (edge `i` joins vertex `i` to `i + 1`)
/// that intersect illegally, if any.
pub fn first_self_intersection(points: &[DVec2]) -> Option<(usize, usize)> {
    let n = points.len();
    for i in 0..n {
        let (a, b) = (points[i], points[(i + 1) % n]);
        for j in (i + 1)..n {
            let (c, d) = (points[j], points[(j + 1) % n]);
            let adjacent_next = j == i + 1;
            let adjacent_prev = i == 0 && j == n - 1;
            if adjacent_next || adjacent_prev {
                // Adjacent edges share one vertex; they are illegal only if they
                // overlap (collinear and folding back on each other).
                let (shared, p, q) = if adjacent_next { (b, a, d) } else { (a, b, c) };
                if orient(p, shared, q) == 0.0 && (p - shared).dot(q - shared) > 0.0 {
                    return Some((i, j));
                }
                continue;
            }
            if segments_intersect(a, b, c, d) {
                return Some((i, j));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<DVec2> {
        vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ]
    }

    #[test]
    fn area_and_winding_of_square() {
        let s = square();
        assert_eq!(signed_area(&s), 1.0);
        assert_eq!(winding_number(&s, DVec2::new(0.5, 0.5)), 1);
        assert_eq!(winding_number(&s, DVec2::new(1.5, 0.5)), 0);
        let mut r = s.clone();
        r.reverse();
        assert_eq!(winding_number(&r, DVec2::new(0.5, 0.5)), -1);
    }

    #[test]
    fn convexity_and_simplicity() {
        assert!(is_convex(&square()));
        let l_shape = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        assert!(!is_convex(&l_shape));
        assert!(is_simple(&l_shape));
        let bowtie = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
        ];
        assert!(!is_simple(&bowtie));
        assert!(!is_convex(&bowtie));
        let pentagram: Vec<DVec2> = (0..5)
            .map(|k| {
                let a = std::f64::consts::TAU * (2 * k) as f64 / 5.0;
                DVec2::new(a.cos(), a.sin())
            })
            .collect();
        assert!(!is_convex(&pentagram));
    }
}
