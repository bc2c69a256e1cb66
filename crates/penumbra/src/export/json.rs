//! The mesh as JSON: per receiver its vertices, edges and faces with their
//! events, discontinuity orders and backprojection labels (Sec. II-B), in
//! world coordinates.
//!
//! The document is serialized straight from the mesh, a receiver and a face
//! at a time ([`write_mesh_json`]): on a large scene a tree of JSON values
//! would hold several times the mesh's own memory. Every object lists its
//! keys in alphabetical order, as a `serde_json::Value` would.

use glam::DVec2;
use serde::ser::{Serialize, SerializeStruct, Serializer};

use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::scene::Scene;

/// World position of a point of a receiver's frame.
pub(super) fn world(scene: &Scene, m: &ReceiverMesh, p: DVec2) -> [f64; 3] {
    scene.to_world(m.receiver.frame.to_world(p)).to_array()
}

/// The whole mesh as a JSON value: per receiver its vertices, edges
/// (events, discontinuity order, polyline, faces on each side) and faces
/// (boundary, class, backprojection type and labels). Positions are world
/// coordinates. Large meshes are better written with [`write_mesh_json`].
///
/// ```
/// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
/// let m = penumbra::mesh::mesh_scene(&scene);
/// let json = penumbra::export::mesh_json(&scene, &m);
/// assert_eq!(json["receivers"].as_array().unwrap().len(), scene.polygons().len());
/// ```
pub fn mesh_json(scene: &Scene, mesh: &SceneMesh) -> serde_json::Value {
    serde_json::to_value(MeshDocument { scene, mesh }).expect("a mesh is valid JSON")
}

/// Writes the document of [`mesh_json`] to `w` as it is serialized, without
/// building it in memory (the same bytes as `serde_json::to_writer` of
/// [`mesh_json`]'s value).
///
/// ```
/// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
/// let m = penumbra::mesh::mesh_scene(&scene);
/// let mut bytes = Vec::new();
/// penumbra::export::write_mesh_json(&scene, &m, &mut bytes).unwrap();
/// assert_eq!(bytes, serde_json::to_vec(&penumbra::export::mesh_json(&scene, &m)).unwrap());
/// ```
pub fn write_mesh_json(
    scene: &Scene,
    mesh: &SceneMesh,
    w: impl std::io::Write,
) -> serde_json::Result<()> {
    serde_json::to_writer(w, &MeshDocument { scene, mesh })
}

/// The document: the light, the receivers, the scene's name.
struct MeshDocument<'a> {
    scene: &'a Scene,
    mesh: &'a SceneMesh,
}

impl Serialize for MeshDocument<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let scene = self.scene;
        let light = scene.light();
        let vertices: Vec<[f64; 3]> = light
            .vertices
            .iter()
            .map(|&v| scene.to_world(v).to_array())
            .collect();
        let receivers = Seq(|| {
            self.mesh
                .receivers
                .iter()
                .map(move |m| ReceiverDocument { scene, m })
        });
        let mut doc = s.serialize_struct("mesh", 3)?;
        doc.serialize_field(
            "light",
            &LightDocument {
                radiance: light.radiance,
                vertices,
            },
        )?;
        doc.serialize_field("receivers", &receivers)?;
        doc.serialize_field("scene", scene.name())?;
        doc.end()
    }
}

#[derive(serde::Serialize)]
struct LightDocument {
    radiance: f64,
    vertices: Vec<[f64; 3]>,
}

/// A sequence serialized from a fresh iterator, item by item.
struct Seq<F>(F);

impl<F, I> Serialize for Seq<F>
where
    F: Fn() -> I,
    I: Iterator,
    I::Item: Serialize,
{
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq((self.0)())
    }
}

/// One receiver: its edges, faces, name, normal, polygon, singular
/// vertices and vertices.
struct ReceiverDocument<'a> {
    scene: &'a Scene,
    m: &'a ReceiverMesh,
}

impl Serialize for ReceiverDocument<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (scene, m) = (self.scene, self.m);
        let at = |n: u32| world(scene, m, m.nodes[n as usize]);
        let edges = Seq(|| {
            m.edges.iter().map(move |e| EdgeDocument {
                // Through values, for their keys in order.
                events: e.events.iter().map(|v| serde_json::json!(v)).collect(),
                faces: e.faces,
                nodes: e.nodes,
                order: e.order.map(|o| format!("D{o}")),
                polyline: e.nodes.map(at),
            })
        });
        let faces = Seq(|| (0..m.faces.len()).map(move |k| FaceDocument { scene, m, k }));
        let vertices = Seq(|| m.nodes.iter().map(move |&p| world(scene, m, p)));
        let polygon = m.receiver.polygon;
        let mut r = s.serialize_struct("receiver", 7)?;
        r.serialize_field("edges", &edges)?;
        r.serialize_field("faces", &faces)?;
        r.serialize_field("name", &scene.polygons()[polygon as usize].name)?;
        r.serialize_field("normal", &m.receiver.plane.normal.to_array())?;
        r.serialize_field("polygon", &polygon)?;
        r.serialize_field("singular_vertices", &m.singular_vertices())?;
        r.serialize_field("vertices", &vertices)?;
        r.end()
    }
}

#[derive(serde::Serialize)]
struct EdgeDocument {
    events: Vec<serde_json::Value>,
    faces: [Option<u32>; 2],
    nodes: [u32; 2],
    order: Option<String>,
    polyline: [[f64; 3]; 2],
}

/// Face `k` of a receiver: area, labels, class, boundary (points and edges).
struct FaceDocument<'a> {
    scene: &'a Scene,
    m: &'a ReceiverMesh,
    k: usize,
}

impl Serialize for FaceDocument<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (scene, m) = (self.scene, self.m);
        let f = &m.faces[self.k];
        let rings: Vec<Vec<[f64; 3]>> = m
            .face_rings(self.k)
            .into_iter()
            .map(|r| r.into_iter().map(|p| world(scene, m, p)).collect())
            .collect();
        let labels = Seq(|| {
            f.structure
                .iter()
                .map(|l| Seq(move || l.iter().map(|x| x.to_string())))
        });
        let mut d = s.serialize_struct("face", 8)?;
        d.serialize_field("area", &f.area)?;
        d.serialize_field("backprojection", &labels)?;
        d.serialize_field("backprojection_type", &f.backprojection_type)?;
        d.serialize_field("class", &f.class)?;
        d.serialize_field("hole_edges", &f.holes)?;
        d.serialize_field("holes", &rings[1..])?;
        d.serialize_field("outer", &rings[0])?;
        d.serialize_field("outer_edges", &f.outer)?;
        d.end()
    }
}
