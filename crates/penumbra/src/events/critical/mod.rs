//! Traces of the events that do not involve a source *vertex*: EV between a
//! scene vertex and a scene edge, and EEE with a source edge or three scene
//! edges. Each is followed by its critical lines, parametrised by a point
//! moving along one generator edge (`docs/ARCHITECTURE.md`, *Visual events*): the
//! line through that point meeting the other generators is intersected with
//! the receiver's plane. A trace point is kept where its critical line touches every
//! generator segment (and the source) in the order source, generators,
//! receiver. EV traces are straight; EEE traces (conic arcs) are discretised
//! adaptively until no chord is further than `CURVE_TOLERANCE` times the
//! receiver's diameter from the curve.
//!
//! The critical lines themselves are in `line`, their sweep along the
//! generator parameter in `sweep`, and the events whose critical lines fill
//! a plane in `planar`.

mod line;
mod planar;
mod sweep;

use super::{Event, Receiver, Trace};
use crate::geometry::tolerance::{CURVE_COARSENING, MAX_TRACE_PIECES, TRACE_BOX_PAD};
use crate::scene::Scene;
use line::Critical;
pub(super) use line::{meet, transversal};
pub(super) use planar::horizon_edge;
use planar::{crossing_edges_trace, horizon_edge_trace, parallel_edges_trace};
use sweep::sweep;

/// Largest distance between an EEE trace and its polyline, relative to the receiver's diameter.
pub const CURVE_TOLERANCE: f64 = crate::geometry::tolerance::CURVE;

/// Why an event could not be traced on a receiver.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TraceError {
    /// A trace point came out NaN or infinite (a degenerate solve).
    #[error("a point of its trace is not finite ({0})")]
    NonFinite(String),
    /// The curve's points are noisier than the curve tolerance even when
    /// coarsened: it would take more than this many pieces.
    #[error(
        "its curve does not settle within the tolerance (over {0} pieces): a nearly degenerate EEE event"
    )]
    Unsettled(usize),
}

/// The traces on receiver `r` of an EV (vertex, edge) or EEE event, as segments.
///
/// Fails, instead of returning unusable geometry, when a trace point is not
/// finite.
pub fn trace(scene: &Scene, r: &Receiver, event: &Event) -> Result<Vec<Trace>, TraceError> {
    // A curve whose points are noisier than the tolerance (a nearly degenerate
    // EEE event: generator edges nearly parallel or coplanar) would be split
    // to the depth limit everywhere; it is traced again with a coarser
    // tolerance, and fails if even the coarsest does not settle.
    for coarsening in CURVE_COARSENING {
        let traces = trace_pieces_of(scene, r, event, coarsening);
        if let Some(t) = traces
            .iter()
            .find(|t| !(t.a.is_finite() && t.b.is_finite()))
        {
            return Err(TraceError::NonFinite(format!("{} to {}", t.a, t.b)));
        }
        if traces.len() <= MAX_TRACE_PIECES {
            return Ok(traces);
        }
    }
    Err(TraceError::Unsettled(MAX_TRACE_PIECES))
}

/// The traces of `event` on `r`, with the curve tolerance scaled by
/// `coarsening`: the plane events as their one segment, the others swept
/// along each light segment they start from.
fn trace_pieces_of(scene: &Scene, r: &Receiver, event: &Event, coarsening: f64) -> Vec<Trace> {
    let Some(source) = &r.source else {
        return Vec::new();
    };
    if let Event::ParallelEdges { edges: [e1, e2] } = *event {
        return parallel_edges_trace(scene, r, source, e1, e2)
            .into_iter()
            .collect();
    }
    let (lo, hi) = crate::geometry::box_index::bounding_box(r.local.iter().copied());
    let pad = (hi - lo).max_element() * TRACE_BOX_PAD;
    let light = scene.light();
    let c = Critical {
        scene,
        r,
        source_local: source
            .vertices
            .iter()
            .map(|&w| light.frame.to_local(w))
            .collect(),
        lo: lo - pad,
        hi: hi + pad,
        segment: None,
    };
    let tol = CURVE_TOLERANCE * coarsening * (hi - lo).length();
    match *event {
        Event::SourceEdgeEdgeEdge {
            source_edge,
            edges: [e1, e2],
        } if horizon_edge(source, source_edge) => {
            horizon_edge_trace(scene, r, source, source_edge, e1, e2)
                .into_iter()
                .collect()
        }
        Event::SourceEdgeEdgeEdge { source_edge, edges } => {
            if let Some(trace) = crossing_edges_trace(scene, r, source, source_edge, edges) {
                return trace.into_iter().collect();
            }
            let src = &source.vertices;
            let j = source_edge as usize;
            let segment = Some((src[j % src.len()], src[(j + 1) % src.len()]));
            sweep(&Critical { segment, ..c }, event, tol)
        }
        Event::TraceEdgeEdge { polygon, .. } => super::trace_pieces(scene, source, polygon)
            .into_iter()
            .flat_map(|piece| {
                sweep(
                    &Critical {
                        segment: Some(piece),
                        source_local: c.source_local.clone(),
                        ..c
                    },
                    event,
                    tol,
                )
            })
            .collect(),
        _ => sweep(&c, event, tol),
    }
}
