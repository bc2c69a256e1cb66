//! Continuity of interpolants across shared sides (C0, paper Sec. VI-B),
//! shared by the interpolation and degree-selection tests.

use std::collections::{HashMap, HashSet};

use glam::DVec2;
use penumbra::interpolation::ReceiverInterpolant;
use penumbra::mesh::ReceiverMesh;

/// The scale of an interpolant's values: its largest node value (at least
/// 1e-12, for receivers in umbra), which the tests' tolerances are shares of.
pub fn value_scale(i: &ReceiverInterpolant) -> f64 {
    i.elements
        .iter()
        .flat_map(|e| e.values)
        .fold(1e-12, f64::max)
}

/// Every side of the triangulation, as a sorted node pair, with the elements
/// having it.
pub fn sides(i: &ReceiverInterpolant) -> HashMap<[u32; 2], Vec<usize>> {
    let mut out: HashMap<[u32; 2], Vec<usize>> = HashMap::new();
    for (e, el) in i.elements.iter().enumerate() {
        let n = el.triangle.nodes;
        for k in 0..3 {
            let (a, b) = (n[k], n[(k + 1) % 3]);
            out.entry([a.min(b), a.max(b)]).or_default().push(e);
        }
    }
    out
}

/// The D0 sides of the domain: every side of a D0 edge's chain.
pub fn d0_sides(m: &ReceiverMesh, i: &ReceiverInterpolant) -> HashSet<[u32; 2]> {
    (0..m.edges.len())
        .filter(|&k| m.edges[k].order == Some(0))
        .flat_map(|k| {
            i.domain
                .edge_chain(m, k)
                .windows(2)
                .map(|w| [w[0].min(w[1]), w[0].max(w[1])])
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The two elements of every shared side but D0 ones agree at five points
/// of it.
pub fn shared_sides_agree(i: &ReceiverInterpolant, d0: &HashSet<[u32; 2]>, scale: f64, what: &str) {
    for (key, users) in sides(i) {
        if users.len() != 2 || d0.contains(&key) {
            continue;
        }
        let (a, b) = (i.nodes()[key[0] as usize], i.nodes()[key[1] as usize]);
        for t in [0.1, 0.3, 0.5, 0.7, 0.9] {
            // Exactly on the side (barycentric), and at the rounded point.
            let on_side = |e: usize| {
                let n = i.elements[e].triangle.nodes;
                let mut l = [0.0; 3];
                l[n.iter().position(|&x| x == key[0]).unwrap()] = 1.0 - t;
                l[n.iter().position(|&x| x == key[1]).unwrap()] = t;
                i.element_value_at(e, l)
            };
            let (u, v) = (on_side(users[0]), on_side(users[1]));
            assert!(
                (u - v).abs() <= 1e-12 * scale,
                "{what}: side {key:?} at t = {t}: {u} vs {v}"
            );
            // At a point, the coordinates of a rounded position in a sliver
            // (a side of 1e-9 next to sides of 1) carry errors near 1e-7 of
            // the far corner's weight (measured up to 1.3e-6 of the scale on
            // big-scene): agreement is looser there.
            let p: DVec2 = a + (b - a) * t;
            let (u, v) = (i.element_value(users[0], p), i.element_value(users[1], p));
            assert!(
                (u - v).abs() <= 1e-4 * scale,
                "{what}: side {key:?} at the point {p} (t = {t}): {u} vs {v}"
            );
        }
    }
}
