//! Interpolants for the triangles at a singular vertex (paper Sec. VI-C,
//! Fig. 17; singular vertices Sec. III, Fig. 4; `docs/ARCHITECTURE.md`,
//! *Interpolants*).
//!
//! At a singular vertex `s` (a map node on a D0 edge where umbra, penumbra
//! and light faces meet) irradiance is multi-valued: its limit at `s`
//! depends on the direction of approach, from 0 next to the umbra to the
//! unoccluded value `L_max` next to the light. The triangles of the
//! interpolant having `s` as a corner in penumbra faces, in angular order
//! around `s`, split into fans (runs of consecutive triangles sharing a side
//! `s-x` that is no D0 edge). Each fan triangle `(s, a, b)` gets a
//! degenerate tensor-product element ([`basis::Singular`]): its `r = 0` row
//! (at `s`) from the fan's Eq. 5 interval ([`basis::singular_intervals`],
//! [`basis::apex_values`]), taken from the fan's end next to umbra towards
//! its end next to light; its `r = 1/2` row the exact values at `mid(s, a)`,
//! the centre `p(1/2, 1/2)` and `mid(s, b)`; its `r = 1` row the shared
//! values at `a`, `mid(a, b)`, `b`.
//!
//! Continuity (C0): along side `ab` the element is the quadratic through
//! the shared values at `a`, `mid(a, b)`, `b`, as its neighbour is; between
//! two fan triangles the top of one's interval is bitwise the bottom of the
//! next one's; the umbra and light triangles at `s` take their own face's
//! value there (0 in umbra, the unoccluded value in light), which is the
//! fan's value at its ends where these are next to umbra and light.

use glam::DVec2;
use rustc_hash::FxHashMap;

use super::node_values::NodeValues;
use super::{basis, CellElement, Element};
use crate::backprojection::FaceClass;
use crate::irradiance;

/// A degenerate tensor-product element on a triangle at a singular vertex
/// (Sec. VI-C), over one element of [`super::ReceiverInterpolant`].
#[derive(Clone, Copy, Debug)]
pub struct SingularElement {
    /// The singular vertex (a node of the receiver's map and domain).
    pub vertex: u32,
    /// The element (index into [`super::ReceiverInterpolant::elements`]).
    pub element: u32,
    /// Its fan (numbered over the receiver); a fan's elements are
    /// consecutive, counter-clockwise around `s`.
    pub fan: u32,
    /// The corners of the element's triangle at `s`, `a` and `b`, `(s, a,
    /// b)` counter-clockwise.
    pub corners: [u8; 3],
    /// Its geometry.
    pub geometry: basis::Singular,
    /// The unoccluded irradiance at `s` (displaced into the fan where it is
    /// 0 or undefined at `s` itself).
    pub l_max: f64,
    /// Whether `l_max` was taken at a displaced point.
    pub displaced: bool,
    /// The element's values at `s` along `s-a` and `s-b` (its Eq. 5
    /// interval, in the fan's direction from umbra towards light).
    pub apex: [f64; 2],
    /// The values at its nine nodes, in [`basis::SINGULAR_NODES`] order.
    pub values: [f64; 9],
}

impl SingularElement {
    /// The element's value at barycentric coordinates `l` of its triangle's
    /// corners: `r = l_a + l_b`, `t = l_b / r` (as [`basis::Singular::params`]).
    pub fn value_at(&self, l: [f64; 3]) -> f64 {
        let (la, lb) = (l[self.corners[1] as usize], l[self.corners[2] as usize]);
        let r = la + lb;
        let t = if r == 0.0 { 0.5 } else { lb / r };
        let n = basis::degenerate_biquadratic([r, t]);
        n.iter().zip(&self.values).map(|(x, y)| x * y).sum()
    }

    /// The element's value at local point `p`.
    pub fn value(&self, p: DVec2) -> f64 {
        self.geometry.value(&self.values, p)
    }
}

/// A triangle at `s`: its element, corners at `s`, `a`, `b` (counter-clockwise).
#[derive(Clone, Copy, Debug)]
struct AtVertex {
    element: usize,
    corners: [usize; 3],
    nodes: [u32; 3],
    class: FaceClass,
}

/// The values of the singular elements at their vertex (Sec. VI-C).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Apex<'a> {
    /// The paper's approximation, Eq. 5, at the map's singular vertices.
    Eq5,
    /// The limits of the exact irradiance along the element's sides and
    /// its middle direction ([`bounded`](super::bounded)), at the map's
    /// singular vertices and these further vertices (where objects touch).
    Limits(&'a [u32]),
}

/// The vertices singular elements are built at: the map's singular
/// vertices, and with [`Apex::Limits`] its further vertices, sorted.
pub(super) fn vertices(mesh: &crate::mesh::ReceiverMesh, apex: Apex) -> Vec<u32> {
    let mut v = mesh.singular_vertices();
    if let Apex::Limits(more) = apex {
        v.extend(more);
        v.sort_unstable();
        v.dedup();
    }
    v
}

/// Build the singular elements of `vertices` (of the map, see [`vertices`]), set
/// `elements[e].singular` for the fan triangles, and give the umbra and light
/// triangles (and cells) at a singular vertex their own face's value there.
/// The values at the vertex are Eq. 5's, or with [`Apex::Limits`] the limits
/// of the exact irradiance along each fan triangle's sides `s-a`, `s-b` (one
/// value per side, shared by the triangles on it but across D0 edges) and
/// its middle direction `t = 1/2` ([`limit`]). Returns the elements and the
/// number of limits evaluated.
pub(super) fn build(
    values: &mut NodeValues,
    elements: &mut [Element],
    cells: &mut [CellElement],
    apex_mode: Apex,
    vertices: &[u32],
) -> (Vec<SingularElement>, usize) {
    let (scene, mesh, domain) = (values.scene, values.mesh, values.domain);
    if vertices.is_empty() || mesh.receiver.source.is_none() {
        return (Vec::new(), 0);
    }
    let mut side_limits: FxHashMap<([u32; 2], u32), f64> = FxHashMap::default();
    let mut middle_limits = 0;
    let mut at: FxHashMap<u32, Vec<AtVertex>> = FxHashMap::default();
    for s in vertices {
        at.insert(*s, Vec::new());
    }
    let p = |n: u32| domain.nodes[n as usize];
    for (e, el) in elements.iter().enumerate() {
        let n = el.triangle.nodes;
        for k in 0..3 {
            let Some(list) = at.get_mut(&n[k]) else {
                continue;
            };
            let (mut ka, mut kb) = ((k + 1) % 3, (k + 2) % 3);
            if (p(n[ka]) - p(n[k])).perp_dot(p(n[kb]) - p(n[k])) < 0.0 {
                std::mem::swap(&mut ka, &mut kb);
            }
            list.push(AtVertex {
                element: e,
                corners: [k, ka, kb],
                nodes: [n[k], n[ka], n[kb]],
                class: mesh.faces[el.triangle.face as usize].class,
            });
        }
    }
    let step = 1e-6 * scene.tolerance().diameter;
    let mut out = Vec::new();
    for &s in vertices {
        let tris = &at[&s];
        let d0 = |x: u32| {
            let ends = [s.min(x), s.max(x)];
            values.edge_of.get(&ends).is_some_and(|&k| values.is_d0(k))
        };
        // The class of the triangle across side s-x from triangle `t`, if
        // any and the side is no D0 edge.
        let across = |t: usize, x: u32| {
            if d0(x) {
                return None;
            }
            tris.iter()
                .enumerate()
                .find(|&(u, o)| u != t && (o.nodes[1] == x || o.nodes[2] == x))
                .map(|(_, o)| o.class)
        };
        let pen: Vec<usize> = (0..tris.len())
            .filter(|&t| {
                tris[t].class == FaceClass::Penumbra && elements[tris[t].element].singular.is_none()
            })
            .collect();
        // Fans: chains of penumbra triangles, `b` of one the `a` of the next.
        let next = |t: usize| {
            let b = tris[t].nodes[2];
            if d0(b) {
                return None;
            }
            pen.iter().copied().find(|&u| tris[u].nodes[1] == b)
        };
        let has_prev = |t: usize| pen.iter().any(|&u| next(u) == Some(t));
        let angle = |t: usize| {
            let d = p(tris[t].nodes[1]) - p(s);
            d.y.atan2(d.x)
        };
        let mut starts: Vec<usize> = pen.iter().copied().filter(|&t| !has_prev(t)).collect();
        starts.sort_by(|&x, &y| angle(x).total_cmp(&angle(y)));
        let mut used = vec![false; tris.len()];
        let mut fans: Vec<Vec<usize>> = Vec::new();
        for start in starts.into_iter().chain(pen.iter().copied()) {
            if used[start] {
                continue;
            }
            let mut fan = vec![start];
            used[start] = true;
            let mut t = start;
            while let Some(u) = next(t) {
                if used[u] {
                    break;
                }
                used[u] = true;
                fan.push(u);
                t = u;
            }
            fans.push(fan);
        }
        let fans: Vec<(Vec<usize>, Option<FaceClass>, Option<FaceClass>)> = fans
            .into_iter()
            .map(|fan| {
                let (first, last) = (fan[0], fan[fan.len() - 1]);
                let start = across(first, tris[first].nodes[1]);
                let end = across(last, tris[last].nodes[2]);
                (fan, start, end)
            })
            .collect();
        for (fan, start, end) in fans {
            let fan_id = out.last().map_or(0, |e: &SingularElement| e.fan + 1);
            let geometry = |t: usize| {
                let [s, a, b] = tris[t].nodes.map(p);
                basis::Singular { s, a, b }
            };
            let theta: Vec<f64> = fan
                .iter()
                .map(|&t| {
                    let g = geometry(t);
                    let (u, v) = (g.a - g.s, g.b - g.s);
                    u.perp_dot(v).atan2(u.dot(v))
                })
                .collect();
            let (first, last) = (fan[0], fan[fan.len() - 1]);
            let is = |c: Option<FaceClass>, k: FaceClass| c == Some(k);
            let forward = if is(start, FaceClass::Umbra) != is(end, FaceClass::Umbra) {
                is(start, FaceClass::Umbra)
            } else if is(start, FaceClass::Light) != is(end, FaceClass::Light) {
                is(end, FaceClass::Light)
            } else {
                // Alike ends: from the one whose value near s is lower.
                let near = |t: usize, side: f64| {
                    let f = elements[tris[t].element].triangle.face;
                    values.evaluate(f, geometry(t).point([1e-4, side]))
                };
                near(first, 0.1) <= near(last, 0.9)
            };
            // L_max at s, or displaced along the fan's bisector into it.
            let mut displaced = false;
            let mut l_max = irradiance::unoccluded(scene, &mesh.receiver.query(p(s)));
            if !(l_max > 0.0 && l_max.is_finite()) {
                let g = geometry(first);
                let a0 = (g.a - g.s).to_angle();
                let dir = DVec2::from_angle(a0 + 0.5 * theta.iter().sum::<f64>());
                l_max = irradiance::unoccluded(scene, &mesh.receiver.query(p(s) + step * dir));
                displaced = true;
            }
            let ordered: Vec<f64> = if forward {
                theta.clone()
            } else {
                theta.iter().rev().copied().collect()
            };
            let mut intervals = basis::singular_intervals(&ordered, l_max);
            if !forward {
                intervals.reverse();
                for i in &mut intervals {
                    i.swap(0, 1);
                }
            }
            for (&t, interval) in fan.iter().zip(intervals) {
                let tri = tris[t];
                let el = &mut elements[tri.element];
                let f = el.triangle.face;
                let [_, a, b] = tri.nodes;
                let g = geometry(t);
                let (interval, apex) = match apex_mode {
                    Apex::Eq5 => (interval, basis::apex_values(interval)),
                    Apex::Limits(_) => {
                        let mut along = |x: u32| {
                            let ends = [s.min(x), s.max(x)];
                            let on_d0 = values.edge_of.get(&ends).is_some_and(|&k| values.is_d0(k));
                            let key = (ends, if on_d0 { f } else { u32::MAX });
                            *side_limits
                                .entry(key)
                                .or_insert_with(|| limit(values, f, g.s, p(x) - g.s))
                        };
                        let (lo, hi) = (along(a), along(b));
                        middle_limits += 1;
                        let mid = limit(values, f, g.s, 0.5 * (g.a + g.b) - g.s);
                        ([lo, hi], [lo, mid, hi])
                    }
                };
                let node_values = [
                    apex[0],
                    apex[1],
                    apex[2],
                    values.midpoint(s, a, f),
                    values.evaluate(f, g.point([0.5, 0.5])),
                    values.midpoint(s, b, f),
                    values.node(a, f),
                    values.midpoint(a, b, f),
                    values.node(b, f),
                ];
                el.singular = Some(out.len() as u32);
                out.push(SingularElement {
                    vertex: s,
                    element: tri.element as u32,
                    fan: fan_id,
                    corners: tri.corners.map(|k| k as u8),
                    geometry: g,
                    l_max,
                    displaced,
                    apex: interval,
                    values: node_values,
                });
            }
        }
        // Umbra and light triangles at s: their own face's value there.
        for tri in tris.iter().filter(|t| t.class != FaceClass::Penumbra) {
            let el = &mut elements[tri.element];
            el.values[tri.corners[0]] = values.evaluate(el.triangle.face, p(s));
        }
        for c in cells.iter_mut() {
            for (k, &n) in c.grid_cell.corners.iter().enumerate() {
                if n == s {
                    c.values[k] = values.evaluate(c.grid_cell.face, p(s));
                }
            }
        }
    }
    (out, side_limits.len() + middle_limits)
}

/// The limit at `s` of face `f`'s exact irradiance along direction `d`
/// (Secs. III, VI-C: at a singular vertex irradiance is a limit depending
/// on the direction of approach): the face's backprojection evaluated at
/// `s + h d` and `s + 2 h d`, `h` a millionth of the scene's diameter, and
/// extrapolated to `h = 0` (Richardson: along a ray from `s` irradiance is
/// smooth, the planes through the point and the occluder's edges at `s`
/// depending only on the direction).
fn limit(values: &NodeValues, f: u32, s: DVec2, d: DVec2) -> f64 {
    let h = 1e-6 * values.scene.tolerance().diameter;
    let u = d.normalize_or_zero();
    let (near, far) = (
        values.evaluate(f, s + h * u),
        values.evaluate(f, s + 2.0 * h * u),
    );
    2.0 * near - far
}
