//! Lagrange basis functions on a triangle (paper Sec. VI-B), in barycentric
//! coordinates `l = (l0, l1, l2)` of its vertices `v0, v1, v2`.
//!
//! * linear: 3 nodes, the vertices: `N_i = l_i`;
//! * quadratic: 6 nodes, the vertices then the side midpoints `m01, m12, m20`:
//!   `N_i = l_i (2 l_i - 1)` at vertex `i`, `N = 4 l_i l_j` at `m_ij`.
//!
//! Each reproduces the polynomials of its degree exactly and interpolates its
//! node values; along a side it depends only on that side's nodes, so two
//! triangles sharing a side and its node values are continuous (C0) there.
//!
//! ```
//! use glam::DVec2;
//! use penumbra::interpolation::basis;
//! let tri = [DVec2::ZERO, DVec2::X, DVec2::Y];
//! let l = basis::barycentric(tri, DVec2::new(0.25, 0.25));
//! assert!((l[0] - 0.5).abs() < 1e-15);
//! assert!((basis::quadratic(l).iter().sum::<f64>() - 1.0).abs() < 1e-15);
//! ```

use glam::DVec2;

use crate::geometry::polygon2d::orient;

/// Barycentric coordinates of `p` in triangle `t` (they sum to 1; all in
/// `[0, 1]` inside). The sub-triangle areas come from the adaptive exact
/// orientation predicate, so that slivers (a side far shorter than the
/// others, common next to mesh vertices) keep accurate coordinates.
pub fn barycentric(t: [DVec2; 3], p: DVec2) -> [f64; 3] {
    let whole = orient(t[0], t[1], t[2]);
    [
        orient(p, t[1], t[2]) / whole,
        orient(t[0], p, t[2]) / whole,
        orient(t[0], t[1], p) / whole,
    ]
}

/// The linear basis at barycentric coordinates `l`.
pub fn linear(l: [f64; 3]) -> [f64; 3] {
    l
}

/// The quadratic basis at barycentric coordinates `l`: vertices 0, 1, 2, then
/// midpoints of sides 01, 12, 20.
pub fn quadratic(l: [f64; 3]) -> [f64; 6] {
    let [a, b, c] = l;
    [
        a * (2.0 * a - 1.0),
        b * (2.0 * b - 1.0),
        c * (2.0 * c - 1.0),
        4.0 * a * b,
        4.0 * b * c,
        4.0 * c * a,
    ]
}

/// The six nodes of the quadratic triangle on `t`: its vertices, then the
/// midpoints of sides 01, 12, 20.
pub fn quadratic_nodes(t: [DVec2; 3]) -> [DVec2; 6] {
    [
        t[0],
        t[1],
        t[2],
        0.5 * (t[0] + t[1]),
        0.5 * (t[1] + t[2]),
        0.5 * (t[2] + t[0]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangle() -> [DVec2; 3] {
        [
            DVec2::new(0.3, -0.2),
            DVec2::new(1.7, 0.4),
            DVec2::new(0.1, 1.3),
        ]
    }

    fn points() -> Vec<[f64; 3]> {
        let mut out = Vec::new();
        for i in 0..=6 {
            for j in 0..=(6 - i) {
                let (a, b) = (i as f64 / 6.0, j as f64 / 6.0);
                out.push([a, b, 1.0 - a - b]);
            }
        }
        out
    }

    fn at(t: [DVec2; 3], l: [f64; 3]) -> DVec2 {
        t[0] * l[0] + t[1] * l[1] + t[2] * l[2]
    }

    #[test]
    fn barycentric_coordinates_reconstruct_the_point() {
        let t = triangle();
        for l in points() {
            let back = barycentric(t, at(t, l));
            for k in 0..3 {
                assert!((back[k] - l[k]).abs() < 1e-14, "{back:?} {l:?}");
            }
        }
    }

    #[test]
    fn linear_basis_reproduces_linear_polynomials() {
        let t = triangle();
        let f = |p: DVec2| 0.7 - 1.3 * p.x + 2.1 * p.y;
        let values = t.map(f);
        for l in points() {
            let n = linear(l);
            let v: f64 = (0..3).map(|k| n[k] * values[k]).sum();
            assert!((v - f(at(t, l))).abs() < 1e-13);
        }
    }

    #[test]
    fn quadratic_basis_reproduces_quadratics_and_interpolates_its_nodes() {
        let t = triangle();
        let f = |p: DVec2| {
            0.7 - 1.3 * p.x + 2.1 * p.y + 0.9 * p.x * p.x - 1.7 * p.x * p.y + 0.4 * p.y * p.y
        };
        let nodes = quadratic_nodes(t);
        let values = nodes.map(f);
        for l in points() {
            let n = quadratic(l);
            let v: f64 = (0..6).map(|k| n[k] * values[k]).sum();
            assert!((v - f(at(t, l))).abs() < 1e-13);
        }
        for (k, node) in nodes.iter().enumerate() {
            let n = quadratic(barycentric(t, *node));
            for (j, x) in n.iter().enumerate() {
                let expected = if j == k { 1.0 } else { 0.0 };
                assert!((x - expected).abs() < 1e-14, "node {k}, basis {j}: {x}");
            }
        }
    }

    #[test]
    fn a_cubic_is_not_reproduced_by_the_quadratic_basis() {
        // The oracle above would pass a basis that returns f itself; this one
        // shows the quadratic basis is what it claims, not exact for cubics.
        let t = triangle();
        let f = |p: DVec2| p.x * p.x * p.x;
        let values = quadratic_nodes(t).map(f);
        let l = [0.2, 0.3, 0.5];
        let v: f64 = (0..6).map(|k| quadratic(l)[k] * values[k]).sum();
        assert!((v - f(at(t, l))).abs() > 1e-6);
    }
}
