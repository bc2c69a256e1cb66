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

use glam::{DVec2, DVec3};

use super::{Event, Receiver, Trace};
use crate::backprojection::SourceVertex;
use crate::geometry::polygon2d::winding_number;
use crate::geometry::predicates::collinear;
use crate::geometry::tolerance::{
    CURVE_COARSENING, DEGENERATE_SOLVE_SINE2, MAX_TRACE_PIECES, TRACE_BOX_PAD,
};
use crate::scene::Scene;

/// Largest distance between an EEE trace and its polyline, relative to the receiver's diameter.
pub const CURVE_TOLERANCE: f64 = crate::geometry::tolerance::CURVE;
/// Uniform samples of the generator parameter before refinement.
const SAMPLES: usize = 96;

/// Parameter along segment `ab` where the line `x + l d` meets the line of
/// `ab` (they are coplanar by construction).
fn meet(x: DVec3, d: DVec3, a: DVec3, b: DVec3) -> Option<(f64, DVec3)> {
    let ab = b - a;
    let c = ab.cross(d);
    let c2 = c.length_squared();
    if !(c2 > DEGENERATE_SOLVE_SINE2 * ab.length_squared() * d.length_squared()) {
        return None;
    }
    let s = (x - a).cross(d).dot(c) / c2;
    Some((s, a + ab * s))
}

/// Direction of the line through `x` meeting the lines of `l1` and `l2`.
fn transversal(x: DVec3, l1: [DVec3; 2], l2: [DVec3; 2]) -> Option<DVec3> {
    let n1 = (l1[0] - x).cross(l1[1] - x);
    let n2 = (l2[0] - x).cross(l2[1] - x);
    let d = n1.cross(n2);
    (d.length_squared() > DEGENERATE_SOLVE_SINE2 * n1.length_squared() * n2.length_squared())
        .then_some(d)
}

/// Evaluates the trace point of an event for a generator parameter `t`.
struct Critical<'a> {
    scene: &'a Scene,
    r: &'a Receiver,
    source_local: Vec<DVec2>,
    lo: DVec2,
    hi: DVec2,
    /// The light segment the critical lines start from, for EEE events with a
    /// source edge or a piercing polygon's trace.
    segment: Option<(DVec3, DVec3)>,
}

impl Critical<'_> {
    fn edge(&self, e: u32) -> [DVec3; 2] {
        let t = self.scene.topology();
        let [a, b] = t.edge(e);
        [t.vertex(a), t.vertex(b)]
    }

    /// Receiver point of the critical line from `from` (the generator point
    /// nearest the source) along `d`, if the line reaches the receiver inside
    /// its bounding box, with every `between` point strictly between.
    fn land(&self, from: DVec3, d: DVec3, source_side: DVec3, between: &[DVec3]) -> Option<DVec2> {
        let plane = &self.r.plane;
        let denom = plane.normal.dot(d);
        if denom == 0.0 {
            return None;
        }
        let p = from - d * (plane.signed_distance(from) / denom);
        let top = plane.signed_distance(source_side);
        // A generator lying in the light's plane (a vertex or edge of a
        // polygon touching the light) is fixed on the source, like a source
        // vertex or edge: its critical lines start there, not below it.
        for &y in between {
            let h = plane.signed_distance(y);
            let ordered = if self.on_light(y) {
                h > 0.0
            } else {
                h > 0.0 && h < top && self.scene.light_height(y) >= 0.0
            };
            if !ordered {
                return None;
            }
        }
        let q = self.r.frame.to_local(p);
        (q.cmpge(self.lo).all() && q.cmple(self.hi).all()).then_some(q)
    }

    /// Whether scene point `y` lies in the light's plane (within the weld
    /// distance: `Scene::light_height`, as in the from-point clipping).
    fn on_light(&self, y: DVec3) -> bool {
        self.scene.light_height(y) == 0.0
    }

    /// Where the line through `x` along `d` meets the light's plane, if inside the effective source.
    fn through_source(&self, x: DVec3, d: DVec3) -> Option<DVec3> {
        let light = self.scene.light();
        let denom = light.plane.normal.dot(d);
        if denom == 0.0 {
            return None;
        }
        let w = x - d * (light.plane.signed_distance(x) / denom);
        (winding_number(&self.source_local, light.frame.to_local(w)) != 0).then_some(w)
    }

    /// The trace point for parameter `t` of the event's first generator.
    fn point(&self, event: &Event, t: f64) -> Option<DVec2> {
        match *event {
            Event::SourceEdgeEdgeEdge {
                edges: [e1, e2], ..
            }
            | Event::TraceEdgeEdge {
                edges: [e1, e2], ..
            } => {
                let (w0, w1) = self.segment?;
                let (l1, l2) = (self.edge(e1), self.edge(e2));
                // An edge lying in the light's plane crosses the light segment
                // at a fixed point: the event is EV of that point and the
                // other edge, followed along the other edge.
                let fixed = [(l1, l2), (l2, l1)]
                    .into_iter()
                    .find(|(l, _)| self.on_light(l[0]) && self.on_light(l[1]));
                if let Some((l, other)) = fixed {
                    let (s, w) = meet(l[0], l[1] - l[0], w0, w1)?;
                    let (u, _) = meet(w0, w1 - w0, l[0], l[1])?;
                    if !((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&u)) {
                        return None;
                    }
                    let y = other[0] + (other[1] - other[0]) * t;
                    return self.land(w, w - y, w, &[y]);
                }
                let x = w0 + (w1 - w0) * t;
                let d = transversal(x, l1, l2)?;
                let (s1, y1) = meet(x, d, l1[0], l1[1])?;
                let (s2, y2) = meet(x, d, l2[0], l2[1])?;
                if !((0.0..=1.0).contains(&s1) && (0.0..=1.0).contains(&s2)) {
                    return None;
                }
                self.land(x, d, x, &[y1, y2])
            }
            Event::EdgeEdgeEdge {
                edges: [e1, e2, e3],
            } => {
                let (l1, l2, l3) = (self.edge(e1), self.edge(e2), self.edge(e3));
                let x = l1[0] + (l1[1] - l1[0]) * t;
                let d = transversal(x, l2, l3)?;
                let (s2, y2) = meet(x, d, l2[0], l2[1])?;
                let (s3, y3) = meet(x, d, l3[0], l3[1])?;
                if !((0.0..=1.0).contains(&s2) && (0.0..=1.0).contains(&s3)) {
                    return None;
                }
                let w = self.through_source(x, d)?;
                self.land(w, d, w, &[x, y2, y3])
            }
            Event::VertexEdge { vertex, edge } => {
                let v = self.scene.topology().vertex(vertex);
                let l = self.edge(edge);
                let x = l[0] + (l[1] - l[0]) * t;
                let d = v - x;
                let w = self.through_source(x, d)?;
                self.land(w, d, w, &[x, v])
            }
            _ => None,
        }
    }
}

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
        Event::SourceEdgeEdgeEdge { source_edge, .. } => {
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

/// Follow the event's critical lines along its generator parameter: find the
/// runs where they are valid, refine their ends, and cut them into segments.
fn sweep(c: &Critical, event: &Event, tol: f64) -> Vec<Trace> {
    let straight = matches!(event, Event::VertexEdge { .. });
    let mut out = Vec::new();
    let ts: Vec<f64> = (0..=SAMPLES).map(|k| k as f64 / SAMPLES as f64).collect();
    let valid: Vec<bool> = ts.iter().map(|&t| c.point(event, t).is_some()).collect();
    let mut k = 0;
    while k <= SAMPLES {
        if !valid[k] {
            k += 1;
            continue;
        }
        let start = k;
        while k < SAMPLES && valid[k + 1] {
            k += 1;
        }
        // Refine the ends of the valid run by bisection against invalid neighbours.
        let refine = |inside: f64, outside: f64| {
            let (mut a, mut b) = (inside, outside);
            for _ in 0..40 {
                let m = 0.5 * (a + b);
                if c.point(event, m).is_some() {
                    a = m;
                } else {
                    b = m;
                }
            }
            a
        };
        let t0 = if start > 0 {
            refine(ts[start], ts[start - 1])
        } else {
            0.0
        };
        let t1 = if k < SAMPLES {
            refine(ts[k], ts[k + 1])
        } else {
            1.0
        };
        k += 1;
        let (Some(p0), Some(p1)) = (c.point(event, t0), c.point(event, t1)) else {
            continue;
        };
        if straight {
            out.push(Trace {
                event: *event,
                a: p0,
                b: p1,
            });
        } else {
            subdivide(c, event, (t0, p0), (t1, p1), tol, 0, &mut out);
        }
    }
    out
}

fn subdivide(
    c: &Critical,
    event: &Event,
    (t0, p0): (f64, DVec2),
    (t1, p1): (f64, DVec2),
    tol: f64,
    depth: u32,
    out: &mut Vec<Trace>,
) {
    let tm = 0.5 * (t0 + t1);
    if let Some(pm) = c.point(event, tm) {
        let chord = p1 - p0;
        let dev = if chord.length_squared() > 0.0 {
            (pm - p0).perp_dot(chord).abs() / chord.length()
        } else {
            pm.distance(p0)
        };
        if depth < 16 && (dev > tol || depth < 2) {
            subdivide(c, event, (t0, p0), (tm, pm), tol, depth + 1, out);
            subdivide(c, event, (tm, pm), (t1, p1), tol, depth + 1, out);
            return;
        }
    }
    out.push(Trace {
        event: *event,
        a: p0,
        b: p1,
    });
}

/// Whether source edge `j` joins two horizon vertices (it lies in the receiver's plane).
fn horizon_edge(source: &crate::backprojection::EffectiveSource, j: u32) -> bool {
    let n = source.kinds.len();
    let j = j as usize % n;
    [j, (j + 1) % n]
        .iter()
        .all(|&k| matches!(source.kinds[k], SourceVertex::Horizon(_)))
}

/// EEE of a horizon edge of the effective source (lying in the receiver's
/// plane) and two scene edges: its critical lines lie in the receiver's plane
/// too, on the line through the points `z1`, `z2` where the edges meet it,
/// which crosses the horizon edge at `x`. The projections of both edges pass
/// through `x` from every receiver point of that line beyond both `z` (seen
/// from `x`): the trace is that ray, like the horizon vertex's EV traces.
fn horizon_edge_trace(
    scene: &Scene,
    r: &Receiver,
    source: &crate::backprojection::EffectiveSource,
    j: u32,
    e1: u32,
    e2: u32,
) -> Option<Trace> {
    let src = &source.vertices;
    let j = j as usize % src.len();
    let (h0, h1) = (src[j], src[(j + 1) % src.len()]);
    let z1 = super::receiver_plane_point(scene, r, e1)?;
    let z2 = super::receiver_plane_point(scene, r, e2)?;
    let (s, x) = meet(z1, z2 - z1, h0, h1)?;
    if !(0.0..=1.0).contains(&s) || (z1 - x).dot(z2 - x) <= 0.0 {
        return None;
    }
    let far = if z1.distance(x) >= z2.distance(x) {
        z1
    } else {
        z2
    };
    let bbox = super::receiver_box(r);
    let reach = (bbox[0] - bbox[2]).length() + far.distance(bbox[0]) + far.distance(bbox[2]);
    let b = far + (far - x).normalize_or_zero() * reach;
    Some(Trace {
        event: Event::SourceEdgeEdgeEdge {
            source_edge: j as u32,
            edges: [e1.min(e2), e1.max(e2)],
        },
        a: r.frame.to_local(far),
        b: r.frame.to_local(b),
    })
}

/// The plane of two parallel or meeting edges on the receiver, if it cuts the source.
fn parallel_edges_trace(
    scene: &Scene,
    r: &Receiver,
    source: &crate::backprojection::EffectiveSource,
    e1: u32,
    e2: u32,
) -> Option<Trace> {
    let topo = scene.topology();
    let [a, b] = topo.edge(e1);
    let (a, b) = (topo.vertex(a), topo.vertex(b));
    // The end of `e2` further from the line of `e1` (the other may lie on it).
    let c = topo
        .edge(e2)
        .map(|v| topo.vertex(v))
        .into_iter()
        .max_by(|p, q| {
            let off = |x: DVec3| (b - a).cross(x - a).length_squared();
            off(*p).total_cmp(&off(*q))
        })
        .expect("an edge has two ends");
    if collinear(a, b, c) {
        return None; // no plane
    }
    let normal = (b - a).cross(c - a);
    let plane = crate::geometry::Plane::from_point_normal(a, normal);
    let sides = source.vertices.iter().map(|&w| plane.signed_distance(w));
    let tol = scene.tolerance().weld;
    let (above, below) = sides.fold((false, false), |(p, q), x| (p || x > tol, q || x < -tol));
    if !(above && below) {
        return None;
    }
    let bbox = super::receiver_box(r);
    let (pa, pb) = super::plane_line_in_box(&r.plane, &plane, &r.frame, &bbox)?;
    Some(Trace {
        event: Event::ParallelEdges {
            edges: [e1.min(e2), e1.max(e2)],
        },
        a: pa,
        b: pb,
    })
}
