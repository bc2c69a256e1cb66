//! Splitting a simple polygon into convex pieces, for emitters that are not
//! convex (`docs/ARCHITECTURE.md`, *Several lights*).
//!
//! The backprojection of Sec. II needs a convex source, and irradiance is
//! additive over disjoint parts of an emitter, so a non-convex emitter is lit
//! as the sum of convex lights. The pieces come from an ear-clipping
//! triangulation (`earcut`) whose diagonals are then removed greedily while
//! the union of the two triangles or pieces they separate stays convex
//! (Hertel and Mehlhorn's method: at most four times the minimum number of
//! pieces, no new vertices). No crate offers the merge step on its own.

use glam::DVec2;

use super::polygon2d::{is_convex, orient, signed_area};

/// Convex pieces of a simple polygon, as cycles of indices into `points`,
/// counter-clockwise whatever the input's orientation. A convex polygon is
/// returned whole (one piece, its own vertex order made counter-clockwise).
///
/// ```
/// use glam::DVec2;
/// use penumbra::geometry::convex_split::convex_pieces;
/// let l_shape = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)]
///     .map(|(x, y)| DVec2::new(x, y));
/// let pieces = convex_pieces(&l_shape);
/// assert_eq!(pieces.len(), 2);
/// assert_eq!(pieces.iter().map(|p| p.len()).sum::<usize>(), 8);
/// ```
pub fn convex_pieces(points: &[DVec2]) -> Vec<Vec<usize>> {
    let ccw = |mut cycle: Vec<usize>| {
        let pts: Vec<DVec2> = cycle.iter().map(|&i| points[i]).collect();
        if signed_area(&pts) < 0.0 {
            cycle.reverse();
        }
        cycle
    };
    if is_convex(points) {
        return vec![ccw((0..points.len()).collect())];
    }
    let mut pieces = triangles(points);
    while let Some((a, b, merged)) = first_convex_merge(points, &pieces) {
        let (hi, lo) = (a.max(b), a.min(b));
        pieces.swap_remove(hi);
        pieces[lo] = merged;
    }
    pieces
}

/// Ear-clipping triangles, each counter-clockwise.
fn triangles(points: &[DVec2]) -> Vec<Vec<usize>> {
    let mut indices: Vec<usize> = Vec::new();
    earcut::Earcut::new().earcut(points.iter().map(|p| [p.x, p.y]), &[], &mut indices);
    indices
        .chunks_exact(3)
        .map(|t| {
            if orient(points[t[0]], points[t[1]], points[t[2]]) < 0.0 {
                vec![t[0], t[2], t[1]]
            } else {
                t.to_vec()
            }
        })
        .filter(|t| orient(points[t[0]], points[t[1]], points[t[2]]) > 0.0)
        .collect()
}

/// The first pair of pieces sharing a diagonal whose union is convex, with
/// that union.
fn first_convex_merge(
    points: &[DVec2],
    pieces: &[Vec<usize>],
) -> Option<(usize, usize, Vec<usize>)> {
    for (a, pa) in pieces.iter().enumerate() {
        for (k, &u) in pa.iter().enumerate() {
            let v = pa[(k + 1) % pa.len()];
            // The twin of edge u -> v is v -> u in the neighbouring piece.
            let Some((b, pb)) = pieces.iter().enumerate().skip(a + 1).find(|(_, p)| {
                p.iter()
                    .enumerate()
                    .any(|(j, &x)| x == v && p[(j + 1) % p.len()] == u)
            }) else {
                continue;
            };
            let merged = splice(pa, k, pb, v);
            let pts: Vec<DVec2> = merged.iter().map(|&i| points[i]).collect();
            if is_convex(&pts) {
                return Some((a, b, merged));
            }
        }
    }
    None
}

/// The cycle of `pa` with its edge `k` (u -> v) replaced by the path of `pb`
/// from u round to v (`pb` holds the twin edge v -> u).
fn splice(pa: &[usize], k: usize, pb: &[usize], v: usize) -> Vec<usize> {
    let mut out = Vec::with_capacity(pa.len() + pb.len() - 2);
    // pa from v round to u (u is pa[k], v is pa[k + 1]).
    for step in 1..=pa.len() {
        out.push(pa[(k + step) % pa.len()]);
    }
    // pb from u (after v) round to just before v.
    let start = pb.iter().position(|&x| x == v).expect("twin edge in piece");
    for step in 2..pb.len() {
        out.push(pb[(start + step) % pb.len()]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area_of(points: &[DVec2], cycle: &[usize]) -> f64 {
        signed_area(&cycle.iter().map(|&i| points[i]).collect::<Vec<_>>())
    }

    /// Pieces are convex, counter-clockwise, and tile the polygon: their
    /// areas add up to its area and every vertex is used.
    fn check_tiling(points: &[DVec2]) -> usize {
        let pieces = convex_pieces(points);
        let mut total = 0.0;
        for piece in &pieces {
            let pts: Vec<DVec2> = piece.iter().map(|&i| points[i]).collect();
            assert!(is_convex(&pts), "{piece:?}");
            let a = area_of(points, piece);
            assert!(a > 0.0, "{piece:?} is clockwise");
            total += a;
        }
        let whole = signed_area(points).abs();
        assert!((total - whole).abs() <= 1e-12 * whole, "{total} vs {whole}");
        let mut used: Vec<usize> = pieces.iter().flatten().copied().collect();
        used.sort_unstable();
        used.dedup();
        assert_eq!(used.len(), points.len());
        pieces.len()
    }

    #[test]
    fn convex_polygons_stay_whole_and_turn_counter_clockwise() {
        let cw = [(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0)].map(|(x, y)| DVec2::new(x, y));
        let pieces = convex_pieces(&cw);
        assert_eq!(pieces.len(), 1);
        assert!(area_of(&cw, &pieces[0]) > 0.0);
    }

    #[test]
    fn non_convex_polygons_tile_with_few_pieces() {
        let l_shape = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]
        .map(|(x, y)| DVec2::new(x, y));
        assert_eq!(check_tiling(&l_shape), 2);
        let mut reversed = l_shape.to_vec();
        reversed.reverse();
        assert_eq!(check_tiling(&reversed), 2);
        // A comb with three teeth: every reflex vertex needs a cut, so at
        // least three pieces, and Hertel-Mehlhorn gives at most four times that.
        let comb = [
            (0.0, 0.0),
            (5.0, 0.0),
            (5.0, 2.0),
            (4.0, 2.0),
            (4.0, 1.0),
            (3.0, 1.0),
            (3.0, 2.0),
            (2.0, 2.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]
        .map(|(x, y)| DVec2::new(x, y));
        let n = check_tiling(&comb);
        assert!((3..=12).contains(&n), "{n} pieces");
        // A star: five reflex vertices.
        let star: Vec<DVec2> = (0..10)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 10.0;
                let r = if k % 2 == 0 { 1.0 } else { 0.4 };
                DVec2::new(r * a.cos(), r * a.sin())
            })
            .collect();
        check_tiling(&star);
    }
}
