//! Files describing a scene's discontinuity mesh: a picture per receiver
//! (SVG or PNG, from one [`drawing::Drawing`]; of the exact mesh, of a
//! detail window of it, of the reduced mesh: the paper's Figs. 13 and 14),
//! a glTF 2.0 binary (`.glb`) of the whole meshed scene with irradiance as
//! vertex colours, the mesh as JSON, and statistics (counts and timings split
//! like the paper's Table VIII).
//!
//! The files of an interpolant are in [`interpolant`], those of the
//! overlays of several lights' meshes in [`overlay`].
//!
//! Every function returns the file's bytes; writing them (atomically) is the
//! caller's business.

pub mod drawing;
pub mod interpolant;
pub mod overlay;

use std::collections::BTreeMap;

use glam::DVec2;
use serde::Serialize;
use serde_json::json;

use crate::backprojection::{BackprojectionType, FaceClass};
use crate::events::{Event, EventCounts};
use crate::geometry::tolerance::{EXPORT_LIFT, TINY};
use crate::mesh::{MeshFace, ReceiverMesh, SceneMesh};
use crate::scene::Scene;
use drawing::{Drawing, Item, Rgb, Stroke, TEXT_LINE};

/// Fill colour of a face: dark umbra, pale light, penumbra by backprojection type.
fn face_colour(f: &MeshFace) -> Rgb {
    match (f.class, f.backprojection_type) {
        (FaceClass::Umbra, _) => Rgb([0x3b, 0x3b, 0x4f]),
        (FaceClass::Light, _) => Rgb([0xff, 0xf6, 0xd5]),
        (_, Some(BackprojectionType::SimpleConvex)) => Rgb([0xa9, 0xd4, 0xf5]),
        (_, Some(BackprojectionType::SimpleConcave)) => Rgb([0xf5, 0xc2, 0x8f]),
        _ => Rgb([0xd3, 0xa8, 0xe8]),
    }
}

/// The kind an edge is drawn as, from the kinds of its events
/// ([`Event::kind`]): D0 over EEE over EV over the light's plane;
/// `"boundary"` for an edge with none of those (the receiver's boundary).
///
/// ```
/// use penumbra::events::Event;
/// use penumbra::export::edge_kind;
/// assert_eq!(edge_kind(&[Event::SourcePlane]), "source-plane");
/// assert_eq!(edge_kind(&[]), "boundary");
/// ```
pub fn edge_kind(events: &[Event]) -> &'static str {
    ["D0", "EEE", "EV", "source-plane"]
        .into_iter()
        .find(|&k| events.iter().any(|e| e.kind() == k))
        .unwrap_or("boundary")
}

/// Stroke colour of an edge by its kind ([`edge_kind`]).
pub(crate) fn edge_colour(events: &[Event]) -> Rgb {
    match edge_kind(events) {
        "D0" => Rgb([0x00, 0x00, 0x00]),
        "EEE" => Rgb([0xd6, 0x27, 0x28]),
        "EV" => Rgb([0x1f, 0x60, 0xc4]),
        "source-plane" => Rgb([0x2c, 0xa0, 0x2c]),
        _ => Rgb([0x77, 0x77, 0x77]),
    }
}

/// Green of the structured sampling's lines (Fig. 10) and of quadratic
/// sides (Fig. 15).
const GREEN: Rgb = Rgb([0x2c, 0xa0, 0x2c]);
/// Red of linear and constant sides (Fig. 15).
const RED: Rgb = Rgb([0xd6, 0x27, 0x28]);
/// Outline of a merged face of a reduced mesh (Fig. 14).
const MERGED: Rgb = Rgb([0xe0, 0x20, 0xa0]);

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
    receiver_drawing(scene, m, &Overlay::default(), View::Whole).svg()
}

/// Which part of a receiver a drawing shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum View {
    /// The whole receiver, 1000 units along its longer side, with a margin.
    Whole,
    /// A window of the receiver frame (lower and upper corners), enlarged
    /// to 1000 units along its longer side and clipped: a detail view
    /// (Figs. 13d, 14d).
    Detail([DVec2; 2]),
}

/// Share of a receiver's longer side that the automatic detail window spans.
pub const DETAIL_SHARE: f64 = 0.25;

/// The detail window of a receiver (Figs. 13d, 14d): the square of side
/// [`DETAIL_SHARE`] of the receiver's longer extent, inside its bounding
/// box, holding the most faces (counted by their sample points), among the
/// squares centred on a face's sample point. The whole bounding box for a
/// receiver without faces.
///
/// ```
/// let scene = penumbra::scene::builtin::load("simple-desk", 0).unwrap();
/// let m = penumbra::mesh::mesh_receiver(&scene, 0);
/// let [lo, hi] = penumbra::export::detail_window(&m);
/// assert!(hi.x > lo.x && hi.y > lo.y);
/// ```
pub fn detail_window(m: &ReceiverMesh) -> [DVec2; 2] {
    let (lo, hi) = receiver_bounds(m);
    let side = DETAIL_SHARE * (hi - lo).max_element();
    let size = DVec2::splat(side).min(hi - lo);
    let square = |c: DVec2| {
        let a = (c - 0.5 * size).clamp(lo, (hi - size).max(lo));
        [a, a + size]
    };
    let inside = |[a, b]: [DVec2; 2], p: DVec2| p.cmpge(a).all() && p.cmple(b).all();
    m.faces
        .iter()
        .map(|f| square(f.sample))
        .map(|w| (m.faces.iter().filter(|f| inside(w, f.sample)).count(), w))
        // The first of the fullest, for a deterministic choice.
        .fold(
            None,
            |best: Option<(usize, [DVec2; 2])>, (n, w)| match best {
                Some((b, _)) if b >= n => best,
                _ => Some((n, w)),
            },
        )
        .map_or([lo, hi], |(_, w)| w)
}

/// The bounding box of a receiver (receiver frame).
fn receiver_bounds(m: &ReceiverMesh) -> (DVec2, DVec2) {
    bounds(&m.receiver.local)
}

/// The corners of the bounding box of `points`.
fn bounds(points: &[DVec2]) -> (DVec2, DVec2) {
    (
        points.iter().fold(DVec2::INFINITY, |a, &p| a.min(p)),
        points.iter().fold(DVec2::NEG_INFINITY, |a, &p| a.max(p)),
    )
}

/// A drawing of a receiver's exact mesh ([`receiver_svg`]'s) with a legend
/// line of its counts: the whole receiver, with `window` marked (dashed
/// black) if given, or a detail of it (Fig. 13b, d).
///
/// ```
/// use penumbra::export::{self, View};
/// let scene = penumbra::scene::builtin::load("simple-desk", 0).unwrap();
/// let m = penumbra::mesh::mesh_receiver(&scene, 0);
/// let w = export::detail_window(&m);
/// let whole = export::mesh_drawing(&scene, &m, View::Whole, Some(w)).svg();
/// let detail = export::mesh_drawing(&scene, &m, View::Detail(w), None).svg();
/// assert_eq!(whole.matches("class=\"face\"").count(), m.faces.len());
/// assert!(detail.matches("class=\"face\"").count() < m.faces.len());
/// ```
pub fn mesh_drawing(
    scene: &Scene,
    m: &ReceiverMesh,
    view: View,
    window: Option<[DVec2; 2]>,
) -> Drawing {
    let overlay = Overlay {
        window,
        legend: vec![format!(
            "exact mesh: {} faces, {} edges",
            m.faces.len(),
            m.edges.len()
        )],
        ..Overlay::default()
    };
    receiver_drawing(scene, m, &overlay, view)
}

/// A drawing of a receiver's reduced mesh (Sec. V-B.1, Fig. 14b, d): its
/// faces and edges as [`mesh_drawing`] draws them; every merged face (one
/// with [`MeshFace::parts`]) outlined in magenta, the boundaries of the
/// exact faces it was made of (the removed edges) faint and dashed inside
/// it; a legend with the counts before (`exact_faces`) and after.
///
/// ```
/// use penumbra::export::{self, View};
/// let scene = penumbra::scene::builtin::load("simple-desk", 0).unwrap();
/// let exact = penumbra::mesh::mesh_receiver(&scene, 0);
/// let (reduced, _) = penumbra::reduction::reduce_receiver(&exact, 0.09);
/// let svg = export::reduced_drawing(&scene, &reduced, exact.faces.len(), 0.09, View::Whole, None).svg();
/// assert_eq!(svg.matches("class=\"face\"").count(), reduced.faces.len());
/// assert!(svg.contains("class=\"merged-face\"") && svg.contains("class=\"removed-edge\""));
/// ```
pub fn reduced_drawing(
    scene: &Scene,
    reduced: &ReceiverMesh,
    exact_faces: usize,
    area_tol: f64,
    view: View,
    window: Option<[DVec2; 2]>,
) -> Drawing {
    let merged: Vec<usize> = (0..reduced.faces.len())
        .filter(|&f| reduced.faces[f].parts.len() > 1)
        .collect();
    let removed_rings = merged
        .iter()
        .flat_map(|&f| reduced.faces[f].parts.iter().flat_map(|p| p.rings.clone()))
        .collect();
    let n = reduced.faces.len();
    let percent = if exact_faces == 0 {
        0.0
    } else {
        100.0 * (exact_faces.saturating_sub(n)) as f64 / exact_faces as f64
    };
    let overlay = Overlay {
        window,
        merged_faces: merged.clone(),
        removed_rings,
        legend: vec![
            format!(
                "reduced mesh (area-tol {area_tol}): {n} faces of {exact_faces} ({percent:.1}% removed), {} edges",
                reduced.edges.len()
            ),
            format!(
                "{} merged faces outlined in magenta; the edges removed inside them faint, dashed",
                merged.len()
            ),
        ],
        ..Overlay::default()
    };
    receiver_drawing(scene, reduced, &overlay, view)
}

/// Segments (receiver frame) and marks drawn over a receiver's faces.
#[derive(Default)]
struct Overlay {
    /// Faint dashed grey: the boundaries of the exact faces inside merged
    /// faces of a reduced mesh (the removed edges).
    removed_rings: Vec<Vec<DVec2>>,
    /// Faces outlined in magenta: the merged faces of a reduced mesh.
    merged_faces: Vec<usize>,
    /// Thin grey: the sides of the interpolant's triangles.
    triangle_sides: Vec<[DVec2; 2]>,
    /// Dashed green: the lines of structured sampling over the receiver.
    sampling_lines: Vec<[DVec2; 2]>,
    /// Solid green: those lines where they were inserted (light faces).
    inserted_lines: Vec<[DVec2; 2]>,
    /// Sides drawn with a class and stroke of their own (Fig. 15's degrees).
    classed_sides: Vec<([DVec2; 2], &'static str, Stroke)>,
    /// Leave the mesh's edges out (the sides drawn over them show them).
    no_edges: bool,
    /// A window of the receiver frame marked dashed black (where a detail
    /// view is taken).
    window: Option<[DVec2; 2]>,
    /// Lines of text under the drawing.
    legend: Vec<String>,
}

/// Font size of legend lines.
pub(crate) const LEGEND_SIZE: f64 = 14.0;

/// The drawing of a receiver's faces, `overlay` and edges (in that order)
/// and the legend under them, of the whole receiver or a detail.
fn receiver_drawing(scene: &Scene, m: &ReceiverMesh, overlay: &Overlay, view: View) -> Drawing {
    let vp = Viewport::new(m, view);
    let (mut d, legend, margin) = canvas(scene, m, overlay, view, &vp);
    for (k, f) in m.faces.iter().enumerate() {
        d.items.push(Item::Fill {
            class: "face",
            rings: m.face_rings(k).iter().map(|r| vp.ring(r)).collect(),
            colour: face_colour(f),
        });
    }
    overlay_items(&mut d, m, overlay, &vp);
    if !overlay.no_edges {
        for e in &m.edges {
            let [a, b] = e.nodes.map(|n| vp.map(m.nodes[n as usize]));
            d.items.push(Item::Line {
                class: "edge",
                from: a,
                to: b,
                stroke: Stroke::solid(edge_colour(&e.events), 1.2),
            });
        }
    }
    decorations(&mut d, overlay, view, &vp, &legend, margin);
    d
}

/// The part of a receiver's frame a drawing shows, mapped to 1000 units
/// across (drawing y points down: flipped).
pub(crate) struct Viewport {
    lo: DVec2,
    hi: DVec2,
    scale: f64,
    /// Width and height in drawing units.
    pub(crate) w: f64,
    pub(crate) h: f64,
}

impl Viewport {
    fn new(m: &ReceiverMesh, view: View) -> Viewport {
        match view {
            View::Whole => Viewport::around(&m.receiver.local),
            View::Detail([a, b]) => Viewport::of(a, b),
        }
    }

    /// The bounding box of `points` (a receiver's outline).
    pub(crate) fn around(points: &[DVec2]) -> Viewport {
        let (lo, hi) = bounds(points);
        Viewport::of(lo, hi)
    }

    /// The box from `lo` to `hi`.
    fn of(lo: DVec2, hi: DVec2) -> Viewport {
        let size = (hi - lo).max(DVec2::splat(TINY));
        let scale = 1000.0 / size.max_element();
        Viewport {
            lo,
            hi,
            scale,
            w: size.x * scale,
            h: size.y * scale,
        }
    }

    fn map(&self, p: DVec2) -> [f64; 2] {
        [
            (p.x - self.lo.x) * self.scale,
            (self.hi.y - p.y) * self.scale,
        ]
    }

    fn ring(&self, r: &[DVec2]) -> Vec<[f64; 2]> {
        r.iter().map(|&p| self.map(p)).collect()
    }
}

/// An empty drawing of a receiver with its title, room for its legend (the
/// overlay's lines and, for a detail, its window), and its margin.
fn canvas(
    scene: &Scene,
    m: &ReceiverMesh,
    overlay: &Overlay,
    view: View,
    vp: &Viewport,
) -> (Drawing, Vec<String>, f64) {
    let margin = match view {
        View::Whole => 10.0,
        View::Detail(_) => 0.0,
    };
    let what = match view {
        View::Whole => String::new(),
        View::Detail([a, b]) => format!(
            "detail [{:.4}, {:.4}] x [{:.4}, {:.4}] of the receiver frame",
            a.x, b.x, a.y, b.y
        ),
    };
    let mut legend = overlay.legend.clone();
    if !what.is_empty() {
        legend.push(what.clone());
    }
    let legend_height = if legend.is_empty() {
        0.0
    } else {
        8.0 + TEXT_LINE * legend.len() as f64
    };
    let mut d = Drawing::new(
        [
            -margin,
            -margin,
            vp.w + 2.0 * margin,
            vp.h + 2.0 * margin + legend_height,
        ],
        format!(
            "{} {}: {} faces, {} edges{}{what}",
            scene.name(),
            scene.polygon_label(m.receiver.polygon as usize),
            m.faces.len(),
            m.edges.len(),
            if what.is_empty() { "" } else { "; " }
        ),
    );
    if let View::Detail(_) = view {
        d.clip = Some([0.0, 0.0, vp.w, vp.h]);
    }
    (d, legend, margin)
}

/// What an overlay adds under the mesh edges: removed edges (dashed),
/// merged faces, the triangulation's sides, sampling and inserted lines,
/// and sides coloured by class.
fn overlay_items(d: &mut Drawing, m: &ReceiverMesh, overlay: &Overlay, vp: &Viewport) {
    for r in &overlay.removed_rings {
        d.items.push(Item::Outline {
            class: "removed-edge",
            rings: vec![vp.ring(r)],
            stroke: Stroke::dashed(Rgb([0x30, 0x30, 0x30]), 0.8, [3.0, 2.0]).faint(0.6),
        });
    }
    for &f in &overlay.merged_faces {
        d.items.push(Item::Outline {
            class: "merged-face",
            rings: m.face_rings(f).iter().map(|r| vp.ring(r)).collect(),
            stroke: Stroke::solid(MERGED, 3.0),
        });
    }
    let grey = Rgb([0x8a, 0x8a, 0x8a]);
    let styles: [(&[[DVec2; 2]], &str, Stroke); 3] = [
        (
            &overlay.triangle_sides,
            "triangle-side",
            Stroke::solid(grey, 0.4),
        ),
        (
            &overlay.sampling_lines,
            "sampling-line",
            Stroke::dashed(GREEN, 0.8, [6.0, 4.0]),
        ),
        (
            &overlay.inserted_lines,
            "inserted-line",
            Stroke::solid(GREEN, 1.6),
        ),
    ];
    for (segments, class, stroke) in styles {
        for [a, b] in segments {
            d.items.push(Item::Line {
                class,
                from: vp.map(*a),
                to: vp.map(*b),
                stroke,
            });
        }
    }
    for ([a, b], class, stroke) in &overlay.classed_sides {
        d.items.push(Item::Line {
            class,
            from: vp.map(*a),
            to: vp.map(*b),
            stroke: *stroke,
        });
    }
}

/// What goes over the mesh: the detail window marked on a whole receiver,
/// a detail's frame, and the legend's lines.
fn decorations(
    d: &mut Drawing,
    overlay: &Overlay,
    view: View,
    vp: &Viewport,
    legend: &[String],
    margin: f64,
) {
    if let Some([a, b]) = overlay.window {
        let ([x0, y1], [x1, y0]) = (vp.map(a), vp.map(b));
        d.items.push(Item::Outline {
            class: "detail-window",
            rings: vec![vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]],
            stroke: Stroke::dashed(Rgb([0, 0, 0]), 2.5, [10.0, 6.0]),
        });
    }
    let (w, h) = (vp.w, vp.h);
    if let View::Detail(_) = view {
        d.items.push(Item::Outline {
            class: "frame",
            rings: vec![vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]],
            stroke: Stroke::solid(Rgb([0, 0, 0]), 1.0),
        });
    }
    for (k, line) in legend.iter().enumerate() {
        d.items.push(Item::Text {
            at: [4.0, h + margin + 6.0 + TEXT_LINE * k as f64],
            size: LEGEND_SIZE,
            text: line.clone(),
        });
    }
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
