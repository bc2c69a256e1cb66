//! Files describing an interpolant (paper Secs. IV-VI): a glTF binary of
//! its elements coloured by the interpolated irradiance, its nodes and
//! elements as JSON, a drawing of the triangulation per receiver (Fig. 10c)
//! and of its sides' degrees (Fig. 15), and statistics (Table VIII's
//! timings).
//!
//! ```
//! use penumbra::{export::interpolant, interpolation::{self, Degree}, mesh, scene::builtin};
//! let scene = builtin::load("simple-desk", 0).unwrap();
//! let m = mesh::mesh_scene(&scene);
//! let i = interpolation::interpolate(&scene, &m, Degree::Quadratic);
//! let json = interpolant::interpolant_json(&scene, &m, &i);
//! assert_eq!(json["receivers"].as_array().unwrap().len(), m.receivers.len());
//! ```

use std::collections::BTreeMap;

use glam::DVec2;
use rustc_hash::FxHashMap;
use serde::Serialize;
use serde_json::json;

use super::drawing::{Drawing, Stroke};
use super::{receiver_drawing, shaded_glb, world, Overlay, View, GREEN, RED};
use crate::geometry::tolerance::EXPORT_LIFT;
use crate::interpolation::degree::ClassifiedSide;
use crate::interpolation::{Degree, Interpolant, ReceiverInterpolant};
use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::scene::Scene;

/// An SVG of one receiver's interpolant domains (Fig. 10): the mesh's faces
/// and edges as [`super::receiver_svg`] draws them; the lines of structured
/// sampling across the whole receiver, dashed (Fig. 10a); their segments
/// inserted in light faces, solid green (Fig. 10b); the sides of the
/// triangles in thin grey (Fig. 10c).
pub fn triangulation_svg(scene: &Scene, m: &ReceiverMesh, i: &ReceiverInterpolant) -> String {
    triangulation_drawing(scene, m, i).svg()
}

/// The drawing [`triangulation_svg`] writes, for its SVG or PNG.
pub fn triangulation_drawing(scene: &Scene, m: &ReceiverMesh, i: &ReceiverInterpolant) -> Drawing {
    let mut sides: Vec<[u32; 2]> = i
        .elements
        .iter()
        .flat_map(|e| {
            let [a, b, c] = e.triangle.nodes;
            [[a, b], [b, c], [c, a]].map(|[x, y]| [x.min(y), x.max(y)])
        })
        .collect();
    sides.sort_unstable();
    sides.dedup();
    let at = |s: &[u32; 2]| s.map(|n| i.nodes()[n as usize]);
    let overlay = Overlay {
        triangle_sides: sides.iter().map(at).collect(),
        sampling_lines: i.sampling.as_ref().map_or_else(Vec::new, |s| {
            s.segments(&m.receiver)
                .into_iter()
                .map(|(a, b)| [a, b])
                .collect()
        }),
        inserted_lines: i.domain.face_segments.iter().flatten().map(at).collect(),
        ..Overlay::default()
    };
    receiver_drawing(scene, m, &overlay, View::Whole)
}

/// A drawing of one receiver's degree selection (Sec. VI-A, Fig. 15): the
/// mesh's faces as [`super::receiver_svg`] fills them and every side of the
/// interpolant's triangles ([`ReceiverInterpolant::sides`]) over them,
/// linear and constant sides red (`class="side-linear"`), quadratic ones
/// green (`class="side-quadratic"`); the mesh's edges are not drawn apart,
/// their sides show them. A legend gives the counts (Tables VI and VII's
/// `n_el`, `n_eq`, `%Lin.`).
///
/// ```
/// use penumbra::interpolation::{DegreeSelection, Options, ReceiverInterpolant};
/// use penumbra::{export::{interpolant, View}, mesh, scene::builtin};
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let m = mesh::mesh_receiver(&scene, 0);
/// let options = Options { degree_selection: Some(DegreeSelection { linear_tol: 1e-3 }), ..Options::default() };
/// let i = ReceiverInterpolant::with_options(&scene, &m, &options);
/// let svg = interpolant::degree_drawing(&scene, &m, &i, View::Whole).svg();
/// let count = |c: &str| svg.matches(&format!("class=\"{c}\"")).count();
/// assert_eq!(count("side-linear") + count("side-quadratic"), i.sides.len());
/// assert_eq!(count("side-linear"), i.degree_stats().n_el);
/// ```
pub fn degree_drawing(
    scene: &Scene,
    m: &ReceiverMesh,
    i: &ReceiverInterpolant,
    view: View,
) -> Drawing {
    let at = |s: &[u32; 2]| s.map(|n| i.nodes()[n as usize]);
    // Quadratic sides first, so the linear ones (the selection's work)
    // stay on top where they meet.
    let mut sides: Vec<&ClassifiedSide> = i.sides.iter().collect();
    sides.sort_by_key(|s| !s.class.is_quadratic());
    let classed_sides = sides
        .iter()
        .map(|s| {
            if s.class.is_quadratic() {
                (at(&s.nodes), "side-quadratic", Stroke::solid(GREEN, 0.9))
            } else {
                (at(&s.nodes), "side-linear", Stroke::solid(RED, 0.9))
            }
        })
        .collect();
    let stats = i.degree_stats();
    let overlay = Overlay {
        classed_sides,
        no_edges: true,
        legend: vec![format!(
            "degree selection: {} linear sides in red ({} of them constant), {} quadratic in green: {:.1}% linear",
            stats.n_el,
            stats.n_constant,
            stats.n_eq,
            stats.percent_linear()
        )],
        ..Overlay::default()
    };
    receiver_drawing(scene, m, &overlay, view)
}

/// The barycentric coordinates of a triangle split into four by its side
/// midpoints: every node of a quadratic element is a vertex of the pieces.
const QUARTERS: [[[f64; 3]; 3]; 4] = [
    [[1.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5]],
    [[0.5, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.5, 0.5]],
    [[0.5, 0.0, 0.5], [0.0, 0.5, 0.5], [0.0, 0.0, 1.0]],
    [[0.5, 0.5, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5]],
];

/// A glTF 2.0 binary of every element, coloured by the interpolated
/// irradiance at its vertices (`reflectance * E / pi`, exposed as
/// [`super::scene_glb`] does): a linear element as its triangle, a
/// quadratic one as the four triangles its side midpoints cut it into, so
/// that every node's value is shown. Elements share no vertices, so D0
/// jumps stay sharp.
pub fn interpolant_glb(scene: &Scene, mesh: &SceneMesh, interpolant: &Interpolant) -> Vec<u8> {
    let mut positions: Vec<[f32; 3]> = Vec::new();
    let mut radiance: Vec<[f64; 3]> = Vec::new();
    for (m, i) in mesh.receivers.iter().zip(&interpolant.receivers) {
        let rho = scene.polygons()[m.receiver.polygon as usize].reflectance;
        let lift = m.receiver.plane.normal * (EXPORT_LIFT * scene.tolerance().diameter);
        for (e, el) in i.elements.iter().enumerate() {
            let corners = i.corners(e);
            let pieces: &[[[f64; 3]; 3]] = match el.degree {
                Degree::Linear => &[[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]],
                Degree::Quadratic => &QUARTERS,
            };
            for l in pieces.iter().flatten() {
                let p = corners[0] * l[0] + corners[1] * l[1] + corners[2] * l[2];
                let w = m.receiver.frame.to_world(p) + lift;
                positions.push([w.x as f32, w.y as f32, w.z as f32]);
                let k = std::f64::consts::FRAC_1_PI * i.element_value_at(e, *l).max(0.0);
                radiance.push([rho[0] * k, rho[1] * k, rho[2] * k]);
            }
        }
    }
    shaded_glb(scene, "interpolant", &positions, &radiance)
}

/// The interpolant as JSON, per receiver: its nodes (world positions; the
/// value where every element at the node agrees, `null` where a D0 edge
/// makes it two-valued) and its elements (face, degree, the degree of each
/// side 01, 12, 20, node ids: corners then, for quadratic elements, side
/// midpoints; the element's own node values; the bi-quadratic cell it is
/// half of, whose value it takes) and its cells (face, corner node ids, the
/// nine nodes' world positions in [`crate::interpolation::basis::CELL_NODES`]
/// order and their values).
pub fn interpolant_json(
    scene: &Scene,
    mesh: &SceneMesh,
    interpolant: &Interpolant,
) -> serde_json::Value {
    let receivers: Vec<serde_json::Value> = mesh
        .receivers
        .iter()
        .zip(&interpolant.receivers)
        .map(|(m, i)| receiver_json(scene, m, i))
        .collect();
    json!({"scene": scene.name(), "receivers": receivers})
}

fn receiver_json(scene: &Scene, m: &ReceiverMesh, i: &ReceiverInterpolant) -> serde_json::Value {
    let mut nodes = NodeTable::new(i.nodes());
    let elements: Vec<serde_json::Value> = i
        .elements
        .iter()
        .map(|el| {
            let [a, b, c] = el.triangle.nodes;
            let mut ids = vec![a, b, c];
            if el.degree == Degree::Quadratic {
                ids.extend([[a, b], [b, c], [c, a]].map(|[x, y]| nodes.midpoint(x, y)));
            }
            let count = ids.len();
            for (k, &id) in ids.iter().enumerate() {
                nodes.value(id, el.values[k]);
            }
            json!({
                "face": el.triangle.face,
                "degree": el.degree,
                "side_degrees": el.quadratic_sides.map(|q| if q { Degree::Quadratic } else { Degree::Linear }),
                "nodes": ids,
                "values": &el.values[..count],
                "error_bound": el.error_bound(),
                "cell": el.cell,
                "singular": el.singular,
            })
        })
        .collect();
    let nodes: Vec<serde_json::Value> = nodes
        .positions
        .iter()
        .zip(&nodes.values)
        .map(|(&p, v)| json!({"position": world(scene, m, p), "value": v.single()}))
        .collect();
    let cells: Vec<serde_json::Value> = i
        .cells
        .iter()
        .map(|c| {
            json!({
                "face": c.grid_cell.face,
                "corners": c.grid_cell.corners,
                "nodes": crate::interpolation::basis::CELL_NODES.map(|uv| world(scene, m, c.cell.point(uv))),
                "values": c.values,
            })
        })
        .collect();
    json!({
        "polygon": i.polygon,
        "name": scene.polygons()[i.polygon as usize].name,
        "nodes": nodes,
        "elements": elements,
        "cells": cells,
    })
}

/// The values one node got from the elements at it.
#[derive(Clone, Copy, Debug)]
enum NodeValue {
    None,
    One(f64),
    Several,
}

impl NodeValue {
    fn add(self, v: f64) -> NodeValue {
        match self {
            NodeValue::None => NodeValue::One(v),
            NodeValue::One(u) if u == v => self,
            _ => NodeValue::Several,
        }
    }

    fn single(self) -> Option<f64> {
        match self {
            NodeValue::One(v) => Some(v),
            _ => None,
        }
    }
}

/// The nodes of the JSON: the domain's, then side midpoints, each once.
struct NodeTable {
    positions: Vec<DVec2>,
    values: Vec<NodeValue>,
    midpoints: FxHashMap<[u32; 2], u32>,
}

impl NodeTable {
    fn new(domain_nodes: &[DVec2]) -> NodeTable {
        NodeTable {
            positions: domain_nodes.to_vec(),
            values: vec![NodeValue::None; domain_nodes.len()],
            midpoints: FxHashMap::default(),
        }
    }

    fn midpoint(&mut self, a: u32, b: u32) -> u32 {
        let key = [a.min(b), a.max(b)];
        if let Some(&id) = self.midpoints.get(&key) {
            return id;
        }
        let [p, q] = key.map(|n| self.positions[n as usize]);
        self.positions.push(0.5 * (p + q));
        self.values.push(NodeValue::None);
        let id = (self.positions.len() - 1) as u32;
        self.midpoints.insert(key, id);
        id
    }

    fn value(&mut self, id: u32, v: f64) {
        self.values[id as usize] = self.values[id as usize].add(v);
    }
}

/// Counts and timings of an interpolant (Table VIII's `t_tri`, `t_int`).
#[derive(Clone, Debug, Serialize)]
pub struct InterpolantStats {
    /// Scene name.
    pub scene: String,
    /// Elements in all receivers.
    pub elements: usize,
    /// Elements by degree.
    pub elements_by_degree: BTreeMap<String, usize>,
    /// Bi-quadratic cells of the structured sampling (two elements each).
    pub cells: usize,
    /// Elements at singular vertices (degenerate tensor products, Sec. VI-C).
    pub singular_elements: usize,
    /// Nodes (corners and, for quadratic elements, side midpoints), each once.
    pub nodes: usize,
    /// Nodes the domains added to the mesh's (adaptive subdivision).
    pub added_nodes: usize,
    /// The largest error estimate of an element (Sec. VI-D, Eq. 6).
    pub error_bound_max: f64,
    /// The area-weighted mean of the elements' error estimates.
    pub error_bound_mean: f64,
    /// Per receiver: polygon, elements, nodes.
    pub receivers: Vec<[usize; 3]>,
}

/// The statistics of an interpolant.
pub fn interpolant_stats(scene: &Scene, mesh: &SceneMesh, i: &Interpolant) -> InterpolantStats {
    let mut stats = InterpolantStats {
        scene: scene.name().to_string(),
        elements: 0,
        elements_by_degree: BTreeMap::new(),
        cells: 0,
        singular_elements: 0,
        nodes: 0,
        added_nodes: 0,
        error_bound_max: 0.0,
        error_bound_mean: 0.0,
        receivers: Vec::new(),
    };
    let (mut weighted, mut area) = (0.0, 0.0);
    for (m, r) in mesh.receivers.iter().zip(&i.receivers) {
        let mut midpoints: Vec<[u32; 2]> = Vec::new();
        for (e, el) in r.elements.iter().enumerate() {
            let [a, b, c] = r.corners(e);
            let (bound, size) = (el.error_bound(), 0.5 * (b - a).perp_dot(c - a).abs());
            stats.error_bound_max = stats.error_bound_max.max(bound);
            weighted += bound * size;
            area += size;
            let name = serde_json::to_value(el.degree).unwrap_or_default();
            *stats
                .elements_by_degree
                .entry(name.as_str().unwrap_or("").to_string())
                .or_default() += 1;
            if el.degree == Degree::Quadratic {
                let [a, b, c] = el.triangle.nodes;
                midpoints.extend([[a, b], [b, c], [c, a]].map(|[x, y]| [x.min(y), x.max(y)]));
            }
        }
        midpoints.sort_unstable();
        midpoints.dedup();
        let nodes = r.nodes().len() + midpoints.len();
        stats.elements += r.elements.len();
        stats.cells += r.cells.len();
        stats.singular_elements += r.singular.len();
        stats.nodes += nodes;
        stats.added_nodes += r.nodes().len() - m.nodes.len();
        stats
            .receivers
            .push([r.polygon as usize, r.elements.len(), nodes]);
    }
    if area > 0.0 {
        stats.error_bound_mean = weighted / area;
    }
    stats
}
