//! The hidden parts of event traces, cut off before they are arranged
//! (paper Sec. II-B; `docs/ARCHITECTURE.md`, *Visual events*).
//!
//! An event changes the backprojection at a trace point `P` only where the
//! light along its critical lines is visible from `P`, and only where its
//! generators project onto the light at all. Only what surely cannot change
//! the structure is cut; what is left uncut only costs arrangement edges
//! that merging removes.
//!
//! * **Plane events** (a polygon seen edge-on, two parallel edges): the
//!   critical lines fill the event's plane `Π` between `P` and the section
//!   of the light by `Π`. Such an event matters only where each generator's
//!   projection from `P` meets the light's section (its 2D penumbra on the
//!   trace); elsewhere the trace goes.
//! * **EEE** (a ruled quadric, not a plane): piece by piece of the traced
//!   chain, where one polygon hides the critical line deep inside, see
//!   [`Ruled`].
//!
//! Every other event is left whole. Cutting EV traces with an apex by the
//! blockers' sections in `Π`, and plane events where one blocker's section
//! hides the light's section within `Π`, made meshes miss events: a
//! blocker hiding the event within `Π` need not hide it beside `Π`, and
//! checking every face of the overlays of several lights' meshes found
//! faces with the wrong structure on random scenes. Those rules are gone.

use glam::{DVec2, DVec3};

use super::{Event, Receiver, Trace};
use crate::geometry::plane::polygon_plane_section;
use crate::geometry::tolerance::END_SNAP;
use crate::geometry::Plane;
use crate::scene::Scene;
use crate::topology::{EdgeId, PolygonId};

/// A plane event's generators (each a polygon's or an edge's points) and
/// the point of them that spans `Π` with the trace best.
struct PlaneEvent {
    through: DVec3,
    generators: Vec<Vec<DVec3>>,
}

impl PlaneEvent {
    fn new(scene: &Scene, r: &Receiver, t: &Trace) -> Option<PlaneEvent> {
        let topo = scene.topology();
        let generators = match t.event {
            Event::FacePlane { polygon } => {
                vec![scene.polygons()[polygon as usize].vertices.clone()]
            }
            Event::ParallelEdges { edges } => edges
                .iter()
                .map(|&e| topo.edge(e).map(|v| topo.vertex(v)).to_vec())
                .collect(),
            _ => return None,
        };
        let all: Vec<DVec3> = generators.iter().flatten().copied().collect();
        Some(PlaneEvent {
            through: farthest_from(r, t, &all)?,
            generators,
        })
    }
}

/// The point of `points` farthest from the line of trace `t` (it spans the
/// event's plane with the trace best).
fn farthest_from(r: &Receiver, t: &Trace, points: &[DVec3]) -> Option<DVec3> {
    let (wa, wb) = (r.frame.to_world(t.a), r.frame.to_world(t.b));
    let off = |x: &DVec3| (*x - wa).cross(wb - wa).length_squared();
    points
        .iter()
        .copied()
        .max_by(|x, y| off(x).total_cmp(&off(y)))
}

/// The parts of trace `t` that may change the structure, appended to
/// `out`; returns how many. Visible pieces no longer than `merge` (the
/// arrangement's node merging distance) are dropped.
pub fn visible_parts(
    scene: &Scene,
    r: &Receiver,
    t: &Trace,
    merge: f64,
    out: &mut Vec<Trace>,
) -> usize {
    let len = (t.b - t.a).length();
    let keep = if len > 0.0 { merge / len } else { 0.0 };
    let mut hidden = super::silhouette::hidden_intervals(scene, r, t, keep);
    if let Some(ruled) = Ruled::new(scene, &t.event) {
        if ruled.hidden(scene, r, t) {
            return 0;
        }
    } else if let Some(pe) = PlaneEvent::new(scene, r, t) {
        if let Some(plane) = EventPlane::new(scene, r, t, pe.through) {
            hidden.extend(plane.outside_penumbra(scene, r, &pe.generators));
        }
    }
    let before = out.len();
    let mut from = 0.0;
    let keep = |s0: f64, s1: f64, out: &mut Vec<Trace>| {
        if (s1 - s0) * len > merge {
            out.push(piece(t, s0, s1));
        }
    };
    // A hidden part ending within a few merge distances of an end of the
    // trace hides that end too: the stub left there would end in a second
    // node beside the trace's end node, too close to it for a face between
    // them to mean anything (and the interpolants' contact handling sees two
    // corners where there is one).
    let snap = END_SNAP * merge / len.max(f64::MIN_POSITIVE);
    for (lo, hi) in merged(hidden) {
        let (lo, hi) = (
            if lo <= snap { 0.0 } else { lo },
            if hi >= 1.0 - snap { 1.0 } else { hi },
        );
        keep(from, lo, out);
        from = hi;
    }
    keep(from, 1.0, out);
    out.len() - before
}

/// The part of `t` between parameters `s0` and `s1`.
fn piece(t: &Trace, s0: f64, s1: f64) -> Trace {
    let at = |s: f64| {
        if s <= 0.0 {
            t.a
        } else if s >= 1.0 {
            t.b
        } else {
            t.a + (t.b - t.a) * s
        }
    };
    Trace {
        event: t.event,
        a: at(s0),
        b: at(s1),
    }
}

/// Intervals of `[0, 1]`, sorted and merged where they overlap.
fn merged(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(v.len());
    for (lo, hi) in v {
        match out.last_mut() {
            Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
            _ => out.push((lo, hi)),
        }
    }
    out
}

/// The plane `Π` of one trace's critical lines, with 2D coordinates in which
/// the trace runs along the first axis.
struct EventPlane {
    origin: DVec3,
    normal: DVec3,
    e1: DVec3,
    e2: DVec3,
    /// Trace ends in the plane's coordinates.
    pa: DVec2,
    pb: DVec2,
    /// Points this close to the receiver's plane give no projection.
    near: f64,
}

impl EventPlane {
    /// The plane through trace `t` and point `through`, if they span one.
    fn new(scene: &Scene, r: &Receiver, t: &Trace, through: DVec3) -> Option<EventPlane> {
        let tol = scene.tolerance();
        let (wa, wb) = (r.frame.to_world(t.a), r.frame.to_world(t.b));
        let normal = crate::geometry::normalize_robust((wa - through).cross(wb - through))?;
        let e1 = crate::geometry::normalize_robust(wb - wa)?;
        let e2 = normal.cross(e1);
        let mut plane = EventPlane {
            origin: through,
            normal,
            e1,
            e2,
            pa: DVec2::ZERO,
            pb: DVec2::ZERO,
            near: tol.point_on_polygon,
        };
        (plane.pa, plane.pb) = (plane.to2(wa), plane.to2(wb));
        // The point must stand clear of the trace's line.
        (plane.pa.y.abs() > tol.point_on_polygon).then_some(plane)
    }

    fn to2(&self, x: DVec3) -> DVec2 {
        let d = x - self.origin;
        DVec2::new(d.dot(self.e1), d.dot(self.e2))
    }

    /// The trace parameter where the line from `apex` through `x` meets the trace's line.
    fn param(&self, apex: DVec2, x: DVec2) -> f64 {
        (self.pa - apex).perp_dot(x - apex) / (x - apex).perp_dot(self.pb - self.pa)
    }

    /// A plane event: the trace intervals beyond where some generator's
    /// projection from the trace point reaches the section of the effective
    /// source by `Π` (the lines from the section's ends through the
    /// generator's points bound its 2D penumbra on the trace).
    fn outside_penumbra(
        &self,
        scene: &Scene,
        r: &Receiver,
        generators: &[Vec<DVec3>],
    ) -> Vec<(f64, f64)> {
        let Some(source) = &r.source else {
            return Vec::new();
        };
        let plane = Plane::from_point_normal(self.origin, self.normal);
        let Some(&(s0, s1)) = polygon_plane_section(&source.vertices, &plane, 0.0).first() else {
            return Vec::new();
        };
        let h = |x: DVec3| r.plane.signed_distance(x);
        if !(h(s0) > self.near && h(s1) > self.near) {
            return Vec::new();
        }
        let (a0, a1) = (self.to2(s0), self.to2(s1));
        // The lines from the section's ends through a generator point reach
        // the trace beyond it only if the point is lower than both ends
        // above the receiver's plane (which need not be parallel to the
        // light's).
        let eps = scene.tolerance().point_on_polygon;
        let top = h(s0).min(h(s1)) - eps;
        let light = &scene.light().plane;
        let between = |x: DVec3| h(x) > eps && h(x) < top && light.signed_distance(x) > eps;
        let mut out = Vec::new();
        for g in generators.iter().filter(|g| g.iter().all(|&x| between(x))) {
            let ts = g.iter().flat_map(|&x| {
                let x = self.to2(x);
                [self.param(a0, x), self.param(a1, x)]
            });
            let (lo, hi) = ts.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
                (lo.min(t), hi.max(t))
            });
            if lo.is_finite() && hi.is_finite() {
                out.push((f64::NEG_INFINITY, lo));
                out.push((hi, f64::INFINITY));
            }
        }
        out
    }
}

/// The critical lines of an EEE event with two scene edges `l1`, `l2`
/// (and a source edge, or a third scene edge `l3`): from a trace point
/// `P`, the one line through `P` meeting both edges, up to the light's
/// plane. They sweep a ruled quadric, not a plane, so the hidden parts of
/// its trace (a chain of short segments, Sec. II-B) are found piece by
/// piece: a piece goes when one polygon hides both of its ends deep inside
/// (by a quarter of the distance between the two crossings, far more than
/// the crossing can stray between two points of a chain that follows the
/// curve within [`super::CURVE_TOLERANCE`]).
struct Ruled {
    l1: [DVec3; 2],
    l2: [DVec3; 2],
    l3: Option<[DVec3; 2]>,
    own: Vec<PolygonId>,
}

impl Ruled {
    fn new(scene: &Scene, event: &Event) -> Option<Ruled> {
        let topo = scene.topology();
        let seg = |e: EdgeId| {
            let [a, b] = topo.edge(e);
            [topo.vertex(a), topo.vertex(b)]
        };
        let (edges, l3) = match *event {
            Event::SourceEdgeEdgeEdge { edges, .. } => (edges.to_vec(), None),
            Event::EdgeEdgeEdge { edges } => (edges.to_vec(), Some(seg(edges[2]))),
            _ => return None,
        };
        let mut own: Vec<PolygonId> = edges
            .iter()
            .flat_map(|&e| topo.edge_polygons(e).iter().copied())
            .collect();
        own.sort_unstable();
        own.dedup();
        Some(Ruled {
            l1: seg(edges[0]),
            l2: seg(edges[1]),
            l3,
            own,
        })
    }

    /// The critical line through receiver point `p`: `p` and where it
    /// meets the light's plane; `None` where it is degenerate or misses
    /// the third edge.
    fn line(&self, scene: &Scene, p: DVec3) -> Option<(DVec3, DVec3)> {
        let tol = scene.tolerance();
        let d = super::critical::transversal(p, self.l1, self.l2)?;
        let light = &scene.light().plane;
        let (h, slope) = (light.signed_distance(p), light.normal.dot(d));
        if h <= 0.0 || slope == 0.0 {
            return None;
        }
        let s = p - d * (h / slope);
        if let Some(l3) = self.l3 {
            let n = (l3[1] - l3[0]).cross(s - p);
            let off = n.dot(p - l3[0]).abs() / n.length();
            if !(off <= tol.point_on_polygon) {
                return None;
            }
        }
        Some((p, s))
    }

    /// Whether one polygon hides both ends of trace piece `t` deep inside.
    fn hidden(&self, scene: &Scene, r: &Receiver, t: &Trace) -> bool {
        let (Some(a), Some(b)) = (
            self.line(scene, r.frame.to_world(t.a)),
            self.line(scene, r.frame.to_world(t.b)),
        ) else {
            return false;
        };
        let Some((id, _)) = self.first_blocker(scene, a) else {
            return false;
        };
        let (Some(xa), Some(xb)) = (crossing(scene, id, a), crossing(scene, id, b)) else {
            return false;
        };
        let deep = 0.25 * xa.distance(xb) + scene.tolerance().weld;
        let inside = |x: DVec3| depth(scene, id, x) >= deep;
        inside(xa) && inside(xb)
    }

    /// The nearest polygon (not of the event's edges) whose interior the
    /// open segment `(p, s)` crosses.
    fn first_blocker(&self, scene: &Scene, (p, s): (DVec3, DVec3)) -> Option<(PolygonId, f64)> {
        let d = s - p;
        let len = d.length();
        if len == 0.0 {
            return None;
        }
        let eps = scene.tolerance().ray_epsilon / len;
        scene.bvh().closest_hit(p, d, eps, 1.0 - eps, |id, t_max| {
            if self.own.contains(&id) {
                return None;
            }
            let t = scene.intersect_polygon(id, p, d, eps, t_max)?;
            (depth(scene, id, p + d * t) > 0.0).then_some(t)
        })
    }
}

/// Where critical line `(p, s)` crosses polygon `id`'s plane, strictly
/// between its ends.
fn crossing(scene: &Scene, id: PolygonId, (p, s): (DVec3, DVec3)) -> Option<DVec3> {
    let plane = &scene.geometry(id as usize).plane;
    let (dp, ds) = (plane.signed_distance(p), plane.signed_distance(s));
    ((dp > 0.0) != (ds > 0.0) && dp != 0.0 && ds != 0.0).then(|| p + (s - p) * (dp / (dp - ds)))
}

/// How far inside polygon `id` the point `x` of its plane lies (0 outside).
fn depth(scene: &Scene, id: PolygonId, x: DVec3) -> f64 {
    let g = scene.geometry(id as usize);
    let q = g.frame.to_local(x);
    if crate::geometry::polygon2d::winding_number(&g.local, q) == 0 {
        return 0.0;
    }
    crate::geometry::polygon2d::distance_to_boundary(&g.local, q)
}
