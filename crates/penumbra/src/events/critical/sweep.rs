//! The sweep of an event's critical lines (`docs/ARCHITECTURE.md`, *Visual
//! events*): the generator parameter sampled uniformly and around the
//! parameters where a valid run can start or end, the valid runs' ends
//! refined by bisection, and each run cut into trace segments: one for a
//! straight EV trace, an adaptive polyline for an EEE conic arc.

use glam::{DVec2, DVec3};

use super::line::{meet, transversal, Critical};
use crate::events::{Event, Trace};
use crate::geometry::polygon2d::{segments_cross, winding_number};

/// Uniform samples of the generator parameter before refinement.
const SAMPLES: usize = 96;

/// Halvings of a sampling step whose critical lines may cross the source
/// between samples ([`Critical::source_crossings`]).
const SOURCE_CROSSING_DEPTH: u32 = 16;

/// Follow the event's critical lines along its generator parameter: find the
/// runs where they are valid, refine their ends, and cut them into segments.
pub(super) fn sweep(c: &Critical, event: &Event, tol: f64) -> Vec<Trace> {
    let straight = c.point_and_edge(event).is_some();
    let ts = sample_params(c, event);
    let mut out = Vec::new();
    for (t0, t1) in valid_runs(c, event, &ts) {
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

/// The parameters the sweep samples, in order: uniform ones, the critical
/// parameters ([`Critical::critical_params`]) with the midpoints of the gaps
/// next to them, and the parameters where the critical lines may cross the
/// source between samples ([`Critical::source_crossings`]).
fn sample_params(c: &Critical, event: &Event) -> Vec<f64> {
    let mut ts: Vec<f64> = (0..=SAMPLES).map(|k| k as f64 / SAMPLES as f64).collect();
    let critical = c.critical_params(event);
    if !critical.is_empty() {
        // The critical parameters and the midpoints of the gaps next to
        // them, so that a valid run between two of them is sampled.
        ts.extend_from_slice(&critical);
        ts.sort_unstable_by(f64::total_cmp);
        ts.dedup();
        let mut with_mid = Vec::with_capacity(ts.len() + 2 * critical.len());
        for (i, &t) in ts.iter().enumerate() {
            with_mid.push(t);
            if let Some(&u) = ts.get(i + 1) {
                let m = 0.5 * (t + u);
                if (critical.contains(&t) || critical.contains(&u)) && m > t && m < u {
                    with_mid.push(m);
                }
            }
        }
        ts = with_mid;
    }
    let crossings = c.source_crossings(event, &ts);
    if !crossings.is_empty() {
        ts.extend(crossings);
        ts.sort_unstable_by(f64::total_cmp);
        ts.dedup();
    }
    ts
}

/// The runs of consecutive samples `ts` with a trace point, as parameter
/// intervals whose ends are refined against the invalid neighbours (an end
/// of the sampling closes a run).
fn valid_runs(c: &Critical, event: &Event, ts: &[f64]) -> Vec<(f64, f64)> {
    let mut runs = Vec::new();
    let last = ts.len() - 1;
    let valid: Vec<bool> = ts.iter().map(|&t| c.point(event, t).is_some()).collect();
    let mut k = 0;
    while k <= last {
        if !valid[k] {
            k += 1;
            continue;
        }
        let start = k;
        while k < last && valid[k + 1] {
            k += 1;
        }
        let t0 = if start > 0 {
            refine_end(c, event, ts[start], ts[start - 1])
        } else {
            0.0
        };
        let t1 = if k < last {
            refine_end(c, event, ts[k], ts[k + 1])
        } else {
            1.0
        };
        k += 1;
        runs.push((t0, t1));
    }
    runs
}

/// The end of a valid run between a parameter `inside` it and one
/// `outside`, refined by bisection.
fn refine_end(c: &Critical, event: &Event, inside: f64, outside: f64) -> f64 {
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
}

/// Cut the arc from `(t0, p0)` to `(t1, p1)` into chords by halving its
/// parameter interval while the curve's midpoint is further than `tol`
/// from the chord (at least two and at most 16 halvings deep, where the
/// midpoint has a trace point).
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

/// Append to `out` where the segment `x0 x1` meets the plane of the point
/// `y` and the line `l`, if it does.
fn push_through(x0: DVec3, x1: DVec3, y: DVec3, l: [DVec3; 2], out: &mut Vec<f64>) {
    let n = (l[0] - y).cross(l[1] - y);
    let (d0, d1) = (n.dot(x0 - y), n.dot(x1 - y));
    if d0 != d1 {
        let t = d0 / (d0 - d1);
        if (0.0..=1.0).contains(&t) {
            out.push(t);
        }
    }
}

impl Critical<'_> {
    /// Generator parameters where the event's critical line passes through
    /// an end of another generator or leaves the source: the valid runs of
    /// [`Critical::point`] start and end at such parameters. A run can be
    /// far shorter than the uniform sampling step (a vertex next to the edge
    /// it sees, an edge ending next to another), so the sweep samples around
    /// these too.
    fn critical_params(&self, event: &Event) -> Vec<f64> {
        let mut out = Vec::new();
        if let Some(((w0, w1), l1, l2)) = self.swept_edges(event) {
            for (l, other) in [(l1, l2), (l2, l1)] {
                for y in l {
                    push_through(w0, w1, y, other, &mut out);
                }
            }
            return out;
        }
        match *event {
            Event::EdgeEdgeEdge {
                edges: [e1, e2, e3],
            } if self.point_and_edge(event).is_none() => {
                let (l1, l2, l3) = (self.edge(e1), self.edge(e2), self.edge(e3));
                for (l, other) in [(l2, l3), (l3, l2)] {
                    for y in l {
                        push_through(l1[0], l1[1], y, other, &mut out);
                    }
                }
            }
            Event::VertexEdge { .. } | Event::EdgeEdgeEdge { .. } => {
                self.source_chord_params(event, &mut out);
            }
            _ => {}
        }
        out
    }

    /// For EV (or EEE through a crossing of two edges): the parameters of
    /// the critical lines through the ends of the chord of the event's plane
    /// across the source, which bound the valid run, appended to `out`.
    fn source_chord_params(&self, event: &Event, out: &mut Vec<f64>) {
        let Some((v, l)) = self.point_and_edge(event) else {
            return;
        };
        let n = (l[0] - v).cross(l[1] - v);
        let Some(source) = &self.r.source else {
            return;
        };
        let src = &source.vertices;
        for k in 0..src.len() {
            let (a, b) = (src[k], src[(k + 1) % src.len()]);
            let (da, db) = (n.dot(a - v), n.dot(b - v));
            if (da <= 0.0) != (db <= 0.0) {
                let w = a + (b - a) * (da / (da - db));
                if let Some((t, _)) = meet(w, v - w, l[0], l[1]) {
                    if (0.0..=1.0).contains(&t) {
                        out.push(t);
                    }
                }
            }
        }
    }

    /// For EEE of three scene edges (none crossing another): where the line
    /// through the point of the first edge at parameter `t` and meeting the
    /// other two reaches the light's plane, inside the source or not, in the
    /// light's frame.
    fn light_point(&self, event: &Event, t: f64) -> Option<DVec2> {
        let Event::EdgeEdgeEdge {
            edges: [e1, e2, e3],
        } = *event
        else {
            return None;
        };
        let (l1, l2, l3) = (self.edge(e1), self.edge(e2), self.edge(e3));
        let x = l1[0] + (l1[1] - l1[0]) * t;
        let d = transversal(x, l2, l3)?;
        let light = self.scene.light();
        let denom = light.plane.normal.dot(d);
        if denom == 0.0 {
            return None;
        }
        let w = x - d * (light.plane.signed_distance(x) / denom);
        Some(light.frame.to_local(w)).filter(|w| w.is_finite())
    }

    /// Parameters between samples `ts` where the EEE's critical lines may
    /// cross the source unseen: where the light-plane points of two
    /// consecutive samples, both outside the source, span a chord through
    /// its interior (a run far shorter than a sampling step when the source
    /// is small beside the edges). Each such step is sampled finer,
    /// recursively.
    ///
    /// A chord only touching the source, or running along one of its edges,
    /// passes no interior: when the critical surface contains a source edge
    /// every light-plane point lies on that edge, and counting the touch as
    /// a crossing split every step 16 times over (5 million samples for one
    /// event of a 33-polygon scene, a minute of meshing).
    fn source_crossings(&self, event: &Event, ts: &[f64]) -> Vec<f64> {
        let mut out = Vec::new();
        let inside = |w: DVec2| winding_number(&self.source_local, w) != 0;
        let n = self.source_local.len();
        let meets = |a: DVec2, b: DVec2| {
            inside(a)
                || inside(b)
                || inside(0.5 * (a + b))
                || (0..n).any(|k| {
                    let (p, q) = (self.source_local[k], self.source_local[(k + 1) % n]);
                    segments_cross(a, b, p, q)
                })
        };
        let mut stack: Vec<(f64, f64, u32)> = ts.windows(2).map(|w| (w[0], w[1], 0)).collect();
        while let Some((t0, t1, depth)) = stack.pop() {
            let (Some(a), Some(b)) = (self.light_point(event, t0), self.light_point(event, t1))
            else {
                continue;
            };
            if inside(a) || inside(b) || !meets(a, b) || depth >= SOURCE_CROSSING_DEPTH {
                continue;
            }
            let m = 0.5 * (t0 + t1);
            out.push(m);
            stack.push((t0, m, depth + 1));
            stack.push((m, t1, depth + 1));
        }
        out
    }
}
