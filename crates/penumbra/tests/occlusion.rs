//! The hidden parts of traces (`events::visible_parts`): what is cut off must
//! separate equal structures, checked against from-point backprojections on
//! either side; and it must cut something where an occluder is known to hide
//! another one.

mod common;

use std::collections::{BTreeMap, BTreeSet};

use glam::{DVec2, DVec3};
use penumbra::backprojection::from_point;
use penumbra::events::{self, Event, Receiver, Trace};
use penumbra::geometry::box_index::bounding_box;
use penumbra::geometry::polygon2d::winding_number;
use penumbra::mesh::ReceiverMesh;
use penumbra::scene::{Polygon, Scene};

/// The traces on receiver `id`: the ones enumerated with the source, and
/// those of every event on an edge of its final mesh (the discovered ones).
fn all_traces(scene: &Scene, r: &Receiver, id: u32) -> Vec<Trace> {
    let (mut traces, _) = events::source_traces(scene, r);
    let mesh = penumbra::mesh::mesh_receiver(scene, id);
    let mut discovered: Vec<Event> = mesh
        .edges
        .iter()
        .flat_map(|e| e.events.iter().copied())
        .filter(|e| events::trace(scene, r, e).is_ok() && !traces.iter().any(|t| t.event == *e))
        .collect();
    discovered.sort_unstable();
    discovered.dedup();
    for e in discovered {
        traces.extend(events::trace(scene, r, &e).unwrap());
    }
    traces
}

/// Whether `p` lies within `tol` of a visible piece of another event's
/// trace or of the receiver's boundary (a change there is that trace's:
/// `tol` is twice the offset at which the two sides are compared, since on
/// a tessellated smooth object the traces of two real events with
/// neighbouring generators run within a micrometre of each other).
fn on_other(p: DVec2, event: Event, visible: &[Trace], r: &Receiver, tol: f64) -> bool {
    let near = |a: DVec2, b: DVec2| {
        let l = (b - a).length();
        let u = (p - a).dot(b - a) / (l * l);
        l > 0.0 && u > -1e-9 && u < 1.0 + 1e-9 && (p - a).perp_dot(b - a).abs() / l < tol
    };
    visible.iter().any(|o| o.event != event && near(o.a, o.b))
        || (0..r.local.len()).any(|k| near(r.local[k], r.local[(k + 1) % r.local.len()]))
}

/// Samples the hidden parts of the traces on receiver `id` of the events
/// `only` accepts and returns how many points were checked and which showed
/// a change of structure across the trace (at the point and a little to
/// either side along it).
fn hidden_changes(scene: &Scene, id: u32, only: &dyn Fn(&Event) -> bool) -> (usize, Vec<String>) {
    let r = Receiver::new(scene, id);
    let merge = 1e-10 * receiver_size(&r);
    let traces = all_traces(scene, &r, id);
    let mut visible = Vec::new();
    for t in &traces {
        events::visible_parts(scene, &r, t, merge, &mut visible);
    }
    let (mut checked, mut changes) = (0, Vec::new());
    for t in traces.iter().filter(|t| only(&t.event)) {
        let mut parts = Vec::new();
        events::visible_parts(scene, &r, t, merge, &mut parts);
        let (c, found) = changes_along(scene, &r, t, &parts, &visible);
        checked += c;
        changes.extend(found);
    }
    (checked, changes)
}

fn receiver_size(r: &Receiver) -> f64 {
    let (lo, hi) = bounding_box(r.local.iter().copied());
    (hi - lo).length()
}

/// Samples trace `t` but for its `shown` parts and returns how many points
/// were checked and which see the structure change across it (at the point
/// and a little to either side along it) away from every `visible` trace.
fn changes_along(
    scene: &Scene,
    r: &Receiver,
    t: &Trace,
    shown: &[Trace],
    visible: &[Trace],
) -> (usize, Vec<String>) {
    let size = receiver_size(r);
    let (mut checked, mut changes) = (0, Vec::new());
    let len = (t.b - t.a).length();
    if len == 0.0 {
        return (0, changes);
    }
    let (dir, normal) = ((t.b - t.a) / len, (t.b - t.a).perp() / len);
    let param = |q: DVec2| (q - t.a).dot(dir) / len;
    for k in 0..24 {
        let s = (k as f64 + 0.5) / 24.0;
        let p = t.a + (t.b - t.a) * s;
        let is_shown = shown.iter().any(|o| {
            let (u, v) = (param(o.a), param(o.b));
            s >= u.min(v) - 1e-9 && s <= u.max(v) + 1e-9
        });
        if is_shown || winding_number(&r.local, p) == 0 {
            continue;
        }
        checked += 1;
        let d = 1e-7 * size;
        let across = |q: DVec2| {
            from_point(scene, &r.query(q + normal * d)).structure()
                != from_point(scene, &r.query(q - normal * d)).structure()
        };
        let along = dir * 1e-5 * size;
        if across(p)
            && across(p + along)
            && across(p - along)
            && !on_other(p, t.event, visible, r, 2.0 * d)
        {
            changes.push(format!("{:?} at {p}", t.event));
        }
    }
    (checked, changes)
}

/// Asserts that no hidden point of `receivers` sees a change; returns how
/// many were checked.
fn checked_without_change(scene: &Scene, name: &str, receivers: &[u32]) -> usize {
    checked_without_change_of(scene, name, receivers, &|_| true)
}

/// [`checked_without_change`] for the traces of the events `only` accepts.
fn checked_without_change_of(
    scene: &Scene,
    name: &str,
    receivers: &[u32],
    only: &dyn Fn(&Event) -> bool,
) -> usize {
    let mut total = 0;
    for &id in receivers {
        let (checked, changes) = hidden_changes(scene, id, only);
        assert!(
            changes.is_empty(),
            "{name} receiver {id}: {} hidden points see a change, e.g. {}",
            changes.len(),
            changes[0]
        );
        total += checked;
    }
    total
}

#[test]
fn hidden_parts_separate_equal_structures_on_builtin_scenes() {
    // Big Scene's 259 is a drawer front, upright: the light's plane is not
    // parallel to it.
    for (name, light, receivers) in [
        ("simple-desk", 0, (0..12).collect::<Vec<u32>>()),
        ("big-scene", 0, vec![0, 1, 2, 3, 259]),
        ("desk-drawers", 4, (0..8).collect()),
        ("tables-8", 0, vec![0]),
    ] {
        let scene = penumbra::scene::builtin::load(name, light).unwrap();
        let total = checked_without_change(&scene, name, &receivers);
        // The floors lie under furniture: a good share of their traces is hidden.
        assert!(total > 1000, "{name}: only {total} hidden points checked");
    }
}

#[test]
fn hidden_parts_separate_equal_structures_on_random_scenes() {
    let mut total = 0;
    for seed in 0..12 {
        let scene = common::random_scene(seed);
        total += checked_without_change(&scene, &format!("seed {seed}"), &[0]);
    }
    assert!(total > 100, "only {total} hidden points checked");
}

#[test]
fn hidden_parts_separate_equal_structures_on_smooth_objects() {
    // Tessellated smooth objects: most traces are cut where one of their
    // generators is no silhouette seen from the trace point.
    let mut total = 0;
    for (name, receivers) in [
        ("ball-200", vec![0, 5, 60, 150]),
        ("figure-200", vec![0, 40, 120]),
        ("vase-float-200", vec![0, 30, 90]),
        ("torus-200", vec![0, 100]),
    ] {
        let scene = penumbra::scene::builtin::load(name, 0).unwrap();
        total += checked_without_change(&scene, name, &receivers);
    }
    assert!(total > 2000, "only {total} hidden points checked");
}

/// Whether a scene generator of `event` lies, at least in part, strictly
/// inside a convex closed solid (a limb's vertex or edge in the body).
fn generator_inside(scene: &Scene, event: &Event) -> bool {
    let topo = scene.topology();
    let (vertices, edges): (Vec<u32>, Vec<u32>) = match *event {
        Event::SourceVertexEdge { edge, .. } => (vec![], vec![edge]),
        Event::SourceEdgeVertex { vertex, .. } | Event::TraceEdgeVertex { vertex, .. } => {
            (vec![vertex], vec![])
        }
        Event::VertexEdge { vertex, edge } => (vec![vertex], vec![edge]),
        Event::TraceEdgeEdge { edges, .. } | Event::SourceEdgeEdgeEdge { edges, .. } => {
            (vec![], edges.to_vec())
        }
        Event::EdgeEdgeEdge { edges } => (vec![], edges.to_vec()),
        _ => (vec![], vec![]),
    };
    vertices.iter().any(|&v| topo.vertex_inside(v).is_some())
        || edges.iter().any(|&e| !topo.edge_inside(e).is_empty())
}

#[test]
fn generators_inside_another_part_hide_their_events_there() {
    // The figure's limbs and head reach into its convex body: their
    // vertices and edges there are strictly inside it, and a critical line
    // through such a point crosses the body's interior. The parts of traces
    // cut for it must separate equal structures like every other hidden part.
    for name in ["figure-200", "figure-float-200"] {
        let scene = penumbra::scene::builtin::load(name, 0).unwrap();
        let topo = scene.topology();
        let inside_vertices = (0..topo.vertex_count() as u32)
            .filter(|&v| topo.vertex_inside(v).is_some())
            .count();
        let crossing_edges = (0..topo.edge_count() as u32)
            .filter(|&e| {
                topo.edge_inside(e)
                    .iter()
                    .any(|&(t0, t1, _)| t0 > 0.0 || t1 < 1.0)
            })
            .count();
        assert!(
            inside_vertices >= 10 && crossing_edges >= 20,
            "{name}: {inside_vertices} vertices inside a part, {crossing_edges} edges crossing into one"
        );
        // The floor, and polygons of limbs crossing into the body.
        let crossing: Vec<u32> = (1..scene.polygons().len() as u32)
            .filter(|&p| {
                topo.buried_in(p).is_none()
                    && topo
                        .polygon_edges(p)
                        .iter()
                        .any(|&e| !topo.edge_inside(e).is_empty())
            })
            .step_by(7)
            .take(3)
            .collect();
        let receivers: Vec<u32> = std::iter::once(0).chain(crossing).collect();
        let checked =
            checked_without_change_of(&scene, name, &receivers, &|e| generator_inside(&scene, e));
        assert!(
            checked > 200,
            "{name}: only {checked} hidden points checked"
        );
    }
}

/// The events discovery proposes from the structures of every face (and face part) of
/// receiver `r`'s final mesh (`mesh`), deduplicated and sorted.
fn proposed_on_mesh(scene: &Scene, r: &Receiver, mesh: &ReceiverMesh) -> Vec<Event> {
    let mut out = Vec::new();
    let samples = mesh
        .faces
        .iter()
        .flat_map(|f| std::iter::once(f.sample).chain(f.parts.iter().map(|p| p.sample)));
    for sample in samples {
        let inst = from_point(scene, &r.query(sample));
        events::proposed_events(scene, r, &inst.structure(), &inst.carriers, &mut out);
    }
    out.sort_unstable();
    out.dedup();
    out
}

#[test]
fn events_dropped_before_tracing_change_no_structure_along_their_traces() {
    // Discovery drops a proposed event untraced where a fold generator is no
    // silhouette from any of its critical lines (`events::hidden_everywhere`).
    // Traced anyway, such an event must separate equal structures along all
    // of its trace: nothing of it is shown. Small and large lights (2 is the
    // large one), resting and floating objects.
    let mut dropped: BTreeMap<&str, usize> = BTreeMap::new();
    let mut checked = 0;
    for (name, light, receivers) in [
        ("ball-200", 0, vec![0]),
        ("ball-200", 2, vec![0]),
        ("torus-200", 2, vec![0]),
        ("vase-float-200", 0, vec![0]),
        ("figure-200", 0, vec![0]),
    ] {
        let scene = penumbra::scene::builtin::load(name, light).unwrap();
        for id in receivers {
            let r = Receiver::new(&scene, id);
            let merge = 1e-10 * receiver_size(&r);
            let mut visible = Vec::new();
            for t in &all_traces(&scene, &r, id) {
                events::visible_parts(&scene, &r, t, merge, &mut visible);
            }
            let mesh = penumbra::mesh::mesh_receiver(&scene, id);
            let hidden: Vec<Event> = proposed_on_mesh(&scene, &r, &mesh)
                .into_iter()
                .filter(|e| events::hidden_everywhere(&scene, &r, e))
                .collect();
            // The first 25 of each family with a trace, to keep the
            // from-point checks few.
            let mut taken: BTreeMap<&str, usize> = BTreeMap::new();
            for e in &hidden {
                let k = taken.entry(e.family()).or_default();
                if *k >= 25 {
                    continue;
                }
                let traces = match events::trace(&scene, &r, e) {
                    Ok(traces) if !traces.is_empty() => traces,
                    _ => continue,
                };
                *k += 1;
                *dropped.entry(e.family()).or_default() += 1;
                // A curved trace has many pieces: three of them.
                for t in traces.iter().step_by((traces.len() / 3).max(1)) {
                    let (c, changes) = changes_along(&scene, &r, t, &[], &visible);
                    assert!(
                        changes.is_empty(),
                        "{name} light {light} receiver {id}: a dropped event changes the structure, {}",
                        changes[0]
                    );
                    checked += c;
                }
            }
        }
    }
    for family in [
        "EV(vertex, edge)",
        "EEE(source edge, edge, edge)",
        "EEE(edge, edge, edge)",
    ] {
        let n = dropped.get(family).copied().unwrap_or(0);
        assert!(
            n >= 10,
            "only {n} dropped {family} events had a trace: {dropped:?}"
        );
    }
    assert!(checked > 2000, "only {checked} points checked");
}

#[test]
fn carriers_the_whole_source_sees_from_one_side_propose_only_hidden_events() {
    // Discovery pairs a structure's labels with the carriers the whole
    // source sees from one side of both their polygons
    // (`events::fold_hidden_from_source`) only where they share a vertex,
    // and proposes no EV event whose vertex lies beyond one side of both
    // planes of its edge's fold. What it leaves out must be hidden along
    // all of its trace: by the fold test before tracing, or by what is cut
    // from the trace after.
    let (mut left_out, mut by_fold_planes) = (0, 0);
    for (name, light) in [
        ("ball-200", 0),
        ("ball-200", 2),
        ("torus-200", 2),
        ("figure-200", 0),
    ] {
        let scene = penumbra::scene::builtin::load(name, light).unwrap();
        let topo = scene.topology();
        let r = Receiver::new(&scene, 0);
        let merge = 1e-10 * receiver_size(&r);
        let mesh = penumbra::mesh::mesh_receiver(&scene, 0);
        let (mut all, mut kept, mut carrier_only) =
            (BTreeSet::new(), BTreeSet::new(), BTreeSet::new());
        for face in &mesh.faces {
            let inst = from_point(&scene, &r.query(face.sample));
            let st = inst.structure();
            let hidden: Vec<bool> = inst
                .carriers
                .iter()
                .map(|&c| events::fold_hidden_from_source(&scene, &r, c))
                .collect();
            let none = vec![false; hidden.len()];
            let (mut a, mut k) = (Vec::new(), Vec::new());
            let source_edges = r.source.as_ref().map_or(0, |s| s.vertices.len()) as u32;
            events::candidate_events(topo, &st, source_edges, &mut a);
            events::candidate_events_with_carriers(topo, &st, &inst.carriers, &none, &mut a);
            events::proposed_events(&scene, &r, &st, &inst.carriers, &mut k);
            let mut fold_only = Vec::new();
            events::candidate_events_with_carriers(
                topo,
                &st,
                &inst.carriers,
                &hidden,
                &mut fold_only,
            );
            carrier_only.extend(fold_only);
            all.extend(a);
            kept.extend(k);
        }
        assert!(
            kept.is_subset(&all),
            "{name}: an event proposed only with the carriers left out"
        );
        for e in all.difference(&kept) {
            if events::hidden_everywhere(&scene, &r, e) {
                continue;
            }
            let mut shown = Vec::new();
            for t in &events::trace(&scene, &r, e).unwrap_or_default() {
                events::visible_parts(&scene, &r, t, merge, &mut shown);
            }
            assert!(
                shown.is_empty(),
                "{name} light {light}: {e:?} is left out, but {} pieces of its trace show",
                shown.len()
            );
        }
        left_out += all.len() - kept.len();
        // Beyond the carriers hidden from the whole source, the fold
        // planes leave out EV events of their own.
        by_fold_planes += carrier_only.difference(&kept).count();
    }
    assert!(left_out > 10_000, "only {left_out} events left out");
    assert!(
        by_fold_planes > 1_000,
        "only {by_fold_planes} EV events left out by their edge's fold planes"
    );
}

#[test]
fn a_hidden_part_reaching_a_trace_end_leaves_no_stub_there() {
    // A part hidden up to an end of its trace ends the visible piece before
    // it; a stub as long as the merge distance left at that end made a
    // second node beside the end (a leg's corner on the floor of
    // simple-desk-long), and the bounded interpolant then failed to resolve
    // the elements at that contact for 40 passes.
    let mut checked = 0;
    for (name, receivers) in [
        ("simple-desk-long", vec![0u32]),
        ("big-scene", vec![0, 1]),
        ("ball-200", vec![0]),
    ] {
        let scene = penumbra::scene::builtin::load(name, 0).unwrap();
        for id in receivers {
            let r = Receiver::new(&scene, id);
            let (lo, hi) = bounding_box(r.local.iter().copied());
            let merge = 1e-10 * (hi - lo).length();
            for t in all_traces(&scene, &r, id) {
                let mut parts = Vec::new();
                events::visible_parts(&scene, &r, &t, merge, &mut parts);
                for p in &parts {
                    // A piece end is an end of the trace or a hidden part's
                    // end, which is then clear of both ends of the trace.
                    for q in [p.a, p.b].into_iter().filter(|&q| q != t.a && q != t.b) {
                        let d = (q - t.a).length().min((q - t.b).length());
                        assert!(
                            d > 4.0 * merge,
                            "{name} receiver {id}: {:?} has a piece end {:.2} merge \
                             distances from an end of its trace",
                            t.event,
                            d / merge
                        );
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 1000, "only {checked} pieces checked");
}

/// A square occluder of side `side` at height `h`, centred above (x, y).
fn square(x: f64, y: f64, side: f64, h: f64) -> Polygon {
    let s = 0.5 * side;
    Polygon::new(vec![
        DVec3::new(x - s, y - s, h),
        DVec3::new(x + s, y - s, h),
        DVec3::new(x + s, y + s, h),
        DVec3::new(x - s, y + s, h),
    ])
}

#[test]
fn an_occluder_in_anothers_umbra_leaves_the_mesh_unchanged() {
    // A small square 0.2 m under a big one, inside the big one's umbra seen
    // from the whole light: from the floor, every critical line of the small
    // square's events passes through the big square. EV traces are left
    // whole (cutting them by blockers made meshes miss events, see
    // `events::visible_parts`), and merging equal structures removes them:
    // the mesh is the big square's alone.
    let floor = Polygon::new(vec![
        DVec3::new(-3.0, -3.0, 0.0),
        DVec3::new(3.0, -3.0, 0.0),
        DVec3::new(3.0, 3.0, 0.0),
        DVec3::new(-3.0, 3.0, 0.0),
    ]);
    let big = square(0.0, 0.0, 2.0, 1.0);
    let small = square(0.0, 0.0, 0.4, 0.8);
    let light = common::square_light(0.2, 2.0);
    let scene = common::scene_of(vec![floor.clone(), big.clone(), small], light.clone());
    let r = Receiver::new(&scene, 0);
    let (traces, _) = events::source_traces(&scene, &r);
    let ev = |e: &Event| {
        matches!(
            e,
            Event::SourceVertexEdge { .. } | Event::SourceEdgeVertex { .. }
        )
    };
    assert!(traces.iter().any(|t| ev(&t.event)));
    for t in traces.iter().filter(|t| ev(&t.event)) {
        let mut out = Vec::new();
        assert_eq!(events::visible_parts(&scene, &r, t, 1e-10, &mut out), 1);
        assert_eq!((out[0].a, out[0].b), (t.a, t.b), "{:?}", t.event);
    }
    // The floor's mesh is the one without the small square.
    let alone = common::scene_of(vec![floor, big], light);
    let faces = |s: &Scene| penumbra::mesh::mesh_receiver(s, 0).faces.len();
    assert_eq!(faces(&scene), faces(&alone));
}

#[test]
fn eee_of_three_edges_crossing_a_small_light_between_samples_is_traced() {
    // On Big Scene's floor (light 0) the projections of a desk's top edge
    // (367), a drawer's vertical edge (382) and a chair's rail (425) meet
    // inside the light only along a run of the sweep shorter than its
    // uniform step. Its trace must be found, and it must separate different
    // structures: without it the faces beside it were only split by traces
    // of hidden events, which are cut off now.
    let scene = penumbra::scene::builtin::load("big-scene", 0).unwrap();
    let r = Receiver::new(&scene, 0);
    let event = Event::EdgeEdgeEdge {
        edges: [367, 382, 425],
    };
    let pieces = events::trace(&scene, &r, &event).unwrap();
    assert!(!pieces.is_empty(), "{event:?} has no trace");
    let differ = pieces
        .iter()
        .filter(|t| {
            let p = 0.5 * (t.a + t.b);
            // Well beyond the curve tolerance (1e-7 of the 6 m floor's size).
            let n = (t.b - t.a).perp().normalize() * 1e-5;
            from_point(&scene, &r.query(p + n)).structure()
                != from_point(&scene, &r.query(p - n)).structure()
        })
        .count();
    assert!(
        differ * 2 > pieces.len(),
        "{differ} of {} pieces separate structures",
        pieces.len()
    );
}
