//! The node values of an interpolant (Sec. VI-B): the exact irradiance at
//! the nodes of a receiver's elements, from the backprojection of the
//! node's face, computed once per node and side of a D0 discontinuity.

use glam::DVec2;
use rustc_hash::FxHashMap;

use super::domain::{Domain, Place};
use super::{basis, grid, CellElement, Degree, Element, Triangle};
use crate::mesh::ReceiverMesh;
use crate::scene::Scene;

/// The exact irradiance at the nodes of a receiver, computed once per node
/// and side of a discontinuity: elements meeting at a node share its value
/// (so the interpolant is continuous) unless a D0 edge, where irradiance
/// jumps, separates them there.
pub(super) struct NodeValues<'a> {
    pub(super) scene: &'a Scene,
    pub(super) mesh: &'a ReceiverMesh,
    pub(super) domain: &'a Domain,
    /// Map edges by the sorted end nodes of their sides in the domain.
    edge_of: FxHashMap<[u32; 2], u32>,
    /// Map edges at each node of the map.
    node_edges: Vec<Vec<u32>>,
    /// Values at (node, representative face of its side).
    at_node: FxHashMap<(u32, u32), f64>,
    /// Values at side midpoints: (sorted ends, face for a D0 side, else `u32::MAX`).
    at_midpoint: FxHashMap<([u32; 2], u32), f64>,
}

impl<'a> NodeValues<'a> {
    pub(super) fn new(
        scene: &'a Scene,
        mesh: &'a ReceiverMesh,
        domain: &'a Domain,
    ) -> NodeValues<'a> {
        let mut node_edges = vec![Vec::new(); mesh.nodes.len()];
        for (k, e) in mesh.edges.iter().enumerate() {
            let [a, b] = e.nodes;
            node_edges[a as usize].push(k as u32);
            node_edges[b as usize].push(k as u32);
        }
        NodeValues {
            scene,
            mesh,
            domain,
            edge_of: domain.edge_sides(mesh),
            node_edges,
            at_node: FxHashMap::default(),
            at_midpoint: FxHashMap::default(),
        }
    }

    /// The exact values computed and stored, at nodes and side midpoints.
    pub(super) fn count(&self) -> usize {
        self.at_node.len() + self.at_midpoint.len()
    }

    /// Whether map edge `k` is a D0 edge (irradiance jumps across it).
    pub(super) fn is_d0(&self, k: u32) -> bool {
        self.mesh.edges[k as usize].order == Some(0)
    }

    /// Whether the domain side with sorted ends `ends` lies on a D0 edge.
    pub(super) fn on_d0(&self, ends: [u32; 2]) -> bool {
        self.edge_of.get(&ends).is_some_and(|&e| self.is_d0(e))
    }

    /// The faces of the map edge the domain side with sorted ends `ends`
    /// lies on, if it lies on one.
    pub(super) fn side_faces(&self, ends: [u32; 2]) -> Option<[Option<u32>; 2]> {
        self.edge_of
            .get(&ends)
            .map(|&e| self.mesh.edges[e as usize].faces)
    }

    /// The face whose backprojection gives node `n`'s value for face `f`.
    /// A map node: the least face reachable from `f` around `n` across edges
    /// at `n` that are not D0. A node added on an edge: the edge's least
    /// face, or `f` if the edge is D0; inside a face: `f`.
    fn side_of(&self, n: u32, f: u32) -> u32 {
        match self.domain.places[n as usize] {
            Place::Map => self.side_of_map_node(n, f),
            Place::Edge(k) if !self.is_d0(k) => {
                let faces = self.mesh.edges[k as usize].faces;
                faces.into_iter().flatten().min().unwrap_or(f)
            }
            Place::Edge(_) | Place::Face(_) => f,
        }
    }

    fn side_of_map_node(&self, n: u32, f: u32) -> u32 {
        let mut reached = vec![f];
        let mut k = 0;
        while k < reached.len() {
            let g = reached[k];
            for &e in &self.node_edges[n as usize] {
                if self.is_d0(e) {
                    continue;
                }
                if let [Some(a), Some(b)] = self.mesh.edges[e as usize].faces {
                    let other = if a == g {
                        b
                    } else if b == g {
                        a
                    } else {
                        continue;
                    };
                    if !reached.contains(&other) {
                        reached.push(other);
                    }
                }
            }
            k += 1;
        }
        reached.into_iter().min().unwrap_or(f)
    }

    pub(super) fn evaluate(&self, f: u32, p: DVec2) -> f64 {
        self.mesh.face_irradiance::<f64>(self.scene, f as usize, p)
    }

    pub(super) fn node(&mut self, n: u32, f: u32) -> f64 {
        let side = self.side_of(n, f);
        if let Some(&v) = self.at_node.get(&(n, side)) {
            return v;
        }
        let v = self.evaluate(side, self.domain.nodes[n as usize]);
        self.at_node.insert((n, side), v);
        v
    }

    pub(super) fn midpoint(&mut self, a: u32, b: u32, f: u32) -> f64 {
        let ends = [a.min(b), a.max(b)];
        let key = (ends, if self.on_d0(ends) { f } else { u32::MAX });
        if let Some(&v) = self.at_midpoint.get(&key) {
            return v;
        }
        let p = 0.5 * (self.domain.nodes[a as usize] + self.domain.nodes[b as usize]);
        let v = self.evaluate(f, p);
        self.at_midpoint.insert(key, v);
        v
    }

    /// The bi-quadratic element of a cell: corner and side-midpoint values
    /// shared with the neighbours (as a quadratic triangle's), the centre's
    /// its own.
    pub(super) fn cell(&mut self, g: grid::GridCell) -> CellElement {
        let f = g.face;
        let [c0, c1, c2, c3] = g.corners;
        let p = |n: u32| self.domain.nodes[n as usize];
        let cell = basis::Cell {
            corner: p(c0),
            side_u: p(c1) - p(c0),
            side_v: p(c3) - p(c0),
        };
        let centre = self.evaluate(f, cell.point([0.5, 0.5]));
        let values = [
            self.node(c0, f),
            self.node(c1, f),
            self.node(c2, f),
            self.node(c3, f),
            self.midpoint(c0, c1, f),
            self.midpoint(c1, c2, f),
            self.midpoint(c2, c3, f),
            self.midpoint(c3, c0, f),
            centre,
        ];
        CellElement {
            grid_cell: g,
            cell,
            values,
        }
    }

    /// The element of `triangle` with its node values.
    /// (For a linear side the midpoint slot holds the mean of its ends, the
    /// value the mixed basis takes there; a linear element leaves them 0.)
    pub(super) fn element(&mut self, triangle: Triangle, quadratic_sides: [bool; 3]) -> Element {
        let [a, b, c] = triangle.nodes;
        let f = triangle.face;
        let mut values = [
            self.node(a, f),
            self.node(b, f),
            self.node(c, f),
            0.0,
            0.0,
            0.0,
        ];
        let degree = if quadratic_sides.contains(&true) {
            Degree::Quadratic
        } else {
            Degree::Linear
        };
        if degree == Degree::Quadratic {
            for (k, [x, y]) in [[a, b], [b, c], [c, a]].into_iter().enumerate() {
                values[3 + k] = if quadratic_sides[k] {
                    self.midpoint(x, y, f)
                } else {
                    0.5 * (values[k] + values[(k + 1) % 3])
                };
            }
        }
        Element {
            triangle,
            degree,
            values,
            quadratic_sides,
            cell: None,
            singular: None,
        }
    }
}
