//! Interpolant domains and elements (paper Secs. V-A, VI-B), on every
//! built-in scene and light position: the triangulation of every receiver is
//! proper and conforming, carries every mesh edge, and tiles the receiver;
//! the interpolant equals the exact (from-point) irradiance at its nodes and
//! is continuous across every shared side but D0 ones.

mod common;

use common::continuity::{d0_sides, shared_sides_agree, sides, value_scale};
use penumbra::interpolation::{self, triangulation, Degree, ReceiverInterpolant};
use penumbra::irradiance;
use penumbra::mesh::{self, ReceiverMesh};
use penumbra::scene::{builtin, Scene};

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
    let d0 = d0_sides(m, i);
    // Nodes where the from-point value is not the face's: on a D0 edge
    // (irradiance jumps) or on the receiver's boundary (an object touching
    // it there may let light in at the very boundary).
    let touches_d0: std::collections::HashSet<u32> =
        chains(|e| e.order == Some(0) || e.faces.contains(&None))
            .flatten()
            .collect();
    let scale = value_scale(i);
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
    shared_sides_agree(i, &d0, scale, what);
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

/// Singular vertices (Secs. III and VI-C): every penumbra triangle at one
/// is a degenerate tensor-product element of a fan, which interpolates its
/// nine node values (the `r = 1/2` and `r = 1` ones exact, the `r = 0` ones
/// Eq. 5's, in `[0, L_max]` and monotone along the fan), and is closer to
/// the exact irradiance near the vertex than the plain quadratic element.
#[test]
fn singular_elements_interpolate_their_nodes_and_approach_the_vertex_better() {
    use penumbra::backprojection::FaceClass;
    let plain_options = interpolation::Options {
        singular: false,
        ..Default::default()
    };
    let (mut vertices, mut fans, mut triangles) = (0, 0, 0);
    let (mut displaced, mut bare) = (0, 0);
    let (mut meets, mut meets_bitwise) = ([0usize; 2], [0usize; 2]);
    let (mut err_singular, mut err_plain, mut points) = (0.0, 0.0, 0usize);
    let (mut nodes_checked, mut nodes_rounded, mut worst_node) = (0usize, 0usize, 0.0f64);
    for info in builtin::list() {
        for light in 0..info.light_positions {
            let scene = builtin::load(info.name, light).unwrap();
            let sm = mesh::mesh_scene(&scene);
            let (mut v, mut f, mut t) = (0, 0, 0);
            for m in &sm.receivers {
                let singular = m.singular_vertices();
                if singular.is_empty() {
                    continue;
                }
                let what = format!(
                    "{} light {light} receiver {}",
                    info.name, m.receiver.polygon
                );
                let i = ReceiverInterpolant::with_options(&scene, m, &Default::default());
                let plain = ReceiverInterpolant::with_options(&scene, m, &plain_options);
                assert!(plain.singular.is_empty());
                let touches_d0: std::collections::HashSet<u32> = (0..m.edges.len())
                    .filter(|&k| m.edges[k].order == Some(0) || m.edges[k].faces.contains(&None))
                    .flat_map(|k| i.domain.edge_chain(m, k))
                    .collect();
                let scale = value_scale(&i);
                // Every penumbra triangle at a singular vertex, or at the end
                // of a contact inside a region, is singular.
                let built_at: Vec<u32> = singular
                    .iter()
                    .copied()
                    .chain(interpolation::singular::multi_valued_vertices(&scene, m))
                    .collect();
                for (e, el) in i.elements.iter().enumerate() {
                    let at = el.triangle.nodes.iter().any(|n| built_at.contains(n));
                    let pen = m.faces[el.triangle.face as usize].class == FaceClass::Penumbra;
                    assert_eq!(el.singular.is_some(), at && pen, "{what}: element {e}");
                }
                v += singular.len();
                displaced += i.singular.iter().filter(|s| s.displaced).count();
                bare += singular
                    .iter()
                    .filter(|&&x| i.singular.iter().all(|s| s.vertex != x))
                    .count();
                t += i.singular.len();
                f += i.singular.iter().map(|s| s.fan + 1).max().unwrap_or(0) as usize;
                for (k, se) in i.singular.iter().enumerate() {
                    let e = se.element as usize;
                    assert_eq!(i.elements[e].singular, Some(k as u32));
                    // Eq. 5 is at the map's singular vertices (the limits
                    // elsewhere: `singular_limits_*`).
                    if !singular.contains(&se.vertex) {
                        continue;
                    }
                    let face = i.elements[e].triangle.face as usize;
                    let nodes = se.geometry.nodes();
                    for (n, p) in nodes.iter().enumerate().skip(3) {
                        let value = i.element_value(e, *p);
                        assert!(
                            (value - se.values[n]).abs() <= 1e-12 * scale,
                            "{what}: singular element {k} node {n}: {value} vs {}",
                            se.values[n]
                        );
                        // The exact value from the triangle's face: the shared
                        // values (side midpoints, r = 1 nodes) may come from a
                        // neighbouring face's backprojection, equal but for
                        // rounding.
                        // A corner on a D0 edge or the boundary keeps the value of
                        // its side's representative face, which may differ
                        // there (as `check_values` skips it).
                        let corner = match n {
                            6 => Some(se.corners[1]),
                            8 => Some(se.corners[2]),
                            _ => None,
                        };
                        let node = corner.map(|c| i.elements[e].triangle.nodes[c as usize]);
                        if node.is_some_and(|x| touches_d0.contains(&x)) {
                            continue;
                        }
                        let exact: f64 = m.face_irradiance(&scene, face, *p);
                        let off = (value - exact).abs() / scale;
                        assert!(
                            off <= 1e-6,
                            "{what}: singular element {k} node {n}: {value} vs exact {exact}"
                        );
                        nodes_checked += 1;
                        if off > 1e-12 {
                            nodes_rounded += 1;
                            worst_node = worst_node.max(off);
                        }
                    }
                    // The r = 0 row: the apex values, in [0, L_max].
                    let [lo, hi] = se.apex;
                    assert_eq!(se.values[..3], interpolation::basis::apex_values([lo, hi]));
                    for x in [lo, hi] {
                        assert!(
                            (0.0..=se.l_max).contains(&x),
                            "{what}: apex {x} of {}",
                            se.l_max
                        );
                    }
                    // Near s along s-a and s-b the element tends to them.
                    // (exactly, from barycentric coordinates: a rounded point
                    // this close to s would carry large errors in t).
                    let near = |t: f64| {
                        let r = 1e-9;
                        let mut l = [0.0; 3];
                        l[se.corners[0] as usize] = 1.0 - r;
                        l[se.corners[1] as usize] = r * (1.0 - t);
                        l[se.corners[2] as usize] = r * t;
                        i.element_value_at(e, l)
                    };
                    assert!((near(0.0) - lo).abs() <= 1e-6 * scale, "{what}: {k} at s-a");
                    assert!((near(1.0) - hi).abs() <= 1e-6 * scale, "{what}: {k} at s-b");
                    // r = 0.25: against the exact value and the plain element.
                    for t in [0.25, 0.5, 0.75] {
                        let p = se.geometry.point([0.25, t]);
                        let exact: f64 = m.face_irradiance(&scene, face, p);
                        err_singular += (i.element_value(e, p) - exact).abs() / scale;
                        // (Located: without singular elements the sides
                        // between two multi-valued vertices are not split.)
                        let at = plain.value(p).expect("on the receiver");
                        err_plain += (at - exact).abs() / scale;
                        points += 1;
                    }
                }
                // Along each fan (counter-clockwise) the apex values are
                // contiguous and monotone, from 0 at one end to L_max at
                // the other.
                let mut k = 0;
                while k < i.singular.len() {
                    let fan: Vec<_> = i.singular[k..]
                        .iter()
                        .take_while(|s| s.fan == i.singular[k].fan)
                        .collect();
                    k += fan.len();
                    if !singular.contains(&fan[0].vertex) {
                        continue;
                    }
                    let up = fan[0].apex[0] <= fan[0].apex[1];
                    for w in fan.windows(2) {
                        assert_eq!(w[0].apex[1], w[1].apex[0], "{what}: fan {}", w[0].fan);
                    }
                    for s in &fan {
                        assert_eq!(s.apex[0] <= s.apex[1], up, "{what}: fan {}", s.fan);
                    }
                    // Where an end of the fan meets an umbra or light
                    // triangle along its side s-x, that triangle's value at s
                    // is the fan's there: 0, or L_max (its face's value).
                    let ends = [
                        (fan[0], 1, fan[0].apex[0]),
                        (fan[fan.len() - 1], 2, fan[fan.len() - 1].apex[1]),
                    ];
                    for (se, c, end) in ends {
                        let n = i.elements[se.element as usize].triangle.nodes;
                        let x = n[se.corners[c] as usize];
                        let other = i.elements.iter().enumerate().find(|(o, el)| {
                            *o != se.element as usize
                                && el.triangle.nodes.contains(&se.vertex)
                                && el.triangle.nodes.contains(&x)
                        });
                        let Some((o, el)) = other else { continue };
                        let class = m.faces[el.triangle.face as usize].class;
                        if class == FaceClass::Penumbra {
                            continue;
                        }
                        let at_s = el.values[el
                            .triangle
                            .nodes
                            .iter()
                            .position(|&y| y == se.vertex)
                            .unwrap()];
                        let slot = usize::from(class == FaceClass::Light);
                        meets[slot] += 1;
                        if at_s == end {
                            meets_bitwise[slot] += 1;
                        }
                        assert!(
                            (at_s - end).abs() <= 1e-12 * scale,
                            "{what}: fan {} meets {class:?} element {o} at s: {at_s} vs {end}",
                            se.fan
                        );
                    }
                    let (first, last) = (fan[0].apex[0], fan[fan.len() - 1].apex[1]);
                    let (bottom, top) = if up { (first, last) } else { (last, first) };
                    assert_eq!(
                        (bottom, top),
                        (0.0, fan[0].l_max),
                        "{what}: fan {}",
                        fan[0].fan
                    );
                }
            }
            if v > 0 {
                eprintln!(
                    "{} light {light}: {v} singular vertices, {f} fans, {t} fan triangles",
                    info.name
                );
            }
            vertices += v;
            fans += f;
            triangles += t;
        }
    }
    let (mean_singular, mean_plain) = (
        err_singular / points.max(1) as f64,
        err_plain / points.max(1) as f64,
    );
    eprintln!(
        "{vertices} singular vertices, {fans} fans, {triangles} fan triangles; mean abs error at r = 0.25 \
         ({points} points, of the scale): singular {mean_singular:.3e}, plain quadratic {mean_plain:.3e}"
    );
    eprintln!(
        "{bare} singular vertices without a penumbra triangle of their own; {displaced} fan \
         triangles with L_max displaced off s"
    );
    eprintln!(
        "fan ends meeting umbra / light triangles: {} / {} ({} / {} bitwise equal at s)",
        meets[0], meets[1], meets_bitwise[0], meets_bitwise[1]
    );
    eprintln!(
        "{nodes_rounded} of {nodes_checked} r = 1/2 and r = 1 node values off their face's by more than \
         1e-12 of the scale (worst {worst_node:.1e})"
    );
    assert!(
        vertices > 0 && triangles > 0,
        "no singular vertex in the built-in scenes"
    );
    assert!(
        mean_singular < mean_plain,
        "singular {mean_singular:.3e} vs plain {mean_plain:.3e}"
    );
}

/// Mixed elements (Sec. VI-B, Fig. 16) with the degree of each side an
/// input: continuous across every shared side but D0 ones, linear along
/// linear sides, through the midpoint values of quadratic ones.
#[test]
fn per_side_degrees_give_continuous_mixed_elements() {
    // Which sides are linear: a hash of the side, about half of them.
    let degree = |s: [u32; 2]| {
        let h = (s[0] as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)
            ^ (s[1] as u64).wrapping_mul(0xc2b2_ae3d_27d4_eb4f);
        if h >> 63 == 0 {
            Degree::Linear
        } else {
            Degree::Quadratic
        }
    };
    for (name, light) in [("simple-desk", 0), ("desk-drawers", 4)] {
        let scene = builtin::load(name, light).unwrap();
        let sm = mesh::mesh_scene(&scene);
        let mut mixed = 0;
        for m in &sm.receivers {
            let i = ReceiverInterpolant::with_side_degrees(
                &scene,
                m,
                &interpolation::Options::default(),
                &degree,
            );
            let what = format!("{name} light {light} receiver {}", i.polygon);
            check_domain(&scene, m, &i, &what);
            assert!(i.cells.is_empty() && i.singular.is_empty());
            let scale = value_scale(&i);
            for (e, el) in i.elements.iter().enumerate() {
                let n = el.triangle.nodes;
                let sides = el.quadratic_sides;
                if sides.contains(&true) && sides.contains(&false) {
                    mixed += 1;
                }
                for k in 0..3 {
                    let (a, b) = (n[k], n[(k + 1) % 3]);
                    assert_eq!(sides[k], degree([a.min(b), a.max(b)]) == Degree::Quadratic);
                    let mut l = [0.0; 3];
                    l[k] = 0.5;
                    l[(k + 1) % 3] = 0.5;
                    let mid = i.element_value_at(e, l);
                    // A quadratic side takes its (shared, exact) midpoint
                    // value; a linear one the mean of its ends.
                    let expected = if sides[k] {
                        el.values[3 + k]
                    } else {
                        0.5 * (el.values[k] + el.values[(k + 1) % 3])
                    };
                    assert!(
                        (mid - expected).abs() <= 1e-12 * scale,
                        "{what}: element {e} side {k} ({}): {mid} vs {expected}",
                        if sides[k] { "quadratic" } else { "linear" }
                    );
                }
            }
            shared_sides_agree(&i, &d0_sides(m, &i), scale, &what);
        }
        assert!(mixed > 100, "{name}: only {mixed} mixed elements");
    }
}

/// Next to every corner of every element, the interpolant is its face's
/// exact irradiance there (within 1e-3 of the receiver's scale), but at the
/// map's singular vertices, where Eq. 5 approximates the limits. At the
/// further multi-valued vertices (the end of a contact inside a region, a
/// box's corner with penumbra only around it, a corner of a receiver
/// another polygon touches) a value shared from one face's backprojection
/// was wrong for the others: simple-desk light 0 had -3.8e-3 W/m^2 at a
/// book's corner on the desk, on an umbra triangle and on penumbra ones,
/// from a tiny face's structure evaluated at the node.
#[test]
fn the_interpolant_tends_to_the_exact_irradiance_at_every_corner() {
    let (mut corners, mut at_contacts) = (0usize, 0usize);
    for info in builtin::list() {
        for light in 0..info.light_positions {
            // Big Scene (ten times the others' time): the positions where
            // its multi-valued vertices broke this.
            if info.name == "big-scene" && ![0, 1, 7].contains(&light) {
                continue;
            }
            let scene = builtin::load(info.name, light).unwrap();
            let sm = mesh::mesh_scene(&scene);
            for m in &sm.receivers {
                let what = format!(
                    "{} light {light} receiver {}",
                    info.name, m.receiver.polygon
                );
                let i = ReceiverInterpolant::with_options(&scene, m, &Default::default());
                let scale = value_scale(&i);
                let eq5 = m.singular_vertices();
                let contacts = interpolation::singular::multi_valued_vertices(&scene, m);
                for (e, el) in i.elements.iter().enumerate() {
                    let face = el.triangle.face as usize;
                    let c = i.corners(e);
                    for k in 0..3 {
                        let n = el.triangle.nodes[k];
                        if eq5.contains(&n) {
                            continue;
                        }
                        let mut l = [0.5e-7; 3];
                        l[k] = 1.0 - 1e-7;
                        let p = c[0] * l[0] + c[1] * l[1] + c[2] * l[2];
                        let exact: f64 = m.face_irradiance(&scene, face, p);
                        let value = i.element_value_at(e, l);
                        assert!(
                            (value - exact).abs() <= 1e-3 * scale,
                            "{what}: element {e} corner {k} (node {n}): {value} vs exact {exact}"
                        );
                        corners += 1;
                        at_contacts += usize::from(contacts.contains(&n));
                    }
                }
            }
        }
    }
    eprintln!("{corners} corners, {at_contacts} at multi-valued vertices");
    assert!(
        at_contacts > 0,
        "no multi-valued vertex beyond the singular ones was met"
    );
}
