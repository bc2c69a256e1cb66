//! The discovery loop of one receiver (paper Sec. II-B): arrange the traces
//! found so far, read the backprojection structure of every face a new trace
//! touched, propose the events those structures can meet in, trace the new
//! ones, and go round until none is new.

use std::time::Instant;

use glam::DVec2;
use rayon::prelude::*;
use rustc_hash::FxHashSet as HashSet;

use super::{injected_fault, MeshFailure};
use crate::arrangement::{Arrangement, Builder, Segment};
use crate::backprojection::{from_point, Instance, Structure};
use crate::events::{self, Event, EventCounts, Receiver, Trace};
use crate::geometry::box_index::bounding_box;
use crate::geometry::clip::clip_to_polygon;
use crate::geometry::polygon2d::winding_number;
use crate::geometry::tolerance::{ARRANGEMENT_MERGE, PROBE_OFFSET};
use crate::scene::Scene;

/// Whether every source label of an instance indexes a vertex of an effective
/// source with `n` vertices (the one per receiver that its faces are evaluated with).
fn fits_source(instance: &Instance, n: usize) -> bool {
    use crate::backprojection::Label;
    let mut labels = instance.loops.iter().flat_map(|l| &l.labels);
    labels.all(|l| match *l {
        Label::S(i) | Label::SE(i, _) | Label::ST(i, _) => (i as usize) < n,
        _ => true,
    })
}

/// Safety bound on events discovered per receiver: this many per polygon of
/// the scene (a receiver under n polygons meets O(n) events in practice,
/// and the tables-16 floor under 9,218 polygons about 220,000), and never
/// fewer than [`MIN_DISCOVERED_EVENTS`].
const DISCOVERED_EVENTS_PER_POLYGON: usize = 1_000;

/// The bound on discovered events of a receiver in a small scene.
const MIN_DISCOVERED_EVENTS: usize = 200_000;

/// Rounds of edge probing once the faces' sample points propose nothing new
/// ([`edge_probes`]).
const CLOSING_ROUNDS: usize = 3;

/// What discovery found on a receiver: the final arrangement with the
/// backprojection of every face (`None` after a failure that leaves the
/// receiver without a mesh), the event counts, the failures and the times.
pub(super) struct Discovered {
    /// The final arrangement and its faces' instances.
    pub found: Option<(Arrangement<Event>, Vec<Option<Instance>>)>,
    /// Events by family.
    pub counts: EventCounts,
    /// What went wrong (the mesh may still be complete but for these).
    pub failures: Vec<MeshFailure>,
    /// Seconds arranging and tracing (`t_m`).
    pub t_mesh: f64,
    /// Seconds computing backprojections (`t_bp`).
    pub t_bp: f64,
}

/// Arrange the receiver's source traces, read the structure of every face,
/// and trace the events those structures can meet in; repeat until no new
/// event turns up (`start`: when the receiver's meshing began).
pub(super) fn discover(
    scene: &Scene,
    receiver: &Receiver,
    traces: Vec<Trace>,
    counts: EventCounts,
    start: Instant,
) -> Discovered {
    let mut d = Discovery::new(scene, receiver, counts);
    let traces = d.finite(traces);
    let mut traces = d.visible(traces);
    let mut start_arr = start;
    let found = loop {
        let (arr, mut instances, dirty) = d.pass(std::mem::take(&mut traces), start_arr);
        if let Some(failure) = d.unfit_face(&arr, &instances) {
            d.failures.push(failure);
            break None;
        }
        let mut candidates = proposed_events(scene, receiver, &instances, &dirty, &d.traced);
        candidates.retain(|e| d.traced.insert(*e));
        // A face's carriers serve only its own proposals, made now (a face
        // inherited by a later pass is not asked again), and they are most
        // of an instance's size.
        instances
            .iter_mut()
            .flatten()
            .for_each(|i| i.carriers = Vec::new());
        if candidates.is_empty() && d.closing_rounds < CLOSING_ROUNDS {
            // Converged on what the faces' sample points show: probe both
            // sides of the edges between different structures (all of them
            // the first time, then those of the faces new events touched).
            let all = vec![true; arr.faces.len()];
            let which = if d.closing_rounds == 0 { &all } else { &dirty };
            d.closing_rounds += 1;
            let start_probe = Instant::now();
            let probes = edge_probes(scene, receiver, &arr, &instances, which);
            d.t_bp += start_probe.elapsed().as_secs_f64();
            let flags = vec![true; probes.len()];
            let probes: Vec<Option<Instance>> = probes.into_iter().map(Some).collect();
            candidates = proposed_events(scene, receiver, &probes, &flags, &d.traced);
            candidates.retain(|e| d.traced.insert(*e));
        }
        if candidates.is_empty() || d.over_bound() {
            break Some((arr, instances));
        }
        d.previous = Some(PassFaces::new(arr, instances));
        let start_tr = Instant::now();
        traces = d.trace(&candidates);
        traces = d.visible(traces);
        d.t_mesh += start_tr.elapsed().as_secs_f64();
        start_arr = Instant::now();
    };
    Discovered {
        found,
        counts: d.counts,
        failures: d.failures,
        t_mesh: d.t_mesh,
        t_bp: d.t_bp,
    }
}

/// The state of the discovery loop on one receiver (Sec. II-B): the
/// arrangement built so far, the events traced, the previous pass's faces
/// and what went wrong.
struct Discovery<'a> {
    scene: &'a Scene,
    receiver: &'a Receiver,
    /// Vertices of the receiver's effective source.
    source_len: usize,
    /// The receiver's bounding box and merge distance of its arrangement.
    lo: DVec2,
    hi: DVec2,
    merge: f64,
    builder: Option<Builder<Event>>,
    counts: EventCounts,
    /// Every event proposed so far.
    traced: HashSet<Event>,
    /// Events traced in the last pass with a non-empty trace.
    fresh: HashSet<Event>,
    /// The previous pass's faces, whose backprojections are reused where no
    /// newly traced event touches a face (such a face is an old one, up to
    /// snapping).
    previous: Option<PassFaces>,
    failures: Vec<MeshFailure>,
    /// Rounds of edge probing done.
    closing_rounds: usize,
    t_mesh: f64,
    t_bp: f64,
}

impl<'a> Discovery<'a> {
    fn new(scene: &'a Scene, receiver: &'a Receiver, counts: EventCounts) -> Discovery<'a> {
        let (lo, hi) = bounding_box(receiver.local.iter().copied());
        Discovery {
            scene,
            receiver,
            source_len: receiver.source.as_ref().map_or(0, |s| s.vertices.len()),
            lo,
            hi,
            // Points closer than this are one node: a tiny fraction of the
            // receiver's size, far above the round-off of trace crossings.
            merge: ARRANGEMENT_MERGE * (hi - lo).length(),
            builder: None,
            counts,
            traced: HashSet::default(),
            fresh: HashSet::default(),
            previous: None,
            failures: Vec::new(),
            closing_rounds: 0,
            t_mesh: 0.0,
            t_bp: 0.0,
        }
    }

    /// The traces with finite ends; the others are failures of their events.
    fn finite(&mut self, mut traces: Vec<Trace>) -> Vec<Trace> {
        traces.retain(|t| {
            let finite = t.a.is_finite() && t.b.is_finite();
            if !finite {
                self.failures.push(MeshFailure {
                    polygon: self.receiver.polygon,
                    event: Some(t.event),
                    message: "a point of its trace is not finite".into(),
                });
            }
            finite
        });
        traces
    }

    /// The parts of `traces` not hidden behind other polygons
    /// ([`events::visible_parts`], in parallel, in order); an event hidden
    /// along its whole trace counts as culled, and is not fresh.
    fn visible(&mut self, traces: Vec<Trace>) -> Vec<Trace> {
        let (scene, receiver, merge) = (self.scene, self.receiver, self.merge);
        let parts: Vec<Vec<Trace>> = traces
            .par_iter()
            .map(|t| {
                let mut out = Vec::new();
                events::visible_parts(scene, receiver, t, merge, &mut out);
                out
            })
            .collect();
        // Events are hidden whole only if none of their pieces shows.
        let mut shown: HashSet<Event> = HashSet::default();
        for p in parts.iter().flatten() {
            shown.insert(p.event);
        }
        let mut hidden: Vec<Event> = traces
            .iter()
            .map(|t| t.event)
            .filter(|e| !shown.contains(e))
            .collect();
        hidden.sort_unstable();
        hidden.dedup();
        for e in hidden {
            let c = self.counts.of(e.family());
            c.traced = c.traced.saturating_sub(1);
            c.culled += 1;
            self.fresh.remove(&e);
        }
        parts.into_iter().flatten().collect()
    }

    /// One pass: the new traces into the arrangement (built incrementally),
    /// and the backprojection of every face a fresh event touched. Returns
    /// the arrangement, the instances and which faces were recomputed.
    fn pass(
        &mut self,
        traces: Vec<Trace>,
        start: Instant,
    ) -> (Arrangement<Event>, Vec<Option<Instance>>, Vec<bool>) {
        let segments = receiver_segments(&traces, &self.receiver.local);
        let (lo, hi, merge) = (self.lo, self.hi, self.merge);
        let builder = self
            .builder
            .get_or_insert_with(|| Builder::new(lo, hi, merge, segments.len()));
        builder.insert(segments);
        let arr = builder.arrangement();
        self.t_mesh += start.elapsed().as_secs_f64();
        let start_bp = Instant::now();
        let dirty = match &self.previous {
            None => vec![true; arr.faces.len()],
            Some(_) => faces_touched_by(&arr, &self.fresh),
        };
        let instances = pass_instances(
            self.scene,
            self.receiver,
            &arr,
            self.previous.take(),
            &dirty,
        );
        self.t_bp += start_bp.elapsed().as_secs_f64();
        (arr, instances, dirty)
    }

    /// A face whose structure names a source vertex the effective source
    /// lacks (a numerical failure of the backprojection), if any.
    fn unfit_face(
        &self,
        arr: &Arrangement<Event>,
        instances: &[Option<Instance>],
    ) -> Option<MeshFailure> {
        let source_len = self.source_len;
        let f = (0..arr.faces.len()).find(|&f| {
            instances[f]
                .as_ref()
                .is_some_and(|inst| !fits_source(inst, source_len))
        })?;
        Some(MeshFailure {
            polygon: self.receiver.polygon,
            event: None,
            message: format!(
                "the backprojection at {} names a source vertex the receiver's \
                 effective source ({source_len} vertices) lacks",
                arr.interior_point(f)
            ),
        })
    }

    /// Whether more events were discovered than a scene of this size can
    /// have (a failure: the mesh may miss some).
    fn over_bound(&mut self) -> bool {
        let bound = (DISCOVERED_EVENTS_PER_POLYGON * self.scene.polygons().len())
            .max(MIN_DISCOVERED_EVENTS);
        let over = self.traced.len() > bound;
        if over {
            self.failures.push(MeshFailure {
                polygon: self.receiver.polygon,
                event: None,
                message: format!("more than {bound} events discovered; the mesh may miss some"),
            });
        }
        over
    }

    /// The traces of the candidate events (in parallel), counted by family;
    /// an event that fails to trace is a failure of its own.
    fn trace(&mut self, candidates: &[Event]) -> Vec<Trace> {
        self.fresh.clear();
        let mut traces = Vec::new();
        let (scene, receiver) = (self.scene, self.receiver);
        let hidden: Vec<bool> = candidates
            .par_iter()
            .map(|e| events::hidden_everywhere(scene, receiver, e))
            .collect();
        let mut shown = Vec::with_capacity(candidates.len());
        for (e, &h) in candidates.iter().zip(&hidden) {
            if h {
                let c = self.counts.of(e.family());
                c.enumerated += 1;
                c.culled += 1;
            } else {
                shown.push(*e);
            }
        }
        let candidates = &shown[..];
        let traced = trace_events(self.scene, self.receiver, candidates);
        for (e, t) in candidates.iter().zip(traced) {
            let t = t.unwrap_or_else(|message| {
                self.failures.push(MeshFailure {
                    polygon: self.receiver.polygon,
                    event: Some(*e),
                    message,
                });
                Vec::new()
            });
            let c = self.counts.of(e.family());
            c.enumerated += 1;
            if t.is_empty() {
                c.culled += 1;
            } else {
                c.traced += 1;
                self.fresh.insert(*e);
            }
            traces.extend(t);
        }
        traces
    }
}

/// The backprojection of every face of a pass's arrangement inside the
/// receiver (`None` outside it): inherited where no new event touches the
/// face (moved out of the previous pass, which is used up), else from the
/// point inside it.
fn pass_instances(
    scene: &Scene,
    receiver: &Receiver,
    arr: &Arrangement<Event>,
    previous: Option<PassFaces>,
    dirty: &[bool],
) -> Vec<Option<Instance>> {
    let heirs: Vec<Option<u32>> = match &previous {
        Some(prev) => (0..arr.faces.len())
            .into_par_iter()
            .map(|f| prev.old_face(arr, f).filter(|_| !dirty[f]))
            .collect(),
        None => vec![None; arr.faces.len()],
    };
    let mut old = previous.map_or_else(Vec::new, |prev| prev.instances);
    // Snapping can leave two faces on the sides of one old face's edges:
    // the first takes the old instance, any later one copies it.
    let mut taker = vec![u32::MAX; old.len()];
    let mut out: Vec<Option<Instance>> = vec![None; heirs.len()];
    for (f, h) in heirs.iter().enumerate() {
        let Some(o) = h.map(|o| o as usize) else {
            continue;
        };
        out[f] = match taker[o] {
            u32::MAX => {
                taker[o] = f as u32;
                old[o].take()
            }
            k => out[k as usize].clone(),
        };
    }
    out.par_iter_mut()
        .zip(&heirs)
        .enumerate()
        .filter(|(_, (_, h))| h.is_none())
        .for_each(|(f, (slot, _))| {
            let p = arr.interior_point(f);
            *slot = (winding_number(&receiver.local, p) != 0)
                .then(|| from_point(scene, &receiver.query(p)));
        });
    out
}

/// Every event the boundaries of the `dirty` faces can meet, with their own
/// features and with the hidden edges whose projections reach the source
/// (but across folds no line through the source sees as silhouettes),
/// but those traced already; sorted. (Faces no new event touches were
/// asked already, as the old faces they are.)
fn proposed_events(
    scene: &Scene,
    receiver: &Receiver,
    instances: &[Option<Instance>],
    dirty: &[bool],
    traced: &HashSet<Event>,
) -> Vec<Event> {
    // Neighbouring faces propose mostly the same events: each thread drops
    // the ones traced already and its own repeats as it goes, so that the
    // proposals of a million faces never sit in memory at once. What a face
    // proposes depends on its structure and carriers alone: a pair a
    // thread has seen already proposes nothing new.
    type Asked = HashSet<(Structure, Vec<crate::topology::EdgeId>)>;
    let mut candidates: Vec<Event> = instances
        .par_iter()
        .zip(dirty)
        .filter_map(|(inst, &d)| inst.as_ref().filter(|_| d))
        .fold(
            || (HashSet::default(), Asked::default()),
            |(mut acc, mut asked): (HashSet<Event>, Asked), inst| {
                let st = inst.structure();
                if asked.insert((st.clone(), inst.carriers.clone())) {
                    let mut out = Vec::new();
                    events::proposed_events(scene, receiver, &st, &inst.carriers, &mut out);
                    acc.extend(out.into_iter().filter(|e| !traced.contains(e)));
                }
                (acc, asked)
            },
        )
        .map(|(acc, _)| acc)
        .reduce(HashSet::default, |mut a, b| {
            a.extend(b);
            a
        })
        .into_iter()
        .collect();
    candidates.sort_unstable();
    candidates
}

/// The traces of `candidates` on the receiver, in parallel (a failure as its message).
fn trace_events(
    scene: &Scene,
    receiver: &Receiver,
    candidates: &[Event],
) -> Vec<Result<Vec<events::Trace>, String>> {
    let fault = injected_fault() == Some(receiver.polygon);
    candidates
        .par_iter()
        .enumerate()
        .map(|(k, e)| {
            if fault && k == 0 {
                return Err("injected numerical failure (PENUMBRA_FAULT_RECEIVER)".into());
            }
            events::trace(scene, receiver, e).map_err(|err| err.to_string())
        })
        .collect()
}

/// The segments of traces on a receiver: cut to the receiver polygon
/// (`local`), but for its own boundary.
fn receiver_segments(traces: &[events::Trace], local: &[DVec2]) -> Vec<Segment<Event>> {
    traces
        .iter()
        .flat_map(|t| {
            match t.event {
                Event::Boundary { .. } => vec![(t.a, t.b)],
                _ => clip_to_polygon(t.a, t.b, local),
            }
            .into_iter()
            .map(|(a, b)| Segment { a, b, tag: t.event })
        })
        .collect()
}

/// One discovery pass's faces: their backprojections, and the faces on
/// either side of every edge. (Nothing else of the pass is kept: the next
/// pass's arrangement is built while this is held, and on a large receiver
/// each is hundreds of megabytes.)
struct PassFaces {
    instances: Vec<Option<Instance>>,
    /// The faces left and right of every edge, by its nodes (node ids stay
    /// from pass to pass: the arrangement only grows).
    sides: rustc_hash::FxHashMap<[u32; 2], [Option<u32>; 2]>,
}

impl PassFaces {
    fn new(arr: Arrangement<Event>, instances: Vec<Option<Instance>>) -> PassFaces {
        PassFaces {
            sides: arr.edges.iter().map(|e| (e.nodes, e.faces)).collect(),
            instances,
        }
    }

    /// Which face of this pass face `f` of `arr` was, if no new event
    /// touches it: the face on the same side of its first boundary edge, if
    /// that edge is still whole.
    fn old_face(&self, arr: &Arrangement<Event>, f: usize) -> Option<u32> {
        let outer = &arr.faces[f].outer;
        let (u, v) = (outer[0], outer[1 % outer.len()]);
        let sides = self.sides.get(&[u.min(v), u.max(v)])?;
        sides[usize::from(u > v)]
    }
}

/// Faces with an edge carrying one of `events`.
fn faces_touched_by(arr: &Arrangement<Event>, events: &HashSet<Event>) -> Vec<bool> {
    let mut touched = vec![false; arr.faces.len()];
    for e in &arr.edges {
        if e.tags.iter().any(|t| events.contains(t)) {
            for f in e.faces.iter().flatten() {
                touched[*f as usize] = true;
            }
        }
    }
    touched
}

/// The backprojections, where they differ from their face's, at points just
/// off the middle of every edge between two different structures (or on the
/// receiver's boundary) of the `which` faces, on both sides.
///
/// A face's structure is read at one point; a region inside it whose
/// structure differs (an event no sampled structure proposed) borders the
/// face's edges, where these probes find it and propose its events. Probes
/// sit a millionth of the receiver's size off the edge (at most a quarter of
/// its length), far above rounding and well inside any face but slivers.
fn edge_probes(
    scene: &Scene,
    receiver: &Receiver,
    arr: &Arrangement<Event>,
    instances: &[Option<Instance>],
    which: &[bool],
) -> Vec<Instance> {
    let (lo, hi) = bounding_box(receiver.local.iter().copied());
    let reach = PROBE_OFFSET * (hi - lo).length();
    let instance = |f: Option<u32>| f.and_then(|f| instances[f as usize].as_ref());
    let same = |f: [Option<u32>; 2]| super::same_sides(instance(f[0]), instance(f[1]));
    // One probed edge, the longest, between two neighbouring faces along one
    // event: the pieces of one curved trace between two faces show one
    // change. Each side of the receiver's boundary is an event of its own,
    // so every boundary side of a face is probed: a thin lit region bounded
    // only by discovered events and reaching the boundary is found there.
    // (On `ball-4000`, `torus-2000`, `vase-2000` and `figure-600`, probing
    // the three longest edges per pair of faces gave the same faces for a
    // third more from-point work.)
    type Pair = ([Option<u32>; 2], Option<Event>);
    let mut longest: rustc_hash::FxHashMap<Pair, (f64, usize)> = Default::default();
    for (k, e) in arr.edges.iter().enumerate() {
        let len = arr.nodes[e.nodes[0] as usize].distance(arr.nodes[e.nodes[1] as usize]);
        let wanted = e.faces.iter().flatten().any(|&f| which[f as usize]);
        if !wanted || len == 0.0 || same(e.faces) {
            continue;
        }
        let faces = [e.faces[0].min(e.faces[1]), e.faces[0].max(e.faces[1])];
        let best = longest
            .entry((faces, e.tags.iter().min().copied()))
            .or_insert((len, k));
        if len > best.0 {
            *best = (len, k);
        }
    }
    let mut chosen: Vec<usize> = longest.into_values().map(|(_, k)| k).collect();
    chosen.sort_unstable();
    chosen
        .par_iter()
        .flat_map_iter(|&k| {
            let e = &arr.edges[k];
            let sides = [instance(e.faces[0]), instance(e.faces[1])];
            let (a, b) = (
                arr.nodes[e.nodes[0] as usize],
                arr.nodes[e.nodes[1] as usize],
            );
            let len = (b - a).length();
            let (mid, left) = (0.5 * (a + b), (b - a).perp() / len);
            let off = reach.min(0.25 * len);
            (0..2).filter_map(move |k| {
                let own = sides[k]?;
                let p = mid + left * if k == 0 { off } else { -off };
                if winding_number(&receiver.local, p) == 0 {
                    return None;
                }
                let inst = from_point(scene, &receiver.query(p));
                (!inst.same_structure(own)).then_some(inst)
            })
        })
        .collect()
}
