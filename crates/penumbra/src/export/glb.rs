//! The glTF 2.0 binary (`.glb`) of a meshed scene: every face triangulated,
//! coloured by its exact irradiance at each vertex from its backprojection
//! (Sec. II-B), so that discontinuities stay sharp.

use serde_json::json;

use crate::geometry::tolerance::EXPORT_LIFT;
use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::scene::Scene;
use glam::DVec2;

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
pub(crate) fn shaded_glb(
    scene: &Scene,
    name: &str,
    positions: &[[f32; 3]],
    radiance: &[[f64; 3]],
) -> Vec<u8> {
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
