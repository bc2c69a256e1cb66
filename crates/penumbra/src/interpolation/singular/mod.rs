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

mod fan;

use glam::DVec2;
use rustc_hash::FxHashMap;

use super::node_values::NodeValues;
use super::{basis, CellElement, Element};
use crate::backprojection::FaceClass;
use crate::geometry::tolerance;
use crate::irradiance;
use crate::mesh::ReceiverMesh;
use crate::scene::Scene;
use fan::{AtVertex, Fan};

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

/// The values of the singular elements at their vertex (Sec. VI-C).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Apex<'a> {
    /// The paper's approximation, Eq. 5, at the map's singular vertices
    /// (the limits at the further multi-valued vertices).
    Eq5,
    /// The limits of the exact irradiance along the element's sides and
    /// its middle direction ([`bounded`](super::bounded)), at the map's
    /// singular vertices and these further vertices (where objects touch).
    Limits(&'a [u32]),
}

/// The vertices singular elements are built at: the map's singular
/// vertices, the further [multi-valued vertices](multi_valued_vertices),
/// and with [`Apex::Limits`] its further vertices, sorted.
pub(super) fn vertices(scene: &Scene, mesh: &ReceiverMesh, apex: Apex) -> Vec<u32> {
    let mut v = multi_valued_vertices(scene, mesh);
    if let Apex::Limits(more) = apex {
        v.extend(more);
        v.sort_unstable();
        v.dedup();
    }
    v
}

/// The nodes at which irradiance is multi-valued (Sec. III: its limit
/// depends on the direction of approach), sorted: the map's singular
/// vertices (umbra, penumbra and light meet at a contact), and the further
/// nodes where two faces of one [region](ReceiverMesh::node_regions), or two
/// parts of a merged face, have different values
/// ([`node_values`](ReceiverMesh::node_values): the corner of a contact
/// with penumbra only around it, the end of a contact inside a region, a
/// corner of the receiver that another polygon touches, such a node inside
/// a face merged by reduction). A value shared there by the region's
/// elements would be wrong for all but one face: their triangles get
/// singular elements.
///
/// ```
/// use penumbra::{interpolation::singular, mesh, scene::builtin};
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let top = mesh::mesh_receiver(&scene, 9); // the desk's top
/// let all = singular::multi_valued_vertices(&scene, &top);
/// assert!(top.singular_vertices().iter().all(|v| all.contains(v)));
/// assert!(all.len() > top.singular_vertices().len());
/// ```
pub fn multi_valued_vertices(scene: &Scene, mesh: &ReceiverMesh) -> Vec<u32> {
    let mut v = mesh.singular_vertices();
    for (n, regions) in mesh.node_regions() {
        let p = mesh.nodes[n as usize];
        // Every limit at the node is within [0, the unoccluded value].
        let scale = irradiance::unoccluded(scene, &mesh.receiver.query(p));
        let spread = |region: &Vec<u32>| {
            let values = region
                .iter()
                .flat_map(|&f| mesh.node_values(scene, f as usize, p));
            let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)));
            hi - lo > tolerance::MULTI_VALUED * scale
        };
        if regions.iter().any(spread) {
            v.push(n);
        }
    }
    v.sort_unstable();
    v.dedup();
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
    let mesh = values.mesh;
    if vertices.is_empty() || mesh.receiver.source.is_none() {
        return (Vec::new(), 0);
    }
    let at = fan::triangles_at(vertices, elements, mesh, values.domain);
    let mut built = FanElements {
        eq5_at: mesh.singular_vertices(),
        values,
        apex_mode,
        side_limits: FxHashMap::default(),
        middle_limits: 0,
        out: Vec::new(),
    };
    for &s in vertices {
        let tris = &at[&s];
        for fan in fan::fans(s, tris, built.values, elements) {
            built.fan(s, tris, &fan, elements);
        }
        own_face_values(built.values, s, tris, elements, cells);
    }
    (built.out, built.side_limits.len() + built.middle_limits)
}

/// The singular elements of a receiver as they are built, fan by fan, and
/// the limits at their vertices evaluated on the way.
struct FanElements<'v, 'a, 'p> {
    values: &'v mut NodeValues<'a>,
    apex_mode: Apex<'p>,
    /// The map's singular vertices (sorted), where [`Apex::Eq5`] applies;
    /// at the further multi-valued vertices the fan's ends need not be
    /// umbra and light, and the values at the vertex are the limits.
    eq5_at: Vec<u32>,
    /// Limits along sides `s-x`, by (sorted ends, face for a D0 side, else
    /// `u32::MAX`).
    side_limits: FxHashMap<([u32; 2], u32), f64>,
    /// Limits along the fan triangles' middle directions.
    middle_limits: usize,
    out: Vec<SingularElement>,
}

/// What the elements of one fan share.
struct FanCommon {
    /// The singular vertex.
    s: u32,
    /// The fan's number.
    id: u32,
    /// The unoccluded irradiance at `s` ([`SingularElement::l_max`]).
    l_max: f64,
    displaced: bool,
}

impl FanElements<'_, '_, '_> {
    /// The elements of one fan at `s`: Eq. 5's intervals over its
    /// triangles' angles at `s`, in the fan's direction from umbra towards
    /// light.
    fn fan(&mut self, s: u32, tris: &[AtVertex], fan: &Fan, elements: &mut [Element]) {
        let id = self.out.last().map_or(0, |e: &SingularElement| e.fan + 1);
        let domain = self.values.domain;
        let theta: Vec<f64> = fan
            .triangles
            .iter()
            .map(|&t| {
                let g = tris[t].geometry(domain);
                let (u, v) = (g.a - g.s, g.b - g.s);
                u.perp_dot(v).atan2(u.dot(v))
            })
            .collect();
        let forward = fan.forward(tris, elements, self.values);
        let first = tris[fan.triangles[0]].geometry(domain);
        let (l_max, displaced) = unoccluded_at_vertex(self.values, first, &theta);
        let intervals = oriented_intervals(&theta, l_max, forward);
        let common = FanCommon {
            s,
            id,
            l_max,
            displaced,
        };
        for (&t, interval) in fan.triangles.iter().zip(intervals) {
            self.element(&common, tris[t], interval, elements);
        }
    }

    /// The element of fan triangle `tri` with Eq. 5's `interval` at `s`.
    fn element(
        &mut self,
        fan: &FanCommon,
        tri: AtVertex,
        interval: [f64; 2],
        elements: &mut [Element],
    ) {
        let s = fan.s;
        let el = &mut elements[tri.element];
        let f = el.triangle.face;
        let [_, a, b] = tri.nodes;
        let g = tri.geometry(self.values.domain);
        let (interval, apex) = self.apex(s, f, g, [a, b], interval);
        let values = &mut *self.values;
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
        el.singular = Some(self.out.len() as u32);
        self.out.push(SingularElement {
            vertex: s,
            element: tri.element as u32,
            fan: fan.id,
            corners: tri.corners.map(|k| k as u8),
            geometry: g,
            l_max: fan.l_max,
            displaced: fan.displaced,
            apex: interval,
            values: node_values,
        });
    }

    /// The values at `s` of the element of face `f` with geometry `g` and
    /// corners `a`, `b`: its interval along `s-a`, `s-b` and its `r = 0`
    /// row. Eq. 5's `interval` as it is, or the limits along its sides and
    /// middle direction ([`Apex::Limits`], and at vertices that are not
    /// the map's singular vertices).
    fn apex(
        &mut self,
        s: u32,
        f: u32,
        g: basis::Singular,
        [a, b]: [u32; 2],
        interval: [f64; 2],
    ) -> ([f64; 2], [f64; 3]) {
        match self.apex_mode {
            Apex::Eq5 if self.eq5_at.binary_search(&s).is_ok() => {
                (interval, basis::apex_values(interval))
            }
            _ => {
                let (lo, hi) = (self.side_limit(s, a, f), self.side_limit(s, b, f));
                self.middle_limits += 1;
                let mid = limit(self.values, f, g.s, 0.5 * (g.a + g.b) - g.s);
                ([lo, hi], [lo, mid, hi])
            }
        }
    }

    /// The limit at `s` along side `s-x` of face `f`'s irradiance: one per
    /// side, shared by the triangles on it but across a D0 edge. Along an
    /// edge to an umbra or light face, that face's own value at `s` (0, or
    /// the unoccluded value), which its triangle takes there: irradiance is
    /// continuous across the edge, and the element meets its neighbour
    /// exactly (C0).
    fn side_limit(&mut self, s: u32, x: u32, f: u32) -> f64 {
        let ends = [s.min(x), s.max(x)];
        let d0 = self.values.on_d0(ends);
        let key = (ends, if d0 { f } else { u32::MAX });
        let values = &*self.values;
        *self.side_limits.entry(key).or_insert_with(|| {
            let p = |n: u32| values.domain.nodes[n as usize];
            let plain = |g: &u32| values.mesh.faces[*g as usize].class != FaceClass::Penumbra;
            let neighbour = values
                .side_faces(ends)
                .filter(|_| !d0)
                .and_then(|faces| faces.into_iter().flatten().find(plain));
            match neighbour {
                Some(g) => values.evaluate(g, p(s)),
                None => limit(values, f, p(s), p(x) - p(s)),
            }
        })
    }
}

/// `L_max` at the vertex of a fan whose first triangle is `first` and whose
/// triangles' angles are `theta`: the unoccluded irradiance at `s`, or
/// where it is 0 or undefined there, displaced along the fan's bisector
/// into it (by a millionth of the scene's diameter). Returns the value and
/// whether it was displaced.
fn unoccluded_at_vertex(values: &NodeValues, first: basis::Singular, theta: &[f64]) -> (f64, bool) {
    let (scene, receiver) = (values.scene, &values.mesh.receiver);
    let l_max = irradiance::unoccluded(scene, &receiver.query(first.s));
    if l_max > 0.0 && l_max.is_finite() {
        return (l_max, false);
    }
    let step = 1e-6 * scene.tolerance().diameter;
    let a0 = (first.a - first.s).to_angle();
    let dir = DVec2::from_angle(a0 + 0.5 * theta.iter().sum::<f64>());
    let l_max = irradiance::unoccluded(scene, &receiver.query(first.s + step * dir));
    (l_max, true)
}

/// Eq. 5's intervals of a fan's triangles with angles `theta`, in the fan's
/// counter-clockwise order: spread over the fan from its end next to umbra
/// (the first triangle if `forward`, else the last), each running in the
/// fan's direction from umbra towards light.
fn oriented_intervals(theta: &[f64], l_max: f64, forward: bool) -> Vec<[f64; 2]> {
    let ordered: Vec<f64> = if forward {
        theta.to_vec()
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
    intervals
}

/// The umbra and light triangles at `s`, and the cells with a corner at
/// `s`: their own face's value there (0 in umbra, the unoccluded value in
/// light).
fn own_face_values(
    values: &NodeValues,
    s: u32,
    tris: &[AtVertex],
    elements: &mut [Element],
    cells: &mut [CellElement],
) {
    let p = |n: u32| values.domain.nodes[n as usize];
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
