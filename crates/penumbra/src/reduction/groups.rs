//! The state of a reduction: the faces of a planar map grouped by the merges
//! made so far, the boundary cycles of a group walked on the map, and the
//! rules of `can_remove` (paper Sec. V-B.1).
//!
//! An edge is removed exactly when both its sides are in one group: a merge
//! of two groups removes every edge between them at once, so no edge is ever
//! left dangling inside a merged face, and no removed-edge flags can go out
//! of step with the groups.

use rustc_hash::FxHashSet;

use crate::backprojection::FaceClass;
use crate::geometry::polygon2d::orient;
use crate::geometry::predicates::{angular_cmp, straight_through};
use crate::mesh::{HalfEdge, ReceiverMesh};

/// Faces of a receiver's mesh grouped into merged faces.
pub(super) struct Groups<'a> {
    pub(super) mesh: &'a ReceiverMesh,
    /// The group of every face, named by the face whose group survived
    /// every merge it took part in.
    group: Vec<u32>,
    /// The faces of every group (empty for a face naming no group).
    members: Vec<Vec<u32>>,
    /// Area of every group.
    pub(super) area: Vec<f64>,
    /// Class of every group: penumbra as soon as one of its faces is.
    class: Vec<FaceClass>,
    /// Whether every group is convex, once asked (cleared by a merge).
    convex: Vec<Option<bool>>,
    /// The outgoing half-edges of every node, counter-clockwise.
    around: Vec<Vec<HalfEdge>>,
    /// The position of every half-edge (by [`key`]) in `around` of its origin.
    slot: Vec<u32>,
    /// Whether edges between light and penumbra stay (`LightFaces::Keep`).
    keep_light: bool,
}

/// A half-edge as an index: `2 edge + forward`.
fn key(h: HalfEdge) -> usize {
    2 * h.edge as usize + usize::from(h.forward)
}

/// Whether the boundary of a region turns right at `v` coming from `a` and
/// going to `b` (the region on the left): an interior angle above 180
/// degrees. Straight-through nodes (a trace ending on a straight side) are
/// no concavity; a fold-back is.
pub(super) fn reflex(a: glam::DVec2, v: glam::DVec2, b: glam::DVec2) -> bool {
    !straight_through(a, v, b) && orient(a, v, b) <= 0.0
}

impl<'a> Groups<'a> {
    /// Every face of `mesh` in a group of its own; `keep_light`: whether
    /// edges between light and penumbra stay.
    pub(super) fn new(mesh: &'a ReceiverMesh, keep_light: bool) -> Groups<'a> {
        let n = mesh.faces.len();
        let mut around: Vec<Vec<HalfEdge>> = vec![Vec::new(); mesh.nodes.len()];
        for k in 0..mesh.edges.len() as u32 {
            for forward in [true, false] {
                let h = HalfEdge { edge: k, forward };
                around[h.origin(&mesh.edges) as usize].push(h);
            }
        }
        let mut slot = vec![0; 2 * mesh.edges.len()];
        for (v, hs) in around.iter_mut().enumerate() {
            let o = mesh.nodes[v];
            let to = |h: &HalfEdge| mesh.nodes[h.destination(&mesh.edges) as usize];
            hs.sort_by(|a, b| angular_cmp(o, to(a), to(b)).then(key(*a).cmp(&key(*b))));
            for (i, h) in hs.iter().enumerate() {
                slot[key(*h)] = i as u32;
            }
        }
        Groups {
            mesh,
            group: (0..n as u32).collect(),
            members: (0..n as u32).map(|f| vec![f]).collect(),
            area: mesh.faces.iter().map(|f| f.area).collect(),
            class: mesh.faces.iter().map(|f| f.class).collect(),
            convex: vec![None; n],
            around,
            slot,
            keep_light,
        }
    }

    /// The group of face `f`.
    pub(super) fn group(&self, f: u32) -> u32 {
        self.group[f as usize]
    }

    /// The group of face `f` (`None` outside the receiver).
    pub(super) fn group_of(&self, f: Option<u32>) -> Option<u32> {
        f.map(|f| self.group[f as usize])
    }

    /// The groups, in increasing order of their names.
    pub(super) fn roots(&self) -> Vec<u32> {
        (0..self.group.len() as u32)
            .filter(|&g| self.group[g as usize] == g)
            .collect()
    }

    /// Whether `g` still names a group.
    pub(super) fn alive(&self, g: u32) -> bool {
        self.group[g as usize] == g
    }

    /// The class of group `g`.
    pub(super) fn class(&self, g: u32) -> FaceClass {
        self.class[g as usize]
    }

    /// The faces of group `g`.
    pub(super) fn members(&self, g: u32) -> &[u32] {
        &self.members[g as usize]
    }

    /// Whether edge `e` is removed: both its sides are in one group.
    pub(super) fn removed(&self, e: u32) -> bool {
        let [a, b] = self.mesh.edges[e as usize].faces;
        matches!((self.group_of(a), self.group_of(b)), (Some(a), Some(b)) if a == b)
    }

    /// Whether the walk around the union of groups `union` (if any) skips
    /// edge `e`: it is removed, or would be by merging them.
    fn hidden(&self, e: u32, union: Option<[u32; 2]>) -> bool {
        let [a, b] = self.mesh.edges[e as usize].faces;
        match (self.group_of(a), self.group_of(b), union) {
            (Some(a), Some(b), _) if a == b => true,
            (Some(a), Some(b), Some(u)) => u.contains(&a) && u.contains(&b),
            _ => false,
        }
    }

    /// The half-edge after `h` on the boundary of the region on its left:
    /// at its destination, the first outgoing half-edge clockwise from its
    /// twin that is not skipped.
    fn next(&self, h: HalfEdge, union: Option<[u32; 2]>) -> HalfEdge {
        let v = h.destination(&self.mesh.edges) as usize;
        let hs = &self.around[v];
        let i = self.slot[key(h.twin())] as usize;
        (1..=hs.len())
            .map(|k| hs[(i + hs.len() - k) % hs.len()])
            .find(|c| !self.hidden(c.edge, union))
            .unwrap_or(h.twin())
    }

    /// The half-edges on the boundary of group `g` (its faces' sides that
    /// are not removed), in the order of its faces' cycles.
    pub(super) fn boundary(&self, g: u32) -> Vec<HalfEdge> {
        let faces = &self.mesh.faces;
        self.members[g as usize]
            .iter()
            .flat_map(|&f| {
                let face = &faces[f as usize];
                face.outer.iter().chain(face.holes.iter().flatten())
            })
            .copied()
            .filter(|h| !self.removed(h.edge))
            .collect()
    }

    /// The boundary cycles through half-edges `start` of the region they
    /// bound (the union of two groups if `union`), each walked once, in the
    /// order of `start`.
    pub(super) fn cycles(&self, start: &[HalfEdge], union: Option<[u32; 2]>) -> Vec<Vec<HalfEdge>> {
        let mut seen: FxHashSet<usize> = FxHashSet::default();
        let mut out = Vec::new();
        for &h0 in start {
            if !seen.insert(key(h0)) {
                continue;
            }
            let mut cycle = vec![h0];
            let mut h = self.next(h0, union);
            // A valid map closes every cycle within its start set; the
            // bound only stops a walk on a corrupt one.
            while h != h0 && cycle.len() <= 2 * self.mesh.edges.len() {
                seen.insert(key(h));
                cycle.push(h);
                h = self.next(h, union);
            }
            out.push(cycle);
        }
        out
    }

    /// The edges between groups `a` and `b`, in increasing order.
    pub(super) fn between(&self, a: u32, b: u32) -> Vec<u32> {
        let (small, other) = if self.members[a as usize].len() <= self.members[b as usize].len() {
            (a, b)
        } else {
            (b, a)
        };
        let mut edges: Vec<u32> = self
            .boundary(small)
            .into_iter()
            .filter(|h| self.group_of(h.twin().face(&self.mesh.edges)) == Some(other))
            .map(|h| h.edge)
            .collect();
        edges.sort_unstable();
        edges.dedup();
        edges
    }

    /// The groups across the boundary of `g`, in increasing order.
    pub(super) fn neighbours(&self, g: u32) -> Vec<u32> {
        let mut out: Vec<u32> = self
            .boundary(g)
            .into_iter()
            .filter_map(|h| self.group_of(h.twin().face(&self.mesh.edges)))
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The groups with a face at node `v` other than `g`, counter-clockwise
    /// around it.
    pub(super) fn around_node(&self, v: u32, g: u32) -> Vec<u32> {
        let mut out: Vec<u32> = Vec::new();
        for h in &self.around[v as usize] {
            if let Some(f) = self.group_of(h.face(&self.mesh.edges)) {
                if f != g && !out.contains(&f) {
                    out.push(f);
                }
            }
        }
        out
    }

    /// The edges at node `v`, counter-clockwise around it.
    pub(super) fn edges_at(&self, v: u32) -> Vec<u32> {
        self.around[v as usize].iter().map(|h| h.edge).collect()
    }

    /// The node positions of a cycle, in order.
    fn ring(&self, cycle: &[HalfEdge]) -> Vec<glam::DVec2> {
        self.mesh.ring(cycle)
    }

    /// Whether one boundary cycle is a convex polygon: no node visited twice
    /// and no reflex corner.
    fn convex_cycle(&self, cycle: &[HalfEdge]) -> bool {
        let mut nodes: Vec<u32> = cycle.iter().map(|h| h.origin(&self.mesh.edges)).collect();
        nodes.sort_unstable();
        nodes.dedup();
        if nodes.len() != cycle.len() || cycle.len() < 3 {
            return false;
        }
        let p = self.ring(cycle);
        let n = p.len();
        (0..n).all(|k| !reflex(p[(k + n - 1) % n], p[k], p[(k + 1) % n]))
    }

    /// Whether group `g` is convex: one boundary cycle (no hole), convex.
    pub(super) fn is_convex(&mut self, g: u32) -> bool {
        if let Some(c) = self.convex[g as usize] {
            return c;
        }
        let cycles = self.cycles(&self.boundary(g), None);
        let c = cycles.len() == 1 && self.convex_cycle(&cycles[0]);
        self.convex[g as usize] = Some(c);
        c
    }

    /// Whether the union of groups `a` and `b` would be convex.
    fn union_convex(&self, a: u32, b: u32) -> bool {
        let union = Some([a, b]);
        let start: Vec<HalfEdge> = [a, b]
            .iter()
            .flat_map(|&g| self.boundary(g))
            .filter(|h| !self.hidden(h.edge, union))
            .collect();
        let Some(&h0) = start.first() else {
            return false;
        };
        let cycle = self.cycles(&[h0], union).remove(0);
        cycle.len() == start.len() && self.convex_cycle(&cycle)
    }

    /// The nodes where the boundary of group `g` turns right (reflex
    /// corners: a concavity), in the order of its cycles.
    pub(super) fn reflex_nodes(&self, g: u32) -> Vec<u32> {
        let mut out = Vec::new();
        for cycle in self.cycles(&self.boundary(g), None) {
            let p = self.ring(&cycle);
            let n = p.len();
            for k in 0..n {
                let v = cycle[k].origin(&self.mesh.edges);
                if reflex(p[(k + n - 1) % n], p[k], p[(k + 1) % n]) && !out.contains(&v) {
                    out.push(v);
                }
            }
        }
        out
    }

    /// The group that survives merging `a` and `b`: the larger (the first
    /// named of equal ones).
    pub(super) fn survivor(&self, a: u32, b: u32) -> (u32, u32) {
        let (aa, ab) = (self.area[a as usize], self.area[b as usize]);
        if aa > ab || (aa == ab && a < b) {
            (a, b)
        } else {
            (b, a)
        }
    }

    /// `can_remove` of Sec. V-B.1 for the edges between groups `a` and `b`:
    /// whether merging them (removing every edge between them, which would
    /// dangle otherwise) is allowed.
    pub(super) fn can_merge(&mut self, a: u32, b: u32) -> bool {
        if a == b {
            return false;
        }
        // Rules 1 and 2: no edge between umbra and penumbra or light.
        // (Umbra never meets umbra: all umbra faces have the same, empty
        // structure, so the exact mesh has merged them already.)
        if self.class[a as usize] == FaceClass::Umbra || self.class[b as usize] == FaceClass::Umbra
        {
            return false;
        }
        // With the lit region taken as cells (`LightFaces::Keep`), light
        // faces neither absorb nor are absorbed.
        let light = |g: u32| self.class[g as usize] == FaceClass::Light;
        if self.keep_light && (light(a) || light(b)) {
            return false;
        }
        let edges = self.between(a, b);
        // A receiver boundary or source-plane edge (order `None`) is no
        // discontinuity of irradiance to smooth over, and a D0 edge (order
        // 0) is one of its value: removing it would put both sides' values,
        // which differ, in one interpolant domain.
        let continuous = |e: &u32| matches!(self.mesh.edges[*e as usize].order, Some(o) if o >= 1);
        if edges.is_empty() || !edges.iter().all(continuous) {
            return false;
        }
        // Rule 3: the absorbing face, if convex, stays convex.
        let (s, o) = self.survivor(a, b);
        !self.is_convex(s) || self.union_convex(s, o)
    }

    /// Merge groups `a` and `b` into the survivor; returns the survivor, the
    /// absorbed group and the edges removed.
    pub(super) fn merge(&mut self, a: u32, b: u32) -> (u32, u32, Vec<u32>) {
        let edges = self.between(a, b);
        let (s, o) = self.survivor(a, b);
        let absorbed = std::mem::take(&mut self.members[o as usize]);
        for &f in &absorbed {
            self.group[f as usize] = s;
        }
        self.members[s as usize].extend(absorbed);
        self.area[s as usize] += self.area[o as usize];
        if self.class[o as usize] == FaceClass::Penumbra {
            self.class[s as usize] = FaceClass::Penumbra;
        }
        self.convex[s as usize] = None;
        (s, o, edges)
    }
}
