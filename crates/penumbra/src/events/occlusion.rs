//! The hidden parts of event traces, cut off before they are arranged
//! (paper Sec. II-B; `docs/ARCHITECTURE.md`, *Visual events*).
//!
//! An event changes the backprojection at a trace point `P` only where the
//! light along its critical lines is visible from `P`. Where another
//! polygon's interior crosses every critical line of `P` between `P` and the
//! light, that polygon's projection covers the place on the light where the
//! event happens, for `P` and every point near it: the structure does not
//! change across the trace there, and the arrangement need not carry it. Only
//! what is surely hidden is cut; what is left uncut only costs arrangement
//! edges that merging removes.
//!
//! * **EV with an apex.** The critical lines of an EV(source vertex, edge) or
//!   EV(source edge, vertex) all pass through one point `O` (the source
//!   vertex or the scene vertex) and lie in the event's plane
//!   `Π`. From `P` the line runs through `O` to the light, which it reaches at
//!   `O` itself or where it meets the light's plane. These segments sweep the
//!   triangle `O Pa Pb` (and `O S(Pa) S(Pb)` beyond a scene vertex); a
//!   polygon crossing `Π` meets it in a segment, whose part inside a
//!   triangle, seen from `O`, covers an interval of the trace: hidden.
//! * **Plane events without an apex** (a polygon seen edge-on, two parallel
//!   edges, and EV events whose plane holds a third
//!   generator, e.g. an edge parallel to a source edge): the critical lines
//!   fill `Π` between `P` and
//!   the section of the light by `Π`. Hidden where one polygon's section hides
//!   both ends of the light's section from `P` (then it hides all of it).
//!   A polygon seen edge-on or two parallel edges matter only where each
//!   generator's projection from `P` meets the light's section (its 2D
//!   penumbra on the trace); elsewhere the trace goes too.
//! * **EEE** (a ruled quadric, not a plane): piece by piece of the traced
//!   chain, see [`Ruled`].
//!
//! EV(vertex, edge), discovered from structures and few, are left whole.
//! Sections through an apex, polygons lying in `Π` or only touching it, and
//! the polygons of the event's own generators are left alone.

use glam::{DVec2, DVec3};

use super::{Event, Receiver, Trace};
use crate::accel::Aabb;
use crate::geometry::plane::{polygon_plane_section, section_by_heights};
use crate::geometry::predicates::{in_plane, parallel};
use crate::geometry::Plane;
use crate::scene::Scene;
use crate::topology::{EdgeId, PolygonId};

/// How the critical lines of a planar event lie in its plane `Π`.
enum Planar {
    /// Every one passes through `apex`; `beyond`: they go on past it to the
    /// light's plane (the apex is a scene vertex, not a light vertex).
    Apex { apex: DVec3, beyond: bool },
    /// They fill `Π` up to the light's section `section` (`None`: the
    /// section of the effective source by `Π`); `through` spans `Π` with the
    /// trace. Each of `generators` (point sets in `Π`) must project onto
    /// the light's section for the event to happen there.
    Umbra {
        through: DVec3,
        section: Option<(DVec3, DVec3)>,
        generators: Vec<Vec<DVec3>>,
    },
}

/// How the critical lines of `t`'s event lie, with the polygons of its
/// generators (which touch `Π` without hiding anything); `None` for the
/// events that are not planar (left to [`Ruled`] or whole).
fn planar(scene: &Scene, r: &Receiver, t: &Trace) -> Option<(Planar, Vec<PolygonId>)> {
    let topo = scene.topology();
    let source = r.source.as_ref()?;
    let n = source.vertices.len();
    let src = |i: usize| source.vertices[i % n];
    let dir = |e: EdgeId| {
        let [a, b] = topo.edge(e);
        topo.vertex(b) - topo.vertex(a)
    };
    let of_edges = |edges: &[EdgeId]| -> Vec<PolygonId> {
        edges
            .iter()
            .flat_map(|&e| topo.edge_polygons(e).iter().copied())
            .collect()
    };
    // Whether another edge at vertex `v` lies in the plane of normal `normal`:
    // then lines through it are critical too, and the vertex is no apex.
    let edge_in_plane = |v, normal: DVec3| {
        topo.vertex_edges(v)
            .iter()
            .any(|&e| in_plane(dir(e), normal))
    };
    let umbra = |through, section| Planar::Umbra {
        through,
        section,
        generators: Vec::new(),
    };
    let planar = match t.event {
        Event::SourceVertexEdge {
            source_vertex,
            edge,
        } => {
            let i = source_vertex as usize;
            let w = *source.vertices.get(i)?;
            // An edge parallel to a source edge at the vertex (an order-1
            // event, [`Event::order`]) projects along that whole source edge.
            let along = [i + 1, i + n - 1]
                .into_iter()
                .find(|&k| parallel(dir(edge), src(k) - w));
            let rule = match along {
                Some(k) => umbra(w, Some((w, src(k)))),
                None => Planar::Apex {
                    apex: w,
                    beyond: false,
                },
            };
            // Polygons at the edge's ends meet `Π` where the edge ends, at the
            // side of the fan: near a box's corner a blocker that only grazes.
            let [a, b] = topo.edge(edge);
            let mut around: Vec<EdgeId> = topo.vertex_edges(a).to_vec();
            around.extend_from_slice(topo.vertex_edges(b));
            (rule, of_edges(&around))
        }
        // A horizon edge lies in the receiver's plane: its events' traces are
        // the horizon line itself.
        Event::SourceEdgeVertex {
            source_edge,
            vertex,
        } if !super::critical::horizon_edge(source, source_edge) => {
            let j = source_edge as usize;
            let v = topo.vertex(vertex);
            let rule = if edge_in_plane(vertex, (src(j + 1) - src(j)).cross(v - src(j))) {
                umbra(v, Some((src(j), src(j + 1))))
            } else {
                Planar::Apex {
                    apex: v,
                    beyond: true,
                }
            };
            (rule, of_edges(topo.vertex_edges(vertex)))
        }
        Event::FacePlane { polygon } => {
            let vs = &scene.polygons()[polygon as usize].vertices;
            let rule = Planar::Umbra {
                through: farthest_from(r, t, vs)?,
                section: None,
                generators: vec![vs.clone()],
            };
            (rule, vec![polygon])
        }
        Event::ParallelEdges { edges } => {
            let ends: Vec<DVec3> = edges
                .iter()
                .flat_map(|&e| topo.edge(e).map(|v| topo.vertex(v)))
                .collect();
            let rule = Planar::Umbra {
                through: farthest_from(r, t, &ends)?,
                section: None,
                generators: vec![ends[..2].to_vec(), ends[2..].to_vec()],
            };
            (rule, of_edges(&edges))
        }
        _ => return None,
    };
    Some(planar)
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

/// The parts of trace `t` not hidden behind other polygons, appended to
/// `out`; returns how many. A hidden interval ends on the trace of the event
/// where a blocker's edge starts to hide (up to rounding, which the
/// arrangement's merging absorbs); visible pieces no longer than `merge` (the
/// arrangement's node merging distance) are gaps between abutting blockers
/// and are dropped.
pub fn visible_parts(
    scene: &Scene,
    r: &Receiver,
    t: &Trace,
    merge: f64,
    out: &mut Vec<Trace>,
) -> usize {
    if let Some(ruled) = Ruled::new(scene, &t.event) {
        if ruled.hidden(scene, r, t) {
            return 0;
        }
        out.push(*t);
        return 1;
    }
    let hidden = planar(scene, r, t)
        .and_then(|(rule, own)| {
            let through = match rule {
                Planar::Apex { apex, .. } => apex,
                Planar::Umbra { through, .. } => through,
            };
            let plane = EventPlane::new(scene, r, t, through)?;
            Some(match rule {
                Planar::Apex { apex, beyond } => plane.hidden_ev(scene, r, t, apex, beyond, &own),
                Planar::Umbra {
                    section,
                    generators,
                    ..
                } => plane.hidden_plane(scene, r, t, section, &generators, &own),
            })
        })
        .unwrap_or_default();
    let len = (t.b - t.a).length();
    let before = out.len();
    let mut from = 0.0;
    let keep = |s0: f64, s1: f64, out: &mut Vec<Trace>| {
        if (s1 - s0) * len > merge {
            out.push(piece(t, s0, s1));
        }
    };
    for (lo, hi) in merged(hidden) {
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
/// the trace runs along the first axis, and the polygons crossing it.
struct EventPlane {
    origin: DVec3,
    normal: DVec3,
    e1: DVec3,
    e2: DVec3,
    /// Trace ends in the plane's coordinates.
    pa: DVec2,
    pb: DVec2,
    /// Sections passing closer than this to a fan's apex are left alone.
    near_apex: f64,
    /// Heights from `Π` within this are in it.
    weld: f64,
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
            near_apex: tol.point_on_polygon,
            weld: tol.weld,
        };
        (plane.pa, plane.pb) = (plane.to2(wa), plane.to2(wb));
        // The point must stand clear of the trace's line.
        (plane.pa.y.abs() > tol.point_on_polygon).then_some(plane)
    }

    fn to2(&self, x: DVec3) -> DVec2 {
        let d = x - self.origin;
        DVec2::new(d.dot(self.e1), d.dot(self.e2))
    }

    /// The fan of segments from `apex` (`height` above the plane holding
    /// `qa qb`) to the segment `qa qb`, if it is not degenerate.
    fn fan(&self, apex: DVec3, qa: DVec3, qb: DVec3, height: f64) -> Option<Fan> {
        (height > self.near_apex).then(|| Fan::new(self.to2(apex), self.to2(qa), self.to2(qb)))
    }

    /// The trace parameter where the line from `apex` through `x` meets the trace's line.
    fn param(&self, apex: DVec2, x: DVec2) -> f64 {
        (self.pa - apex).perp_dot(x - apex) / (x - apex).perp_dot(self.pb - self.pa)
    }

    /// Every section with `Π` of a polygon crossing it inside `bounds`
    /// (not one of `own`), in the plane's coordinates.
    fn sections(
        &self,
        scene: &Scene,
        receiver: &Plane,
        own: &[PolygonId],
        bounds: Aabb,
        mut f: impl FnMut(DVec2, DVec2),
    ) {
        let (lo, hi) = (bounds.min - self.weld, bounds.max + self.weld);
        let (n, c) = (self.normal, self.normal.dot(self.origin));
        let straddles = |b: &Aabb| {
            b.max.cmpge(lo).all()
                && b.min.cmple(hi).all()
                && !b.below_plane(n, c, self.weld)
                && !b.below_plane(-n, -c, self.weld)
        };
        scene.bvh().for_each_candidate(straddles, |id| {
            if own.contains(&id) || !straddles(&scene.geometry(id as usize).bounds) {
                return;
            }
            let vs = &scene.polygons()[id as usize].vertices;
            // A polygon lying in the receiver's plane or the light's touches
            // the fans' far sides from outside.
            let lies_in = |p: &Plane| vs.iter().all(|&v| p.signed_distance(v).abs() <= self.weld);
            if lies_in(receiver) || lies_in(&scene.light().plane) {
                return;
            }
            let ds: Vec<f64> = vs
                .iter()
                .map(|&v| {
                    let d = n.dot(v - self.origin);
                    if d.abs() <= self.weld {
                        0.0
                    } else {
                        d
                    }
                })
                .collect();
            // Only a polygon with vertices strictly on both sides crosses `Π`
            // through its interior; one lying in it or touching it hides nothing.
            if !(ds.iter().any(|&d| d > 0.0) && ds.iter().any(|&d| d < 0.0)) {
                return;
            }
            for (a, b) in section_by_heights(vs, &ds, n) {
                f(self.to2(a), self.to2(b));
            }
        });
    }

    /// The trace interval over which a section `c d` hides `fan`'s apex:
    /// the part of it in the fan, seen from the apex.
    fn shadow(&self, fan: &Fan, c: DVec2, d: DVec2) -> Option<(f64, f64)> {
        let (c0, dir) = (c - fan.apex, d - c);
        let len = dir.length();
        // A section along a line through the apex covers one direction.
        if len == 0.0 || c0.perp_dot(dir).abs() <= self.near_apex * len {
            return None;
        }
        let (s0, s1) = clip(c, d, &fan.halves)?;
        let (t0, t1) = (self.param(fan.apex, s0), self.param(fan.apex, s1));
        let (t0, t1) = (t0.min(t1).max(0.0), t0.max(t1).min(1.0));
        (t0.is_finite() && t1.is_finite() && t1 > t0).then_some((t0, t1))
    }

    /// EV: the trace intervals where some polygon hides the apex (the
    /// light behind it) from the trace point.
    fn hidden_ev(
        &self,
        scene: &Scene,
        r: &Receiver,
        t: &Trace,
        o: DVec3,
        beyond: bool,
        own: &[PolygonId],
    ) -> Vec<(f64, f64)> {
        let tol = scene.tolerance();
        let (wa, wb) = (r.frame.to_world(t.a), r.frame.to_world(t.b));
        let mut pts = vec![o, wa, wb];
        // Receiver side: strictly above the receiver's plane (polygons lying
        // in it touch the trace without hiding it).
        let mut fans: Vec<Fan> = self
            .fan(o, wa, wb, r.plane.signed_distance(o))
            .into_iter()
            .collect();
        if beyond {
            let light = &scene.light().plane;
            let d_o = light.signed_distance(o);
            let to_light = |w: DVec3| {
                let d_w = light.signed_distance(w);
                (d_o > tol.point_on_polygon && d_w > d_o).then(|| w + (o - w) * (d_w / (d_w - d_o)))
            };
            if let (Some(sa), Some(sb)) = (to_light(wa), to_light(wb)) {
                fans.extend(self.fan(o, sa, sb, d_o));
                pts.extend([sa, sb]);
            }
        }
        if fans.is_empty() {
            return Vec::new();
        }
        let mut out = Vec::new();
        self.sections(scene, &r.plane, own, Aabb::from_points(&pts), |c, d| {
            out.extend(fans.iter().filter_map(|fan| self.shadow(fan, c, d)));
        });
        out
    }

    /// A plane event (a polygon seen edge-on, two parallel edges): the trace
    /// intervals where one polygon hides, from the trace point, the whole
    /// section of the effective source by `Π`, where the event's edges project.
    fn hidden_plane(
        &self,
        scene: &Scene,
        r: &Receiver,
        t: &Trace,
        section: Option<(DVec3, DVec3)>,
        generators: &[Vec<DVec3>],
        own: &[PolygonId],
    ) -> Vec<(f64, f64)> {
        let Some(source) = &r.source else {
            return Vec::new();
        };
        let plane = Plane::from_point_normal(self.origin, self.normal);
        let Some((s0, s1)) = section.or_else(|| {
            polygon_plane_section(&source.vertices, &plane, 0.0)
                .first()
                .copied()
        }) else {
            return Vec::new();
        };
        let (wa, wb) = (r.frame.to_world(t.a), r.frame.to_world(t.b));
        let h = |x: DVec3| r.plane.signed_distance(x);
        let (Some(f0), Some(f1)) = (self.fan(s0, wa, wb, h(s0)), self.fan(s1, wa, wb, h(s1)))
        else {
            return Vec::new();
        };
        let mut out = Vec::new();
        // Beyond where a generator's projection reaches the light's section
        // (its 2D penumbra on the trace), the event does not happen. The
        // lines from the section's ends through a generator point reach the
        // trace beyond it only if the point is lower than both ends above
        // the receiver's plane (which need not be parallel to the light's).
        let eps = scene.tolerance().point_on_polygon;
        let top = h(s0).min(h(s1)) - eps;
        let light = &scene.light().plane;
        let between = |x: DVec3| h(x) > eps && h(x) < top && light.signed_distance(x) > eps;
        for g in generators.iter().filter(|g| g.iter().all(|&x| between(x))) {
            let ts = g.iter().flat_map(|&x| {
                let x = self.to2(x);
                [self.param(f0.apex, x), self.param(f1.apex, x)]
            });
            let (lo, hi) = ts.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
                (lo.min(t), hi.max(t))
            });
            if lo.is_finite() && hi.is_finite() {
                out.push((f64::NEG_INFINITY, lo));
                out.push((hi, f64::INFINITY));
            }
        }
        self.sections(
            scene,
            &r.plane,
            own,
            Aabb::from_points(&[s0, s1, wa, wb]),
            |c, d| {
                if let (Some(a), Some(b)) = (self.shadow(&f0, c, d), self.shadow(&f1, c, d)) {
                    if a.1.min(b.1) > a.0.max(b.0) {
                        out.push((a.0.max(b.0), a.1.min(b.1)));
                    }
                }
            },
        );
        out
    }
}

/// The segments from an apex to a far segment: a closed triangle, as three
/// half-planes `n . x >= c`. Its far side lies in the receiver's or the
/// light's plane; polygons lying in those planes, which touch it without
/// crossing the fan, are never blockers ([`EventPlane::sections`]).
struct Fan {
    apex: DVec2,
    halves: [(DVec2, f64); 3],
}

impl Fan {
    fn new(apex: DVec2, qa: DVec2, qb: DVec2) -> Fan {
        let (qa, qb) = (qa - apex, qb - apex);
        // Inward normals of the sides through the apex and of the far side.
        let orient = qa.perp_dot(qb).signum();
        let side_a = DVec2::new(-qa.y, qa.x) * orient;
        let side_b = DVec2::new(qb.y, -qb.x) * orient;
        let far = (qb - qa).perp() * orient;
        let far = far / far.length();
        let shift = |(n, c): (DVec2, f64)| (n, c + n.dot(apex));
        Fan {
            apex,
            halves: [
                shift((side_a, 0.0)),
                shift((side_b, 0.0)),
                shift((far, far.dot(qa))),
            ],
        }
    }
}

/// The part of segment `c d` inside the half-planes (Cyrus-Beck).
fn clip(c: DVec2, d: DVec2, halves: &[(DVec2, f64); 3]) -> Option<(DVec2, DVec2)> {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for &(n, k) in halves {
        let (fc, fd) = (n.dot(c) - k, n.dot(d) - k);
        if fc < 0.0 && fd < 0.0 {
            return None;
        }
        if fc < 0.0 {
            t0 = t0.max(fc / (fc - fd));
        } else if fd < 0.0 {
            t1 = t1.min(fc / (fc - fd));
        }
    }
    (t1 > t0).then(|| (c + (d - c) * t0, c + (d - c) * t1))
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
