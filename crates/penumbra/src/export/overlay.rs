//! Files of the meshes of a scene with several lights: a drawing and the JSON
//! of every overlay, and a glTF binary of them all ([`crate::mesh::Overlay`];
//! `docs/ARCHITECTURE.md`, *Several lights*).

use glam::DVec2;
use serde_json::json;

use super::drawing::{Drawing, Item, Rgb, Stroke, TEXT_LINE};
use super::{edge_colour, Viewport, LEGEND_SIZE};
use crate::events::Event;
use crate::geometry::tolerance::{EXPORT_LIFT, TINY};
use crate::mesh::{LightsMesh, Overlay};
use crate::scene::Scene;

/// The events of the light-mesh edges an overlay edge lies on.
fn edge_events(meshes: &LightsMesh, o: &Overlay, e: usize) -> Vec<Event> {
    o.edges[e]
        .sources
        .iter()
        .filter_map(|&(k, edge)| {
            let m = meshes.side_mesh(k, o.polygon, o.receiver.plane.normal)?;
            Some(m.edges[edge as usize].events.clone())
        })
        .flatten()
        .collect()
}

/// The file stem of an overlay: `receiver-0012`, `-back` for the side
/// facing away from the first light's centroid.
pub fn overlay_name(meshes: &LightsMesh, o: &Overlay) -> String {
    let front = &meshes.lights[0].receivers[o.polygon as usize].receiver;
    let back = front.plane.normal.dot(o.receiver.plane.normal) < 0.0;
    format!(
        "receiver-{:04}{}",
        o.polygon,
        if back { "-back" } else { "" }
    )
}

/// A drawing of an overlay: faces in grey by total irradiance at their
/// samples (white at the overlay's largest), edges coloured by event type as
/// in the single-light drawings (EV blue, EEE red, D0 black, boundary grey),
/// and the edges only a cut of a non-convex emitter causes dashed grey.
///
/// ```
/// use penumbra::{export, mesh, scene::{builtin, Scene}};
/// let mut desc = builtin::description("simple-desk", 0).unwrap();
/// desc.lights.extend(builtin::description("simple-desk", 4).unwrap().lights);
/// let scene = Scene::build(desc, "two lights").unwrap();
/// let m = mesh::mesh_lights(&scene, &|| {});
/// let floor = &m.receiver_overlays(&scene, 0)[0];
/// let svg = export::overlay::overlay_drawing(&scene, &m, floor).svg();
/// assert_eq!(svg.matches("class=\"face\"").count(), floor.faces.len());
/// ```
pub fn overlay_drawing(scene: &Scene, meshes: &LightsMesh, o: &Overlay) -> Drawing {
    let vp = Viewport::around(&o.receiver.local);
    let (w, h) = (vp.w, vp.h);
    let artefacts = o.edges.iter().filter(|e| e.artefact).count();
    let legend = [
        format!(
            "overlay of {} lights: {} faces, {} edges",
            o.lights.len(),
            o.faces.len(),
            o.edges.len()
        ),
        format!("{artefacts} edges only from cuts of non-convex emitters (dashed grey)"),
    ];
    let mut d = Drawing::new(
        [
            -10.0,
            -10.0,
            w + 20.0,
            h + 20.0 + 8.0 + TEXT_LINE * legend.len() as f64,
        ],
        format!(
            "{} {}: overlay of {} lights",
            scene.name(),
            scene.polygon_label(o.polygon as usize),
            o.lights.len()
        ),
    );
    let values: Vec<f64> = (0..o.faces.len())
        .map(|f| o.sample_irradiance(scene, meshes, f))
        .collect();
    let top = values.iter().copied().fold(TINY, f64::max);
    for (face, value) in o.faces.iter().zip(&values) {
        let g = (40.0 + 215.0 * (value / top).clamp(0.0, 1.0)) as u8;
        d.items.push(Item::Fill {
            class: "face",
            rings: face
                .rings
                .iter()
                .map(|r| r.iter().map(|&n| vp.map(o.nodes[n as usize])).collect())
                .collect(),
            colour: Rgb([g, g, g]),
        });
    }
    overlay_edges(&mut d, meshes, o, &vp);
    for (k, line) in legend.iter().enumerate() {
        d.items.push(Item::Text {
            at: [4.0, h + 16.0 + TEXT_LINE * k as f64],
            size: LEGEND_SIZE,
            text: line.clone(),
        });
    }
    d
}

/// An overlay's edges: coloured by the events of the light meshes' edges
/// they lie on, dashed grey where they only come from cutting an emitter.
fn overlay_edges(d: &mut Drawing, meshes: &LightsMesh, o: &Overlay, vp: &Viewport) {
    for (k, e) in o.edges.iter().enumerate() {
        let [a, b] = e.nodes.map(|n| vp.map(o.nodes[n as usize]));
        let (class, stroke) = if e.artefact {
            (
                "artefact-edge",
                Stroke::dashed(Rgb([0x9a, 0x9a, 0x9a]), 1.0, [4.0, 3.0]),
            )
        } else {
            (
                "edge",
                Stroke::solid(edge_colour(&edge_events(meshes, o, k)), 1.2),
            )
        };
        d.items.push(Item::Line {
            class,
            from: a,
            to: b,
            stroke,
        });
    }
}

/// The overlays as JSON (world coordinates): per overlay its receiver,
/// side, lights and nodes; edges with their faces, order, artefact flag and
/// the light-mesh edges they lie on; faces with their rings (node ids),
/// area, total irradiance at their sample and, per light, the face of that
/// light's mesh.
pub fn overlays_json(
    scene: &Scene,
    meshes: &LightsMesh,
    overlays: &[Overlay],
) -> serde_json::Value {
    let items: Vec<serde_json::Value> = overlays
        .iter()
        .map(|o| {
            let world = |p: DVec2| scene.to_world(o.to_world(p)).to_array();
            json!({
                "polygon": o.polygon,
                "name": overlay_name(meshes, o),
                "normal": o.receiver.plane.normal.to_array(),
                "lights": o.lights,
                "vertices": o.nodes.iter().map(|&p| world(p)).collect::<Vec<_>>(),
                "edges": o.edges.iter().map(|e| json!({
                    "nodes": e.nodes,
                    "faces": e.faces,
                    "order": e.order.map(|x| format!("D{x}")),
                    "artefact": e.artefact,
                    "light_edges": e.sources,
                })).collect::<Vec<_>>(),
                "faces": o.faces.iter().enumerate().map(|(f, face)| json!({
                    "rings": face.rings,
                    "area": face.area,
                    "sample": world(face.sample),
                    "irradiance": o.sample_irradiance(scene, meshes, f),
                    "light_faces": face.light_faces,
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "scene": scene.name(),
        "lights": scene.lights().iter().map(|l| json!({
            "emitter": l.emitter,
            "vertices": l.vertices.iter().map(|&v| scene.to_world(v).to_array()).collect::<Vec<_>>(),
            "radiance": l.radiance,
            "split_edges": l.split_edges,
        })).collect::<Vec<_>>(),
        "overlays": items,
    })
}

/// A glTF 2.0 binary of every overlay's faces (ear-clipped), coloured by the
/// total irradiance from every light at each vertex, evaluated from the
/// face's per-light backprojections (vertices are not shared between faces,
/// so discontinuities stay sharp), as [`super::scene_glb`] does for one light.
///
/// ```
/// use penumbra::{export, mesh, scene::{builtin, Scene}};
/// let mut desc = builtin::description("cornell-box", 0).unwrap();
/// desc.lights.push(desc.lights[0].clone());
/// let scene = Scene::build(desc, "twice").unwrap();
/// let m = mesh::mesh_lights(&scene, &|| {});
/// let glb = export::overlay::overlays_glb(&scene, &m, &m.overlays(&scene));
/// assert_eq!(&glb[..4], b"glTF");
/// ```
pub fn overlays_glb(scene: &Scene, meshes: &LightsMesh, overlays: &[Overlay]) -> Vec<u8> {
    let mut positions: Vec<[f32; 3]> = Vec::new();
    let mut radiance: Vec<[f64; 3]> = Vec::new();
    for o in overlays {
        let rho = scene.polygons()[o.polygon as usize].reflectance;
        // Off the surface a hair towards the side's lights, so that a
        // receiver's two sides do not fight in a viewer.
        let lift = o.receiver.plane.normal * (EXPORT_LIFT * scene.tolerance().diameter);
        for (f, face) in o.faces.iter().enumerate() {
            let rings: Vec<Vec<DVec2>> = face
                .rings
                .iter()
                .map(|r| r.iter().map(|&n| o.nodes[n as usize]).collect())
                .collect();
            for p in ear_clipped(&rings) {
                let e = o.face_irradiance(scene, meshes, f, p).max(0.0);
                let w = o.to_world(p) + lift;
                positions.push([w.x as f32, w.y as f32, w.z as f32]);
                let k = std::f64::consts::FRAC_1_PI * e;
                radiance.push([rho[0] * k, rho[1] * k, rho[2] * k]);
            }
        }
    }
    super::shaded_glb(
        scene,
        "overlay of the lights' meshes",
        &positions,
        &radiance,
    )
}

/// The triangle corners of an ear clipping of a face's rings (outer first,
/// then holes).
fn ear_clipped(rings: &[Vec<DVec2>]) -> Vec<DVec2> {
    let mut points: Vec<[f64; 2]> = Vec::new();
    let mut holes = Vec::new();
    for (k, r) in rings.iter().enumerate() {
        if k > 0 {
            holes.push(points.len());
        }
        points.extend(r.iter().map(|p| [p.x, p.y]));
    }
    let mut indices: Vec<usize> = Vec::new();
    earcut::Earcut::new().earcut(points.iter().copied(), &holes, &mut indices);
    indices
        .iter()
        .map(|&i| DVec2::new(points[i][0], points[i][1]))
        .collect()
}
