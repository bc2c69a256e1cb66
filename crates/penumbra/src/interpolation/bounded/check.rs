//! The check of an element against the exact irradiance of its face (the
//! module documentation's step 2; Sec. VI-D's estimates, measured instead of
//! bounded): a barycentric lattice of samples, or at a singular vertex (Sec.
//! VI-C) a grid in the element's `(r, t)` parameters reaching the vertex.

use super::CHECK_LATTICE;
use crate::interpolation::ReceiverInterpolant;
use crate::mesh::ReceiverMesh;
use crate::scene::Scene;

/// What an element's check found.
#[derive(Clone, Copy, Debug)]
pub(super) struct Check {
    pub(super) error: f64,
    /// Barycentric coordinates of the worst sample.
    pub(super) worst: [f64; 3],
    pub(super) points: usize,
    pub(super) nonfinite: usize,
    /// On a singular element: the largest error next to the vertex (from
    /// the interpolation of its limits in `t`), and along its sides from
    /// the vertex (from the interpolation in `r`).
    pub(super) apex: f64,
    pub(super) radial: f64,
}

/// The largest difference between element `e` of `i` and the exact
/// irradiance of its face over its check samples, the barycentric
/// coordinates of the worst sample, the number of samples, and of those
/// whose exact value is not finite (left out). The samples: the lattice of
/// [`CHECK_LATTICE`] pulled towards the centroid by a millionth (so that a
/// corner sample is the limit from inside the element where irradiance is
/// multi-valued); on a singular element (Sec. VI-C) the grid of `t = k /
/// 8` by `r` in `{10^-6, 1/16, 1/8, 2/8, .., 1}`.
///
/// ```
/// use penumbra::interpolation::{bounded, Options, ReceiverInterpolant};
/// use penumbra::{mesh, scene::builtin};
/// let scene = builtin::load("cornell-box", 0).unwrap();
/// let m = mesh::mesh_receiver(&scene, 0);
/// let i = ReceiverInterpolant::with_options(&scene, &m, &Options::default());
/// let (error, points) = bounded::check_element(&scene, &m, &i, 0);
/// assert!(error >= 0.0 && points == 45);
/// ```
pub fn check_element(
    scene: &Scene,
    mesh: &ReceiverMesh,
    i: &ReceiverInterpolant,
    e: usize,
) -> (f64, usize) {
    let c = check(scene, mesh, i, e);
    (c.error, c.points)
}

pub(super) fn check(
    scene: &Scene,
    mesh: &ReceiverMesh,
    i: &ReceiverInterpolant,
    e: usize,
) -> Check {
    let el = &i.elements[e];
    let f = el.triangle.face as usize;
    let corners = i.corners(e);
    let at_vertex = el
        .singular
        .map(|k| i.singular[k as usize].corners.map(usize::from));
    let samples = match at_vertex {
        Some(corners) => singular_samples(corners),
        None => lattice(),
    };
    let mut c = Check {
        error: 0.0,
        worst: [1.0 / 3.0; 3],
        points: 0,
        nonfinite: 0,
        apex: 0.0,
        radial: 0.0,
    };
    for l in samples {
        let p = corners[0] * l[0] + corners[1] * l[1] + corners[2] * l[2];
        let exact: f64 = mesh.face_irradiance(scene, f, p);
        c.points += 1;
        if !exact.is_finite() {
            c.nonfinite += 1;
            continue;
        }
        let d = (i.element_value_at(e, l) - exact).abs();
        // A NaN interpolated value fails.
        let d = if d.is_nan() { f64::INFINITY } else { d };
        if d > c.error {
            c.error = d;
            c.worst = l;
        }
        if let Some([ks, ka, kb]) = at_vertex {
            // The row next to the vertex (r = 10^-6), and the sides s-a, s-b.
            if l[ks] >= 1.0 - 2e-6 {
                c.apex = c.apex.max(d);
            }
            if l[ka] == 0.0 || l[kb] == 0.0 {
                c.radial = c.radial.max(d);
            }
        }
    }
    c
}

/// The check lattice, pulled towards the centroid by a millionth.
fn lattice() -> Vec<[f64; 3]> {
    let n = CHECK_LATTICE;
    let pull = 1e-6;
    let mut out = Vec::with_capacity((n + 1) * (n + 2) / 2);
    for a in 0..=n {
        for b in 0..=n - a {
            let l = [a, b, n - a - b].map(|k| k as f64 / n as f64);
            out.push(l.map(|x| x * (1.0 - pull) + pull / 3.0));
        }
    }
    out
}

/// The samples of a singular element with its corners `s`, `a`, `b` at
/// positions `corners` of the triangle: barycentric coordinates of the
/// points `(r, t)`.
fn singular_samples(corners: [usize; 3]) -> Vec<[f64; 3]> {
    let n = CHECK_LATTICE;
    let mut rs = vec![1e-6, 0.5 / n as f64];
    rs.extend((1..=n).map(|k| k as f64 / n as f64));
    let mut out = Vec::with_capacity(rs.len() * (n + 1));
    for &r in &rs {
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let mut l = [0.0; 3];
            l[corners[0]] = 1.0 - r;
            l[corners[1]] = r * (1.0 - t);
            l[corners[2]] = r * t;
            out.push(l);
        }
    }
    out
}

/// An element as checked: face, corners, kind and the bits of the values it
/// evaluates from. An element of the same key evaluates identically.
pub(super) type Key = (u32, [u32; 3], u8, [u64; 9]);

pub(super) fn key(i: &ReceiverInterpolant, e: usize) -> Key {
    let el = &i.elements[e];
    let mut values = [0u64; 9];
    let tag = match (el.cell, el.singular) {
        (Some(c), _) => {
            values = i.cells[c as usize].values.map(f64::to_bits);
            8
        }
        (None, Some(s)) => {
            values = i.singular[s as usize].values.map(f64::to_bits);
            16
        }
        (None, None) => {
            for (v, x) in values.iter_mut().zip(&el.values) {
                *v = x.to_bits();
            }
            el.quadratic_sides
                .iter()
                .enumerate()
                .map(|(k, &q)| (q as u8) << k)
                .sum()
        }
    };
    (el.triangle.face, el.triangle.nodes, tag, values)
}

/// Whether element `e` has no area to rounding (three nodes collinear to
/// rounding where the triangulation kept them: no point is inside it).
pub(super) fn degenerate(i: &ReceiverInterpolant, e: usize) -> bool {
    let [a, b, c] = i.corners(e);
    let longest = a.distance(b).max(b.distance(c)).max(c.distance(a));
    (b - a).perp_dot(c - a).abs() <= DEGENERATE * longest * longest
}

/// An element is degenerate, and not checked, when twice its area is at
/// most this share of its longest side squared.
const DEGENERATE: f64 = 1e-10;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lattice_covers_the_triangle_and_the_singular_grid_reaches_the_vertex() {
        let l = lattice();
        assert_eq!(l.len(), 45);
        assert!(l
            .iter()
            .all(|b| (b.iter().sum::<f64>() - 1.0).abs() < 1e-12));
        assert!(l.iter().any(|b| b[0] > 0.999_99));
        let s = singular_samples([1, 2, 0]);
        assert!(s.iter().any(|b| b[1] > 1.0 - 2e-6));
        assert!(s
            .iter()
            .all(|b| b.iter().all(|&x| (0.0..=1.0).contains(&x))));
    }
}
