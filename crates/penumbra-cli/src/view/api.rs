//! The viewer's JSON API: what each endpoint answers, computed from one
//! [`Snapshot`] (a scene lit by one light, and its discontinuity mesh).
//!
//! Every answer is a JSON value; every refusal an [`ApiError`] with an HTTP
//! status and a message saying what is wrong. The endpoints and their JSON
//! shapes are listed in the README (*Viewer*). Positions are world
//! coordinates throughout.

use std::sync::Arc;

use glam::{DVec2, DVec3};
use penumbra::backprojection::{Instance, Label, Query, QueryError};
use penumbra::events::Event;
use penumbra::interpolation::triangulation::ear_clipping;
use penumbra::interpolation::{self, Interpolant, Options, ReceiverInterpolant};
use penumbra::mesh::{ReceiverMesh, SceneMesh};
use penumbra::scene::{builtin, Light, Scene, SceneDescription};
use penumbra::{export, irradiance, plot};
use serde::Deserialize;
use serde_json::{json, Value};

use crate::describe::describe_instance;
use crate::scene_arg::SceneSource;

/// A refused request: its HTTP status and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct ApiError {
    /// HTTP status (4xx for the client's mistakes, 5xx for ours).
    pub status: u16,
    /// One line saying what is wrong and, where it helps, what to send instead.
    pub message: String,
}

impl ApiError {
    /// A malformed or impossible request (HTTP 400).
    pub fn bad(message: impl Into<String>) -> ApiError {
        ApiError {
            status: 400,
            message: message.into(),
        }
    }
}

/// A scene lit by one light and its mesh: what the API answers from. The
/// server replaces it whole when the light moves, so a request never sees a
/// mesh of one light with the scene of another.
pub struct Snapshot {
    /// The scene, lit by one convex light.
    pub scene: Scene,
    /// Its discontinuity mesh.
    pub mesh: SceneMesh,
    /// Counts the meshes built by this server (0 for the first).
    pub generation: u64,
    /// The built-in light position it is lit from, if it is.
    pub light_position: Option<usize>,
    /// How many built-in light positions the scene offers (`None`: a file).
    pub light_positions: Option<usize>,
    /// `GET /api/mesh`, built once and shared by every answer (Big Scene's
    /// is megabytes).
    pub mesh_body: Arc<[u8]>,
}

impl Snapshot {
    /// The snapshot of a meshed scene, with its mesh's JSON built.
    pub fn new(
        scene: Scene,
        mesh: SceneMesh,
        generation: u64,
        light_position: Option<usize>,
        light_positions: Option<usize>,
    ) -> Snapshot {
        // The paper's combined interpolant (quadratic elements with structured
        // sampling, Table III), for the page's second colouring.
        let (interpolant, _) = interpolation::build(&scene, &mesh, &Options::default());
        let mesh_body =
            serde_json::to_vec(&mesh_json(&scene, &mesh, Some(&interpolant), generation))
                .expect("JSON of plain values")
                .into();
        Snapshot {
            scene,
            mesh,
            generation,
            light_position,
            light_positions,
            mesh_body,
        }
    }
}

fn world(scene: &Scene, p: DVec3) -> [f64; 3] {
    scene.to_world(p).to_array()
}

/// `GET /api/scene`: every polygon, the light, the views and the light
/// positions a built-in scene offers.
pub fn scene_json(s: &Snapshot) -> Value {
    let scene = &s.scene;
    let polygons: Vec<Value> = scene
        .polygons()
        .iter()
        .enumerate()
        .map(|(id, p)| {
            json!({
                "id": id,
                "name": scene.polygon_label(id),
                "vertices": p.vertices.iter().map(|&v| world(scene, v)).collect::<Vec<_>>(),
                "normal": scene.geometry(id).plane.normal.to_array(),
                "reflectance": p.reflectance,
            })
        })
        .collect();
    let light = scene.light();
    let views: Vec<Value> = scene
        .views()
        .iter()
        .map(|v| {
            json!({"name": v.name, "eye": world(scene, v.eye), "target": world(scene, v.target),
                   "up": v.up.to_array(), "fov_y_deg": v.fov_y_deg})
        })
        .collect();
    json!({
        "name": scene.name(),
        "generation": s.generation,
        "diameter": scene.tolerance().diameter,
        "polygons": polygons,
        "light": {
            "vertices": light.vertices.iter().map(|&v| world(scene, v)).collect::<Vec<_>>(),
            "radiance": light.radiance,
            "normal": light.plane.normal.to_array(),
            "centroid": world(scene, light.centroid),
        },
        "light_position": s.light_position,
        "light_positions": s.light_positions,
        "views": views,
    })
}

/// The family an edge is drawn in, as in the mesh's SVGs
/// ([`export::edge_kind`]); `other` for the receiver's boundary and the
/// light's plane.
fn edge_family(events: &[Event]) -> &'static str {
    match export::edge_kind(events) {
        k @ ("D0" | "EEE" | "EV") => k,
        _ => "other",
    }
}

/// `GET /api/mesh`: per receiver its faces as indexed triangles (flat world
/// positions; at every vertex the exact irradiance from its face's own
/// backprojection and the interpolant's value; the face of each triangle),
/// each face's class, backprojection type and outline, and the edges as
/// flat segment lists per family. Each face is cut into triangles no longer
/// than [`SAMPLE_SPACING`] so that the picture follows the irradiance inside
/// it; vertices are not shared between faces, so discontinuities stay
/// sharp; the triangles wind counter-clockwise seen from the light's side.
pub fn mesh_json(
    scene: &Scene,
    mesh: &SceneMesh,
    interpolant: Option<&Interpolant>,
    generation: u64,
) -> Value {
    let mut peak: f64 = 0.0;
    let receivers: Vec<Value> = mesh
        .receivers
        .iter()
        .filter(|m| !m.faces.is_empty())
        .map(|m| {
            let i = interpolant.map(|i| &i.receivers[m.receiver.polygon as usize]);
            let r = receiver_json(scene, m, i);
            peak = peak.max(r.1);
            r.0
        })
        .collect();
    json!({
        "generation": generation,
        "irradiance_max": peak,
        "receivers": receivers,
        "failures": mesh.failures.iter().map(|f| f.to_string()).collect::<Vec<_>>(),
    })
}

/// How far (share of the scene's diameter) the drawn mesh floats above its
/// polygon: enough for a 24-bit depth buffer at the default camera distance.
const VIEW_LIFT: f64 = 1e-4;

/// Longest side (share of the scene's diameter) of the triangles drawn:
/// colours are interpolated linearly between their vertices, so this is how
/// finely the exact irradiance is sampled for the picture.
const SAMPLE_SPACING: f64 = 1.0 / 120.0;
/// Most pieces a face triangle's side is cut into for drawing.
const MAX_SPLIT: usize = 24;

/// One receiver's part of [`mesh_json`], with its largest irradiance.
fn receiver_json(
    scene: &Scene,
    m: &ReceiverMesh,
    interpolant: Option<&ReceiverInterpolant>,
) -> (Value, f64) {
    // Lift the drawing off the polygon a hair towards the light, so the mesh
    // and the polygon under it do not fight in the depth buffer.
    let normal = m.receiver.plane.normal;
    // Edges and outlines sit a little higher than the faces they bound.
    let lift = normal * (VIEW_LIFT * scene.tolerance().diameter);
    let at = |p: DVec2| scene.to_world(m.receiver.frame.to_world(p) + lift);
    let above = |p: DVec2| scene.to_world(m.receiver.frame.to_world(p) + 2.0 * lift);
    let spacing = SAMPLE_SPACING * scene.tolerance().diameter;
    let mut d = Drawn::default();
    let mut faces = Vec::with_capacity(m.faces.len());
    for (f, face) in m.faces.iter().enumerate() {
        for t in ear_clipping(m, f) {
            let mut corners = t.nodes.map(|n| m.nodes[n as usize]);
            let [a, b, c] = corners.map(|p| m.receiver.frame.to_world(p));
            let twice_area = (b - a).cross(c - a).dot(normal);
            let longest = (b - a).length().max((c - b).length()).max((a - c).length());
            if twice_area.abs() <= 1e-12 * longest * longest {
                // An ear of collinear boundary nodes: it draws nothing.
                continue;
            }
            if twice_area < 0.0 {
                corners.swap(1, 2);
            }
            let first = d.values.len() as u32;
            for p in grid_points(corners, spacing, &mut d.triangles, first) {
                let e = m.face_irradiance::<f64>(scene, f, p).max(0.0);
                d.peak = d.peak.max(e);
                d.positions.extend(at(p).to_array().map(|x| x as f32));
                d.values.push(e as f32);
                let i = interpolant.and_then(|i| i.value(p)).unwrap_or(e);
                d.interpolated.push(i as f32);
            }
            d.triangle_face.resize(d.triangles.len() / 3, f as u32);
        }
        let outline: Vec<f32> = m.face_rings(f)[0]
            .iter()
            .flat_map(|&p| above(p).to_array().map(|x| x as f32))
            .collect();
        faces.push(json!({
            "class": face.class,
            "backprojection_type": face.backprojection_type,
            "area": face.area,
            "outline": outline,
        }));
    }
    let families = ["EV", "EEE", "D0", "other"];
    let mut segments: [Vec<f32>; 4] = Default::default();
    for e in &m.edges {
        let family = edge_family(&e.events);
        let list = &mut segments[families.iter().position(|&f| f == family).unwrap_or(3)];
        for n in e.nodes {
            list.extend(above(m.nodes[n as usize]).to_array().map(|x| x as f32));
        }
    }
    let edges: serde_json::Map<String, Value> = families
        .iter()
        .zip(segments)
        .map(|(f, list)| (f.to_string(), json!(list)))
        .collect();
    let v = json!({
        "polygon": m.receiver.polygon,
        "name": scene.polygon_label(m.receiver.polygon as usize),
        "normal": normal.to_array(),
        "vertices": d.positions,
        "irradiance": d.values,
        "interpolant": d.interpolated,
        "triangles": d.triangles,
        "triangle_face": d.triangle_face,
        "faces": faces,
        "edges": edges,
    });
    (v, d.peak)
}

/// One receiver's drawn triangles, as [`mesh_json`] lists them.
#[derive(Default)]
struct Drawn {
    /// Flat world positions of the vertices.
    positions: Vec<f32>,
    /// Exact irradiance at each vertex.
    values: Vec<f32>,
    /// The interpolant's value at each vertex.
    interpolated: Vec<f32>,
    /// Vertex indices, three per triangle.
    triangles: Vec<u32>,
    /// The mesh face of each triangle.
    triangle_face: Vec<u32>,
    /// The largest exact irradiance.
    peak: f64,
}

/// The points of a regular grid on triangle `corners` fine enough that no
/// side of its small triangles is longer than `spacing` (at most
/// [`MAX_SPLIT`] per side), with the small triangles (indices from `first`)
/// appended to `triangles`, wound as the corners are.
fn grid_points(
    corners: [DVec2; 3],
    spacing: f64,
    triangles: &mut Vec<u32>,
    first: u32,
) -> Vec<DVec2> {
    let [a, b, c] = corners;
    let longest = a.distance(b).max(b.distance(c)).max(c.distance(a));
    let n = ((longest / spacing).ceil() as usize).clamp(1, MAX_SPLIT);
    // Row i holds n + 1 - i points: (i, j) for j in 0..=n - i.
    let index =
        |i: usize, j: usize| first + (i * (n + 1) - i * (i.saturating_sub(1)) / 2 + j) as u32;
    let mut points = Vec::with_capacity((n + 1) * (n + 2) / 2);
    for i in 0..=n {
        for j in 0..=n - i {
            points.push(a + (b - a) * (i as f64 / n as f64) + (c - a) * (j as f64 / n as f64));
        }
    }
    for i in 0..n {
        for j in 0..n - i {
            triangles.extend([index(i, j), index(i + 1, j), index(i, j + 1)]);
            if i + j + 1 < n {
                triangles.extend([index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)]);
            }
        }
    }
    points
}

/// Parse a request body as `T`, naming the endpoint on error.
fn body<'a, T: Deserialize<'a>>(endpoint: &str, bytes: &'a [u8]) -> Result<T, ApiError> {
    serde_json::from_slice(bytes)
        .map_err(|e| ApiError::bad(format!("{endpoint}: malformed request body: {e}")))
}

fn finite(what: &str, v: [f64; 3]) -> Result<DVec3, ApiError> {
    let v = DVec3::from(v);
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ApiError::bad(format!(
            "{what} {v} has a NaN or infinite coordinate"
        )))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointRequest {
    point: [f64; 3],
    /// The polygon the point was picked on: the point is first projected
    /// onto its plane (a pick on the drawn mesh is a hair above it).
    receiver: Option<usize>,
}

/// `POST /api/point` `{"point": [x,y,z], "receiver": id?}`: irradiance, form
/// factor, gradient, face class, backprojection (loops with labels) and the
/// scene features behind every label, at a point of a polygon; the same
/// numbers as `penumbra irradiance --at` (exact method) at the point it
/// answers with.
pub fn point(s: &Snapshot, bytes: &[u8]) -> Result<Value, ApiError> {
    let req: PointRequest = body("/api/point", bytes)?;
    let scene = &s.scene;
    let local = onto(
        scene,
        req.receiver,
        scene.to_local(finite("point", req.point)?),
    )?;
    let q = Query::on_scene(scene, local).map_err(|e| match e {
        QueryError::NotOnSurface { x, y, z, hint, .. } => ApiError::bad(format!(
            "point ({x}, {y}, {z}) lies on no polygon{hint}; pick a point on a polygon"
        )),
        e => ApiError::bad(e.to_string()),
    })?;
    let total = irradiance::total_at_point(scene, &q);
    let mut v = json!({
        "point": world(scene, q.point),
        "normal": q.normal.to_array(),
        "receiver": q.receiver,
        "receiver_name": q.receiver.map(|r| scene.polygon_label(r as usize)),
        "irradiance": total.irradiance,
        "form_factor": irradiance::form_factor(total.irradiance, scene.light().radiance),
        "gradient": total.gradient.to_array(),
        "face": s.mesh.lit_receiver(&q).and_then(|(m, p)| m.locate(p)),
    });
    if let Some(light) = total.per_light.first() {
        describe_instance(scene, &light.instance, &mut v);
        v["generators"] = generators(scene, &light.instance).into();
    }
    Ok(v)
}

/// A local point projected onto the plane of polygon `receiver`, if one is
/// named (a pick on the drawn mesh lies a hair above its polygon).
fn onto(scene: &Scene, receiver: Option<usize>, p: DVec3) -> Result<DVec3, ApiError> {
    let Some(id) = receiver else { return Ok(p) };
    if id >= scene.polygons().len() {
        return Err(ApiError::bad(format!(
            "receiver {id} does not exist: the scene has polygons 0..{}",
            scene.polygons().len() - 1
        )));
    }
    let plane = &scene.geometry(id).plane;
    let d = plane.signed_distance(p);
    // A pick on the drawing lies VIEW_LIFT above its polygon, an edge twice that.
    let reach = 4.0 * VIEW_LIFT * scene.tolerance().diameter;
    if d.abs() > reach {
        return Err(ApiError::bad(format!(
            "point {} is {:.3e} from the plane of receiver {id}; pick a point on it (within {reach:.1e})",
            scene.to_world(p),
            d.abs()
        )));
    }
    Ok(p - plane.normal * d)
}

/// The scene features behind the labels of an instance, once each: the
/// vertex of a `V`, the edges of `SE`, `EE`, `X` and `FE`, the polygons of
/// `ST`, `FE` and `FF` (source vertices `S` are the light's own).
fn generators(scene: &Scene, inst: &Instance) -> Vec<Value> {
    let topo = scene.topology();
    let vertex = |v| json!({"kind": "vertex", "id": v, "points": [world(scene, topo.vertex(v))]});
    let edge = |e| {
        let [a, b] = topo.edge(e);
        json!({"kind": "edge", "id": e, "points": [world(scene, topo.vertex(a)), world(scene, topo.vertex(b))]})
    };
    let polygon = |p: u32| {
        let pts: Vec<_> = scene.polygons()[p as usize]
            .vertices
            .iter()
            .map(|&v| world(scene, v))
            .collect();
        json!({"kind": "polygon", "id": p, "points": pts})
    };
    let mut out: Vec<Value> = Vec::new();
    let mut push = |g: Value, label: &Label| {
        let key = (g["kind"].clone(), g["id"].clone());
        if let Some(seen) = out
            .iter_mut()
            .find(|o| (o["kind"].clone(), o["id"].clone()) == key)
        {
            seen["labels"]
                .as_array_mut()
                .expect("built as an array")
                .push(label.to_string().into());
        } else {
            let mut g = g;
            g["labels"] = json!([label.to_string()]);
            out.push(g);
        }
    };
    for label in inst.loops.iter().flat_map(|l| &l.labels) {
        match *label {
            Label::S(_) => {}
            Label::V(v) => push(vertex(v), label),
            Label::SE(_, e) | Label::X(e) => push(edge(e), label),
            Label::EE(a, b) => {
                push(edge(a), label);
                push(edge(b), label);
            }
            Label::ST(_, p) => push(polygon(p), label),
            Label::FE(p, e) => {
                push(polygon(p), label);
                push(edge(e), label);
            }
            Label::FF(p, q) => {
                push(polygon(p), label);
                push(polygon(q), label);
            }
        }
    }
    out
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LineRequest {
    from: [f64; 3],
    to: [f64; 3],
    samples: Option<usize>,
    /// The polygon both ends were picked on: they are first projected onto
    /// its plane, as a point query's is.
    receiver: Option<usize>,
}

/// Most samples a line profile may ask for.
const MAX_LINE_SAMPLES: usize = 20_000;

/// `POST /api/line` `{"from": [x,y,z], "to": [x,y,z], "samples": n?,
/// "receiver": id?}`:
/// irradiance and its first three derivatives along a segment of one
/// receiver, with the mesh edges it crosses (as `penumbra plot-line`).
pub fn line(s: &Snapshot, bytes: &[u8]) -> Result<Value, ApiError> {
    let req: LineRequest = body("/api/line", bytes)?;
    let scene = &s.scene;
    let n = req.samples.unwrap_or(400);
    if !(3..=MAX_LINE_SAMPLES).contains(&n) {
        return Err(ApiError::bad(format!(
            "samples {n}: give 3 to {MAX_LINE_SAMPLES}"
        )));
    }
    let a = onto(
        scene,
        req.receiver,
        scene.to_local(finite("from", req.from)?),
    )?;
    let b = onto(scene, req.receiver, scene.to_local(finite("to", req.to)?))?;
    if a.distance(b) <= scene.tolerance().point_on_polygon {
        return Err(ApiError::bad(
            "from and to are the same point (within the scene's tolerance)",
        ));
    }
    let id = plot::segment_receiver(scene, a, b).map_err(ApiError::bad)?;
    let profile = plot::line_profile(scene, &s.mesh.receivers[id as usize], a, b, n);
    let column =
        |f: fn(&plot::LineSample) -> f64| -> Vec<f64> { profile.samples.iter().map(f).collect() };
    Ok(json!({
        "receiver": id,
        "from": world(scene, a),
        "to": world(scene, b),
        "length": a.distance(b),
        "s": column(|x| x.s),
        "irradiance": column(|x| x.irradiance),
        "d1": column(|x| x.d1),
        "d2": column(|x| x.d2),
        "d3": column(|x| x.d3),
        "crossings": profile.crossings,
    }))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightRequest {
    /// A built-in light position.
    position: Option<usize>,
    /// Or the light's vertices, counter-clockwise seen from the lit side.
    vertices: Option<Vec<[f64; 3]>>,
    /// Radiance of a light given by its vertices (default: the current one).
    radiance: Option<f64>,
}

/// A light the scene is to be relit by: its description and the built-in
/// position it is, if it is one.
pub struct Relight {
    /// The scene's description with the new light.
    pub description: SceneDescription,
    /// The built-in position, if the request named one.
    pub position: Option<usize>,
}

/// `POST /api/light` `{"position": k}` or `{"vertices": [[x,y,z], ...],
/// "radiance": L?}`: the description of the scene lit anew. The caller
/// builds and meshes it; a light that is not one convex polygon is refused
/// there.
pub fn relight(s: &Snapshot, source: &SceneSource, bytes: &[u8]) -> Result<Relight, ApiError> {
    let req: LightRequest = body("/api/light", bytes)?;
    match (req.position, req.vertices) {
        (Some(k), None) => {
            if req.radiance.is_some() {
                return Err(ApiError::bad(
                    "radiance goes with vertices; a built-in position has its own",
                ));
            }
            let name = s.scene.name();
            if s.light_positions.is_none() {
                return Err(ApiError::bad(format!(
                    "{name} is a scene file: it has no built-in light positions; send vertices"
                )));
            }
            let description = builtin::description(name, k).map_err(|e| ApiError::bad(e.to_string()))?;
            Ok(Relight {
                description,
                position: Some(k),
            })
        }
        (None, Some(vertices)) => {
            let vertices = vertices
                .into_iter()
                .enumerate()
                .map(|(k, v)| finite(&format!("vertex {k}"), v))
                .collect::<Result<Vec<_>, _>>()?;
            let radiance = req.radiance.unwrap_or(s.scene.light().radiance);
            let mut description = source.description.clone();
            description.lights = vec![Light::new(vertices, radiance)];
            Ok(Relight {
                description,
                position: None,
            })
        }
        _ => Err(ApiError::bad(
            "give either \"position\" (a built-in light position) or \"vertices\" (and optionally \"radiance\")",
        )),
    }
}
