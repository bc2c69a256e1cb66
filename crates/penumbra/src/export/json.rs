//! The mesh as JSON: per receiver its vertices, edges and faces with their
//! events, discontinuity orders and backprojection labels (Sec. II-B), in
//! world coordinates.

use glam::DVec2;
use serde_json::json;

use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::scene::Scene;

/// World position of a point of a receiver's frame.
pub(super) fn world(scene: &Scene, m: &ReceiverMesh, p: DVec2) -> [f64; 3] {
    scene.to_world(m.receiver.frame.to_world(p)).to_array()
}

/// The whole mesh as JSON: per receiver its vertices, edges (events,
/// discontinuity order, polyline, faces on each side) and faces (boundary,
/// class, backprojection type and labels). Positions are world coordinates.
pub fn mesh_json(scene: &Scene, mesh: &SceneMesh) -> serde_json::Value {
    let receivers: Vec<serde_json::Value> = mesh
        .receivers
        .iter()
        .map(|m| {
            let edges: Vec<_> = m
                .edges
                .iter()
                .map(|e| {
                    json!({
                        "nodes": e.nodes,
                        "events": e.events,
                        "order": e.order.map(|o| format!("D{o}")),
                        "polyline": [world(scene, m, m.nodes[e.nodes[0] as usize]), world(scene, m, m.nodes[e.nodes[1] as usize])],
                        "faces": e.faces,
                    })
                })
                .collect();
            let faces: Vec<_> = m
                .faces
                .iter()
                .enumerate()
                .map(|(k, f)| {
                    let rings: Vec<Vec<_>> = m
                        .face_rings(k)
                        .into_iter()
                        .map(|r| r.into_iter().map(|p| world(scene, m, p)).collect())
                        .collect();
                    json!({
                        "outer": rings[0],
                        "holes": rings[1..],
                        "outer_edges": f.outer,
                        "hole_edges": f.holes,
                        "area": f.area,
                        "class": f.class,
                        "backprojection_type": f.backprojection_type,
                        "backprojection": f.structure.iter().map(|l| l.iter().map(|x| x.to_string()).collect::<Vec<_>>()).collect::<Vec<_>>(),
                    })
                })
                .collect();
            json!({
                "polygon": m.receiver.polygon,
                "name": scene.polygons()[m.receiver.polygon as usize].name,
                "normal": m.receiver.plane.normal.to_array(),
                "vertices": m.nodes.iter().map(|&p| world(scene, m, p)).collect::<Vec<_>>(),
                "singular_vertices": m.singular_vertices(),
                "edges": edges,
                "faces": faces,
            })
        })
        .collect();
    json!({
        "scene": scene.name(),
        "light": {"vertices": scene.light().vertices.iter().map(|&v| scene.to_world(v).to_array()).collect::<Vec<_>>(), "radiance": scene.light().radiance},
        "receivers": receivers,
    })
}
