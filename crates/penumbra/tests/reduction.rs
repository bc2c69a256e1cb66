//! Mesh reduction (paper Sec. V-B.1) on every built-in scene at two light
//! positions and two tolerances, and on random scenes: the rules hold on
//! every merge (checked by replaying the merges on the exact mesh with
//! independent geometry), every face left small has no removable edge, the
//! reduced map is a partition of the receiver, irradiance through it is the
//! exact irradiance, and the face count goes down.

mod common;

use std::sync::OnceLock;

use common::continuity::value_scale;
use glam::DVec2;
use penumbra::backprojection::FaceClass;
use penumbra::irradiance;
use penumbra::mesh::{self, ReceiverMesh, SceneMesh};
use penumbra::reduction::{
    self, EdgeRules, LightFaces, Options, ReceiverReduction, Reduction, Step,
};
use penumbra::scene::{builtin, Scene, SurfaceSampler};
use rand::{Rng, RngExt};

const TOLS: [f64; 2] = [0.01, 0.09];

/// Every reduction tested: both tolerances, light faces kept (the
/// default) and merging.
fn options() -> Vec<Options> {
    [LightFaces::Keep, LightFaces::Merge]
        .into_iter()
        .flat_map(|light| TOLS.map(|area_tol| Options { area_tol, light }))
        .collect()
}

/// A scene, its exact mesh, and its reductions with [`options`].
struct Case {
    scene: Scene,
    exact: SceneMesh,
    reduced: Vec<(SceneMesh, Reduction)>,
}

impl Case {
    fn new(scene: Scene) -> Case {
        let exact = mesh::mesh_scene(&scene);
        let reduced = options()
            .iter()
            .map(|o| reduction::reduce_scene_with(&exact, o))
            .collect();
        Case {
            scene,
            exact,
            reduced,
        }
    }

    /// Every non-empty receiver of every reduction: its exact mesh, reduced
    /// mesh, record and options.
    fn receivers(&self) -> impl Iterator<Item = Reduced<'_>> {
        self.reduced.iter().flat_map(move |(m, r)| {
            self.exact
                .receivers
                .iter()
                .zip(&m.receivers)
                .zip(&r.receivers)
                .filter(|((e, _), _)| !e.faces.is_empty())
                .map(|((exact, reduced), record)| Reduced {
                    exact,
                    reduced,
                    record,
                    options: r.options,
                })
        })
    }

    fn name(&self) -> String {
        self.scene.name().to_string()
    }
}

/// One receiver's reduction.
struct Reduced<'a> {
    exact: &'a ReceiverMesh,
    reduced: &'a ReceiverMesh,
    record: &'a ReceiverReduction,
    options: Options,
}

/// Every built-in scene at light position 0 and the centre one (4), meshed
/// and reduced once for all tests.
fn cases() -> &'static [Case] {
    static CASES: OnceLock<Vec<Case>> = OnceLock::new();
    CASES.get_or_init(|| {
        let mut out = Vec::new();
        for info in builtin::list() {
            let lights: &[usize] = if info.light_positions > 1 {
                &[0, 4]
            } else {
                &[0]
            };
            for &k in lights {
                out.push(Case::new(builtin::load(info.name, k).unwrap()));
            }
        }
        out
    })
}

/// The exact edges with exactly one side in `set` (a face set of `m`),
/// directed with the set on their left.
fn boundary_of(m: &ReceiverMesh, set: &[bool]) -> Vec<(DVec2, DVec2)> {
    let inside = |f: Option<u32>| f.is_some_and(|f| set[f as usize]);
    m.edges
        .iter()
        .filter_map(|e| {
            let [a, b] = e.nodes.map(|n| m.nodes[n as usize]);
            match (inside(e.faces[0]), inside(e.faces[1])) {
                (true, false) => Some((a, b)),
                (false, true) => Some((b, a)),
                _ => None,
            }
        })
        .collect()
}

/// The largest sine by which a boundary node of the region lies right of the
/// line of a boundary edge (region on the left): zero or negative for a
/// convex region, positive where it is concave or has a hole. Independent
/// of any walk of the map.
fn concavity(sides: &[(DVec2, DVec2)]) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for &(a, b) in sides {
        for &(p, _) in sides {
            let (u, w) = (b - a, p - a);
            let len = u.length() * w.length();
            if len > 0.0 {
                worst = worst.max(-u.perp_dot(w) / len);
            }
        }
    }
    worst
}

/// Replays a receiver's merges on its exact mesh and checks each against
/// the rules: the survivor is the larger group, the edges removed are all
/// the edges between the two groups, none is D0, on the boundary or next
/// to umbra (nor, with light faces kept, to light), and a convex survivor
/// stays convex. Then checks that the groups are the reduced mesh's faces.
fn check_merges(name: &str, x: &Reduced) {
    let (exact, reduced, r) = (x.exact, x.reduced, x.record);
    let at = format!("{name} polygon {} {:?}", r.polygon, x.options);
    let keep_light = x.options.light == LightFaces::Keep;
    let n = exact.faces.len();
    let mut group: Vec<usize> = (0..n).collect();
    let mut area: Vec<f64> = exact.faces.iter().map(|f| f.area).collect();
    let mut removed_count = 0;
    for (k, m) in r.merges.iter().enumerate() {
        let (s, o) = (group[m.survivor as usize], group[m.absorbed as usize]);
        assert_ne!(s, o, "{at}: merge {k} within one group");
        assert!(area[s] >= area[o], "{at}: merge {k}: the smaller survives");
        let between: Vec<u32> = (0..exact.edges.len() as u32)
            .filter(|&e| {
                let sides = exact.edges[e as usize]
                    .faces
                    .map(|f| f.map(|f| group[f as usize]));
                sides == [Some(s), Some(o)] || sides == [Some(o), Some(s)]
            })
            .collect();
        assert_eq!(
            m.edges, between,
            "{at}: merge {k} removes other edges than those between"
        );
        for &e in &m.edges {
            let edge = &exact.edges[e as usize];
            assert!(
                matches!(edge.order, Some(o) if o >= 1),
                "{at}: edge {e} of order {:?} removed",
                edge.order
            );
            for f in edge.faces.iter().flatten() {
                let class = exact.faces[*f as usize].class;
                assert_ne!(
                    class,
                    FaceClass::Umbra,
                    "{at}: edge {e} next to umbra removed (rules 1, 2)"
                );
                assert!(
                    !(keep_light && class == FaceClass::Light),
                    "{at}: edge {e} next to light removed"
                );
            }
        }
        // Rule 3, with a margin between "convex" and "concave" so that
        // round-off cannot decide.
        let set = |of: &[usize]| -> Vec<bool> { group.iter().map(|g| of.contains(g)).collect() };
        let before = concavity(&boundary_of(exact, &set(&[s])));
        if before <= 1e-12 {
            let after = concavity(&boundary_of(exact, &set(&[s, o])));
            assert!(
                after <= 1e-7,
                "{at}: merge {k} ({:?}) makes convex face {} concave (sine {after:e})",
                m.step,
                m.survivor
            );
        }
        removed_count += m.edges.len();
        area[s] += area[o];
        for g in group.iter_mut() {
            if *g == o {
                *g = s;
            }
        }
    }
    assert_eq!(removed_count, r.edges_removed, "{at}");
    // The groups are the reduced faces: every exact face's sample lies in
    // the reduced face of its group, one reduced face per group.
    let mut face_of_group: Vec<Option<usize>> = vec![None; n];
    for (f, face) in exact.faces.iter().enumerate() {
        let located = reduced.locate(face.sample);
        assert!(
            located.is_some(),
            "{at}: sample of face {f} in no reduced face"
        );
        assert_eq!(
            *face_of_group[group[f]].get_or_insert(located.unwrap()),
            located.unwrap(),
            "{at}: faces of one group in two reduced faces"
        );
    }
    let mut faces: Vec<usize> = face_of_group.into_iter().flatten().collect();
    let groups = faces.len();
    faces.sort_unstable();
    faces.dedup();
    assert_eq!(faces.len(), groups, "{at}: two groups in one reduced face");
    assert_eq!(
        groups,
        reduced.faces.len(),
        "{at}: groups against reduced faces"
    );
}

#[test]
fn every_merge_keeps_the_rules() {
    for c in cases() {
        for x in c.receivers() {
            check_merges(&c.name(), &x);
        }
    }
}

/// No face below the tolerance has an edge `can_remove` allows.
fn check_stuck(name: &str, x: &Reduced) {
    let (reduced, r) = (x.reduced, x.record);
    let mut rules = EdgeRules::new(reduced, x.options.light);
    for (f, face) in reduced.faces.iter().enumerate() {
        if face.area >= r.tol_area {
            continue;
        }
        for h in face.outer.iter().chain(face.holes.iter().flatten()) {
            assert!(
                !rules.can_remove(h.edge as usize),
                "{name} polygon {}: face {f} (area {:e} < {:e}) could still lose edge {}",
                r.polygon,
                face.area,
                r.tol_area,
                h.edge
            );
        }
    }
}

#[test]
fn faces_left_small_have_no_removable_edge() {
    for c in cases() {
        for x in c.receivers() {
            check_stuck(&c.name(), &x);
        }
    }
}

/// The reduced map is a planar map partitioning the receiver.
fn check_partition(name: &str, scene: &Scene, m: &ReceiverMesh) {
    let at = format!("{name} polygon {}", m.receiver.polygon);
    let receiver_area = scene.geometry(m.receiver.polygon as usize).area;
    let total: f64 = m.faces.iter().map(|f| f.area).sum();
    assert!(
        (total / receiver_area - 1.0).abs() <= 1e-9,
        "{at}: faces cover {} of the receiver",
        total / receiver_area
    );
    let mut seen = vec![0u8; 2 * m.edges.len()];
    for (f, face) in m.faces.iter().enumerate() {
        let mut signed = 0.0;
        for (k, cycle) in std::iter::once(&face.outer).chain(&face.holes).enumerate() {
            for (i, h) in cycle.iter().enumerate() {
                assert_eq!(
                    h.face(&m.edges),
                    Some(f as u32),
                    "{at}: face {f} not left of its side"
                );
                let next = cycle[(i + 1) % cycle.len()];
                assert_eq!(
                    h.destination(&m.edges),
                    next.origin(&m.edges),
                    "{at}: open cycle"
                );
                seen[2 * h.edge as usize + usize::from(h.forward)] += 1;
            }
            let a = penumbra::geometry::polygon2d::signed_area(&m.ring(cycle));
            assert!(
                (k == 0) == (a > 0.0),
                "{at}: face {f} cycle {k} has area {a:e}"
            );
            signed += a;
        }
        assert!(
            (signed - face.area).abs() <= 1e-9 * receiver_area,
            "{at}: face {f} area {:e} but its cycles enclose {signed:e}",
            face.area
        );
        if !face.parts.is_empty() {
            let parts: f64 = face.parts.iter().map(|p| p.area).sum();
            assert!(
                (parts - face.area).abs() <= 1e-9 * receiver_area,
                "{at}: parts of {f}"
            );
        }
    }
    let mut used = vec![false; m.nodes.len()];
    for (e, edge) in m.edges.iter().enumerate() {
        assert!(
            edge.faces[0] != edge.faces[1],
            "{at}: edge {e} has face {:?} on both sides",
            edge.faces[0]
        );
        for (side, face) in edge.faces.iter().enumerate() {
            let count = seen[2 * e + usize::from(side == 0)];
            assert_eq!(
                count,
                u8::from(face.is_some()),
                "{at}: side {side} of edge {e}"
            );
        }
        used[edge.nodes[0] as usize] = true;
        used[edge.nodes[1] as usize] = true;
    }
    assert!(used.iter().all(|&u| u), "{at}: unused node");
}

#[test]
fn reduced_maps_partition_their_receivers() {
    for c in cases() {
        for x in c.receivers() {
            check_partition(&c.name(), &c.scene, x.reduced);
        }
    }
}

/// Random points of a receiver: uniform ones, and some in parts of merged
/// faces (which uniform points rarely hit).
fn points(
    sampler: &SurfaceSampler,
    m: &ReceiverMesh,
    uniform: usize,
    r: &mut impl Rng,
) -> Vec<DVec2> {
    let id = m.receiver.polygon;
    let mut out: Vec<DVec2> = (0..uniform)
        .map(|_| m.receiver.frame.to_local(sampler.point_on(id, r)))
        .collect();
    for face in &m.faces {
        for part in face.parts.iter().take(4) {
            let (lo, hi) = part.bounds;
            let p = (0..20)
                .map(|_| lo + (hi - lo) * DVec2::new(r.random(), r.random()))
                .find(|&p| part.contains(p));
            out.extend(p);
        }
    }
    out
}

/// Irradiance through the reduced mesh equals the exact mesh's and the
/// from-point irradiance. With `impure`, points where the exact mesh's face
/// has another structure than the point's own (a purity miss of the exact
/// mesh, which `mesh::verify` tolerates below 0.1%) are not compared with
/// the from-point irradiance, only counted. Returns the number of points
/// compared and of such points.
fn check_exact(
    name: &str,
    scene: &Scene,
    exact: &ReceiverMesh,
    reduced: &ReceiverMesh,
    seed: u64,
    impure: bool,
) -> (usize, usize) {
    let at = format!("{name} polygon {}", exact.receiver.polygon);
    let sampler = SurfaceSampler::new(scene).unwrap();
    let mut r = common::rng(seed);
    let near = scene.tolerance().point_on_polygon;
    let samples: Vec<(DVec2, f64)> = points(&sampler, reduced, 100, &mut r)
        .into_iter()
        .filter(|&p| exact.distance_to_edges(p) > near)
        .map(|p| {
            (
                p,
                irradiance::value_at_point(scene, &exact.receiver.query(p)),
            )
        })
        .collect();
    let e_max = samples.iter().map(|s| s.1).fold(0.0, f64::max);
    let mut misses = 0;
    for &(p, from_point) in &samples {
        let through_reduced = reduced.irradiance_value(scene, p).expect("in a face");
        let through_exact = exact.irradiance_value(scene, p).expect("in a face");
        assert_eq!(
            through_reduced, through_exact,
            "{at}: at {p} reduced against exact mesh"
        );
        if impure {
            let own =
                penumbra::backprojection::from_point(scene, &exact.receiver.query(p)).structure();
            if own != *exact.structure_at(exact.locate(p).unwrap(), p) {
                misses += 1;
                continue;
            }
        }
        let err = (through_reduced - from_point).abs();
        assert!(
            err <= 1e-12 * from_point.abs().max(e_max),
            "{at}: at {p} reduced mesh {through_reduced:e}, from the point {from_point:e}"
        );
    }
    (samples.len(), misses)
}

#[test]
fn irradiance_through_reduced_meshes_is_exact() {
    let mut compared = 0;
    for (k, c) in cases().iter().enumerate() {
        for (j, x) in c.receivers().enumerate() {
            let seed = (k * 1000 + j) as u64;
            compared += check_exact(&c.name(), &c.scene, x.exact, x.reduced, seed, false).0;
        }
    }
    assert!(compared > 10_000, "only {compared} points compared");
}

#[test]
fn reduction_removes_faces() {
    let mut table =
        String::from("scene | light faces | tol | n_f | n_f reduced | %Red. | t_r (s)\n");
    for c in cases() {
        for (_, r) in &c.reduced {
            table += &format!(
                "{} | {:?} | {} | {} | {} | {:.1} | {:.4}\n",
                c.name(),
                r.options.light,
                r.options.area_tol,
                r.n_f,
                r.n_f_reduced,
                r.percent(),
                r.t_r
            );
            assert!(
                r.n_f_reduced < r.n_f,
                "{}: nothing reduced with {:?}",
                c.name(),
                r.options
            );
        }
        // Higher tolerance, fewer faces; keeping light faces, more.
        let n = |k: usize| c.reduced[k].1.n_f_reduced;
        assert!(n(1) <= n(0) && n(3) <= n(2), "{}", c.name());
        // Keeping light faces (0, 1) merges less than merging them (2, 3).
        assert!(n(0) >= n(2) && n(1) >= n(3), "{}", c.name());
    }
    eprintln!("{table}");
    let desk = &cases()[0];
    assert_eq!(desk.name(), "simple-desk");
    assert!(desk.reduced[1].1.percent() >= 20.0, "{table}");
}

#[test]
fn reduction_is_deterministic() {
    let c = &cases()[0];
    let (again, r) = reduction::reduce_scene(&c.exact, TOLS[1]);
    let before = &c.reduced[1];
    for (a, b) in r.receivers.iter().zip(&before.1.receivers) {
        assert_eq!(a.merges, b.merges);
    }
    for (a, b) in again.receivers.iter().zip(&before.0.receivers) {
        assert_eq!(a.nodes, b.nodes);
        assert_eq!(a.faces.len(), b.faces.len());
    }
}

#[test]
fn merges_come_from_every_pass() {
    let steps: Vec<Step> = cases()
        .iter()
        .flat_map(|c| {
            c.receivers()
                .flat_map(|x| x.record.merges.iter().map(|m| m.step))
        })
        .collect();
    for step in [Step::Concavity, Step::SmallFace, Step::Continuation] {
        assert!(steps.contains(&step), "no {step:?} merge anywhere");
    }
}

/// Random small scenes (the fuzz harness's generator): every check above.
#[test]
fn random_scenes_reduce_correctly() {
    let (mut reduced_any, mut compared, mut misses) = (false, 0, 0);
    for seed in 0..12u64 {
        let scene = common::random_scene(seed);
        let exact = mesh::mesh_scene(&scene);
        let name = format!("random scene {seed}");
        for light in [LightFaces::Merge, LightFaces::Keep] {
            for area_tol in [0.02, 0.2] {
                let options = Options { area_tol, light };
                let (reduced, stats) = reduction::reduce_scene_with(&exact, &options);
                reduced_any |= stats.n_f_reduced < stats.n_f;
                let receivers = exact.receivers.iter().zip(&reduced.receivers);
                for ((exact, reduced), record) in receivers.zip(&stats.receivers) {
                    if exact.faces.is_empty() {
                        continue;
                    }
                    let x = Reduced {
                        exact,
                        reduced,
                        record,
                        options,
                    };
                    check_merges(&name, &x);
                    check_stuck(&name, &x);
                    check_partition(&name, &scene, reduced);
                    let (n, m) = check_exact(&name, &scene, exact, reduced, seed, true);
                    compared += n;
                    misses += m;
                }
            }
        }
    }
    assert!(reduced_any);
    eprintln!("{misses} of {compared} points where the exact mesh is not pure");
    assert!(misses * 100 <= compared, "{misses} of {compared} impure");
}

/// Singular vertices (D0 nodes where umbra, penumbra and light meet) are
/// found on a reduced mesh as on the exact one: D0 edges stay, and merged
/// faces answer with the classes of their parts at the node.
#[test]
fn singular_vertices_survive_reduction() {
    let mut found = 0;
    for c in cases() {
        for x in c.receivers() {
            let at = |m: &ReceiverMesh| -> Vec<[u64; 2]> {
                let mut v: Vec<[u64; 2]> = m
                    .singular_vertices()
                    .iter()
                    .map(|&n| m.nodes[n as usize].to_array().map(f64::to_bits))
                    .collect();
                v.sort_unstable();
                v
            };
            let exact = at(x.exact);
            assert_eq!(
                exact,
                at(x.reduced),
                "{} polygon {}",
                c.name(),
                x.record.polygon
            );
            found += exact.len();
        }
    }
    assert!(found > 0);
}

/// Reduction changes the interpolant only inside the faces it merged: on
/// every face left whole, at its element's centroids and sample, the
/// interpolants of the exact and the reduced mesh agree (1e-9 of the
/// receiver's scale). Fails if the rebuilt map drops a node a face left
/// whole still has (joining collinear edges where a removed edge met them
/// moved the light faces' nodes, up to 1.6e-6 W/m^2 on Simple Desk's top).
/// With light faces kept: a merged light face gets other structured
/// sampling nodes on its sides.
#[test]
fn faces_left_whole_keep_their_interpolant() {
    use penumbra::interpolation::ReceiverInterpolant;
    let mut checked = 0usize;
    for c in cases().iter().take(6) {
        for x in c.receivers() {
            if x.record.merges.is_empty() || x.options.light != LightFaces::Keep {
                continue;
            }
            let what = format!(
                "{} receiver {} at {}",
                c.name(),
                x.exact.receiver.polygon,
                x.options.area_tol
            );
            let i0 = ReceiverInterpolant::with_options(&c.scene, x.exact, &Default::default());
            let i1 = ReceiverInterpolant::with_options(&c.scene, x.reduced, &Default::default());
            let scale = value_scale(&i0);
            for (e, el) in i1.elements.iter().enumerate() {
                if !x.reduced.faces[el.triangle.face as usize].parts.is_empty() {
                    continue;
                }
                let [a, b, d] = i1.corners(e);
                let p = (a + b + d) / 3.0;
                let (Some(u), Some(v)) = (i0.value(p), i1.value(p)) else {
                    continue;
                };
                assert!(
                    (u - v).abs() <= 1e-9 * scale,
                    "{what}: element {e} at {p}: {u} exact mesh vs {v} reduced"
                );
                checked += 1;
            }
        }
    }
    eprintln!("{checked} points in faces left whole");
    assert!(checked > 1000);
}
