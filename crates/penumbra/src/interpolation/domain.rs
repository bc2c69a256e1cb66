//! The domain an interpolant is built on: a receiver's planar map with the
//! nodes the interpolation stages add to it (paper Sec. IV-A, adaptive
//! subdivision; Sec. IV, the lines of structured sampling).
//!
//! The map itself ([`ReceiverMesh`]) stays as it is: exact, shared by every
//! stage. A [`Domain`] records what the interpolant adds on top of it:
//! nodes on map edges (kept per edge, in order along it, so that the two
//! faces of an edge see the same nodes there and their triangulations
//! conform), nodes inside faces, and constraint segments inside faces. Each
//! face is then triangulated from [`Domain::face_cycles`], its added nodes
//! and segments ([`super::triangulation`]).

use glam::DVec2;
use rustc_hash::FxHashMap;

use crate::mesh::ReceiverMesh;

/// Where a node of a domain lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// A node of the planar map.
    Map,
    /// Added on map edge `k` (between its end nodes).
    Edge(u32),
    /// Added inside face `f`.
    Face(u32),
}

/// A receiver's planar map with added nodes and constraints.
///
/// ```
/// use penumbra::{interpolation::domain::Domain, mesh, scene::builtin};
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let m = mesh::mesh_receiver(&scene, 0);
/// let mut d = Domain::of(&m);
/// let [a, b] = m.edges[0].nodes;
/// let mid = d.split_side(&m, 0, a, b);
/// // Both faces of the edge now pass through the new node.
/// for f in m.edges[0].faces.into_iter().flatten() {
///     assert!(d.face_cycles(&m, f as usize).iter().flatten().any(|&n| n == mid));
/// }
/// ```
#[derive(Clone, Debug)]
pub struct Domain {
    /// Node positions (receiver frame): the map's nodes, then added ones.
    pub nodes: Vec<DVec2>,
    /// Where each node lies.
    pub places: Vec<Place>,
    /// Per map edge, the nodes added on it, in order from `edges[k].nodes[0]`.
    pub edge_nodes: Vec<Vec<u32>>,
    /// Per face, the nodes added inside it.
    pub face_nodes: Vec<Vec<u32>>,
    /// Per face, constraint segments inside it (node pairs).
    pub face_segments: Vec<Vec<[u32; 2]>>,
}

impl Domain {
    /// The map of `mesh` with nothing added.
    pub fn of(mesh: &ReceiverMesh) -> Domain {
        Domain {
            nodes: mesh.nodes.clone(),
            places: vec![Place::Map; mesh.nodes.len()],
            edge_nodes: vec![Vec::new(); mesh.edges.len()],
            face_nodes: vec![Vec::new(); mesh.faces.len()],
            face_segments: vec![Vec::new(); mesh.faces.len()],
        }
    }

    /// Whether anything was added to the map.
    pub fn is_map(&self) -> bool {
        self.nodes.len() == self.places.iter().filter(|&&p| p == Place::Map).count()
            && self.face_segments.iter().all(Vec::is_empty)
    }

    /// Map edge `k` as its chain of domain nodes, from `nodes[0]` to `nodes[1]`.
    pub fn edge_chain(&self, mesh: &ReceiverMesh, k: usize) -> Vec<u32> {
        let [a, b] = mesh.edges[k].nodes;
        let mut chain = Vec::with_capacity(self.edge_nodes[k].len() + 2);
        chain.push(a);
        chain.extend(&self.edge_nodes[k]);
        chain.push(b);
        chain
    }

    /// The boundary cycles of face `f` as domain node ids, each node once
    /// (the origin of each side), the outer cycle first, then the holes.
    pub fn face_cycles(&self, mesh: &ReceiverMesh, f: usize) -> Vec<Vec<u32>> {
        let face = &mesh.faces[f];
        std::iter::once(&face.outer)
            .chain(&face.holes)
            .map(|cycle| {
                let mut ring = Vec::new();
                for h in cycle {
                    let mut chain = self.edge_chain(mesh, h.edge as usize);
                    if !h.forward {
                        chain.reverse();
                    }
                    chain.pop(); // the next side's origin
                    ring.extend(chain);
                }
                ring
            })
            .collect()
    }

    /// Every side of the map's edges in the domain (consecutive nodes of an
    /// edge chain), as a sorted node pair, with its map edge.
    pub fn edge_sides(&self, mesh: &ReceiverMesh) -> FxHashMap<[u32; 2], u32> {
        let mut out = FxHashMap::default();
        for k in 0..mesh.edges.len() {
            for w in self.edge_chain(mesh, k).windows(2) {
                out.insert([w[0].min(w[1]), w[0].max(w[1])], k as u32);
            }
        }
        out
    }

    /// Insert the midpoint of the side `a`-`b` of map edge `k` (two
    /// consecutive nodes of its chain, in either order) and return its id.
    pub fn split_side(&mut self, mesh: &ReceiverMesh, k: usize, a: u32, b: u32) -> u32 {
        let p = 0.5 * (self.nodes[a as usize] + self.nodes[b as usize]);
        self.insert_on_edge(mesh, k, p, 0.0)
    }

    /// The node at point `p` of map edge `k`: an existing node of its chain
    /// within `snap` of `p` (along the edge), else a new node inserted in
    /// order along the edge. `p` is taken on the edge by its parameter.
    pub fn insert_on_edge(&mut self, mesh: &ReceiverMesh, k: usize, p: DVec2, snap: f64) -> u32 {
        let chain = self.edge_chain(mesh, k);
        let (a, b) = (
            self.nodes[chain[0] as usize],
            self.nodes[*chain.last().expect("two ends") as usize],
        );
        let d = b - a;
        let length = d.length();
        let along = |q: DVec2| (q - a).dot(d) / (length * length);
        let t = along(p);
        let params: Vec<f64> = chain
            .iter()
            .map(|&n| along(self.nodes[n as usize]))
            .collect();
        if let Some(k) = (0..chain.len()).find(|&j| ((params[j] - t) * length).abs() <= snap) {
            return chain[k];
        }
        // Chain position `at` (between `at - 1` and `at`) is `edge_nodes` position `at - 1`.
        let at = params.partition_point(|&x| x < t).clamp(1, chain.len() - 1);
        let id = self.push(p, Place::Edge(k as u32));
        self.edge_nodes[k].insert(at - 1, id);
        id
    }

    /// Insert the midpoint of the side `a`-`b` inside face `f` and return
    /// its id; a constraint segment `a`-`b` of the face becomes two.
    pub fn split_inner_side(&mut self, f: usize, a: u32, b: u32) -> u32 {
        let p = 0.5 * (self.nodes[a as usize] + self.nodes[b as usize]);
        let m = self.add_face_node(f, p);
        let segments = &mut self.face_segments[f];
        if let Some(k) = segments.iter().position(|&s| s == [a, b] || s == [b, a]) {
            segments[k] = [a, m];
            segments.push([m, b]);
        }
        m
    }

    /// Add a node at `p` inside face `f` and return its id.
    pub fn add_face_node(&mut self, f: usize, p: DVec2) -> u32 {
        let id = self.push(p, Place::Face(f as u32));
        self.face_nodes[f].push(id);
        id
    }

    fn push(&mut self, p: DVec2, place: Place) -> u32 {
        self.nodes.push(p);
        self.places.push(place);
        (self.nodes.len() - 1) as u32
    }
}
