//! The fans at a singular vertex (Sec. VI-C, Fig. 17): the triangles of the
//! interpolant having the vertex `s` as a corner, oriented around it, and
//! their chains in penumbra faces, consecutive triangles sharing a side
//! `s-x` that is no D0 edge, with the classes of the faces at their ends.

use rustc_hash::FxHashMap;

use crate::backprojection::FaceClass;
use crate::interpolation::domain::Domain;
use crate::interpolation::node_values::NodeValues;
use crate::interpolation::{basis, Element};
use crate::mesh::ReceiverMesh;

/// A triangle at `s`: its element, corners at `s`, `a`, `b` (counter-clockwise).
#[derive(Clone, Copy, Debug)]
pub(super) struct AtVertex {
    pub(super) element: usize,
    pub(super) corners: [usize; 3],
    pub(super) nodes: [u32; 3],
    pub(super) class: FaceClass,
}

/// The triangles of `elements` at each of `vertices`, each with its
/// corners ordered `(s, a, b)` counter-clockwise.
pub(super) fn triangles_at(
    vertices: &[u32],
    elements: &[Element],
    mesh: &ReceiverMesh,
    domain: &Domain,
) -> FxHashMap<u32, Vec<AtVertex>> {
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
    at
}

/// A fan: penumbra triangles at `s` (indices into its [`AtVertex`] list),
/// counter-clockwise, `b` of one the `a` of the next, and the classes of
/// the triangles across its first side `s-a` and its last side `s-b` (none
/// where there is none or the side is a D0 edge).
#[derive(Clone, Debug)]
pub(super) struct Fan {
    pub(super) triangles: Vec<usize>,
    start: Option<FaceClass>,
    end: Option<FaceClass>,
}

/// The fans of the penumbra triangles at `s` that have no singular
/// element yet: chains started where no triangle precedes one, in angular
/// order of their first side, then (closed chains) at the first triangle
/// left.
pub(super) fn fans(
    s: u32,
    tris: &[AtVertex],
    values: &NodeValues,
    elements: &[Element],
) -> Vec<Fan> {
    let star = Star::new(s, tris, values, elements);
    star.chains().into_iter().map(|fan| star.fan(fan)).collect()
}

/// The triangles around `s`, and those of them that fans are made of.
struct Star<'a> {
    s: u32,
    tris: &'a [AtVertex],
    values: &'a NodeValues<'a>,
    /// The penumbra triangles without a singular element.
    pen: Vec<usize>,
}

impl<'a> Star<'a> {
    fn new(
        s: u32,
        tris: &'a [AtVertex],
        values: &'a NodeValues<'a>,
        elements: &[Element],
    ) -> Star<'a> {
        let pen: Vec<usize> = (0..tris.len())
            .filter(|&t| {
                tris[t].class == FaceClass::Penumbra && elements[tris[t].element].singular.is_none()
            })
            .collect();
        Star {
            s,
            tris,
            values,
            pen,
        }
    }

    /// Whether the side `s-x` is a D0 edge.
    fn d0(&self, x: u32) -> bool {
        self.values.on_d0([self.s.min(x), self.s.max(x)])
    }

    /// The class of the triangle across side s-x from triangle `t`, if
    /// any and the side is no D0 edge.
    fn across(&self, t: usize, x: u32) -> Option<FaceClass> {
        if self.d0(x) {
            return None;
        }
        self.tris
            .iter()
            .enumerate()
            .find(|&(u, o)| u != t && (o.nodes[1] == x || o.nodes[2] == x))
            .map(|(_, o)| o.class)
    }

    /// The penumbra triangle after `t` in its fan: the one whose `a` is
    /// `t`'s `b`, unless `s-b` is a D0 edge.
    fn next(&self, t: usize) -> Option<usize> {
        let b = self.tris[t].nodes[2];
        if self.d0(b) {
            return None;
        }
        self.pen
            .iter()
            .copied()
            .find(|&u| self.tris[u].nodes[1] == b)
    }

    fn has_prev(&self, t: usize) -> bool {
        self.pen.iter().any(|&u| self.next(u) == Some(t))
    }

    /// The angle of triangle `t`'s side `s-a`.
    fn angle(&self, t: usize) -> f64 {
        let p = |n: u32| self.values.domain.nodes[n as usize];
        let d = p(self.tris[t].nodes[1]) - p(self.s);
        d.y.atan2(d.x)
    }

    /// Fans: chains of penumbra triangles, `b` of one the `a` of the next.
    fn chains(&self) -> Vec<Vec<usize>> {
        let pen = &self.pen;
        let mut starts: Vec<usize> = pen.iter().copied().filter(|&t| !self.has_prev(t)).collect();
        starts.sort_by(|&x, &y| self.angle(x).total_cmp(&self.angle(y)));
        let mut used = vec![false; self.tris.len()];
        let mut fans: Vec<Vec<usize>> = Vec::new();
        for start in starts.into_iter().chain(pen.iter().copied()) {
            if used[start] {
                continue;
            }
            let mut fan = vec![start];
            used[start] = true;
            let mut t = start;
            while let Some(u) = self.next(t) {
                if used[u] {
                    break;
                }
                used[u] = true;
                fan.push(u);
                t = u;
            }
            fans.push(fan);
        }
        fans
    }

    /// The fan of a chain, with the classes at its ends.
    fn fan(&self, triangles: Vec<usize>) -> Fan {
        let (first, last) = (triangles[0], triangles[triangles.len() - 1]);
        let start = self.across(first, self.tris[first].nodes[1]);
        let end = self.across(last, self.tris[last].nodes[2]);
        Fan {
            triangles,
            start,
            end,
        }
    }
}

impl Fan {
    /// Whether the fan runs from umbra towards light in its
    /// counter-clockwise order: from its end next to umbra, else towards
    /// its end next to light; with alike ends, from the one whose value near
    /// `s` is lower.
    pub(super) fn forward(
        &self,
        tris: &[AtVertex],
        elements: &[Element],
        values: &NodeValues,
    ) -> bool {
        let is = |c: Option<FaceClass>, k: FaceClass| c == Some(k);
        let (start, end) = (self.start, self.end);
        if is(start, FaceClass::Umbra) != is(end, FaceClass::Umbra) {
            is(start, FaceClass::Umbra)
        } else if is(start, FaceClass::Light) != is(end, FaceClass::Light) {
            is(end, FaceClass::Light)
        } else {
            // Alike ends: from the one whose value near s is lower.
            let near = |t: usize, side: f64| {
                let f = elements[tris[t].element].triangle.face;
                values.evaluate(f, tris[t].geometry(values.domain).point([1e-4, side]))
            };
            let (first, last) = (self.triangles[0], self.triangles[self.triangles.len() - 1]);
            near(first, 0.1) <= near(last, 0.9)
        }
    }
}

impl AtVertex {
    /// The triangle's geometry as a singular element's, `(s, a, b)`.
    pub(super) fn geometry(&self, domain: &Domain) -> basis::Singular {
        let [s, a, b] = self.nodes.map(|n| domain.nodes[n as usize]);
        basis::Singular { s, a, b }
    }
}
