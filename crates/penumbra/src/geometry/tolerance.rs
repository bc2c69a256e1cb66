//! The tolerance policy: every tolerance of the project, in one place, with
//! the length it is relative to (`docs/ARCHITECTURE.md`, "Tolerances").
//!
//! Two kinds: the scene-scaled lengths of [`Tolerance`] (fractions of the
//! scene's diameter `D`, fixed when a scene is loaded), and the relative
//! constants below, each a fraction of the length named in its doc comment
//! (a receiver's, the source's, a segment's). Sides of lines in 2D are never
//! decided with a tolerance: they use the adaptive exact `orient2d` of the
//! `robust` crate (`geometry::polygon2d::orient`). Sides of planes in 3D are
//! signed distances against the scene-scaled lengths of [`Tolerance`].

use serde::Serialize;
use thiserror::Error;

/// Largest allowed absolute value of a scene coordinate (world coordinates).
///
/// Together with [`MIN_DIAMETER`] and [`MAX_DIAMETER`] this is the numeric
/// range of the geometry. Every stage works in the scene's local frame
/// (`crate::scene::Scene::origin`), where coordinates are below `5 D`; the
/// largest products formed there are eighth powers of lengths (the squared
/// norm of a cross product of two cross products, as for the transversal of
/// two lines in EEE events). With `D <= MAX_DIAMETER = 1e31`, `(5 D)^8 < 4e252`
/// stays finite, and so does every product of world coordinates within this limit.
pub const MAX_COORDINATE: f64 = 1e30;

/// Largest allowed scene diameter; a scene within [`MAX_COORDINATE`] has a
/// diameter of at most `2 sqrt(3) 1e30`, below this.
pub const MAX_DIAMETER: f64 = 1e31;

/// Smallest allowed scene diameter: the smallest tolerance, `1e-10 D`, squared,
/// and the eighth power of `D` stay normal numbers (`1e-80`, `1e-240`), so no
/// tolerance or product of lengths underflows.
pub const MIN_DIAMETER: f64 = 1e-30;

/// A scene diameter outside [`MIN_DIAMETER`, `MAX_DIAMETER`] (or not a number).
#[derive(Clone, Copy, Debug, Error, PartialEq)]
#[error("the scene's diameter (bounding-box diagonal) {diameter:e} is outside the supported range [{MIN_DIAMETER:e}, {MAX_DIAMETER:e}]")]
pub struct DiameterError {
    /// The rejected diameter.
    pub diameter: f64,
}

// --- Per receiver (relative to the receiver's diameter) --------------------

/// Points of a receiver's arrangement closer than this are one node.
pub const ARRANGEMENT_MERGE: f64 = 1e-10;
/// The bounding box of a segment of an arrangement is grown by this many
/// merge distances: how far snap rounding may move its chain of nodes off it
/// (a multiple, not a length).
pub const SNAP_REACH: f64 = 4.0;
/// A part of a trace hidden up to this many merge distances from an end of
/// the trace is hidden up to that end (a multiple, not a length): no stub
/// shorter than this is left beside a trace's end node.
pub const END_SNAP: f64 = 8.0;
/// Largest distance of a curved (EEE) trace from its polyline.
pub const CURVE: f64 = 1e-7;
/// Curve tolerance multipliers tried in turn for a curve whose points are
/// noisier than [`CURVE`] (a nearly degenerate EEE event).
pub const CURVE_COARSENING: [f64; 3] = [1.0, 1e2, 1e4];
/// More pieces than this for one event's trace means its curve did not settle
/// (the traces of every built-in scene have at most about 650).
pub const MAX_TRACE_PIECES: usize = 8192;
/// Traces are computed in the receiver's bounding box grown by this (relative
/// to its larger side), so that they reach past its boundary before clipping.
pub const TRACE_BOX_PAD: f64 = 1e-3;
/// Segments clipped to a box keep what lies within this of it (relative to
/// the box's larger side).
pub const CLIP_BOX_PAD: f64 = 1e-6;
/// A mesh whose faces' areas sum to the receiver's within this (relative) is
/// complete; the meshing check.
pub const COVERAGE_CHECK: f64 = 1e-6;
/// Largest relative difference between a polygon's area and the sum of its
/// triangles' areas in the surface sampler (a triangulation missing more
/// would bias the sampling).
pub const SAMPLER_COVERAGE: f64 = 1e-6;
/// Coverage and exactness that `verify` accepts (relative).
pub const VERIFY: f64 = 1e-9;
/// Smallest share of sample points whose structure is their face's that
/// `verify` accepts (purity).
pub const VERIFY_PURITY: f64 = 0.999;

// --- Directions (sines of angles) -------------------------------------------

/// Two directions are parallel, and three points straight, when the sine of
/// their angle is below this ([`super::predicates::parallel`]).
pub const PARALLEL_SINE: f64 = 1e-9;
/// Below this squared sine, a line-line solve is degenerate (the lines are
/// parallel to round-off) and has no answer.
pub const DEGENERATE_SOLVE_SINE2: f64 = 1e-30;
/// Below this squared sine, three points span no plane and two planes meet
/// in no line (their unit normals are parallel).
pub const COLLINEAR_SINE2: f64 = 1e-24;
/// Below this squared sine, a frame's hint direction is taken as parallel to
/// its normal and replaced.
pub const FRAME_HINT_SINE2: f64 = 1e-20;

// --- Per backprojection (relative to the source's diameter or area) ---------

/// Offset of the side test points from a boundary piece (below
/// [`NODE_MERGE`], so that a side test never reaches past a neighbouring piece).
pub const SIDE_OFFSET: f64 = 1e-12;
/// Turns of the backprojection boundary smaller than this (sine) are straight: no vertex.
pub const STRAIGHT: f64 = 1e-9;
/// Split points of the backprojection boundary closer than this are one node.
///
/// It must lie far below what scene features that were not welded (further
/// apart than the weld distance, `1e-9 D`) project to on the source: a
/// merge of the same order (it was `4e-9`) collapses the short step between
/// two nearly coincident edges at some points and not at others, so the
/// structure read at a point flips over wide regions with no event to bound
/// them (39 of 90 open fuzz cases broke purity that way). At `4e-12` it stays
/// some 10^4 roundings above the noise of projected positions.
pub const NODE_MERGE: f64 = 4e-12;
/// Occluder pieces nearer the point than this (relative to its height above
/// the light) are clipped away from the pyramid.
pub const PYRAMID_DEPTH: f64 = 1e-12;
/// Projected occluders of area below this (relative to the source's) hide nothing.
pub const SLIVER_AREA: f64 = 1e-14;
/// Margin by which "strictly between the source point and the receiver" is
/// kept off its ends (relative to the source point's height).
pub const STRICT_MARGIN: f64 = 1e-9;
/// Share of a scene edge's length, at either end, within which a critical
/// line through the edge counts as passing its end vertex (the silhouette
/// cut of traces, `events::silhouette`, needs the line strictly inside).
pub const GENERATOR_END: f64 = 1e-6;
/// Distance off a mesh edge at which discovery probes the structure on
/// either side (relative to the receiver's size; at most a quarter of the
/// edge's length).
pub const PROBE_OFFSET: f64 = 1e-6;

// --- Values ----------------------------------------------------------------

/// Two quantities (radiances, areas, parameters along a segment) are equal
/// within this, relative to the larger.
pub const RELATIVE_EQUAL: f64 = 1e-9;
/// Two faces of one region at a node whose backprojections give values
/// there differing by more than this (relative to the unoccluded value at
/// the node, which bounds every limit there) meet at a multi-valued vertex
/// (Sec. III). Where irradiance is continuous they agree to rounding, or
/// nearly (a sliver face's structure, evaluated at its corner, can be off
/// by 1e-4); where it is multi-valued they differ by a share of the value.
pub const MULTI_VALUED: f64 = 1e-3;
/// A directional derivative below this (relative to the irradiance scale) is
/// zero in the monotonicity test (Sec. III-B).
pub const ZERO_DERIVATIVE: f64 = 1e-12;
/// Adaptive subdivision (Sec. IV-A) splits no side shorter than this
/// (relative to the scene's diameter): below it the mesh's own features are
/// merged, and a split could not change the interpolant.
pub const SUBDIVISION_MIN_SIDE: f64 = 1e-6;
/// A bi-quadratic cell's corner is a domain node within this (relative to
/// the receiver's size) of the structured grid's crossing: the rounding of
/// a line's crossing with an edge, far below the snap of nodes, so that a
/// node merely snapped near a crossing makes no cell (Sec. IV).
pub const CELL_CORNER: f64 = 1e-12;
/// Smallest sine of the angle between a camera's `up` and its view direction:
/// closer to parallel, the image's roll is undefined.
pub const VIEW_UP_SINE: f64 = 1e-6;
/// Exported receiver drawings are lifted off their surface by this (relative
/// to the scene's diameter), so that a viewer shows them above it.
pub const EXPORT_LIFT: f64 = 1e-6;
/// Floor of scales that are divided by, so that a degenerate (zero) extent
/// never divides by zero; far below any length a valid scene has.
pub const TINY: f64 = 1e-300;

/// The scene-scaled tolerances, one set for the whole scene.
///
/// Every length tolerance is a fixed fraction of the scene's *diameter* `D` (the
/// diagonal of the bounding box of all polygons and the light), so results do not
/// change when a scene is uniformly scaled:
///
/// | field | value | used for |
/// |---|---|---|
/// | `weld` | `1e-9 D` | two vertices closer than this are one geometric vertex |
/// | `planarity` | `1e-6 D` | largest allowed distance of a polygon vertex from its plane |
/// | `point_on_polygon` | `1e-7 D` | a query point is "on" a polygon within this distance |
/// | `ray_epsilon` | `1e-9 D` | shadow and camera rays ignore hits closer than this |
/// | `horizon` | `1e-12 D` | a light vertex this close to a receiver's plane lies in it |
///
/// **Scene points near the light's plane.** A polygon vertex (or a point of
/// an edge) whose distance from the light's plane is at most `weld` lies
/// *in* it (`Scene::light_height` is zero there), as one within `weld` of a
/// receiver's plane lies in that. Event tracing and the from-point
/// backprojection decide with this one rule, so that they agree: a polygon
/// all of whose vertices lie in the light's plane (`Scene::lies_in_light_plane`)
/// touches the light from the side, hides nothing, and as a receiver gets no
/// light (it sees the light edge-on); a vertex in the plane is fixed on the
/// light, like a light vertex; a polygon pierces the light only with vertices
/// beyond `weld` on both sides. A query point of any other receiver is lit
/// when it is strictly in front of the light: just in front, its irradiance
/// is the limit of the exact one.
///
/// `D` must lie in [`MIN_DIAMETER`, `MAX_DIAMETER`] and every coordinate within
/// [`MAX_COORDINATE`] (checked by scene validation), so that no tolerance
/// underflows and no product of coordinates overflows.
///
/// Orientation in 2D (which side of a line) is never answered with a tolerance:
/// it uses the adaptive exact `orient2d` of the `robust` crate. In 3D, a scene
/// point within `weld` of a receiver's or the light's plane lies in it, for
/// the event tracing and the from-point backprojection alike.
///
/// ```
/// let tol = penumbra::geometry::Tolerance::for_diameter(10.0).unwrap();
/// assert_eq!(tol.weld, 1e-8);
/// assert!(penumbra::geometry::Tolerance::for_diameter(f64::INFINITY).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tolerance {
    /// The scene diameter `D` the tolerances are scaled to.
    pub diameter: f64,
    /// Vertex welding distance.
    pub weld: f64,
    /// Planarity tolerance of polygons.
    pub planarity: f64,
    /// Distance within which a point counts as lying on a polygon.
    pub point_on_polygon: f64,
    /// Minimum hit distance along rays.
    pub ray_epsilon: f64,
    /// Distance within which a light vertex lies in a receiver's plane (on its horizon).
    pub horizon: f64,
}

impl Tolerance {
    /// The policy for a scene of the given diameter; a diameter outside
    /// [`MIN_DIAMETER`, `MAX_DIAMETER`] (zero, infinite or NaN included) is an error.
    pub fn for_diameter(diameter: f64) -> Result<Self, DiameterError> {
        if !(MIN_DIAMETER..=MAX_DIAMETER).contains(&diameter) {
            return Err(DiameterError { diameter });
        }
        let d = diameter;
        Ok(Tolerance {
            diameter: d,
            weld: 1e-9 * d,
            planarity: 1e-6 * d,
            point_on_polygon: 1e-7 * d,
            ray_epsilon: 1e-9 * d,
            horizon: 1e-12 * d,
        })
    }
}
