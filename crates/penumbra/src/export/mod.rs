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
//! The pictures of a receiver are drawn in `receiver` (the part of the
//! receiver shown: `view`), the glTF binary in `glb`, the mesh JSON in
//! `json`, and the statistics in `stats`.
//!
//! Every function returns the file's bytes; writing them (atomically) is the
//! caller's business.

pub mod drawing;
mod glb;
pub mod interpolant;
mod json;
pub mod overlay;
mod receiver;
mod stats;
mod view;

pub use glb::scene_glb;
pub(crate) use glb::shaded_glb;
use json::world;
pub use json::{mesh_json, write_mesh_json};
pub(crate) use receiver::LEGEND_SIZE;
pub use receiver::{mesh_drawing, receiver_svg, reduced_drawing};
use receiver::{receiver_drawing, Overlay, GREEN, RED};
pub use stats::{mesh_stats, MeshStats};
pub(crate) use view::Viewport;
pub use view::{detail_window, View, DETAIL_SHARE};

use crate::events::Event;
use drawing::Rgb;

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
