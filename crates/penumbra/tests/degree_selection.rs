//! Degree selection (paper Sec. VI-A) and the mixed elements it selects
//! (Sec. VI-B, Fig. 16):
//!
//! * the classifier on real segments: a short monotone ramp is linear below
//!   its end difference and quadratic above it; a side through the interior
//!   maximum of unoccluded irradiance is quadratic however large the
//!   tolerance, even with equal ends; sides inside umbra are constant;
//! * on every built-in scene, at 0.001 and 0.008 of the scene's maximum
//!   unoccluded irradiance: the interpolant is C0 across every shared side
//!   but D0 ones, every element takes the exact values at the nodes it uses
//!   and is linear along its linear sides, cells and singular elements are
//!   still built, some but not all sides are linear, and the exact values
//!   saved are the midpoints of the linear sides;
//! * raising the tolerance never makes a side of higher degree, so `%Lin.`
//!   never goes down.

mod common;

use std::collections::{HashMap, HashSet};

use common::continuity::{d0_sides, shared_sides_agree, sides, value_scale};
use glam::{DVec2, DVec3};
use penumbra::backprojection::FaceClass;
use penumbra::interpolation::degree::classify_segment;
use penumbra::interpolation::{
    basis, structured, DegreeSelection, Options, ReceiverInterpolant, SideClass,
};
use penumbra::mesh::{self, ReceiverMesh, SceneMesh};
use penumbra::scene::{builtin, Polygon, Scene};

fn quad(z: f64, s: f64) -> Polygon {
    Polygon::new(vec![
        DVec3::new(-s, -s, z),
        DVec3::new(s, -s, z),
        DVec3::new(s, s, z),
        DVec3::new(-s, s, z),
    ])
}

/// A 4 x 4 floor under a 0.5 x 0.5 light at height 2, with (if `occluded`)
/// a 1 x 1 occluder at height 1: umbra for |x|, |y| < 0.75, penumbra out to
/// 1.25.
fn floor_scene(occluded: bool) -> Scene {
    let mut polygons = vec![quad(0.0, 2.0)];
    if occluded {
        polygons.push(quad(1.0, 0.5));
    }
    common::scene_of(polygons, common::square_light(0.5, 2.0))
}

fn local(m: &ReceiverMesh, x: f64, y: f64) -> DVec2 {
    m.receiver.frame.to_local(DVec3::new(x, y, 0.0))
}

/// The face of `m` containing the whole segment `a b` (its ends and three
/// inner points), which must exist.
fn face_of_segment(m: &ReceiverMesh, a: DVec2, b: DVec2) -> usize {
    let f = m.locate(0.5 * (a + b)).expect("on the receiver");
    for t in [0.0, 0.25, 0.75, 1.0] {
        assert_eq!(
            m.locate(a + (b - a) * t),
            Some(f),
            "segment {a} {b} crosses faces"
        );
    }
    f
}

/// The segment's end difference, from the face's exact irradiance.
fn end_difference(scene: &Scene, m: &ReceiverMesh, f: usize, a: DVec2, b: DVec2) -> f64 {
    let v = |p: DVec2| m.face_irradiance::<f64>(scene, f, p);
    (v(a) - v(b)).abs()
}

#[test]
fn a_short_monotone_ramp_is_linear_below_its_end_difference() {
    // In light (no occluder) and in a smooth penumbra (occluded), along x.
    for (occluded, y) in [(false, 0.0), (true, 0.2)] {
        let scene = floor_scene(occluded);
        let m = mesh::mesh_receiver(&scene, 0);
        let (a, b) = (local(&m, 1.0, y), local(&m, 1.01, y));
        let f = face_of_segment(&m, a, b);
        let expected = if occluded {
            FaceClass::Penumbra
        } else {
            FaceClass::Light
        };
        assert_eq!(m.faces[f].class, expected);
        let d = end_difference(&scene, &m, f, a, b);
        assert!(d > 0.0);
        for (p, q) in [(a, b), (b, a)] {
            assert_eq!(
                classify_segment(&scene, &m, f, p, q, 1.5 * d),
                SideClass::Linear
            );
            assert_eq!(
                classify_segment(&scene, &m, f, p, q, 0.5 * d),
                SideClass::Quadratic
            );
        }
    }
}

#[test]
fn a_side_through_the_unoccluded_maximum_is_quadratic() {
    let scene = floor_scene(false);
    let m = mesh::mesh_receiver(&scene, 0);
    let s = structured::structured_sampling(&scene, &m.receiver).unwrap();
    assert!(s.interior_maximum);
    let tol = 1e3 * s.max_value;
    let x = DVec2::X * 0.1;
    for (a, b) in [
        (s.maximum - x, s.maximum + 2.0 * x),
        // Ends symmetric about the maximum: equal values, still no constant.
        (s.maximum - x, s.maximum + x),
        (s.maximum - x.perp(), s.maximum + x.perp()),
    ] {
        let f = face_of_segment(&m, a, b);
        assert_eq!(
            classify_segment(&scene, &m, f, a, b, tol),
            SideClass::Quadratic
        );
    }
    // Beside the maximum, the same tolerance makes a side linear.
    let (a, b) = (s.maximum + x, s.maximum + 2.0 * x);
    let f = face_of_segment(&m, a, b);
    assert_eq!(
        classify_segment(&scene, &m, f, a, b, tol),
        SideClass::Linear
    );
}

#[test]
fn sides_inside_umbra_are_constant() {
    let scene = floor_scene(true);
    let m = mesh::mesh_receiver(&scene, 0);
    let (a, b) = (local(&m, -0.3, 0.1), local(&m, 0.4, -0.2));
    let f = face_of_segment(&m, a, b);
    assert_eq!(m.faces[f].class, FaceClass::Umbra);
    assert_eq!(
        classify_segment(&scene, &m, f, a, b, 0.0),
        SideClass::Constant
    );
    // In the interpolant every side with only umbra triangles is constant.
    let options = Options {
        degree_selection: Some(DegreeSelection { linear_tol: 1e-6 }),
        ..Options::default()
    };
    let i = ReceiverInterpolant::with_options(&scene, &m, &options);
    let umbra = |e: usize| m.faces[i.elements[e].triangle.face as usize].class == FaceClass::Umbra;
    let mut inside = 0;
    for (side, users) in sides(&i) {
        if users.iter().all(|&e| umbra(e)) {
            inside += 1;
            assert_eq!(i.side_class(side[0], side[1]), Some(SideClass::Constant));
        }
    }
    assert!(inside > 0);
    assert!(i.degree_stats().n_constant >= inside);
}

/// The scene's maximum unoccluded irradiance over its receivers (the
/// structured sampling's maxima), the scale of the paper's tolerances.
fn max_irradiance(scene: &Scene, sm: &SceneMesh) -> f64 {
    sm.receivers
        .iter()
        .filter_map(|m| structured::structured_sampling(scene, &m.receiver))
        .map(|s| s.max_value)
        .fold(0.0, f64::max)
}

fn selected(scene: &Scene, m: &ReceiverMesh, linear_tol: f64) -> ReceiverInterpolant {
    let options = Options {
        degree_selection: Some(DegreeSelection { linear_tol }),
        ..Options::default()
    };
    ReceiverInterpolant::with_options(scene, m, &options)
}

/// Checks one receiver's interpolant `i`, selected at `linear_tol`, against
/// the same receiver's all-quadratic one `q` (the same domain and triangles,
/// so the same nodes and exact values).
fn check_receiver(
    scene: &Scene,
    m: &ReceiverMesh,
    (i, linear_tol): (&ReceiverInterpolant, f64),
    q: &ReceiverInterpolant,
    what: &str,
) {
    assert_eq!(i.elements.len(), q.elements.len(), "{what}");
    // Cells and singular elements are still built, on the same triangles.
    assert_eq!(i.cells.len(), q.cells.len(), "{what}: cells");
    assert_eq!(
        i.singular.len(),
        q.singular.len(),
        "{what}: singular elements"
    );
    let scale = value_scale(q);
    let d0 = d0_sides(m, i);
    let users = sides(i);
    // Every side of every triangle has exactly one class: quadratic on the
    // triangles of cells and at singular vertices, else the higher of its
    // triangles' classes, each from the triangle's own face.
    assert_eq!(i.sides.len(), users.len(), "{what}");
    // The vertices singular elements are built at: the map's singular
    // vertices and the further multi-valued ones.
    let singular_vertices: HashSet<u32> = m
        .singular_vertices()
        .into_iter()
        .chain(penumbra::interpolation::singular::multi_valued_vertices(
            scene, m,
        ))
        .collect();
    for side in &i.sides {
        let (a, b) = (
            i.nodes()[side.nodes[0] as usize],
            i.nodes()[side.nodes[1] as usize],
        );
        let expected = users[&side.nodes]
            .iter()
            .map(|&e| {
                let el = &i.elements[e];
                let forced = el.cell.is_some()
                    || el
                        .triangle
                        .nodes
                        .iter()
                        .any(|n| singular_vertices.contains(n));
                if forced {
                    SideClass::Quadratic
                } else {
                    classify_segment(scene, m, el.triangle.face as usize, a, b, linear_tol)
                }
            })
            .max()
            .unwrap();
        assert_eq!(side.class, expected, "{what}: side {:?}", side.nodes);
    }
    for (e, (el, qe)) in i.elements.iter().zip(&q.elements).enumerate() {
        assert_eq!(el.triangle.nodes, qe.triangle.nodes, "{what}");
        assert_eq!((el.cell, el.singular), (qe.cell, qe.singular), "{what}");
        let n = el.triangle.nodes;
        for k in 0..3 {
            let class = i
                .side_class(n[k], n[(k + 1) % 3])
                .expect("a classified side");
            assert_eq!(
                el.quadratic_sides[k],
                class == SideClass::Quadratic,
                "{what}"
            );
            if el.cell.is_some() || el.singular.is_some() {
                assert_eq!(class, SideClass::Quadratic, "{what}: element {e} side {k}");
            }
        }
        // At every node it uses the element takes the exact value (the
        // all-quadratic element's), but at a singular vertex, where it is
        // multi-valued.
        let apex = el
            .singular
            .map(|s| i.singular[s as usize].corners[0] as usize);
        let nodes = basis::quadratic_nodes(i.corners(e));
        for k in basis::used_nodes(el.quadratic_sides) {
            if Some(k) == apex {
                continue;
            }
            let mut l = [0.0; 3];
            if k < 3 {
                l[k] = 1.0;
            } else {
                l[k - 3] = 0.5;
                l[(k - 2) % 3] = 0.5;
            }
            let (v, exact) = (i.element_value_at(e, l), q.element_value_at(e, l));
            assert!(
                (v - exact).abs() <= 1e-12 * scale,
                "{what}: element {e} node {k} at {}: {v} vs exact {exact}",
                nodes[k]
            );
        }
        // Along a linear side the element is the line through its ends.
        for k in (0..3).filter(|&k| !el.quadratic_sides[k]) {
            let (j, j1) = (k, (k + 1) % 3);
            for t in [0.25, 0.5, 0.8] {
                let mut l = [0.0; 3];
                l[j] = 1.0 - t;
                l[j1] = t;
                let line = (1.0 - t) * el.values[j] + t * el.values[j1];
                let v = i.element_value_at(e, l);
                assert!(
                    (v - line).abs() <= 1e-12 * scale,
                    "{what}: element {e} linear side {k} at {t}: {v} vs {line}"
                );
            }
        }
    }
    shared_sides_agree(i, &d0, scale, what);
    // The values saved are exactly the linear sides' midpoints: one per side,
    // but one per triangle on a D0 side (each side of the jump its own).
    let saved: usize = i
        .sides
        .iter()
        .filter(|s| s.class != SideClass::Quadratic)
        .map(|s| {
            if d0.contains(&s.nodes) {
                users[&s.nodes].len()
            } else {
                1
            }
        })
        .sum();
    assert_eq!(
        q.degree_stats().node_values - i.degree_stats().node_values,
        saved,
        "{what}: exact values saved"
    );
}

#[test]
fn selected_interpolants_are_continuous_and_exact_at_their_nodes_on_every_builtin_scene() {
    for (k, info) in builtin::list().iter().enumerate() {
        let light = k % info.light_positions;
        let scene = builtin::load(info.name, light).unwrap();
        let sm = mesh::mesh_scene(&scene);
        let max = max_irradiance(&scene, &sm);
        assert!(max > 0.0);
        let all: Vec<ReceiverInterpolant> = sm
            .receivers
            .iter()
            .map(|m| ReceiverInterpolant::with_options(&scene, m, &Options::default()))
            .collect();
        let mut percent = Vec::new();
        for share in [0.001, 0.008] {
            let (mut n_eq, mut n_el) = (0, 0);
            for (m, q) in sm.receivers.iter().zip(&all) {
                let i = selected(&scene, m, share * max);
                let what = format!(
                    "{} light {light} receiver {} at {share}",
                    info.name, i.polygon
                );
                check_receiver(&scene, m, (&i, share * max), q, &what);
                let s = i.degree_stats();
                assert!(s.n_constant <= s.n_el);
                assert_eq!(s.n_eq + s.n_el, i.sides.len());
                (n_eq, n_el) = (n_eq + s.n_eq, n_el + s.n_el);
            }
            let lin = 100.0 * n_el as f64 / (n_eq + n_el) as f64;
            eprintln!(
                "{} light {light} at {share}: n_eq {n_eq}, n_el {n_el}, %Lin. {lin:.1}",
                info.name
            );
            assert!(lin > 0.0 && lin < 100.0, "{}: %Lin. {lin}", info.name);
            percent.push(lin);
        }
        assert!(percent[1] >= percent[0], "{}: {percent:?}", info.name);
    }
}

#[test]
fn raising_the_tolerance_never_raises_a_side_s_degree() {
    for (name, light) in [("simple-desk", 4), ("desk-drawers", 2)] {
        let scene = builtin::load(name, light).unwrap();
        let sm = mesh::mesh_scene(&scene);
        let max = max_irradiance(&scene, &sm);
        let tolerances = [0.0, 1e-4, 1e-3, 8e-3, 0.05, 1e9].map(|t| t * max);
        let mut percent = Vec::new();
        let mut stats = Vec::new();
        for m in &sm.receivers {
            let classes: Vec<HashMap<[u32; 2], SideClass>> = tolerances
                .iter()
                .map(|&t| {
                    let i = selected(&scene, m, t);
                    i.sides.iter().map(|s| (s.nodes, s.class)).collect()
                })
                .collect();
            for w in classes.windows(2) {
                assert_eq!(w[0].len(), w[1].len());
                for (side, low) in &w[0] {
                    assert!(
                        w[1][side] <= *low,
                        "{name}: side {side:?} {low:?} -> {:?}",
                        w[1][side]
                    );
                }
            }
            stats.push(classes);
        }
        for k in 0..tolerances.len() {
            let counts =
                stats
                    .iter()
                    .flat_map(|c| c[k].values())
                    .fold((0usize, 0usize), |(q, l), c| {
                        if *c == SideClass::Quadratic {
                            (q + 1, l)
                        } else {
                            (q, l + 1)
                        }
                    });
            percent.push(100.0 * counts.1 as f64 / (counts.0 + counts.1) as f64);
        }
        eprintln!("{name} light {light}: %Lin. {percent:.1?}");
        assert!(
            percent.windows(2).all(|w| w[1] >= w[0]),
            "{name}: {percent:?}"
        );
        // At tolerance 0 only constant sides are linear; a huge one makes
        // far more linear than the paper's tolerances.
        assert!(percent[5] > percent[3], "{name}: {percent:?}");
        let constant_only: HashSet<SideClass> =
            stats.iter().flat_map(|c| c[0].values().copied()).collect();
        assert!(!constant_only.contains(&SideClass::Linear), "{name}");
    }
}
