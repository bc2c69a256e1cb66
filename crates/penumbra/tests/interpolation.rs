//! Interpolant domains and elements (paper Secs. V-A, VI-B), on every
//! built-in scene and light position: the triangulation of every receiver is
//! proper and conforming, carries every mesh edge, and tiles the receiver;
//! the interpolant equals the exact (from-point) irradiance at its nodes and
//! is continuous across every shared side but D0 ones.

use std::collections::HashMap;

use glam::DVec2;
use penumbra::interpolation::{self, triangulation, Degree, ReceiverInterpolant};
use penumbra::irradiance;
use penumbra::mesh::{self, ReceiverMesh};
use penumbra::scene::{builtin, Scene};

/// Every side of the triangulation, as a sorted node pair, with the elements
/// having it.
fn sides(i: &ReceiverInterpolant) -> HashMap<[u32; 2], Vec<usize>> {
    let mut out: HashMap<[u32; 2], Vec<usize>> = HashMap::new();
    for (e, el) in i.elements.iter().enumerate() {
        let n = el.triangle.nodes;
        for k in 0..3 {
            let (a, b) = (n[k], n[(k + 1) % 3]);
            out.entry([a.min(b), a.max(b)]).or_default().push(e);
        }
    }
    out
}

/// The triangulation is proper and conforming, carries every mesh edge and
/// tiles the receiver (areas to 1e-9).
fn check_domain(scene: &Scene, m: &ReceiverMesh, i: &ReceiverInterpolant, what: &str) {
    let receiver_area = scene.geometry(m.receiver.polygon as usize).area;
    let mut total = 0.0;
    for el in &i.elements {
        let a = triangulation::area(i.nodes(), &el.triangle);
        assert!(a > 0.0, "{what}: a triangle {:?} of area {a}", el.triangle);
        total += a;
    }
    assert!(
        (total - receiver_area).abs() <= 1e-9 * receiver_area,
        "{what}: triangles cover {total} of {receiver_area}"
    );
    let sides = sides(i);
    let mut boundary = std::collections::HashSet::new();
    for (k, e) in m.edges.iter().enumerate() {
        // Every side of the edge's chain (the edge itself unless subdivided).
        for w in i.domain.edge_chain(m, k).windows(2) {
            let key = [w[0].min(w[1]), w[0].max(w[1])];
            let Some(users) = sides.get(&key) else {
                panic!(
                    "{what}: mesh edge {:?} side {key:?} is no triangle side",
                    e.nodes
                );
            };
            let faces = e.faces.iter().flatten().count();
            assert_eq!(users.len(), faces, "{what}: mesh edge {:?}", e.nodes);
            if faces == 1 {
                boundary.insert(key);
            }
        }
    }
    for (key, users) in &sides {
        if !boundary.contains(key) {
            assert_eq!(users.len(), 2, "{what}: interior side {key:?} in {users:?}");
        }
    }
}

/// Nodes compared with the from-point irradiance.
#[derive(Default)]
struct Tally {
    nodes: usize,
    impure: usize,
    worst: f64,
    where_worst: String,
}

/// Node values equal the exact irradiance, and the two sides of every
/// shared side agree at five points, but across D0 edges.
fn check_values(
    scene: &Scene,
    m: &ReceiverMesh,
    i: &ReceiverInterpolant,
    what: &str,
    tally: &mut Tally,
) {
    let chains = |keep: fn(&penumbra::mesh::MeshEdge) -> bool| {
        (0..m.edges.len())
            .filter(move |&k| keep(&m.edges[k]))
            .map(|k| i.domain.edge_chain(m, k))
    };
    let d0: std::collections::HashSet<[u32; 2]> = chains(|e| e.order == Some(0))
        .flat_map(|c| {
            c.windows(2)
                .map(|w| [w[0].min(w[1]), w[0].max(w[1])])
                .collect::<Vec<_>>()
        })
        .collect();
    // Nodes where the from-point value is not the face's: on a D0 edge
    // (irradiance jumps) or on the receiver's boundary (an object touching
    // it there may let light in at the very boundary).
    let touches_d0: std::collections::HashSet<u32> =
        chains(|e| e.order == Some(0) || e.faces.contains(&None))
            .flatten()
            .collect();
    let scale = i
        .elements
        .iter()
        .flat_map(|e| e.values)
        .fold(0.0f64, f64::max)
        .max(1e-12);
    for (e, el) in i.elements.iter().enumerate() {
        let corners = i.corners(e);
        let nodes = interpolation::basis::quadratic_nodes(corners);
        for (k, p) in nodes.iter().enumerate() {
            // Away from D0 edges the face's value is the from-point value.
            let on_d0 = if k < 3 {
                touches_d0.contains(&el.triangle.nodes[k])
            } else {
                let (a, b) = (el.triangle.nodes[k - 3], el.triangle.nodes[(k - 2) % 3]);
                touches_d0.contains(&a) || touches_d0.contains(&b)
            };
            if on_d0 || m.receiver.source.is_none() {
                continue;
            }
            let exact = irradiance::value_at_point(scene, &m.receiver.query(*p));
            let off = (exact - el.values[k]).abs() / scale;
            // The face's value is the from-point value wherever the mesh is
            // pure (on mesh edges to 1e-6: the from-point boundary merges
            // features below 4e-9 of the source); impure spots, which
            // `verify` bounds to 0.1% of the area, are counted, not failed.
            tally.nodes += 1;
            if off > 1e-6 {
                tally.impure += 1;
                if off > tally.worst {
                    tally.worst = off;
                    tally.where_worst = format!("{what}, element {e} node {k} at {p}");
                }
            }
        }
    }
    // A bi-quadratic cell's nine nodes, against the from-point value.
    for c in &i.cells {
        for (k, uv) in interpolation::basis::CELL_NODES.iter().enumerate() {
            let p = c.cell.point(*uv);
            // The interpolant takes the cell's value at its nodes.
            let v = i.value(p).expect("a cell's node lies on the receiver");
            assert!(
                (v - c.values[k]).abs() <= 1e-12 * scale,
                "{what}: cell {:?} node {k}: {v} vs {}",
                c.grid_cell,
                c.values[k]
            );
            let exact = irradiance::value_at_point(scene, &m.receiver.query(p));
            tally.nodes += 1;
            let off = (exact - c.values[k]).abs() / scale;
            if off > 1e-6 {
                tally.impure += 1;
                if off > tally.worst {
                    tally.worst = off;
                    tally.where_worst = format!("{what}, cell {:?} node {k} at {p}", c.grid_cell);
                }
            }
        }
    }
    for (key, users) in sides(i) {
        if users.len() != 2 || d0.contains(&key) {
            continue;
        }
        let (a, b) = (i.nodes()[key[0] as usize], i.nodes()[key[1] as usize]);
        for t in [0.1, 0.3, 0.5, 0.7, 0.9] {
            // Exactly on the side (barycentric), and at the rounded point.
            let on_side = |e: usize| {
                let n = i.elements[e].triangle.nodes;
                let mut l = [0.0; 3];
                l[n.iter().position(|&x| x == key[0]).unwrap()] = 1.0 - t;
                l[n.iter().position(|&x| x == key[1]).unwrap()] = t;
                i.element_value_at(e, l)
            };
            let (u, v) = (on_side(users[0]), on_side(users[1]));
            assert!(
                (u - v).abs() <= 1e-12 * scale,
                "{what}: side {key:?} at t = {t}: {u} vs {v}"
            );
            // At a point, the coordinates of a rounded position in a sliver
            // (a side of 1e-9 next to sides of 1) carry errors near 1e-7 of
            // the far corner's weight (measured up to 1.3e-6 of the scale on
            // big-scene): agreement is looser there.
            let p: DVec2 = a + (b - a) * t;
            let (u, v) = (i.element_value(users[0], p), i.element_value(users[1], p));
            assert!(
                (u - v).abs() <= 1e-4 * scale,
                "{what}: side {key:?} at the point {p} (t = {t}): {u} vs {v}"
            );
        }
    }
}

#[test]
fn every_builtin_receiver_has_a_proper_continuous_interpolant() {
    for info in builtin::list() {
        for light in 0..info.light_positions {
            let scene = builtin::load(info.name, light).unwrap();
            let sm = mesh::mesh_scene(&scene);
            let all = interpolation::interpolate(&scene, &sm, Degree::Quadratic);
            let mut tally = Tally::default();
            for (m, i) in sm.receivers.iter().zip(&all.receivers) {
                let what = format!("{} light {light} receiver {}", info.name, i.polygon);
                check_domain(&scene, m, i, &what);
                check_values(&scene, m, i, &what, &mut tally);
            }
            eprintln!(
                "{} light {light}: {} of {} nodes off the from-point value (worst {:.1e}: {})",
                info.name, tally.impure, tally.nodes, tally.worst, tally.where_worst
            );
            // Nodes crowd around mesh vertices, where the remaining impure
            // spots are: up to 0.4% of nodes (desk-drawers light 2, worst
            // 1.7e-3 of the scale) disagree today, beside a purity of 1.0 by
            // area. Fails if that share passes 1%.
            assert!(
                tally.impure * 100 <= tally.nodes,
                "{} light {light}: {} of {} nodes off the from-point value",
                info.name,
                tally.impure,
                tally.nodes
            );
        }
    }
}

/// Adaptive subdivision (Sec. IV-A) keeps every property of the domains
/// and elements, and splits what its criteria ask for.
#[test]
fn subdivided_domains_stay_proper_and_continuous() {
    for (name, light) in [("simple-desk", 0), ("simple-desk", 4), ("desk-drawers", 2)] {
        let scene = builtin::load(name, light).unwrap();
        let sm = mesh::mesh_scene(&scene);
        let plain = interpolation::interpolate(&scene, &sm, Degree::Quadratic);
        let options = interpolation::Options {
            subdivision: Some(interpolation::Subdivision {
                eps: 0.01,
                max_passes: 3,
            }),
            ..Default::default()
        };
        let all = interpolation::interpolate_with(&scene, &sm, &options);
        let mut tally = Tally::default();
        let (mut before, mut after) = (0, 0);
        for ((m, i), p) in sm
            .receivers
            .iter()
            .zip(&all.receivers)
            .zip(&plain.receivers)
        {
            let what = format!("{name} light {light} receiver {} (subdivided)", i.polygon);
            check_domain(&scene, m, i, &what);
            check_values(&scene, m, i, &what, &mut tally);
            before += p.elements.len();
            after += i.elements.len();
        }
        assert!(after > before, "{name} light {light}: nothing subdivided");
        assert!(
            tally.impure * 100 <= tally.nodes,
            "{name} light {light}: {} of {} nodes off the from-point value",
            tally.impure,
            tally.nodes
        );
    }
}

/// The lines of structured sampling (Sec. IV) make the interpolant of the
/// light faces closer to exact, and some cells are entirely in light.
#[test]
fn structured_sampling_lowers_the_object_space_error() {
    for name in ["simple-desk", "desk-drawers", "big-scene"] {
        let scene = builtin::load(name, 0).unwrap();
        let sm = mesh::mesh_scene(&scene);
        let with = interpolation::interpolate_with(&scene, &sm, &interpolation::Options::default());
        let without = interpolation::interpolate_with(
            &scene,
            &sm,
            &interpolation::Options {
                structured: false,
                ..Default::default()
            },
        );
        let cells: usize = with.receivers.iter().map(|r| r.cells.len()).sum();
        assert!(cells > 0, "{name}: no cell entirely in light");
        assert!(without.receivers.iter().all(|r| r.cells.is_empty()));
        let (a, b) = (
            penumbra::evaluation::object_space(&scene, &sm, &with, 16).eps_os,
            penumbra::evaluation::object_space(&scene, &sm, &without, 16).eps_os,
        );
        assert!(
            a < 0.5 * b,
            "{name}: eps_os {a:.3e} with structured sampling, {b:.3e} without"
        );
    }
}

#[test]
fn quadratic_elements_are_closer_to_exact_than_linear_ones() {
    let scene = builtin::load("simple-desk", 0).unwrap();
    let m = mesh::mesh_receiver(&scene, 0);
    let lin = ReceiverInterpolant::new(&scene, &m, Degree::Linear);
    let quad = ReceiverInterpolant::new(&scene, &m, Degree::Quadratic);
    let (mut err_lin, mut err_quad) = (0.0, 0.0);
    for (e, el) in quad.elements.iter().enumerate() {
        // The centroid of every penumbral element.
        if m.faces[el.triangle.face as usize].class != penumbra::backprojection::FaceClass::Penumbra
        {
            continue;
        }
        let c = quad.corners(e);
        let p = (c[0] + c[1] + c[2]) / 3.0;
        let exact = m.face_irradiance::<f64>(&scene, el.triangle.face as usize, p);
        err_lin += (lin.element_value(e, p) - exact).abs();
        err_quad += (quad.element_value(e, p) - exact).abs();
    }
    assert!(
        err_lin > 0.0,
        "linear elements reproduce a non-linear irradiance exactly?"
    );
    assert!(
        err_quad < 0.5 * err_lin,
        "quadratic {err_quad} vs linear {err_lin}"
    );
}
