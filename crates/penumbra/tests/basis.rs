//! The interpolants' basis functions and error estimates (paper Secs. IV,
//! VI-B, VI-C, VI-D): each element reproduces the polynomials of its degree
//! exactly, interpolates its nodes, sums to one, and is continuous (C0) with
//! its neighbours along a shared side; the Eq. 6 bound holds for the linear
//! interpolant of functions whose extremes over the triangle are at its
//! vertices, and fails without that.
//!
//! Shapes are random, well-shaped and slivers. The tensor-product and
//! singular elements are tested on coordinates that are multiples of 2^-20
//! (and parameters of 2^-10), so that the test's points are exactly where it
//! means them: on a sliver a rounding of the point shifts its parameters by
//! far more than 1e-12, which would measure the test's rounding, not the
//! element.

use std::f64::consts::TAU;

use glam::DVec2;
use penumbra::interpolation::basis::{self, Cell, Singular};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

const TOL: f64 = 1e-12;

fn rng(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (diff {:e})",
        (got - want).abs()
    );
}

fn point_in(rng: &mut Pcg64, lo: f64, hi: f64) -> DVec2 {
    DVec2::new(rng.random_range(lo..hi), rng.random_range(lo..hi))
}

// ---------------------------------------------------------------- triangles

/// Random triangles: well-shaped ones, needles (one side 1e-4 of the others)
/// and caps (a vertex 1e-5 off the opposite side).
fn triangles(rng: &mut Pcg64) -> Vec<[DVec2; 3]> {
    let mut out = Vec::new();
    while out.len() < 30 {
        let t = [0; 3].map(|_| point_in(rng, -2.0, 2.0));
        let longest = (0..3)
            .map(|k| (t[k] - t[(k + 1) % 3]).length())
            .fold(0.0, f64::max);
        if (t[1] - t[0]).perp_dot(t[2] - t[0]).abs() > 0.2 * longest * longest {
            out.push(t);
        }
    }
    for _ in 0..10 {
        let (a, b) = (point_in(rng, -2.0, 2.0), point_in(rng, -2.0, 2.0));
        let tiny = DVec2::from_angle(rng.random_range(0.0..TAU));
        out.push([a, b, a + 1e-4 * (b - a).length() * tiny]);
        let normal = (b - a).perp();
        out.push([a, b, a + 0.4 * (b - a) + 1e-5 * normal]);
    }
    out
}

/// A uniformly random point of the triangle, as barycentric coordinates.
fn random_barycentric(rng: &mut Pcg64) -> [f64; 3] {
    let (r1, r2): (f64, f64) = (rng.random(), rng.random());
    let s = r1.sqrt();
    [1.0 - s, s * (1.0 - r2), s * r2]
}

fn at(t: [DVec2; 3], l: [f64; 3]) -> DVec2 {
    t[0] * l[0] + t[1] * l[1] + t[2] * l[2]
}

/// A quadratic `c0 + c1 x + c2 y + c3 x^2 + c4 x y + c5 y^2`.
#[derive(Clone, Copy, Debug)]
struct Quadratic([f64; 6]);

impl Quadratic {
    fn random(rng: &mut Pcg64) -> Quadratic {
        Quadratic([0; 6].map(|_| rng.random_range(-1.0..1.0)))
    }

    fn at(&self, p: DVec2) -> f64 {
        let c = self.0;
        c[0] + c[1] * p.x + c[2] * p.y + c[3] * p.x * p.x + c[4] * p.x * p.y + c[5] * p.y * p.y
    }

    /// Half the second derivative along `d`.
    fn curvature_along(&self, d: DVec2) -> f64 {
        dot(&[d.x * d.x, d.x * d.y, d.y * d.y], &self.0[3..])
    }

    /// This quadratic with its quadratic part projected so that it is
    /// linear along each direction of `lines` (its second difference along
    /// them vanishes), by Gram-Schmidt on the constraint rows.
    fn linear_along(mut self, lines: &[DVec2]) -> Quadratic {
        let mut basis: Vec<[f64; 3]> = Vec::new();
        for d in lines {
            let mut row = [d.x * d.x, d.x * d.y, d.y * d.y];
            // Twice: the rows of a sliver's sides are nearly dependent.
            for _ in 0..2 {
                for b in &basis {
                    let c = dot(&row, b);
                    row = [0, 1, 2].map(|k| row[k] - c * b[k]);
                }
            }
            let n = dot(&row, &row).sqrt();
            if n > 1e-13 * d.length_squared() {
                basis.push(row.map(|x| x / n));
            }
        }
        for _ in 0..2 {
            for b in &basis {
                let c = dot(&self.0[3..], b);
                for (x, bk) in self.0[3..].iter_mut().zip(b) {
                    *x -= c * bk;
                }
            }
        }
        self
    }
}

const PATTERNS: [[bool; 3]; 8] = [
    [false, false, false],
    [true, false, false],
    [false, true, false],
    [false, false, true],
    [true, true, false],
    [false, true, true],
    [true, false, true],
    [true, true, true],
];

fn side_vector(t: [DVec2; 3], k: usize) -> DVec2 {
    t[(k + 1) % 3] - t[k]
}

#[test]
fn linear_and_quadratic_reproduce_their_polynomials_on_random_and_sliver_triangles() {
    let mut rng = rng(1);
    for t in triangles(&mut rng) {
        let q = Quadratic::random(&mut rng);
        let mut line = q;
        line.0[3..].fill(0.0);
        let quadratic_values = basis::quadratic_nodes(t).map(|p| q.at(p));
        let linear_values = t.map(|p| line.at(p));
        for _ in 0..50 {
            let p = at(t, random_barycentric(&mut rng));
            let l = basis::barycentric(t, p);
            close(
                dot(&basis::linear(l), &linear_values),
                line.at(p),
                TOL,
                "linear",
            );
            close(
                dot(&basis::quadratic(l), &quadratic_values),
                q.at(p),
                TOL,
                "quadratic",
            );
        }
    }
}

#[test]
fn mixed_reproduces_the_quadratics_linear_along_its_linear_sides() {
    let mut rng = rng(2);
    for t in triangles(&mut rng) {
        for pattern in PATTERNS {
            let linear_sides: Vec<DVec2> = (0..3)
                .filter(|&k| !pattern[k])
                .map(|k| side_vector(t, k))
                .collect();
            let q = Quadratic::random(&mut rng).linear_along(&linear_sides);
            for d in &linear_sides {
                assert!(q.curvature_along(*d).abs() < 1e-14 * d.length_squared());
            }
            let mut line = Quadratic::random(&mut rng);
            line.0[3..].fill(0.0);
            for f in [q, line] {
                let mut values = basis::quadratic_nodes(t).map(|p| f.at(p));
                // A linear side's midpoint value must not be read.
                for k in (0..3).filter(|&k| !pattern[k]) {
                    values[3 + k] = f64::NAN;
                }
                for _ in 0..30 {
                    let p = at(t, random_barycentric(&mut rng));
                    let v = basis::mixed_value(basis::barycentric(t, p), pattern, &values);
                    close(v, f.at(p), TOL, &format!("{pattern:?} on {t:?}"));
                }
            }
        }
    }
}

#[test]
fn mixed_is_not_quadratic_across_a_linear_side() {
    // The oracle above would pass the plain quadratic basis; this shows a
    // linear side really makes the element linear there.
    let t = [DVec2::ZERO, DVec2::X, DVec2::Y];
    let f = |p: DVec2| p.x * p.x;
    let values = basis::quadratic_nodes(t).map(f);
    let v = basis::mixed_value([0.5, 0.5, 0.0], [false, true, true], &values);
    close(v, 0.5, 1e-15, "the line through 0 and 1 at the midpoint");
    assert!((v - f(DVec2::new(0.5, 0.0))).abs() > 0.2);
}

#[test]
fn mixed_coincides_with_linear_and_quadratic() {
    let mut rng = rng(3);
    for _ in 0..1000 {
        let l = random_barycentric(&mut rng);
        assert_eq!(basis::mixed(l, [true; 3]), basis::quadratic(l));
        let n = basis::mixed(l, [false; 3]);
        for k in 0..3 {
            close(n[k], basis::linear(l)[k], 1e-15, "all-linear vertex weight");
            assert_eq!(n[3 + k], 0.0);
        }
    }
}

#[test]
fn mixed_interpolates_its_nodes_and_sums_to_one() {
    let mut rng = rng(4);
    let t = [
        DVec2::new(0.3, -0.2),
        DVec2::new(1.7, 0.4),
        DVec2::new(0.1, 1.3),
    ];
    let nodes = basis::quadratic_nodes(t);
    for pattern in PATTERNS {
        let used: Vec<usize> = basis::used_nodes(pattern).collect();
        assert_eq!(used.len(), 3 + pattern.iter().filter(|&&q| q).count());
        for (k, node) in nodes.iter().enumerate() {
            let n = basis::mixed(basis::barycentric(t, *node), pattern);
            for (j, x) in n.iter().enumerate() {
                let want = if used.contains(&k) {
                    if j == k {
                        1.0
                    } else {
                        0.0
                    }
                } else {
                    // A linear side's midpoint: half of each of its ends.
                    let (a, b) = (k - 3, (k - 2) % 3);
                    if j == a || j == b {
                        0.5
                    } else {
                        0.0
                    }
                };
                close(*x, want, 1e-15, &format!("{pattern:?} node {k} basis {j}"));
            }
        }
        for _ in 0..100 {
            let n = basis::mixed(random_barycentric(&mut rng), pattern);
            close(n.iter().sum(), 1.0, 1e-15, "partition of unity");
        }
    }
}

/// The triangle on the other side of `t`'s side `k`, that side its side 0
/// (reversed), its third vertex the reflection of `t`'s opposite vertex.
fn neighbour(t: [DVec2; 3], k: usize) -> [DVec2; 3] {
    let (i, j, o) = (k, (k + 1) % 3, (k + 2) % 3);
    [t[j], t[i], t[i] + t[j] - t[o]]
}

/// Fractions along a side: its ends and 5 interior points, multiples of
/// 2^-5 so that on dyadic vertices the points are exactly on the side (a
/// rounding off it would measure the elements' slopes across the side, 1e4
/// on a 1e-4 sliver, not their continuity).
const ALONG: [f64; 7] = [0.0, 0.125, 0.34375, 0.5, 0.71875, 0.9375, 1.0];

#[test]
fn mixed_is_continuous_with_linear_quadratic_and_mixed_neighbours() {
    let mut rng = rng(5);
    for t in triangles(&mut rng).into_iter().map(|t| t.map(round_dyadic)) {
        for pattern in PATTERNS {
            let values: [f64; 6] = [0; 6].map(|_| rng.random_range(-1.0..1.0));
            for k in 0..3 {
                let n = neighbour(t, k);
                let (i, j) = (k, (k + 1) % 3);
                let mut other: [f64; 6] = [0; 6].map(|_| rng.random_range(-1.0..1.0));
                (other[0], other[1], other[3]) = (values[j], values[i], values[3 + k]);
                let mut other_pattern = [0; 3].map(|_| rng.random_bool(0.5));
                other_pattern[0] = pattern[k];
                for s in ALONG {
                    let p = t[i] + s * (t[j] - t[i]);
                    let mine = basis::mixed_value(basis::barycentric(t, p), pattern, &values);
                    let ln = basis::barycentric(n, p);
                    let plain = if pattern[k] {
                        dot(&basis::quadratic(ln), &other)
                    } else {
                        dot(&basis::linear(ln), &other[..3])
                    };
                    let mixed = basis::mixed_value(ln, other_pattern, &other);
                    let what = format!("{pattern:?} side {k} at {s} of {t:?}");
                    close(mine, plain, TOL, &what);
                    close(mine, mixed, TOL, &what);
                }
            }
        }
    }
}

// ---------------------------------------------------- dyadic shapes (exact)

/// A random multiple of 2^-20 in `[lo, hi)`.
fn dyadic(rng: &mut Pcg64, lo: f64, hi: f64) -> f64 {
    let scale = (1u64 << 20) as f64;
    (rng.random_range(lo..hi) * scale).round() / scale
}

fn dyadic_point(rng: &mut Pcg64, lo: f64, hi: f64) -> DVec2 {
    DVec2::new(dyadic(rng, lo, hi), dyadic(rng, lo, hi))
}

fn round_dyadic(p: DVec2) -> DVec2 {
    let scale = (1u64 << 20) as f64;
    (p * scale).round() / scale
}

/// A random multiple of 2^-10 in `[0, 1]`.
fn parameter(rng: &mut Pcg64) -> f64 {
    rng.random_range(0..=1024) as f64 / 1024.0
}

// --------------------------------------------------------- bi-quadratic cell

/// Random cells: rectangles, parallelograms, flat parallelograms (sides
/// 1e-5 rad from parallel) and thin rectangles (one side 1e-5 of the other).
fn cells(rng: &mut Pcg64) -> Vec<Cell> {
    let mut out = Vec::new();
    for kind in 0..40 {
        let corner = dyadic_point(rng, -2.0, 2.0);
        let side_u = round_dyadic(
            DVec2::from_angle(rng.random_range(0.0..TAU)) * rng.random_range(0.2..2.0),
        );
        let side_v = match kind % 4 {
            0 => round_dyadic(side_u.perp() * rng.random_range(0.2..2.0)),
            1 => dyadic_point(rng, -2.0, 2.0),
            2 => round_dyadic(side_u * 0.7 + side_u.perp() * 1e-5),
            _ => round_dyadic(side_u.perp() * 1e-5),
        };
        if side_u.perp_dot(side_v).abs() > 1e-12 {
            out.push(Cell {
                corner,
                side_u,
                side_v,
            });
        }
    }
    // Axis-parallel, as in the receiver's frame.
    out.push(Cell {
        corner: DVec2::new(-1.0, 0.5),
        side_u: DVec2::new(0.75, 0.0),
        side_v: DVec2::new(0.0, 0.25),
    });
    out
}

fn monomial(uv: [f64; 2], i: i32, j: i32) -> f64 {
    uv[0].powi(i) * uv[1].powi(j)
}

#[test]
fn the_cell_reproduces_every_biquadratic_monomial_and_quadratics_in_x_y() {
    let mut rng = rng(6);
    for cell in cells(&mut rng) {
        let q = Quadratic::random(&mut rng);
        let in_xy = cell.nodes().map(|p| q.at(p));
        for i in 0..=2 {
            for j in 0..=2 {
                let values = basis::CELL_NODES.map(|uv| monomial(uv, i, j));
                for _ in 0..30 {
                    let uv = [parameter(&mut rng), parameter(&mut rng)];
                    let p = cell.point(uv);
                    close(cell.params(p)[0], uv[0], TOL, "u");
                    close(cell.params(p)[1], uv[1], TOL, "v");
                    let what = format!("u^{i} v^{j} on {cell:?}");
                    close(cell.value(&values, p), monomial(uv, i, j), TOL, &what);
                    close(cell.value(&in_xy, p), q.at(p), TOL, "a quadratic in x, y");
                }
            }
        }
    }
}

#[test]
fn the_cell_is_not_exact_for_a_cubic() {
    let cell = Cell {
        corner: DVec2::ZERO,
        side_u: DVec2::X,
        side_v: DVec2::Y,
    };
    let values = basis::CELL_NODES.map(|uv| uv[0].powi(3));
    let v = cell.value(&values, DVec2::new(0.25, 0.3));
    assert!((v - 0.25f64.powi(3)).abs() > 1e-3);
}

#[test]
fn the_cell_interpolates_its_nodes_and_sums_to_one() {
    let mut rng = rng(7);
    for (k, uv) in basis::CELL_NODES.iter().enumerate() {
        let n = basis::biquadratic(*uv);
        for (j, x) in n.iter().enumerate() {
            assert_eq!(*x, if j == k { 1.0 } else { 0.0 }, "node {k} basis {j}");
        }
    }
    for _ in 0..1000 {
        let uv = [rng.random(), rng.random()];
        close(
            basis::biquadratic(uv).iter().sum(),
            1.0,
            1e-14,
            "partition of unity",
        );
    }
}

#[test]
fn the_cell_is_continuous_with_a_quadratic_triangle_on_each_side() {
    let mut rng = rng(8);
    // Each side: its corners (from, to) and its midpoint node.
    let sides = [(0, 1, 4), (1, 2, 5), (2, 3, 6), (3, 0, 7)];
    for cell in cells(&mut rng) {
        let nodes = cell.nodes();
        let values: [f64; 9] = [0; 9].map(|_| rng.random_range(-1.0..1.0));
        for (from, to, mid) in sides {
            let outward = nodes[mid] - nodes[8];
            let t = [nodes[to], nodes[from], nodes[mid] + outward];
            let mut tv: [f64; 6] = [0; 6].map(|_| rng.random_range(-1.0..1.0));
            (tv[0], tv[1], tv[3]) = (values[to], values[from], values[mid]);
            for s in ALONG {
                let p = nodes[from] + s * (nodes[to] - nodes[from]);
                let triangle = dot(&basis::quadratic(basis::barycentric(t, p)), &tv);
                close(
                    cell.value(&values, p),
                    triangle,
                    TOL,
                    &format!("side {from}{to} at {s} of {cell:?}"),
                );
            }
        }
    }
}

// ------------------------------------------------- singular (degenerate) ones

/// Random singular triangles: angles at `s` from 0.05 to 3 rad, slivers
/// (angle about 5e-4 at `s`) and short sides `s-a` (1e-4 of `s-b`).
fn singular_triangles(rng: &mut Pcg64) -> Vec<Singular> {
    let mut out = Vec::new();
    for kind in 0..30 {
        let s = dyadic_point(rng, -1.0, 1.0);
        let dir = rng.random_range(0.0..TAU);
        let ray = |angle: f64, len: f64| round_dyadic(s + DVec2::from_angle(angle) * len);
        let (a, b) = match kind % 3 {
            0 => (
                ray(dir, rng.random_range(0.3..2.0)),
                ray(
                    dir + rng.random_range(0.05..3.0),
                    rng.random_range(0.3..2.0),
                ),
            ),
            1 => (ray(dir, 2.0), ray(dir + 5e-4, 2.0)),
            _ => (ray(dir, 2e-4), ray(dir + rng.random_range(0.3..2.0), 2.0)),
        };
        out.push(Singular { s, a, b });
    }
    out
}

/// The map of Sec. VI-C, written as `s + r (a - s) + r t (b - a)` (exact on
/// dyadic coordinates and parameters).
fn singular_point(tri: &Singular, r: f64, t: f64) -> DVec2 {
    tri.s + r * (tri.a - tri.s) + r * t * (tri.b - tri.a)
}

/// A random bi-quadratic `sum c_ij r^i t^j`.
fn random_biquadratic(rng: &mut Pcg64) -> impl Fn([f64; 2]) -> f64 {
    let c: [f64; 9] = [0; 9].map(|_| rng.random_range(-1.0..1.0));
    move |rt| {
        (0..9)
            .map(|k| c[k] * monomial(rt, k as i32 / 3, k as i32 % 3))
            .sum()
    }
}

#[test]
fn singular_params_invert_the_map() {
    let mut rng = rng(9);
    for tri in singular_triangles(&mut rng) {
        for _ in 0..200 {
            let (r, t) = (parameter(&mut rng).max(1.0 / 1024.0), parameter(&mut rng));
            let p = singular_point(&tri, r, t);
            assert_eq!(tri.point([r, t]), p, "the element's map is the paper's");
            let [r2, t2] = tri.params(p);
            close(r2, r, 1e-14, "r");
            close(t2, t, 1e-14, "t");
        }
        assert_eq!(tri.params(tri.s), [0.0, 0.5]);
    }
}

#[test]
fn singular_reproduces_biquadratics_in_r_t_with_its_apex_values_from_them() {
    let mut rng = rng(10);
    for tri in singular_triangles(&mut rng) {
        let mut functions: Vec<Box<dyn Fn([f64; 2]) -> f64>> = Vec::new();
        for k in 0..9 {
            functions.push(Box::new(move |rt| monomial(rt, k / 3, k % 3)));
        }
        functions.push(Box::new(random_biquadratic(&mut rng)));
        for g in &functions {
            // The r = 0 nodes take g(0, t): g's limits at s along each t.
            let values = basis::SINGULAR_NODES.map(g);
            for _ in 0..30 {
                let (r, t) = (parameter(&mut rng).max(1.0 / 1024.0), parameter(&mut rng));
                let p = singular_point(&tri, r, t);
                close(
                    tri.value(&values, p),
                    g([r, t]),
                    TOL,
                    &format!("({r}, {t}) on {tri:?}"),
                );
            }
        }
    }
}

#[test]
fn singular_is_not_exact_for_a_cubic_in_r() {
    let tri = Singular {
        s: DVec2::ZERO,
        a: DVec2::X,
        b: DVec2::Y,
    };
    let values = basis::SINGULAR_NODES.map(|rt| rt[0].powi(3));
    let v = tri.value(&values, singular_point(&tri, 0.25, 0.5));
    assert!((v - 0.25f64.powi(3)).abs() > 1e-3);
}

#[test]
fn singular_interpolates_its_nodes_and_sums_to_one() {
    let mut rng = rng(11);
    for (k, rt) in basis::SINGULAR_NODES.iter().enumerate() {
        let n = basis::degenerate_biquadratic(*rt);
        for (j, x) in n.iter().enumerate() {
            assert_eq!(*x, if j == k { 1.0 } else { 0.0 }, "node {k} basis {j}");
        }
    }
    for tri in singular_triangles(&mut rng) {
        let values: [f64; 9] = [0; 9].map(|_| rng.random_range(-1.0..1.0));
        let nodes = tri.nodes();
        assert!(nodes[..3].iter().all(|&p| p == tri.s));
        // Off s, the nodes are points of the triangle and their values hold.
        for k in 3..9 {
            close(
                tri.value(&values, nodes[k]),
                values[k],
                TOL,
                &format!("node {k}"),
            );
        }
        // At s, the value is the limit along t = 1/2, node 1's.
        close(tri.value(&values, tri.s), values[1], TOL, "at s");
        for _ in 0..100 {
            let n = basis::degenerate_biquadratic([rng.random(), rng.random()]);
            close(n.iter().sum(), 1.0, 1e-14, "partition of unity");
        }
    }
}

#[test]
fn the_singular_side_ab_is_continuous_with_a_quadratic_triangle() {
    let mut rng = rng(12);
    for tri in singular_triangles(&mut rng) {
        let values: [f64; 9] = [0; 9].map(|_| rng.random_range(-1.0..1.0));
        let t = [tri.b, tri.a, tri.a + tri.b - tri.s];
        let mut tv: [f64; 6] = [0; 6].map(|_| rng.random_range(-1.0..1.0));
        (tv[0], tv[1], tv[3]) = (values[8], values[6], values[7]);
        for s in ALONG {
            let p = tri.a + s * (tri.b - tri.a);
            let triangle = dot(&basis::quadratic(basis::barycentric(t, p)), &tv);
            close(
                tri.value(&values, p),
                triangle,
                TOL,
                &format!("{s} along ab of {tri:?}"),
            );
        }
    }
}

#[test]
fn singular_intervals_follow_eq5() {
    let mut rng = rng(13);
    for n in 1..8 {
        let angles: Vec<f64> = (0..n).map(|_| rng.random_range(1e-4..2.0)).collect();
        let l_max = rng.random_range(0.1..10.0);
        let intervals = basis::singular_intervals(&angles, l_max);
        let total: f64 = angles.iter().sum();
        assert_eq!(intervals.len(), n);
        assert_eq!(intervals[0][0], 0.0);
        assert_eq!(intervals[n - 1][1], l_max);
        let mut below = 0.0;
        for (j, [lo, hi]) in intervals.iter().enumerate() {
            close(
                *lo,
                l_max * below / total,
                1e-14,
                "bottom: the angles before j",
            );
            below += angles[j];
            close(*hi, l_max * below / total, 1e-14, "top: the angles up to j");
            if j + 1 < n {
                assert_eq!(*hi, intervals[j + 1][0], "shared side {j}");
            }
        }
    }
    assert_eq!(basis::apex_values([0.25, 0.75]), [0.25, 0.5, 0.75]);
}

#[test]
fn neighbouring_singular_triangles_agree_on_their_shared_side() {
    let mut rng = rng(14);
    for _ in 0..30 {
        // A fan around s: rays at increasing angles spanning under 2 pi.
        let s = dyadic_point(&mut rng, -1.0, 1.0);
        let n = rng.random_range(2..7);
        let mut angle = rng.random_range(0.0..TAU);
        let mut rays = vec![round_dyadic(
            s + DVec2::from_angle(angle) * rng.random_range(0.3..2.0),
        )];
        for _ in 0..n {
            angle += rng.random_range(0.05..1.8 * std::f64::consts::PI / n as f64);
            rays.push(round_dyadic(
                s + DVec2::from_angle(angle) * rng.random_range(0.3..2.0),
            ));
        }
        let fan: Vec<Singular> = (0..n)
            .map(|j| Singular {
                s,
                a: rays[j],
                b: rays[j + 1],
            })
            .collect();
        let thetas: Vec<f64> = fan.iter().map(|t| (t.a - s).angle_to(t.b - s)).collect();
        let intervals = basis::singular_intervals(&thetas, rng.random_range(0.5..5.0));
        // Values at each ray's end and middle, shared by the triangles on it.
        let ends: Vec<f64> = (0..=n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let middles: Vec<f64> = (0..=n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let values: Vec<[f64; 9]> = (0..n)
            .map(|j| {
                let [lo, mid, hi] = basis::apex_values(intervals[j]);
                let free = [0; 2].map(|_| rng.random_range(-1.0..1.0));
                [
                    lo,
                    mid,
                    hi,
                    middles[j],
                    free[0],
                    middles[j + 1],
                    ends[j],
                    free[1],
                    ends[j + 1],
                ]
            })
            .collect();
        for j in 0..n - 1 {
            // Along s-b of triangle j = s-a of triangle j + 1 (not at s itself,
            // where the value is multi-valued by design).
            for f in [1.0 / 1024.0, 0.05, 0.25, 0.5, 0.75, 1.0] {
                let p = s + f * (rays[j + 1] - s);
                let (left, right) = (
                    fan[j].value(&values[j], p),
                    fan[j + 1].value(&values[j + 1], p),
                );
                close(left, right, TOL, &format!("ray {} at {f}", j + 1));
            }
        }
    }
}

// ------------------------------------------------------------- error bounds

/// An increasing function of one variable.
fn monotone(kind: usize, x: f64) -> f64 {
    match kind % 6 {
        0 => x.exp(),
        1 => (3.0 * x).tanh(),
        2 => x * x * x + 0.1 * x,
        3 => (5.0 * x).atan(),
        4 => (x + 10.0).sqrt(),
        _ => (x + 10.0).ln(),
    }
}

/// Functions whose extremes over `t` are at its vertices: `g(w . p)` for a
/// monotone `g` (monotone along every line); `g1(w1 . p) + g2(w2 . p)` and
/// `e^{w1 . p} (2 + tanh(w2 . p))` with `w1, w2` projecting with one sign on
/// each side of `t` (monotone along the sides; the gradient, a positive
/// combination of `w1` and `w2`, never vanishes inside).
fn extreme_at_vertices(rng: &mut Pcg64, t: [DVec2; 3], kind: usize) -> Box<dyn Fn(DVec2) -> f64> {
    let w1 = DVec2::from_angle(rng.random_range(0.0..TAU)) * rng.random_range(0.3..2.0);
    let w2 = loop {
        let w = DVec2::from_angle(w1.to_angle() + rng.random_range(-1.5..1.5))
            * rng.random_range(0.3..2.0);
        if (0..3).all(|k| (w1.dot(side_vector(t, k)) * w.dot(side_vector(t, k))) > 0.0) {
            break w;
        }
    };
    let g = rng.random_range(0..6);
    match kind % 3 {
        0 => Box::new(move |p| monotone(g, w1.dot(p))),
        1 => Box::new(move |p| monotone(g, w1.dot(p)) + monotone(g + 1, w2.dot(p))),
        _ => Box::new(move |p| w1.dot(p).exp() * (2.0 + w2.dot(p).tanh())),
    }
}

/// The linear interpolant's largest error over a dense sampling of `t`, and
/// the sampled range of `f`.
fn linear_error(t: [DVec2; 3], f: &dyn Fn(DVec2) -> f64) -> (f64, f64, f64) {
    let values = t.map(f);
    let (mut error, mut lo, mut hi) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    let n = 60;
    for i in 0..=n {
        for j in 0..=(n - i) {
            let l = [
                i as f64 / n as f64,
                j as f64 / n as f64,
                (n - i - j) as f64 / n as f64,
            ];
            let fp = f(at(t, l));
            error = error.max((fp - dot(&basis::linear(l), &values)).abs());
            (lo, hi) = (lo.min(fp), hi.max(fp));
        }
    }
    (error, lo, hi)
}

#[test]
fn eq6_bounds_the_linear_error_of_functions_extreme_at_the_vertices() {
    let mut rng = rng(15);
    for t in triangles(&mut rng) {
        for kind in 0..12 {
            let f = extreme_at_vertices(&mut rng, t, kind);
            let values = t.map(&f);
            let b = basis::vertex_bound(values);
            let (error, lo, hi) = linear_error(t, &f);
            // The premise, checked on the samples: f stays in the vertex range.
            let (vlo, vhi) = (
                values.iter().copied().fold(f64::INFINITY, f64::min),
                values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
            assert!(
                lo >= vlo - 1e-12 && hi <= vhi + 1e-12,
                "kind {kind}: not extreme at vertices"
            );
            assert!(
                error <= b + 1e-12,
                "kind {kind} on {t:?}: error {error} > B = {b}"
            );
        }
    }
}

#[test]
fn eq6_fails_for_a_function_monotone_in_x_and_y_but_not_along_a_side() {
    // f = g(x) + g(y), g increasing, is not monotone along x + y = 1: its
    // maximum there is inside the side, and B (vertex values 1, 1, 1.26)
    // misses it. Eq. 6 needs monotonicity along the triangle's sides.
    let g = |x: f64| 1.0 - (-20.0 * x).exp();
    let f = move |p: DVec2| g(p.x) + g(p.y);
    let t = [DVec2::X, DVec2::Y, DVec2::splat(0.05)];
    let b = basis::vertex_bound(t.map(f));
    let (error, _, _) = linear_error(t, &f);
    assert!(b < 0.3 && error > 0.9, "B = {b}, error = {error}");
}

#[test]
fn eq6_is_the_range_of_the_vertex_values() {
    let mut rng = rng(16);
    for _ in 0..100 {
        let v: [f64; 3] = [0; 3].map(|_| rng.random_range(-5.0..5.0));
        let pairs = [(0, 1), (1, 2), (2, 0)].map(|(i, j)| (v[i] - v[j]).abs());
        assert_eq!(
            basis::vertex_bound(v),
            pairs.iter().copied().fold(0.0, f64::max)
        );
        assert_eq!(
            basis::vertex_bound([v[2], v[0], v[1]]),
            basis::vertex_bound(v)
        );
    }
}

#[test]
fn the_midpoint_estimate_extends_eq6_by_the_sides_midpoints() {
    let mut rng = rng(17);
    for pattern in PATTERNS {
        for _ in 0..200 {
            let mut v: [f64; 6] = [0; 6].map(|_| rng.random_range(-1.0..1.0));
            let e = basis::midpoint_estimate(&v, pattern);
            let b = basis::vertex_bound([v[0], v[1], v[2]]);
            assert!(e >= b);
            for k in 0..3 {
                let (i, j) = (k, (k + 1) % 3);
                if pattern[k] {
                    // At least the linear interpolant's error at the midpoint.
                    assert!(e >= (v[3 + k] - 0.5 * (v[i] + v[j])).abs());
                    assert!(e >= (v[3 + k] - v[i]).abs() && e >= (v[3 + k] - v[j]).abs());
                }
            }
            // A linear side's midpoint slot is not read.
            for k in (0..3).filter(|&k| !pattern[k]) {
                v[3 + k] = 1e9;
            }
            assert_eq!(basis::midpoint_estimate(&v, pattern), e);
            // Midpoint values between their side's ends: the estimate is B.
            for k in 0..3 {
                v[3 + k] = v[k] + rng.random::<f64>() * (v[(k + 1) % 3] - v[k]);
            }
            assert_eq!(basis::midpoint_estimate(&v, pattern), b);
        }
    }
}

#[test]
fn the_midpoint_estimate_covers_the_linear_error_along_the_sides_of_a_quadratic() {
    // Along a side the linear interpolant's error for a quadratic is a
    // parabola vanishing at the ends, largest at the midpoint; the estimate
    // catches an extremum inside a side that B misses.
    let mut rng = rng(18);
    let mut missed_by_b = 0;
    for t in triangles(&mut rng) {
        let q = Quadratic::random(&mut rng);
        let values = basis::quadratic_nodes(t).map(|p| q.at(p));
        let e = basis::midpoint_estimate(&values, [true; 3]);
        let mut along = 0.0f64;
        for k in 0..3 {
            let (i, j) = (k, (k + 1) % 3);
            for step in 0..=100 {
                let s = step as f64 / 100.0;
                let line = (1.0 - s) * values[i] + s * values[j];
                along = along.max((q.at(t[i] + s * (t[j] - t[i])) - line).abs());
            }
        }
        assert!(
            e >= along - 1e-12,
            "estimate {e} < error along the sides {along}"
        );
        if basis::vertex_bound([values[0], values[1], values[2]]) < along {
            missed_by_b += 1;
        }
    }
    assert!(
        missed_by_b > 0,
        "no case where B alone misses the sides' error"
    );
}
