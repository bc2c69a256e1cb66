//! Files describing a scene's discontinuity mesh: an SVG picture per receiver,
//! a glTF 2.0 binary (`.glb`) of the whole meshed scene with irradiance as
//! vertex colours, the mesh as JSON, and statistics (counts and timings split
//! like the paper's Table VIII).
//!
//! The files of an interpolant are in [`interpolant`].
//!
//! Every function returns the file's bytes; writing them (atomically) is the
//! caller's business.

pub mod interpolant;

use std::collections::BTreeMap;

use glam::DVec2;
use serde::Serialize;
use serde_json::json;

use crate::backprojection::{BackprojectionType, FaceClass};
use crate::events::{Event, EventCounts};
use crate::geometry::tolerance::{EXPORT_LIFT, TINY};
use crate::mesh::{MeshFace, ReceiverMesh, SceneMesh};
use crate::scene::Scene;

/// Fill colour of a face: dark umbra, pale light, penumbra by backprojection type.
fn face_colour(f: &MeshFace) -> &'static str {
    match (f.class, f.backprojection_type) {
        (FaceClass::Umbra, _) => "#3b3b4f",
        (FaceClass::Light, _) => "#fff6d5",
        (_, Some(BackprojectionType::SimpleConvex)) => "#a9d4f5",
        (_, Some(BackprojectionType::SimpleConcave)) => "#f5c28f",
        _ => "#d3a8e8",
    }
}

/// Stroke colour of an edge by the kind of its events (D0 over EEE over EV).
fn edge_colour(events: &[Event]) -> &'static str {
    let has = |k: &str| events.iter().any(|e| e.kind() == k);
    if has("D0") {
        "#000000"
    } else if has("EEE") {
        "#d62728"
    } else if has("EV") {
        "#1f60c4"
    } else if has("source-plane") {
        "#2ca02c"
    } else {
        "#777777"
    }
}

/// An SVG drawing of one receiver's mesh: faces filled by class (umbra,
/// light; penumbra by convex / concave / disconnected backprojection), edges
/// coloured by event type (EV blue, EEE red, D0 black, boundary grey).
///
/// ```
/// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
/// let mesh = penumbra::mesh::mesh_receiver(&scene, 0);
/// let svg = penumbra::export::receiver_svg(&scene, &mesh);
/// assert!(svg.starts_with("<svg"));
/// ```
pub fn receiver_svg(scene: &Scene, m: &ReceiverMesh) -> String {
    receiver_drawing(scene, m, &Overlay::default())
}

/// Segments (receiver frame) drawn over a receiver's faces, under its edges.
#[derive(Default)]
struct Overlay {
    /// Thin grey: the sides of the interpolant's triangles.
    triangle_sides: Vec<[DVec2; 2]>,
    /// Dashed green: the lines of structured sampling over the receiver.
    sampling_lines: Vec<[DVec2; 2]>,
    /// Solid green: those lines where they were inserted (light faces).
    inserted_lines: Vec<[DVec2; 2]>,
}

/// [`receiver_svg`] with the segments of `overlay`.
fn receiver_drawing(scene: &Scene, m: &ReceiverMesh, overlay: &Overlay) -> String {
    use svg::node::element::{Path, Rectangle, Title};
    use svg::Document;
    let lo = m
        .receiver
        .local
        .iter()
        .fold(DVec2::INFINITY, |a, &p| a.min(p));
    let hi = m
        .receiver
        .local
        .iter()
        .fold(DVec2::NEG_INFINITY, |a, &p| a.max(p));
    let size = (hi - lo).max(DVec2::splat(TINY));
    let scale = 1000.0 / size.max_element();
    // SVG's y axis points down: flip.
    let map = |p: DVec2| ((p.x - lo.x) * scale, (hi.y - p.y) * scale);
    let (w, h) = (size.x * scale, size.y * scale);
    let mut doc = Document::new()
        .set("viewBox", (-10.0, -10.0, w + 20.0, h + 20.0))
        .set("width", (w + 20.0).round())
        .set("height", (h + 20.0).round())
        .add(Title::new(format!(
            "{} {}: {} faces, {} edges",
            scene.name(),
            scene.polygon_label(m.receiver.polygon as usize),
            m.faces.len(),
            m.edges.len()
        )))
        .add(
            Rectangle::new()
                .set("x", -10)
                .set("y", -10)
                .set("width", w + 20.0)
                .set("height", h + 20.0)
                .set("fill", "white"),
        );
    for (k, f) in m.faces.iter().enumerate() {
        let mut d = String::new();
        for ring in &m.face_rings(k) {
            for (k, p) in ring.iter().enumerate() {
                let (x, y) = map(*p);
                d.push_str(&format!("{}{x:.3},{y:.3} ", if k == 0 { "M" } else { "L" }));
            }
            d.push_str("Z ");
        }
        doc = doc.add(
            Path::new()
                .set("d", d)
                .set("fill", face_colour(f))
                .set("fill-rule", "evenodd"),
        );
    }
    let styles: [(&[[DVec2; 2]], &str, f64, &str); 3] = [
        (&overlay.triangle_sides, "#8a8a8a", 0.4, "none"),
        (&overlay.sampling_lines, "#2ca02c", 0.8, "6 4"),
        (&overlay.inserted_lines, "#2ca02c", 1.6, "none"),
    ];
    for (segments, colour, width, dashes) in styles {
        for [a, b] in segments {
            doc = doc.add(
                svg_line(map(*a), map(*b))
                    .set("stroke", colour)
                    .set("stroke-width", width)
                    .set("stroke-dasharray", dashes),
            );
        }
    }
    for e in &m.edges {
        let [a, b] = e.nodes.map(|n| map(m.nodes[n as usize]));
        doc = doc.add(
            svg_line(a, b)
                .set("stroke", edge_colour(&e.events))
                .set("stroke-width", 1.2)
                .set("stroke-linecap", "round"),
        );
    }
    doc.to_string()
}

/// An SVG line between two drawing points (coordinates to 0.001).
fn svg_line((x1, y1): (f64, f64), (x2, y2): (f64, f64)) -> svg::node::element::Line {
    svg::node::element::Line::new()
        .set("x1", format!("{x1:.3}"))
        .set("y1", format!("{y1:.3}"))
        .set("x2", format!("{x2:.3}"))
        .set("y2", format!("{y2:.3}"))
}

/// Triangles of a face (ear clipping over its outer ring and holes), as local points.
fn triangulate(m: &ReceiverMesh, f: usize) -> Vec<[DVec2; 3]> {
    crate::interpolation::triangulation::ear_clipping(m, f)
        .iter()
        .map(|t| t.nodes.map(|n| m.nodes[n as usize]))
        .collect()
}

/// A glTF 2.0 binary of every receiver's mesh faces (triangulated), coloured
/// by exact irradiance at each vertex evaluated from its face's backprojection
/// (vertices are not shared between faces, so discontinuities stay sharp).
/// Colours are linear `reflectance * E / pi` scaled so that the 98th percentile
/// is 0.85; the material is unlit (`KHR_materials_unlit`).
///
/// Positions are stored in the scene's local frame (single precision keeps
/// them accurate there) and the node carries [`Scene::origin`] as its
/// translation, so a viewer places the mesh at its world position.
///
/// We write the small GLB container ourselves (header, JSON chunk, binary
/// chunk) with `serde_json`: no writer crate adds anything for one mesh.
pub fn scene_glb(scene: &Scene, mesh: &SceneMesh) -> Vec<u8> {
    let (positions, radiance) = shaded_triangles(scene, mesh);
    shaded_glb(scene, "discontinuity mesh", &positions, &radiance)
}

/// A glTF binary of unlit triangles (three vertices each, local frame)
/// coloured by the radiance at each vertex, auto-exposed as [`scene_glb`] says.
fn shaded_glb(scene: &Scene, name: &str, positions: &[[f32; 3]], radiance: &[[f64; 3]]) -> Vec<u8> {
    let peaks: Vec<f64> = radiance
        .iter()
        .map(|c| c.iter().copied().fold(0.0, f64::max))
        .collect();
    let exposure = crate::render::auto_exposure(peaks, 1.0);
    let colours: Vec<[f32; 3]> = radiance
        .iter()
        .map(|c| c.map(|x| (x * exposure).min(1.0) as f32))
        .collect();
    let mut bin: Vec<u8> = Vec::with_capacity(positions.len() * 24);
    for x in positions.iter().chain(&colours).flatten() {
        bin.extend_from_slice(&x.to_le_bytes());
    }
    let colour_offset = positions.len() * 12;
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for p in positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let n = positions.len();
    if n == 0 {
        // glTF forbids empty accessors and buffers: a scene without a mesh.
        let doc = json!({"asset": {"version": "2.0", "generator": "penumbra"}, "scene": 0,
                         "scenes": [{"nodes": [], "name": scene.name()}]});
        return glb_container(
            &serde_json::to_vec(&doc).expect("JSON of plain values"),
            &[],
        );
    }
    let mut node = json!({"mesh": 0, "name": name});
    if scene.origin() != glam::DVec3::ZERO {
        node["translation"] = json!(scene.origin().to_array());
    }
    let doc = json!({
        "asset": {"version": "2.0", "generator": "penumbra"},
        "extensionsUsed": ["KHR_materials_unlit"],
        "scene": 0,
        "scenes": [{"nodes": [0], "name": scene.name()}],
        "nodes": [node],
        "materials": [{"name": "irradiance", "doubleSided": true,
                       "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0},
                       "extensions": {"KHR_materials_unlit": {}}}],
        "meshes": [{"name": scene.name(), "primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "material": 0, "mode": 4}]}],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": colour_offset, "target": 34962},
            {"buffer": 0, "byteOffset": colour_offset, "byteLength": bin.len() - colour_offset, "target": 34962}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": lo, "max": hi},
            {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"}
        ]
    });
    glb_container(
        &serde_json::to_vec(&doc).expect("JSON of plain values"),
        &bin,
    )
}

/// Every face's triangles as vertex positions (single precision, in the
/// scene's local frame) with the outgoing radiance `rho E / pi` at each.
fn shaded_triangles(scene: &Scene, mesh: &SceneMesh) -> (Vec<[f32; 3]>, Vec<[f64; 3]>) {
    let mut positions: Vec<[f32; 3]> = Vec::new();
    let mut radiance: Vec<[f64; 3]> = Vec::new();
    for m in &mesh.receivers {
        let rho = scene.polygons()[m.receiver.polygon as usize].reflectance;
        // Lift the drawing off the surface a hair towards the light, so the
        // receiver's two sides do not fight in a viewer.
        let lift = m.receiver.plane.normal * (EXPORT_LIFT * scene.tolerance().diameter);
        for f in 0..m.faces.len() {
            for p in triangulate(m, f).into_iter().flatten() {
                let e = m.face_irradiance::<f64>(scene, f, p).max(0.0);
                let w = m.receiver.frame.to_world(p) + lift;
                positions.push([w.x as f32, w.y as f32, w.z as f32]);
                let k = std::f64::consts::FRAC_1_PI * e;
                radiance.push([rho[0] * k, rho[1] * k, rho[2] * k]);
            }
        }
    }
    (positions, radiance)
}

/// The GLB container: 12-byte header, then a JSON and (if not empty) a BIN
/// chunk, each padded to 4 bytes.
fn glb_container(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |len: usize| (4 - len % 4) % 4;
    let (jpad, bpad) = (pad(json.len()), pad(bin.len()));
    let bin_chunk = if bin.is_empty() {
        0
    } else {
        8 + bin.len() + bpad
    };
    let total = 12 + 8 + json.len() + jpad + bin_chunk;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&((json.len() + jpad) as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(json);
    out.extend(std::iter::repeat_n(b' ', jpad));
    if !bin.is_empty() {
        out.extend_from_slice(&((bin.len() + bpad) as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(bin);
        out.extend(std::iter::repeat_n(0u8, bpad));
    }
    out
}

/// World position of a point of a receiver's frame.
fn world(scene: &Scene, m: &ReceiverMesh, p: DVec2) -> [f64; 3] {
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
