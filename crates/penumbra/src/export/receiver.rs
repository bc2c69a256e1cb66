//! Drawings of a receiver's mesh (Figs. 13 and 14): its faces filled by
//! class and backprojection type, what an overlay adds (the merged faces of
//! a reduced mesh, an interpolant's sides and lines), its edges coloured by
//! event kind, and a legend; one [`Drawing`] for the SVG and PNG files.

use glam::DVec2;

use super::drawing::{Drawing, Item, Rgb, Stroke, TEXT_LINE};
use super::edge_colour;
use super::view::{View, Viewport};
use crate::backprojection::{BackprojectionType, FaceClass};
use crate::mesh::{MeshFace, ReceiverMesh};
use crate::scene::Scene;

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

/// Green of the structured sampling's lines (Fig. 10) and of quadratic
/// sides (Fig. 15).
pub(super) const GREEN: Rgb = Rgb([0x2c, 0xa0, 0x2c]);
/// Red of linear and constant sides (Fig. 15).
pub(super) const RED: Rgb = Rgb([0xd6, 0x27, 0x28]);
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
pub(super) struct Overlay {
    /// Faint dashed grey: the boundaries of the exact faces inside merged
    /// faces of a reduced mesh (the removed edges).
    pub(super) removed_rings: Vec<Vec<DVec2>>,
    /// Faces outlined in magenta: the merged faces of a reduced mesh.
    pub(super) merged_faces: Vec<usize>,
    /// Thin grey: the sides of the interpolant's triangles.
    pub(super) triangle_sides: Vec<[DVec2; 2]>,
    /// Dashed green: the lines of structured sampling over the receiver.
    pub(super) sampling_lines: Vec<[DVec2; 2]>,
    /// Solid green: those lines where they were inserted (light faces).
    pub(super) inserted_lines: Vec<[DVec2; 2]>,
    /// Sides drawn with a class and stroke of their own (Fig. 15's degrees).
    pub(super) classed_sides: Vec<([DVec2; 2], &'static str, Stroke)>,
    /// Leave the mesh's edges out (the sides drawn over them show them).
    pub(super) no_edges: bool,
    /// A window of the receiver frame marked dashed black (where a detail
    /// view is taken).
    pub(super) window: Option<[DVec2; 2]>,
    /// Lines of text under the drawing.
    pub(super) legend: Vec<String>,
}

/// Font size of legend lines.
pub(crate) const LEGEND_SIZE: f64 = 14.0;

/// The drawing of a receiver's faces, `overlay` and edges (in that order)
/// and the legend under them, of the whole receiver or a detail.
pub(super) fn receiver_drawing(
    scene: &Scene,
    m: &ReceiverMesh,
    overlay: &Overlay,
    view: View,
) -> Drawing {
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
