//! Interpolants: a compact, continuous irradiance on the exact mesh (paper
//! Secs. V-A and VI-B; `docs/ARCHITECTURE.md`, *Interpolants*).
//!
//! * [`triangulation`]: every face of a receiver's planar map triangulated on
//!   its own (constrained Delaunay), conforming across faces;
//! * [`basis`]: linear and quadratic Lagrange bases on a triangle;
//! * [`ReceiverInterpolant`]: an element per triangle, its node values the
//!   exact irradiance from a face's backprojection, evaluated anywhere on the
//!   receiver.
//!
//! A node's value is computed once and shared by every element at the node,
//! except across D0 edges, where irradiance jumps and each side keeps its
//! own value. A side's values depend only on that side's nodes, so the
//! interpolant is continuous (C0) across every shared side but D0 ones.
//!
//! ```
//! use penumbra::{interpolation::{self, Degree}, mesh, scene::builtin};
//! let scene = builtin::load("simple-desk", 0).unwrap();
//! let m = mesh::mesh_receiver(&scene, 0);
//! let i = interpolation::ReceiverInterpolant::new(&scene, &m, Degree::Quadratic);
//! // At an element's corner the interpolant is the exact irradiance of its face.
//! let e = &i.elements[0];
//! let corner = i.nodes[e.triangle.nodes[0] as usize];
//! let exact: f64 = m.face_irradiance(&scene, e.triangle.face as usize, corner);
//! assert!((i.element_value(0, corner) - exact).abs() <= 1e-12);
//! ```

pub mod basis;
pub mod locate;
pub mod triangulation;

use glam::DVec2;
use rayon::prelude::*;
use rustc_hash::FxHashMap;
use serde::Serialize;

use crate::geometry::box_index::{bounding_box, BoxIndex};
use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::scene::Scene;
use crate::topology::PolygonId;
pub use triangulation::Triangle;

/// Polynomial degree of an element (Sec. VI-B).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Degree {
    /// Three nodes, the vertices.
    Linear,
    /// Six nodes, the vertices and the side midpoints.
    Quadratic,
}

/// One element: a triangle of a face, its degree and its node values.
#[derive(Clone, Copy, Debug)]
pub struct Element {
    /// The triangle (node ids of the receiver's map) and its face.
    pub triangle: Triangle,
    /// Linear or quadratic.
    pub degree: Degree,
    /// Exact irradiance at the nodes: vertices 0, 1, 2, then (quadratic) the
    /// midpoints of sides 01, 12, 20.
    pub values: [f64; 6],
}

/// The interpolant of one receiver: its elements over the receiver's plane.
#[derive(Clone, Debug)]
pub struct ReceiverInterpolant {
    /// The receiver polygon.
    pub polygon: PolygonId,
    /// Node positions (the receiver mesh's nodes, in its frame).
    pub nodes: Vec<DVec2>,
    /// The elements, face by face.
    pub elements: Vec<Element>,
    index: BoxIndex,
}

impl ReceiverInterpolant {
    /// Triangulate every face of `mesh` and give each triangle an element of
    /// `degree` with exact node values.
    pub fn new(scene: &Scene, mesh: &ReceiverMesh, degree: Degree) -> ReceiverInterpolant {
        let mut values = NodeValues::new(scene, mesh);
        let elements: Vec<Element> = (0..mesh.faces.len())
            .flat_map(|f| triangulation::triangulate_face(mesh, f).0)
            .map(|triangle| values.element(triangle, degree))
            .collect();
        let boxes: Vec<(DVec2, DVec2)> = elements
            .iter()
            .map(|e| bounding_box(e.triangle.nodes.map(|n| mesh.nodes[n as usize])))
            .collect();
        ReceiverInterpolant {
            polygon: mesh.receiver.polygon,
            nodes: mesh.nodes.clone(),
            elements,
            index: BoxIndex::new(&boxes),
        }
    }

    /// The corners of element `e`.
    pub fn corners(&self, e: usize) -> [DVec2; 3] {
        self.elements[e]
            .triangle
            .nodes
            .map(|n| self.nodes[n as usize])
    }

    /// The element containing local point `p` (on a shared side, either).
    pub fn element_at(&self, p: DVec2) -> Option<usize> {
        self.index
            .candidates(p)
            .iter()
            .map(|&e| e as usize)
            .find(|&e| {
                let l = basis::barycentric(self.corners(e), p);
                l.iter().all(|&x| x >= -ON_SIDE)
            })
    }

    /// Element `e`'s value at local point `p` (extended beyond it if outside).
    pub fn element_value(&self, e: usize, p: DVec2) -> f64 {
        self.element_value_at(e, basis::barycentric(self.corners(e), p))
    }

    /// Element `e`'s value at barycentric coordinates `l` of its corners.
    pub fn element_value_at(&self, e: usize, l: [f64; 3]) -> f64 {
        let el = &self.elements[e];
        match el.degree {
            Degree::Linear => dot(&basis::linear(l), &el.values[..3]),
            Degree::Quadratic => dot(&basis::quadratic(l), &el.values),
        }
    }

    /// The interpolated irradiance at local point `p`, `None` off the receiver.
    pub fn value(&self, p: DVec2) -> Option<f64> {
        self.element_at(p).map(|e| self.element_value(e, p))
    }
}

/// Barycentric slack within which a point on a side belongs to both elements.
const ON_SIDE: f64 = 1e-12;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The exact irradiance at the nodes of a receiver, computed once per node
/// and side of a discontinuity: elements meeting at a node share its value
/// (so the interpolant is continuous) unless a D0 edge, where irradiance
/// jumps, separates them there.
struct NodeValues<'a> {
    scene: &'a Scene,
    mesh: &'a ReceiverMesh,
    /// Mesh edges by their sorted end nodes.
    edge_of: FxHashMap<[u32; 2], u32>,
    /// Mesh edges at each node.
    node_edges: Vec<Vec<u32>>,
    /// Values at (node, representative face of its side).
    at_node: FxHashMap<(u32, u32), f64>,
    /// Values at side midpoints: (sorted ends, face for a D0 side, else `u32::MAX`).
    at_midpoint: FxHashMap<([u32; 2], u32), f64>,
}

impl<'a> NodeValues<'a> {
    fn new(scene: &'a Scene, mesh: &'a ReceiverMesh) -> NodeValues<'a> {
        let mut node_edges = vec![Vec::new(); mesh.nodes.len()];
        let mut edge_of = FxHashMap::default();
        for (k, e) in mesh.edges.iter().enumerate() {
            let [a, b] = e.nodes;
            node_edges[a as usize].push(k as u32);
            node_edges[b as usize].push(k as u32);
            edge_of.insert([a.min(b), a.max(b)], k as u32);
        }
        NodeValues {
            scene,
            mesh,
            edge_of,
            node_edges,
            at_node: FxHashMap::default(),
            at_midpoint: FxHashMap::default(),
        }
    }

    fn is_d0(&self, k: u32) -> bool {
        self.mesh.edges[k as usize].order == Some(0)
    }

    /// The face whose backprojection gives node `n`'s value for face `f`:
    /// the least face reachable from `f` around `n` across edges at `n` that
    /// are not D0.
    fn side_of(&self, n: u32, f: u32) -> u32 {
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

    fn evaluate(&self, f: u32, p: DVec2) -> f64 {
        self.mesh.face_irradiance::<f64>(self.scene, f as usize, p)
    }

    fn node(&mut self, n: u32, f: u32) -> f64 {
        let side = self.side_of(n, f);
        if let Some(&v) = self.at_node.get(&(n, side)) {
            return v;
        }
        let v = self.evaluate(side, self.mesh.nodes[n as usize]);
        self.at_node.insert((n, side), v);
        v
    }

    fn midpoint(&mut self, a: u32, b: u32, f: u32) -> f64 {
        let ends = [a.min(b), a.max(b)];
        let d0 = self.edge_of.get(&ends).is_some_and(|&e| self.is_d0(e));
        let key = (ends, if d0 { f } else { u32::MAX });
        if let Some(&v) = self.at_midpoint.get(&key) {
            return v;
        }
        let p = 0.5 * (self.mesh.nodes[a as usize] + self.mesh.nodes[b as usize]);
        let v = self.evaluate(f, p);
        self.at_midpoint.insert(key, v);
        v
    }

    /// The element of `triangle` with its node values.
    fn element(&mut self, triangle: Triangle, degree: Degree) -> Element {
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
        if degree == Degree::Quadratic {
            values[3] = self.midpoint(a, b, f);
            values[4] = self.midpoint(b, c, f);
            values[5] = self.midpoint(c, a, f);
        }
        Element {
            triangle,
            degree,
            values,
        }
    }
}

/// The interpolant of every receiver of a scene.
#[derive(Clone, Debug)]
pub struct Interpolant {
    /// One per polygon, in polygon order.
    pub receivers: Vec<ReceiverInterpolant>,
}

/// Interpolate every receiver of `mesh` with elements of `degree`, receivers in parallel.
pub fn interpolate(scene: &Scene, mesh: &SceneMesh, degree: Degree) -> Interpolant {
    Interpolant {
        receivers: mesh
            .receivers
            .par_iter()
            .map(|m| ReceiverInterpolant::new(scene, m, degree))
            .collect(),
    }
}
