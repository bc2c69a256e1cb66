//! Statistics of a scene's mesh: counts per receiver and in total, faces by
//! class and backprojection type, events by family, and the timings split
//! like the paper's Table VIII (`t_m`, `t_bp`).

use std::collections::BTreeMap;

use serde::Serialize;
use serde_json::json;

use crate::events::EventCounts;
use crate::mesh::SceneMesh;
use crate::scene::Scene;

/// Counts per receiver and in total, faces by class and backprojection type,
/// events by family and stage, and timings (Table VIII's `t_m`, `t_bp`).
#[derive(Clone, Debug, Serialize)]
pub struct MeshStats {
    /// Scene name.
    pub scene: String,
    /// Faces in all receivers.
    pub faces: usize,
    /// Edges in all receivers.
    pub edges: usize,
    /// Vertices (nodes) in all receivers.
    pub vertices: usize,
    /// Faces of the arrangements before equal structures were merged.
    pub arrangement_faces: usize,
    /// Faces by class.
    pub faces_by_class: BTreeMap<String, usize>,
    /// Penumbral faces by backprojection type.
    pub faces_by_backprojection_type: BTreeMap<String, usize>,
    /// Edges by discontinuity order (`D0`, `D1`, `D2`, `none`).
    pub edges_by_order: BTreeMap<String, usize>,
    /// Events by family: enumerated, culled, traced, kept.
    pub events: EventCounts,
    /// Mesh construction, seconds summed over threads (`t_m`).
    pub t_m_s: f64,
    /// Backprojections of faces, seconds summed over threads (`t_bp`).
    pub t_bp_s: f64,
    /// Per receiver: polygon, faces, edges, vertices.
    pub receivers: Vec<[usize; 4]>,
}

/// The statistics of a scene's mesh.
pub fn mesh_stats(scene: &Scene, mesh: &SceneMesh) -> MeshStats {
    let mut stats = MeshStats {
        scene: scene.name().to_string(),
        faces: 0,
        edges: 0,
        vertices: 0,
        arrangement_faces: 0,
        faces_by_class: BTreeMap::new(),
        faces_by_backprojection_type: BTreeMap::new(),
        edges_by_order: BTreeMap::new(),
        events: EventCounts::default(),
        t_m_s: mesh.t_mesh,
        t_bp_s: mesh.t_backprojection,
        receivers: Vec::new(),
    };
    let name = |v: serde_json::Value| v.as_str().unwrap_or("none").to_string();
    for m in &mesh.receivers {
        stats.faces += m.faces.len();
        stats.edges += m.edges.len();
        stats.vertices += m.nodes.len();
        stats.arrangement_faces += m.arrangement_faces;
        stats.receivers.push([
            m.receiver.polygon as usize,
            m.faces.len(),
            m.edges.len(),
            m.nodes.len(),
        ]);
        stats.events.add(&m.counts);
        for f in &m.faces {
            *stats
                .faces_by_class
                .entry(name(json!(f.class)))
                .or_default() += 1;
            if let Some(t) = f.backprojection_type {
                *stats
                    .faces_by_backprojection_type
                    .entry(name(json!(t)))
                    .or_default() += 1;
            }
        }
        for e in &m.edges {
            *stats
                .edges_by_order
                .entry(e.order.map_or("none".to_string(), |o| format!("D{o}")))
                .or_default() += 1;
        }
    }
    stats
}
