//! Lagrange basis functions of the interpolants (paper Secs. IV, VI-B, VI-C)
//! and the element error estimates of Sec. VI-D.
//!
//! On a triangle, in barycentric coordinates `l = (l0, l1, l2)` of its
//! vertices `v0, v1, v2`, sides numbered 01, 12, 20 (side `k` joins vertex `k`
//! and vertex `k + 1 mod 3`):
//!
//! * linear: 3 nodes, the vertices: `N_i = l_i`;
//! * quadratic: 6 nodes, the vertices then the side midpoints `m01, m12, m20`:
//!   `N_i = l_i (2 l_i - 1)` at vertex `i`, `N = 4 l_i l_j` at `m_ij`;
//! * mixed linear/quadratic ([`mixed`], Sec. VI-B, Fig. 16): the six-point
//!   layout, a linear side's midpoint unused (4 or 5 values).
//!
//! On a parallelogram cell in light ([`Cell`], Sec. IV) the 9-node
//! bi-quadratic tensor product; on a triangle at a singular vertex
//! ([`Singular`], Sec. VI-C) the degenerate tensor product, its apex values
//! from Eq. 5 ([`singular_intervals`]).
//!
//! Each reproduces the polynomials of its degree exactly and interpolates its
//! node values; along a side it depends only on that side's nodes, and is the
//! quadratic through them (the line through the end values on a linear side),
//! so two elements sharing a side and its node values are continuous (C0)
//! there, whatever their kinds.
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

/// Barycentric coordinates of `p` in triangle `t` (they sum to 1 to
/// rounding; all in `[0, 1]` inside). Each comes from a sub-triangle's area
/// accurate to a few ulps of that area, so that slivers (a side
/// far shorter than the others, or a vertex all but on the opposite side,
/// common next to mesh vertices) keep accurate coordinates. (The adaptive
/// orientation predicate guarantees the sign only: its value can be off by
/// 1e-11 relative on a 1e-5 sliver.)
///
/// ```
/// use glam::DVec2;
/// let t = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(0.0, 2.0)];
/// assert_eq!(penumbra::interpolation::basis::barycentric(t, DVec2::new(1.0, 0.5)), [0.25, 0.5, 0.25]);
/// ```
pub fn barycentric(t: [DVec2; 3], p: DVec2) -> [f64; 3] {
    let whole = area2(t[0], t[1], t[2]);
    [
        area2(p, t[1], t[2]) / whole,
        area2(t[0], p, t[2]) / whole,
        area2(t[0], t[1], p) / whole,
    ]
}

/// Twice the signed area of `(a, b, c)`, `(b - a) x (c - a)`, to a few ulps
/// of the result (plus 1e-32 of `|b - a| |c - a|`): the differences are
/// taken exactly and the leading products error-free, so only the final
/// additions round.
pub(crate) fn area2(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    cross(exact_difference(b, a), exact_difference(c, a))
}

/// `b - a` as an unevaluated sum `hi + lo` (Knuth's two-sum, per
/// coordinate).
fn exact_difference(b: DVec2, a: DVec2) -> (DVec2, DVec2) {
    let two_sum = |x: f64, y: f64| {
        let s = x + y;
        let z = s - x;
        (s, (x - (s - z)) + (y - z))
    };
    let ((hx, lx), (hy, ly)) = (two_sum(b.x, -a.x), two_sum(b.y, -a.y));
    (DVec2::new(hx, hy), DVec2::new(lx, ly))
}

/// The cross product of two vectors given as `hi + lo`: the `hi x hi`
/// products split exactly by a fused multiply-add, the `lo` terms (a
/// rounding's size) to first order.
fn cross((u, du): (DVec2, DVec2), (v, dv): (DVec2, DVec2)) -> f64 {
    let (p, q) = (u.x * v.y, u.y * v.x);
    let (ep, eq) = (u.x.mul_add(v.y, -p), u.y.mul_add(v.x, -q));
    (p - q) + ((ep - eq) + (u.x * dv.y + du.x * v.y) - (u.y * dv.x + du.y * v.x))
}

/// The linear basis at barycentric coordinates `l`.
///
/// ```
/// assert_eq!(penumbra::interpolation::basis::linear([0.2, 0.3, 0.5]), [0.2, 0.3, 0.5]);
/// ```
pub fn linear(l: [f64; 3]) -> [f64; 3] {
    l
}

/// The quadratic basis at barycentric coordinates `l`: vertices 0, 1, 2, then
/// midpoints of sides 01, 12, 20.
///
/// ```
/// // At the midpoint of side 01 only its node's function is non-zero.
/// assert_eq!(penumbra::interpolation::basis::quadratic([0.5, 0.5, 0.0]), [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
/// ```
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
///
/// ```
/// use glam::DVec2;
/// let n = penumbra::interpolation::basis::quadratic_nodes([DVec2::ZERO, DVec2::X, DVec2::Y]);
/// assert_eq!(n[3], DVec2::new(0.5, 0.0));
/// ```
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

/// The vertices of side `k` (01, 12, 20).
fn side(k: usize) -> (usize, usize) {
    (k, (k + 1) % 3)
}

/// The mixed linear/quadratic basis (Sec. VI-B, Fig. 16) at barycentric `l`,
/// side `k` (01, 12, 20) quadratic where `quadratic[k]`. Same six slots as
/// [`quadratic`]; a linear side's midpoint slot has weight 0 (its value is
/// not needed: 5 values with one linear side, 4 with two).
///
/// The paper's construction: the six-point quadratic interpolant whose value
/// at a linear side's midpoint is on the line through the side's end values,
/// i.e. their average. Folding that average into the vertex weights gives,
/// at vertex `i`, the function that is 1 at `i`, 1/2 at the midpoint of a
/// linear side through `i` and 0 at the other nodes (Fig. 16(b)). Along a
/// linear side the element is then the line through its end values (C0 with
/// a linear neighbour); along a quadratic side the quadratic through its
/// three nodes (C0 with a quadratic neighbour). All sides quadratic gives
/// [`quadratic`] exactly, all linear [`linear`] to rounding.
///
/// ```
/// use penumbra::interpolation::basis;
/// // Side 01 linear: at its midpoint the element is the vertices' average.
/// let n = basis::mixed([0.5, 0.5, 0.0], [false, true, true]);
/// assert_eq!(n, [0.5, 0.5, 0.0, 0.0, 0.0, 0.0]);
/// ```
pub fn mixed(l: [f64; 3], quadratic_sides: [bool; 3]) -> [f64; 6] {
    let mut n = quadratic(l);
    for k in (0..3).filter(|&k| !quadratic_sides[k]) {
        let (i, j) = side(k);
        let half = 0.5 * n[3 + k];
        n[i] += half;
        n[j] += half;
        n[3 + k] = 0.0;
    }
    n
}

/// The slots of the six-point layout a mixed element uses: the 3 vertices
/// and the midpoints of its quadratic sides.
///
/// ```
/// use penumbra::interpolation::basis;
/// let used: Vec<usize> = basis::used_nodes([true, false, false]).collect();
/// assert_eq!(used, [0, 1, 2, 3]);
/// ```
pub fn used_nodes(quadratic_sides: [bool; 3]) -> impl Iterator<Item = usize> {
    (0..6).filter(move |&k| k < 3 || quadratic_sides[k - 3])
}

/// The mixed element's value at barycentric `l` from its node `values`
/// (six-point layout; the slots of linear sides' midpoints are not read, so
/// they may hold anything).
///
/// ```
/// use penumbra::interpolation::basis;
/// let values = [1.0, 3.0, 0.0, f64::NAN, 5.0, 1.0];
/// let v = basis::mixed_value([0.5, 0.5, 0.0], [false, true, true], &values);
/// assert_eq!(v, 2.0);
/// ```
pub fn mixed_value(l: [f64; 3], quadratic_sides: [bool; 3], values: &[f64; 6]) -> f64 {
    let n = mixed(l, quadratic_sides);
    used_nodes(quadratic_sides).map(|k| n[k] * values[k]).sum()
}

/// The 1D quadratic Lagrange basis on nodes 0, 1/2, 1 at `x`.
fn quadratic_1d(x: f64) -> [f64; 3] {
    [
        (1.0 - x) * (1.0 - 2.0 * x),
        4.0 * x * (1.0 - x),
        x * (2.0 * x - 1.0),
    ]
}

/// The nodes of the bi-quadratic cell element in its parameters `(u, v)`:
/// corners `(0,0), (1,0), (1,1), (0,1)`, then the midpoints of sides
/// corner 0-1, 1-2, 2-3, 3-0, then the centre.
///
/// ```
/// assert_eq!(penumbra::interpolation::basis::CELL_NODES[8], [0.5, 0.5]);
/// ```
pub const CELL_NODES: [[f64; 2]; 9] = [
    [0.0, 0.0],
    [1.0, 0.0],
    [1.0, 1.0],
    [0.0, 1.0],
    [0.5, 0.0],
    [1.0, 0.5],
    [0.5, 1.0],
    [0.0, 0.5],
    [0.5, 0.5],
];

/// Index in [`quadratic_1d`] (0, 1/2, 1) of each [`CELL_NODES`] coordinate.
const CELL_INDEX: [[usize; 2]; 9] = [
    [0, 0],
    [2, 0],
    [2, 2],
    [0, 2],
    [1, 0],
    [2, 1],
    [1, 2],
    [0, 1],
    [1, 1],
];

/// The 9-node bi-quadratic tensor-product Lagrange basis (Sec. IV: cells of
/// the structured sampling entirely in light) at parameters `uv` in
/// `[0, 1]^2`, in the order of [`CELL_NODES`]: the product of the 1D
/// quadratics on 0, 1/2, 1 in `u` and in `v`. On a side (`u` or `v` at 0
/// or at 1) only that side's three nodes are non-zero, and the element is
/// the quadratic through them.
///
/// ```
/// use penumbra::interpolation::basis;
/// let n = basis::biquadratic([0.5, 0.5]);
/// assert_eq!(n, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
/// ```
pub fn biquadratic(uv: [f64; 2]) -> [f64; 9] {
    let (bu, bv) = (quadratic_1d(uv[0]), quadratic_1d(uv[1]));
    CELL_INDEX.map(|[i, j]| bu[i] * bv[j])
}

/// A parallelogram cell `corner + u * side_u + v * side_v`, `(u, v)` in
/// `[0, 1]^2` (an axis-parallel rectangle of the receiver's frame in
/// practice), carrying the bi-quadratic element [`biquadratic`].
///
/// ```
/// use glam::DVec2;
/// use penumbra::interpolation::basis::Cell;
/// let cell = Cell { corner: DVec2::ZERO, side_u: DVec2::new(2.0, 0.0), side_v: DVec2::new(0.0, 1.0) };
/// // Values of f(x, y) = x y at the nodes are reproduced exactly.
/// let values = cell.nodes().map(|p| p.x * p.y);
/// assert!((cell.value(&values, DVec2::new(0.5, 0.25)) - 0.125).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// The corner at `(u, v) = (0, 0)`.
    pub corner: DVec2,
    /// The side from `(0, 0)` to `(1, 0)`.
    pub side_u: DVec2,
    /// The side from `(0, 0)` to `(0, 1)`.
    pub side_v: DVec2,
}

impl Cell {
    /// The point at parameters `uv`.
    ///
    /// ```
    /// use glam::DVec2;
    /// let cell = penumbra::interpolation::basis::Cell { corner: DVec2::ONE, side_u: DVec2::X, side_v: DVec2::Y };
    /// assert_eq!(cell.point([0.5, 1.0]), DVec2::new(1.5, 2.0));
    /// ```
    pub fn point(&self, uv: [f64; 2]) -> DVec2 {
        self.corner + uv[0] * self.side_u + uv[1] * self.side_v
    }

    /// The parameters of `p` (the inverse affine map, by Cramer's rule).
    ///
    /// ```
    /// use glam::DVec2;
    /// let cell = penumbra::interpolation::basis::Cell { corner: DVec2::ONE, side_u: DVec2::X, side_v: DVec2::Y };
    /// assert_eq!(cell.params(DVec2::new(1.5, 2.0)), [0.5, 1.0]);
    /// ```
    pub fn params(&self, p: DVec2) -> [f64; 2] {
        // Accurate cross products, so that flat cells keep accurate
        // parameters (as for `barycentric`).
        let d = exact_difference(p, self.corner);
        let (u, v) = ((self.side_u, DVec2::ZERO), (self.side_v, DVec2::ZERO));
        let det = cross(u, v);
        [cross(d, v) / det, cross(u, d) / det]
    }

    /// The nine nodes, in the order of [`CELL_NODES`].
    ///
    /// ```
    /// use glam::DVec2;
    /// let cell = penumbra::interpolation::basis::Cell { corner: DVec2::ZERO, side_u: DVec2::X, side_v: DVec2::Y };
    /// assert_eq!(cell.nodes()[5], DVec2::new(1.0, 0.5));
    /// ```
    pub fn nodes(&self) -> [DVec2; 9] {
        CELL_NODES.map(|uv| self.point(uv))
    }

    /// The element's value at `p` from its node `values` (order of
    /// [`CELL_NODES`]).
    ///
    /// ```
    /// use glam::DVec2;
    /// let cell = penumbra::interpolation::basis::Cell { corner: DVec2::ZERO, side_u: DVec2::X, side_v: DVec2::Y };
    /// let values = [0.0, 1.0, 2.0, 1.0, 0.5, 1.5, 1.5, 0.5, 1.0]; // x + y
    /// assert!((cell.value(&values, DVec2::new(0.25, 0.5)) - 0.75).abs() < 1e-15);
    /// ```
    pub fn value(&self, values: &[f64; 9], p: DVec2) -> f64 {
        dot(&biquadratic(self.params(p)), values)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The nodes of the degenerate tensor product [`Singular`] in its parameters
/// `(r, t)`: node `3 i + j` at `r = i / 2`, `t = j / 2`. Nodes 0, 1, 2
/// (`r = 0`) all sit at the singular vertex `s` and carry its values along
/// sides `s-a`, towards the middle of side `ab`, and along `s-b`; nodes 3, 4,
/// 5 are `mid(s, a)`, `s / 2 + (a + b) / 4`, `mid(s, b)`; nodes 6, 7, 8 are
/// `a`, `mid(a, b)`, `b`.
///
/// ```
/// assert_eq!(penumbra::interpolation::basis::SINGULAR_NODES[7], [1.0, 0.5]);
/// ```
pub const SINGULAR_NODES: [[f64; 2]; 9] = [
    [0.0, 0.0],
    [0.0, 0.5],
    [0.0, 1.0],
    [0.5, 0.0],
    [0.5, 0.5],
    [0.5, 1.0],
    [1.0, 0.0],
    [1.0, 0.5],
    [1.0, 1.0],
];

/// The degenerate tensor-product basis at `rt = (r, t)`, in the order of
/// [`SINGULAR_NODES`]: the product of the 1D quadratics on 0, 1/2, 1 in `r`
/// and in `t`.
///
/// ```
/// use penumbra::interpolation::basis;
/// // At the singular vertex only the three r = 0 nodes count, by t.
/// let n = basis::degenerate_biquadratic([0.0, 0.0]);
/// assert_eq!(n, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
/// ```
pub fn degenerate_biquadratic(rt: [f64; 2]) -> [f64; 9] {
    let (br, bt) = (quadratic_1d(rt[0]), quadratic_1d(rt[1]));
    std::array::from_fn(|k| br[k / 3] * bt[k % 3])
}

/// A triangle `(s, a, b)` at a singular vertex `s` (Sec. VI-C, Fig. 17),
/// parametrised `p(r, t) = (1 - r) s + r ((1 - t) a + t b)`, `(r, t)` in
/// `[0, 1]^2`: the square's side `r = 0` collapses to `s`, where irradiance
/// is multi-valued (a limit depending on the direction of approach), so the
/// element's value at `s` varies with `t`.
///
/// Along side `ab` (`r = 1`) the element is the quadratic through `a`,
/// `mid(a, b)`, `b` (C0 with a quadratic triangle on `ab`); along side `s-a`
/// (`t = 0`) the quadratic in `r` through `s` (node 0), `mid(s, a)`, `a`, and
/// along `s-b` (`t = 1`) through `s` (node 2), `mid(s, b)`, `b`. Two
/// singular triangles sharing a side from `s` agree on it when one's value
/// at `s` there (node 2, the top of its Eq. 5 interval) equals the other's
/// (node 0, the bottom of its interval), as [`singular_intervals`] gives.
///
/// ```
/// use glam::DVec2;
/// use penumbra::interpolation::basis::{self, Singular};
/// let tri = Singular { s: DVec2::ZERO, a: DVec2::X, b: DVec2::Y };
/// let mut values = [1.0; 9];
/// values[..3].copy_from_slice(&basis::apex_values([0.0, 0.5]));
/// // Approaching s along s-a gives 0, along s-b 0.5.
/// assert!(tri.value(&values, DVec2::new(1e-9, 0.0)).abs() < 1e-8);
/// assert!((tri.value(&values, DVec2::new(0.0, 1e-9)) - 0.5).abs() < 1e-8);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Singular {
    /// The singular vertex.
    pub s: DVec2,
    /// The vertex at `(r, t) = (1, 0)`.
    pub a: DVec2,
    /// The vertex at `(r, t) = (1, 1)`.
    pub b: DVec2,
}

impl Singular {
    /// The point at parameters `rt`.
    ///
    /// ```
    /// use glam::DVec2;
    /// let tri = penumbra::interpolation::basis::Singular { s: DVec2::ZERO, a: DVec2::X, b: DVec2::Y };
    /// assert_eq!(tri.point([0.5, 0.5]), DVec2::new(0.25, 0.25));
    /// ```
    pub fn point(&self, rt: [f64; 2]) -> DVec2 {
        let [r, t] = rt;
        (1.0 - r) * self.s + r * ((1.0 - t) * self.a + t * self.b)
    }

    /// The parameters `(r, t)` of `p`, in closed form from its barycentric
    /// coordinates `(l_s, l_a, l_b)`: `p - s = r (1 - t) (a - s) + r t (b -
    /// s)`, so `r = l_a + l_b`, `t = l_b / (l_a + l_b)`. Summing `l_a + l_b`
    /// rather than taking `1 - l_s` keeps `r` accurate near `s`. At `s`
    /// itself `t` is arbitrary; 1/2 is returned (the value there is then
    /// node 1's, the middle of its interval).
    ///
    /// ```
    /// use glam::DVec2;
    /// let tri = penumbra::interpolation::basis::Singular { s: DVec2::ZERO, a: DVec2::X, b: DVec2::Y };
    /// assert_eq!(tri.params(DVec2::new(0.25, 0.25)), [0.5, 0.5]);
    /// assert_eq!(tri.params(DVec2::ZERO), [0.0, 0.5]);
    /// ```
    pub fn params(&self, p: DVec2) -> [f64; 2] {
        let [_, la, lb] = barycentric([self.s, self.a, self.b], p);
        let r = la + lb;
        let t = if r == 0.0 { 0.5 } else { lb / r };
        [r, t]
    }

    /// The nine nodes, in the order of [`SINGULAR_NODES`] (the first three
    /// all `s`).
    ///
    /// ```
    /// use glam::DVec2;
    /// let tri = penumbra::interpolation::basis::Singular { s: DVec2::ZERO, a: DVec2::X, b: DVec2::Y };
    /// assert_eq!(tri.nodes()[5], DVec2::new(0.0, 0.5));
    /// ```
    pub fn nodes(&self) -> [DVec2; 9] {
        SINGULAR_NODES.map(|rt| self.point(rt))
    }

    /// The element's value at `p` from its node `values` (order of
    /// [`SINGULAR_NODES`]; the first three from [`apex_values`]).
    ///
    /// ```
    /// use glam::DVec2;
    /// let tri = penumbra::interpolation::basis::Singular { s: DVec2::ZERO, a: DVec2::X, b: DVec2::Y };
    /// let values = [0.0, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
    /// // Half-way to a: the quadratic in r through 0, 1, 1.
    /// assert!((tri.value(&values, DVec2::new(0.25, 0.0)) - 0.625).abs() < 1e-15);
    /// ```
    pub fn value(&self, values: &[f64; 9], p: DVec2) -> f64 {
        dot(&degenerate_biquadratic(self.params(p)), values)
    }
}

/// The values at the singular vertex of the triangles around it (Eq. 5):
/// triangle `j`, its angle at the vertex `angles[j]` (the triangles in
/// order around the vertex, triangle `j`'s side `s-b` being triangle `j +
/// 1`'s side `s-a`), varies in `[L_max sum_{i<j} theta_i / theta_tot, L_max
/// sum_{i<=j} theta_i / theta_tot]`, `theta_tot` the sum of the angles.
/// Each bound comes from one prefix sum, so triangle `j`'s top equals
/// triangle `j + 1`'s bottom exactly (C0 along their shared side), and the
/// last top is `l_max` exactly. The fan is taken as open: triangle 0's side
/// `s-a` (value 0) and the last one's side `s-b` (value `l_max`) are the two
/// ends of the range.
///
/// ```
/// use penumbra::interpolation::basis;
/// let i = basis::singular_intervals(&[1.0, 3.0], 2.0);
/// assert_eq!(i, vec![[0.0, 0.5], [0.5, 2.0]]);
/// ```
pub fn singular_intervals(angles: &[f64], l_max: f64) -> Vec<[f64; 2]> {
    let total: f64 = angles.iter().sum();
    let mut below = 0.0;
    let mut bottom = 0.0;
    angles
        .iter()
        .map(|theta| {
            below += theta;
            let top = l_max * (below / total);
            let interval = [bottom, top];
            bottom = top;
            interval
        })
        .collect()
}

/// The values of the three `r = 0` nodes of a [`Singular`] element from its
/// Eq. 5 interval `[lo, hi]`: `lo` along `s-a`, `hi` along `s-b`, and "the
/// midpoint vertex in the tensor product is assigned the average of these
/// two values" (Sec. VI-C).
///
/// ```
/// assert_eq!(penumbra::interpolation::basis::apex_values([1.0, 2.0]), [1.0, 1.5, 2.0]);
/// ```
pub fn apex_values(interval: [f64; 2]) -> [f64; 3] {
    let [lo, hi] = interval;
    [lo, 0.5 * (lo + hi), hi]
}

/// The error bound of Eq. 6 (Sec. VI-D) for a triangle over which
/// irradiance is monotonic: `B = max |f(p_i) - f(p_j)|` over its three
/// vertex values, i.e. their range.
///
/// It bounds the linear interpolant's error whenever `f` takes its extremes
/// over the triangle at vertices (monotone along each side, no interior
/// extremum): `f` and the interpolant then both lie in `[min, max]` of the
/// vertex values. The paper calls it a heuristic since monotonicity is not
/// guaranteed; a function monotone in `x` and `y` but not along a side can
/// exceed it.
///
/// ```
/// assert_eq!(penumbra::interpolation::basis::vertex_bound([0.5, 2.0, 1.0]), 1.5);
/// ```
pub fn vertex_bound(values: [f64; 3]) -> f64 {
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    max - min
}

/// The error estimate of Sec. VI-D for a quadratic or mixed element (side
/// `k` quadratic where `quadratic_sides[k]`, node values in the six-point
/// layout) on a face with a single extremum: the maximum of `B` (Eq. 6) and
/// of `|f(m_k) - f(v_i)|`, `|f(m_k) - f(v_j)|` for the midpoint `m_k` of each
/// quadratic side `k = (v_i, v_j)`.
///
/// The paper's "maximum difference of the irradiance values of the interior
/// points along each edge of the triangle used in the quadratic interpolant
/// construction" is read as: the interior points are the midpoints the
/// element samples (so only quadratic sides count), and each is compared
/// with the other values along its own edge, its two end vertices. An
/// extremum inside a side makes its midpoint value leave the end values'
/// range, which `B` alone misses. Then the estimate is `B` when every
/// midpoint value lies between its side's end values, and it is at least the
/// linear interpolant's error at each sampled midpoint, `|f(m_k) - (f(v_i) +
/// f(v_j)) / 2|`. It is an estimate, not a bound.
///
/// ```
/// use penumbra::interpolation::basis;
/// // A maximum inside side 01 (midpoint value 3 above ends 1 and 0).
/// let values = [1.0, 0.0, 0.5, 3.0, 0.2, 0.7];
/// assert_eq!(basis::midpoint_estimate(&values, [true, true, true]), 3.0);
/// assert_eq!(basis::midpoint_estimate(&values, [false, true, true]), 1.0);
/// ```
pub fn midpoint_estimate(values: &[f64; 6], quadratic_sides: [bool; 3]) -> f64 {
    let vertices = [values[0], values[1], values[2]];
    (0..3)
        .filter(|&k| quadratic_sides[k])
        .flat_map(|k| {
            let (i, j) = side(k);
            [
                (values[3 + k] - values[i]).abs(),
                (values[3 + k] - values[j]).abs(),
            ]
        })
        .fold(vertex_bound(vertices), f64::max)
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
