//! Adversarial review of the from-point backprojection in degenerate
//! configurations (`docs/ARCHITECTURE.md`: *Scene and topology*, *Backprojections and
//! labels*, *Robustness*): parallel and collinear edges,
//! receiver points on EV critical planes, welded and touching occluders,
//! non-convex occluders, occluders crossing the shaft, the light's plane or the
//! receiver, horizon clipping through vertices, points almost in the light's
//! plane, many-sided and triangular lights, extreme scales, and grid-snapped
//! random scenes.
//!
//! Oracles: the Monte Carlo estimator (2^16 samples, within 5 standard errors
//! with a floor of one sample's worth of light), and, wherever the visible part
//! of the light can be written down, an exact value: the source clipped by the
//! receiver's horizon, minus the projections of disjoint occluders (clipped by
//! the light's plane and the pyramid in 3D, Sutherland-Hodgman in the test),
//! integrated by an independent implementation of Lambert's formula. Every
//! instance is also checked for the invariants of a backprojection.

mod common;

use std::collections::BTreeSet;

use glam::{DVec2, DVec3};
use penumbra::backprojection::{
    containing_polygon, from_point, BackprojectionType, EffectiveSource, FaceClass, Instance,
    Label, Query,
};
use penumbra::geometry::polygon2d;
use penumbra::irradiance::{self, PointIrradiance};
use penumbra::montecarlo;
use penumbra::scene::{Light, Polygon, Scene, SceneDescription};
use rand::{Rng, RngExt};

/// Monte Carlo samples for the explicit scenes.
const MC: usize = 1 << 16;
/// Largest allowed |exact - MC| in standard errors.
const Z_MAX: f64 = 5.0;

// ---------------------------------------------------------------------------
// Scene construction
// ---------------------------------------------------------------------------

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

fn poly(vs: &[DVec3]) -> Polygon {
    Polygon::new(vs.to_vec())
}

/// A scene from polygons and a light, every coordinate multiplied by `scale`.
fn build_scaled(polygons: &[Polygon], light: &Light, scale: f64) -> Scene {
    let polygons = polygons
        .iter()
        .map(|p| Polygon::new(p.vertices.iter().map(|&x| x * scale).collect()))
        .collect();
    let light = Light::new(
        light.vertices.iter().map(|&x| x * scale).collect(),
        light.radiance,
    );
    let desc = SceneDescription {
        name: "degenerate".into(),
        polygons,
        light,
        views: vec![],
    };
    Scene::build(desc, "degenerate").expect("a valid scene")
}

fn build(polygons: Vec<Polygon>, light: Light) -> Scene {
    build_scaled(&polygons, &light, 1.0)
}

/// The axis-aligned rectangle light `[x0, x1] x [z0, z1]` at height `h` (y up),
/// radiance 1, emitting downwards.
fn rect_light(x0: f64, x1: f64, z0: f64, z1: f64, h: f64) -> Light {
    Light::new(
        vec![v(x0, h, z0), v(x1, h, z0), v(x1, h, z1), v(x0, h, z1)],
        1.0,
    )
}

/// The unit square light `[-0.5, 0.5]^2` at height 1, emitting downwards.
fn square_light() -> Light {
    rect_light(-0.5, 0.5, -0.5, 0.5, 1.0)
}

/// A regular `n`-gon of circumradius `r` at height `h`, first vertex at angle
/// `phase` from +x towards +z, emitting downwards.
fn ngon_light(n: usize, r: f64, h: f64, phase: f64) -> Light {
    let vs = (0..n)
        .map(|k| {
            let a = phase + std::f64::consts::TAU * k as f64 / n as f64;
            v(r * a.cos(), h, r * a.sin())
        })
        .collect();
    Light::new(vs, 1.0)
}

/// Horizontal quad `[x0, x1] x [z0, z1]` at height `y`.
fn hplate(x0: f64, x1: f64, z0: f64, z1: f64, y: f64) -> Polygon {
    poly(&[v(x0, y, z0), v(x1, y, z0), v(x1, y, z1), v(x0, y, z1)])
}

/// The floor `[-3, 3]^2` at y = 0.
fn floor() -> Polygon {
    hplate(-3.0, 3.0, -3.0, 3.0, 0.0)
}

/// A query at a point lying on some scene polygon.
fn on(scene: &Scene, p: DVec3) -> Query {
    Query::on_scene(scene, p).unwrap_or_else(|e| panic!("{e}"))
}

// ---------------------------------------------------------------------------
// Independent oracles
// ---------------------------------------------------------------------------

/// Lambert's formula, written independently of the library: irradiance at `p`
/// (normal `n`) from the polygon `verts` (either orientation), radiance 1. The
/// polygon must lie above the horizon of `p`.
fn polygon_irradiance(p: DVec3, n: DVec3, verts: &[DVec3]) -> f64 {
    let u: Vec<DVec3> = verts.iter().map(|&w| (w - p).normalize()).collect();
    let m = u.len();
    let mut sum = 0.0;
    for k in 0..m {
        let (a, b) = (u[k], u[(k + 1) % m]);
        let c = a.cross(b);
        let s = c.length();
        if s > 0.0 {
            sum += s.atan2(a.dot(b)) * n.dot(c / s);
        }
    }
    (0.5 * sum).abs()
}

/// Sutherland-Hodgman in 3D: the part of `poly` where `normal . x >= offset`.
fn clip3(poly: &[DVec3], normal: DVec3, offset: f64) -> Vec<DVec3> {
    let mut out = Vec::new();
    let m = poly.len();
    for i in 0..m {
        let (c, d) = (poly[i], poly[(i + 1) % m]);
        let (dc, dd) = (normal.dot(c) - offset, normal.dot(d) - offset);
        if dc >= 0.0 {
            out.push(c);
        }
        if (dc >= 0.0) != (dd >= 0.0) {
            out.push(c + (d - c) * (dc / (dc - dd)));
        }
    }
    out
}

/// Sutherland-Hodgman in 2D against a counter-clockwise convex polygon.
fn clip2(subject: &[DVec2], clip: &[DVec2]) -> Vec<DVec2> {
    let mut out = subject.to_vec();
    let n = clip.len();
    for j in 0..n {
        if out.is_empty() {
            break;
        }
        let (a, b) = (clip[j], clip[(j + 1) % n]);
        let side = |p: DVec2| (b - a).perp_dot(p - a);
        let input = std::mem::take(&mut out);
        let m = input.len();
        for i in 0..m {
            let (c, d) = (input[i], input[(i + 1) % m]);
            let (sc, sd) = (side(c), side(d));
            if sc >= 0.0 {
                out.push(c);
            }
            if (sc >= 0.0) != (sd >= 0.0) {
                out.push(c + (d - c) * (sc / (sc - sd)));
            }
        }
    }
    out
}

fn area2(points: &[DVec2]) -> f64 {
    polygon2d::signed_area(points)
}

/// The exact visible part of the light: the light clipped by the receiver's
/// horizon (computed here, not by the library), minus `holes`, polygons on the
/// light's plane (any orientation) whose parts inside the source are pairwise
/// disjoint. Returns the irradiance and the visible area.
fn exact_minus_holes(scene: &Scene, q: &Query, holes: &[Vec<DVec3>]) -> (f64, f64) {
    let light = scene.light();
    if light.plane.signed_distance(q.point) <= 0.0 {
        return (0.0, 0.0); // behind the one-sided light, or in its plane
    }
    let frame = &light.frame;
    let source3 = clip3(&light.vertices, q.normal, q.normal.dot(q.point));
    let source: Vec<DVec2> = source3.iter().map(|&w| frame.to_local(w)).collect();
    if source.len() < 3 || area2(&source) <= 0.0 {
        return (0.0, 0.0);
    }
    let mut e = polygon_irradiance(q.point, q.normal, &source3);
    let mut area = area2(&source);
    for hole in holes {
        let local: Vec<DVec2> = hole.iter().map(|&w| frame.to_local(w)).collect();
        let inside = clip2(&local, &source);
        if inside.len() < 3 {
            continue;
        }
        let world: Vec<DVec3> = inside.iter().map(|&x| frame.to_world(x)).collect();
        e -= polygon_irradiance(q.point, q.normal, &world);
        area -= area2(&inside).abs();
    }
    (e * light.radiance, area)
}

/// Central projection through `p` onto the light's plane.
fn project(scene: &Scene, p: DVec3, x: DVec3) -> DVec3 {
    let plane = scene.light().plane;
    let d = x - p;
    p + d * (-plane.signed_distance(p) / plane.normal.dot(d))
}

/// The projection of an occluder: clipped in 3D to the lit side of the light's
/// plane and to the pyramid of `q` and the light (so every remaining point lies
/// strictly in front of `q`), then projected onto the light's plane.
fn projection_of(scene: &Scene, q: &Query, occluder: &[DVec3]) -> Vec<DVec3> {
    let light = scene.light();
    let p = q.point;
    let mut poly = clip3(occluder, light.plane.normal, light.plane.offset);
    let ws = &light.vertices;
    let c = light.centroid;
    for j in 0..ws.len() {
        let mut m = (ws[j] - p).cross(ws[(j + 1) % ws.len()] - p);
        if m.dot(c - p) < 0.0 {
            m = -m;
        }
        poly = clip3(&poly, m, m.dot(p));
    }
    poly.iter().map(|&x| project(scene, p, x)).collect()
}

/// Exact irradiance and visible area when the projections of `occluders` are
/// pairwise disjoint (inside the source).
fn exact_disjoint(scene: &Scene, q: &Query, occluders: &[&[DVec3]]) -> (f64, f64) {
    let holes: Vec<Vec<DVec3>> = occluders
        .iter()
        .map(|o| projection_of(scene, q, o))
        .collect();
    exact_minus_holes(scene, q, &holes)
}

/// Points on the light's plane given by their x and z (the light is horizontal).
fn on_light(scene: &Scene, xz: &[(f64, f64)]) -> Vec<DVec3> {
    let light = scene.light();
    let n = light.plane.normal;
    assert!(n.x == 0.0 && n.z == 0.0, "a horizontal light");
    let h = light.vertices[0].y;
    xz.iter().map(|&(x, z)| v(x, h, z)).collect()
}

// ---------------------------------------------------------------------------
// Invariants of an instance and the Monte Carlo check
// ---------------------------------------------------------------------------

struct Checked {
    e: PointIrradiance,
    unoccluded: f64,
    /// Sum of the signed areas of the loops in the light's frame.
    area: f64,
}

fn kinds(inst: &Instance) -> BTreeSet<&'static str> {
    inst.loops
        .iter()
        .flat_map(|l| l.labels.iter())
        .map(|l| match l {
            Label::S(_) => "S",
            Label::SE(..) => "SE",
            Label::V(_) => "V",
            Label::EE(..) => "EE",
            Label::X(_) => "X",
            Label::ST(..) => "ST",
            Label::FE(..) => "FE",
            Label::FF(..) => "FF",
        })
        .collect()
}

fn set(items: &[&'static str]) -> BTreeSet<&'static str> {
    items.iter().copied().collect()
}

fn describe(inst: &Instance) -> String {
    inst.loops
        .iter()
        .map(|l| {
            l.labels
                .iter()
                .zip(&l.positions)
                .map(|(lab, p)| format!("{lab}@({:.6},{:.6},{:.6})", p.x, p.y, p.z))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join(" | ")
}

/// Whether segments `ab` and `cd` cross at a point farther than `tol` from the
/// lines of both (a genuine crossing, not a touch within round-off).
fn crosses(a: DVec2, b: DVec2, c: DVec2, d: DVec2, tol: f64) -> bool {
    let o = polygon2d::orient;
    let (o1, o2, o3, o4) = (o(a, b, c), o(a, b, d), o(c, d, a), o(c, d, b));
    if !(o1 * o2 < 0.0 && o3 * o4 < 0.0) {
        return false;
    }
    let (lab, lcd) = ((b - a).length(), (d - c).length());
    [
        o1.abs() / lab,
        o2.abs() / lab,
        o3.abs() / lcd,
        o4.abs() / lcd,
    ]
    .iter()
    .all(|&dist| dist > tol)
}

/// Exact irradiance at `q` and every invariant of its instance.
fn check_instance(scene: &Scene, q: &Query, what: &str) -> Checked {
    check_instance_within(scene, q, 1e-9, what)
}

/// As [`check_instance`], vertex positions allowed `inside_tol` times the
/// light's diameter off the light's plane and outside the source.
fn check_instance_within(scene: &Scene, q: &Query, inside_tol: f64, what: &str) -> Checked {
    let e = irradiance::at_point(scene, q);
    let inst = &e.instance;
    let unoccluded = irradiance::unoccluded(scene, q);
    let ctx = || format!("{what}: E = {}, loops {}", e.irradiance, describe(inst));
    assert!(!inst.degenerate, "degenerate instance; {}", ctx());
    assert!(
        e.irradiance.is_finite() && e.gradient.is_finite(),
        "{}",
        ctx()
    );
    let fast = irradiance::value_at_point(scene, q);
    assert!(
        (fast - e.irradiance).abs() <= 1e-12 * unoccluded + 1e-15,
        "value_at_point {fast}; {}",
        ctx()
    );
    let slack = 1e-12 * unoccluded;
    assert!(
        e.irradiance >= -slack && e.irradiance <= unoccluded + slack,
        "E outside [0, {unoccluded}]; {}",
        ctx()
    );
    // Canonical form.
    let structure = inst.structure();
    let mut sorted = structure.clone();
    sorted.sort();
    assert_eq!(structure, sorted, "loops sorted; {}", ctx());
    for l in &structure {
        assert_eq!(l[0], *l.iter().min().unwrap(), "rotation; {}", ctx());
    }
    let Some(source) = EffectiveSource::new(scene.light(), q, scene.tolerance()) else {
        assert!(inst.loops.is_empty() && e.irradiance == 0.0, "{}", ctx());
        assert_eq!(inst.class, FaceClass::Umbra, "{}", ctx());
        return Checked {
            e,
            unoccluded,
            area: 0.0,
        };
    };
    let light = scene.light();
    let frame = &light.frame;
    let diameter = light
        .vertices
        .iter()
        .flat_map(|a| light.vertices.iter().map(move |b| a.distance(*b)))
        .fold(0.0, f64::max);
    let tol = inside_tol * diameter;
    let topo = scene.topology();
    let (ne, nv, np) = (
        topo.edge_count() as u32,
        topo.vertex_count() as u32,
        scene.polygons().len() as u32,
    );
    let ns = source.vertices.len() as u32;
    let mut area = 0.0;
    for l in &inst.loops {
        assert!(l.labels.len() >= 3, "loop of < 3 vertices; {}", ctx());
        assert_eq!(l.labels.len(), l.positions.len());
        for (lab, &x) in l.labels.iter().zip(&l.positions) {
            let ok = match *lab {
                Label::S(i) => i < ns && x == source.vertices[i as usize],
                Label::SE(j, e) => j < ns && e < ne,
                Label::V(w) => w < nv,
                Label::EE(a, b) => a < b && b < ne,
                Label::X(e) => e < ne,
                Label::ST(j, f) => j < ns && f < np,
                Label::FE(f, e) => f < np && e < ne,
                Label::FF(f, g) => f < g && g < np,
            };
            assert!(ok, "bad label {lab}; {}", ctx());
            assert!(x.is_finite(), "{lab} at {x}; {}", ctx());
            let off = light.plane.signed_distance(x).abs();
            assert!(off <= tol, "{lab} {off:e} off the light's plane; {}", ctx());
            let local = frame.to_local(x);
            let m = source.local.len();
            for k in 0..m {
                let (a, b) = (source.local[k], source.local[(k + 1) % m]);
                let inward = (b - a).perp_dot(local - a) / (b - a).length();
                assert!(
                    inward >= -tol,
                    "{lab} {:e} outside source edge {k}; {}",
                    -inward,
                    ctx()
                );
            }
        }
        let pts: Vec<DVec2> = l.positions.iter().map(|&x| frame.to_local(x)).collect();
        let m = pts.len();
        for k in 0..m {
            let (a, x, b) = (pts[(k + m - 1) % m], pts[k], pts[(k + 1) % m]);
            assert!(
                l.labels[k] != l.labels[(k + 1) % m],
                "label {} repeated (a zero-length edge); {}",
                l.labels[k],
                ctx()
            );
            // A vertex in line with its neighbours must lie between them: a
            // loop never folds back on itself.
            let turn = (x - a).perp_dot(b - x).abs();
            let folds =
                (x - a).dot(b - x) < 0.0 && turn <= tol * (x - a).length().max((b - x).length());
            assert!(!folds, "the loop folds back at {}; {}", l.labels[k], ctx());
        }
        for i in 0..m {
            for j in (i + 2)..m {
                if i == 0 && j == m - 1 {
                    continue;
                }
                let (a, b, c, d) = (pts[i], pts[(i + 1) % m], pts[j], pts[(j + 1) % m]);
                assert!(
                    !crosses(a, b, c, d, tol),
                    "loop edges {i} and {j} cross; {}",
                    ctx()
                );
            }
        }
        let a = area2(&pts);
        assert!(a != 0.0, "zero-area loop; {}", ctx());
        area += a;
    }
    let atol = 1e-9 * source.area;
    assert!(
        area >= -atol && area <= source.area + atol,
        "visible area {area} outside [0, {}]; {}",
        source.area,
        ctx()
    );
    match inst.class {
        FaceClass::Umbra => {
            assert!(inst.loops.is_empty() && e.irradiance == 0.0, "{}", ctx());
        }
        FaceClass::Light => {
            assert_eq!(inst.loops.len(), 1, "{}", ctx());
            assert!(
                (e.irradiance - unoccluded).abs() <= 1e-12 * unoccluded + 1e-15,
                "{}",
                ctx()
            );
            assert!((area - source.area).abs() <= atol, "{}", ctx());
        }
        FaceClass::Penumbra => {
            assert!(!inst.loops.is_empty(), "{}", ctx());
            assert!(area > 0.0, "penumbra of zero visible area; {}", ctx());
        }
    }
    Checked {
        e,
        unoccluded,
        area,
    }
}

/// `|exact - MC|` in standard errors (floored at one sample's worth of light).
fn mc_z(scene: &Scene, q: &Query, exact: f64, samples: usize, seed: u64) -> (f64, String) {
    let est = montecarlo::irradiance(scene, q, samples, seed);
    let floor = irradiance::unoccluded(scene, q) / est.samples as f64;
    let diff = (exact - est.mean).abs();
    let z = if diff == 0.0 {
        0.0
    } else {
        diff / est.stderr.max(floor)
    };
    (
        z,
        format!(
            "exact {exact} vs MC {} +- {} (z = {z:.2})",
            est.mean, est.stderr
        ),
    )
}

/// The exact gradient against central differences (relative error `1e-5`),
/// where the structure is the same at every displaced point and the
/// differences have converged (steps `1e-7` and `2.5e-8` of the scene's
/// diameter agree); returns whether it could be checked.
fn check_gradient(scene: &Scene, q: &Query, e: &PointIrradiance, what: &str) -> bool {
    let structure = e.instance.structure();
    let at = |p: DVec3| Query { point: p, ..*q };
    let central = |h: f64| -> Option<DVec3> {
        let mut fd = DVec3::ZERO;
        for axis in 0..3 {
            let mut d = DVec3::ZERO;
            d[axis] = h;
            let (qp, qm) = (at(q.point + d), at(q.point - d));
            if from_point(scene, &qp).structure() != structure
                || from_point(scene, &qm).structure() != structure
            {
                return None;
            }
            fd[axis] = (irradiance::value_at_point(scene, &qp)
                - irradiance::value_at_point(scene, &qm))
                / (2.0 * h);
        }
        Some(fd)
    };
    let h = 1e-7 * scene.tolerance().diameter;
    let (Some(coarse), Some(fine)) = (central(h), central(0.25 * h)) else {
        return false;
    };
    let scale = e
        .gradient
        .length()
        .max(1e-3 * e.irradiance / scene.tolerance().diameter);
    if scale == 0.0 {
        assert_eq!(fine, DVec3::ZERO, "{what} at {}", q.point);
        return true;
    }
    if (coarse - fine).length() > 1e-6 * scale {
        return false; // too curved at this scale for central differences
    }
    let err = (e.gradient - fine).length() / scale;
    assert!(
        err < 1e-5,
        "{what} at {}: gradient {} vs central differences {fine} (relative {err:e}); loops {}",
        q.point,
        e.gradient,
        describe(&e.instance)
    );
    true
}

/// Monte Carlo, then the invariants and the gradient, at one point.
fn check(scene: &Scene, q: &Query, seed: u64, what: &str) -> Checked {
    let e = irradiance::value_at_point(scene, q);
    let (z, msg) = mc_z(scene, q, e, MC, seed);
    assert!(
        z <= Z_MAX,
        "{what} at {}: {msg}; loops {}",
        q.point,
        describe(&from_point(scene, q))
    );
    let c = check_instance(scene, q, what);
    check_gradient(scene, q, &c.e, what);
    c
}

/// Invariants, Monte Carlo and the exact value and visible area. The value is
/// compared first, so that a wrong label shows as a wrong irradiance.
fn check_exact(scene: &Scene, q: &Query, expected: (f64, f64), seed: u64, what: &str) -> Checked {
    compare_exact(scene, q, expected, Some(seed), what)
}

/// As [`check_exact`], without Monte Carlo: for points closer to an occluder
/// than the shadow rays' epsilon (`1e-9` of the scene's diameter), where the
/// estimator sees through it.
fn check_exact_only(scene: &Scene, q: &Query, expected: (f64, f64), what: &str) -> Checked {
    compare_exact(scene, q, expected, None, what)
}

fn compare_exact(
    scene: &Scene,
    q: &Query,
    expected: (f64, f64),
    seed: Option<u64>,
    what: &str,
) -> Checked {
    let (e, area) = expected;
    let got = irradiance::at_point(scene, q);
    let unoccluded = irradiance::unoccluded(scene, q);
    // Lambert's formula sums terms of order one: at grazing configurations
    // (values far below one) round-off leaves an absolute error near 1e-16.
    assert!(
        (got.irradiance - e).abs() <= 1e-9 * unoccluded + 1e-14,
        "{what} at {}: E = {} expected {e} ({}); loops {}",
        q.point,
        got.irradiance,
        mc_z(scene, q, e, MC, seed.unwrap_or(0)).1,
        describe(&got.instance)
    );
    let c = match seed {
        Some(seed) => check(scene, q, seed, what),
        None => check_instance(scene, q, what),
    };
    assert!(
        (c.area - area).abs() <= 1e-9 * scene.light().area,
        "{what} at {}: visible area {} expected {area}; loops {}",
        q.point,
        c.area,
        describe(&c.e.instance)
    );
    c
}

/// Every edge named by a label of `inst` that two polygons share must be a
/// silhouette from `q`: both polygons on the same side of the plane through
/// the point and the edge (otherwise its projection is covered on both sides).
fn assert_silhouette_labels(scene: &Scene, q: &Query, inst: &Instance, what: &str) {
    let topo = scene.topology();
    let p = q.point;
    for lab in inst.loops.iter().flat_map(|l| l.labels.iter()) {
        let edges: Vec<u32> = match *lab {
            Label::SE(_, e) | Label::FE(_, e) => vec![e],
            Label::EE(a, b) => vec![a, b],
            _ => vec![],
        };
        for e in edges {
            let polys = topo.edge_polygons(e);
            if polys.len() != 2 {
                continue;
            }
            let [a, b] = topo.edge(e);
            let (a, b) = (topo.vertex(a), topo.vertex(b));
            let m = (a - p).cross(b - p).normalize();
            let side = |f: u32| {
                let s = topo
                    .polygon_vertices(f)
                    .iter()
                    .map(|&w| m.dot(topo.vertex(w) - p))
                    .max_by(|x, y| x.abs().total_cmp(&y.abs()))
                    .unwrap();
                if s.abs() < 1e-9 {
                    0.0
                } else {
                    s.signum()
                }
            };
            let (s0, s1) = (side(polys[0]), side(polys[1]));
            assert!(
                s0 * s1 >= 0.0,
                "{what} at {p}: label {lab} names edge {e}, which is not a silhouette; {}",
                describe(inst)
            );
        }
    }
}

// ---------------------------------------------------------------------------
// The set-up itself
// ---------------------------------------------------------------------------

#[test]
fn oracle_and_light_orientation_are_as_assumed() {
    let s = build(vec![floor()], square_light());
    assert!((s.light().plane.normal - v(0.0, -1.0, 0.0)).length() < 1e-15);
    let q = on(&s, DVec3::ZERO);
    let (e, area) = exact_minus_holes(&s, &q, &[]);
    assert!((e - 0.7522747).abs() < 1e-6, "{e}");
    assert!((area - 1.0).abs() < 1e-15);
    let c = check_exact(&s, &q, (e, area), 1, "bare light");
    assert_eq!(c.e.instance.class, FaceClass::Light);
}

// ---------------------------------------------------------------------------
// Parallel and collinear edges, points on EV critical planes
// ---------------------------------------------------------------------------

#[test]
fn occluder_edges_parallel_to_source_edges() {
    // Seen from the origin the plate covers [-0.2, 1.2] x [-0.2, 0.2] of the
    // light's plane: a notch cut into the source edge x = 0.5.
    let plate = hplate(-0.1, 0.6, -0.1, 0.1, 0.5);
    let s = build(vec![floor(), plate.clone()], square_light());
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.05, 0.0, 0.03), v(-0.2, 0.0, 0.1)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
        let c = check_exact(&s, &q, expected, 10 + k as u64, "parallel edges");
        let inst = &c.e.instance;
        assert_eq!(inst.class, FaceClass::Penumbra);
        assert_eq!(inst.loops.len(), 1, "{}", describe(inst));
        assert_eq!(
            inst.backprojection_type(&s),
            Some(BackprojectionType::SimpleConcave)
        );
        assert_eq!(inst.loops[0].labels.len(), 8, "{}", describe(inst));
        assert_eq!(kinds(inst), set(&["S", "SE", "V"]), "{}", describe(inst));
    }
}

#[test]
fn projected_edge_collinear_with_source_edge() {
    // (a) From the origin the plate projects to [0, 0.5] x [-0.2, 0.2]: its
    // right edge lies exactly on the source edge x = 0.5, covered from inside.
    let inner = hplate(0.0, 0.25, -0.1, 0.1, 0.5);
    let s = build(vec![floor(), inner.clone()], square_light());
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&inner.vertices]);
    let c = check_exact(&s, &q, expected, 20, "collinear from inside");
    assert_eq!(c.e.instance.loops.len(), 1);
    assert_eq!(
        c.e.instance.loops[0].labels.len(),
        8,
        "{}",
        describe(&c.e.instance)
    );

    // (b) The plate projects to [0.5, 1.2] x [-0.2, 0.2]: it touches the
    // source edge from outside along a segment and hides nothing.
    let outer = hplate(0.25, 0.6, -0.1, 0.1, 0.5);
    let s = build(vec![floor(), outer], square_light());
    let q = on(&s, DVec3::ZERO);
    let c = check(&s, &q, 21, "collinear from outside");
    assert_eq!(
        c.e.instance.class,
        FaceClass::Light,
        "{}",
        describe(&c.e.instance)
    );

    // (c) A tilted parallelogram whose edge AB lies in the plane through the
    // origin and the source edge x = 0.5: AB projects onto the whole source
    // edge (and beyond), so the source vertices on it are hidden.
    let (a, b) = (v(0.15, 0.3, -0.3), v(0.3, 0.6, 0.3));
    let shift = v(0.1, 0.0, 0.0);
    let tilted = vec![a, b, b - shift, a - shift];
    let s = build(vec![floor(), poly(&tilted)], square_light());
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&tilted]);
    let c = check_exact(&s, &q, expected, 22, "edge projecting onto a source edge");
    let inst = &c.e.instance;
    assert_eq!(inst.loops.len(), 1);
    assert_eq!(inst.loops[0].labels.len(), 4, "{}", describe(inst));
    assert_eq!(kinds(inst), set(&["S", "SE"]), "{}", describe(inst));
    // Moving off the critical plane changes the value continuously.
    for dx in [1e-12, -1e-12, 1e-7, -1e-7] {
        let q = on(&s, v(dx, 0.0, 0.0));
        let expected = exact_disjoint(&s, &q, &[&tilted]);
        check_exact(&s, &q, expected, 23, "next to the critical plane");
    }
}

#[test]
fn receiver_on_ev_critical_planes() {
    let cases: Vec<(&str, Vec<DVec3>, Option<FaceClass>)> = vec![
        // A vertex projects onto the interior of source edge z = 0.5, from inside.
        (
            "vertex on a source edge, inside",
            vec![v(0.0, 0.5, 0.25), v(-0.1, 0.5, 0.0), v(0.1, 0.5, 0.0)],
            Some(FaceClass::Penumbra),
        ),
        // ... and from outside: it touches the light at one point.
        (
            "vertex on a source edge, outside",
            vec![v(0.0, 0.5, 0.25), v(-0.1, 0.5, 0.5), v(0.1, 0.5, 0.5)],
            Some(FaceClass::Light),
        ),
        // An edge projects through source vertex (0.5, 0.5).
        (
            "edge through a source vertex",
            vec![v(0.0, 0.5, 0.0), v(0.4, 0.5, 0.4), v(0.4, 0.5, 0.0)],
            Some(FaceClass::Penumbra),
        ),
        // A vertex projects onto source vertex (0.5, 0.5), one edge along x = 0.5.
        (
            "vertex on a source vertex, edge on a source edge",
            vec![v(0.0, 0.5, 0.0), v(0.25, 0.5, 0.25), v(0.25, 0.5, 0.0)],
            Some(FaceClass::Penumbra),
        ),
        // Touching the light only at its corner, edges along the source edges' lines.
        (
            "vertex on a source vertex, outside",
            vec![v(0.25, 0.5, 0.25), v(0.4, 0.5, 0.25), v(0.25, 0.5, 0.4)],
            Some(FaceClass::Light),
        ),
        // A vertex projects onto a source vertex from inside, edges inside.
        (
            "vertex on a source vertex, inside",
            vec![v(0.25, 0.5, 0.25), v(0.1, 0.5, 0.2), v(0.2, 0.5, 0.1)],
            Some(FaceClass::Penumbra),
        ),
    ];
    for (k, (what, tri, class)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&tri)], square_light());
        for (j, p) in [
            v(0.0, 0.0, 0.0),
            v(0.0, 0.0, 1e-12),
            v(0.0, 0.0, -1e-12),
            v(1e-7, 0.0, 1e-7),
            v(-1e-7, 0.0, -1e-7),
        ]
        .into_iter()
        .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&tri]);
            let c = check_exact(&s, &q, expected, 30 + 10 * k as u64 + j as u64, what);
            if j == 0 {
                if let Some(class) = class {
                    assert_eq!(
                        c.e.instance.class,
                        class,
                        "{what}: {}",
                        describe(&c.e.instance)
                    );
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Occluders sharing edges, overlapping, containing and touching projections
// ---------------------------------------------------------------------------

/// The six faces of the box `[lo, hi]`.
fn closed_box(lo: DVec3, hi: DVec3) -> Vec<Polygon> {
    assert!(lo.y > 0.0);
    common::boxed(lo, hi)
}

#[test]
fn welded_closed_box() {
    let (lo, hi) = (v(-0.15, 0.4, -0.15), v(0.15, 0.6, 0.15));
    let mut polys = vec![floor()];
    polys.extend(closed_box(lo, hi));
    assert_eq!(polys.len(), 7);
    let s = build(polys, square_light());
    // Straight below, the box's shadow on the light is its bottom face's.
    let q = on(&s, DVec3::ZERO);
    let bottom = vec![
        v(lo.x, lo.y, lo.z),
        v(hi.x, lo.y, lo.z),
        v(hi.x, lo.y, hi.z),
        v(lo.x, lo.y, hi.z),
    ];
    let expected = exact_disjoint(&s, &q, &[&bottom]);
    let c = check_exact(&s, &q, expected, 100, "closed box from below");
    let inst = &c.e.instance;
    assert_eq!(inst.loops.len(), 2, "{}", describe(inst));
    let topo = s.topology();
    for lab in &inst
        .loops
        .iter()
        .find(|l| l.labels.len() == 4 && kinds_of(l) == set(&["V"]))
        .expect("the hole: four V labels")
        .labels
    {
        let Label::V(w) = *lab else { unreachable!() };
        assert_eq!(topo.vertex(w).y, lo.y, "hole vertices are bottom vertices");
    }
    // Elsewhere: the silhouette of the box is made of welded edges.
    let mut k = 0;
    for x in [0.3, 0.6, 0.9, 1.3] {
        for z in [0.0, 0.1, 0.45] {
            let q = on(&s, v(x, 0.0, z));
            let c = check(&s, &q, 110 + k, "closed box");
            assert_silhouette_labels(&s, &q, &c.e.instance, "closed box");
            k += 1;
        }
    }
}

fn kinds_of(l: &penumbra::backprojection::Loop) -> BTreeSet<&'static str> {
    kinds(&Instance {
        loops: vec![l.clone()],
        class: FaceClass::Penumbra,
        degenerate: false,
        carriers: Vec::new(),
    })
}

#[test]
fn welded_open_box() {
    // A square tube (four walls, open at both ends) above the origin: looking
    // up through it, only the top rim bounds the visible part.
    let (x, y0, y1) = (0.2, 0.3, 0.7);
    let walls = vec![
        poly(&[v(-x, y0, -x), v(x, y0, -x), v(x, y1, -x), v(-x, y1, -x)]),
        poly(&[v(x, y0, -x), v(x, y0, x), v(x, y1, x), v(x, y1, -x)]),
        poly(&[v(x, y0, x), v(-x, y0, x), v(-x, y1, x), v(x, y1, x)]),
        poly(&[v(-x, y0, x), v(-x, y0, -x), v(-x, y1, -x), v(-x, y1, x)]),
    ];
    let mut polys = vec![floor()];
    polys.extend(walls.clone());
    let s = build(polys, square_light());
    assert_eq!(s.topology().edge_count(), 4 + 12, "welded walls");
    let q = on(&s, DVec3::ZERO);
    let c = check(&s, &q, 120, "through the tube");
    let inst = &c.e.instance;
    assert_eq!(inst.loops.len(), 1, "{}", describe(inst));
    assert_eq!(kinds(inst), set(&["V"]), "{}", describe(inst));
    let rim: Vec<DVec3> = [(-x, -x), (x, -x), (x, x), (-x, x)]
        .iter()
        .map(|&(a, b)| project(&s, q.point, v(a, y1, b)))
        .collect();
    let e = polygon_irradiance(q.point, q.normal, &rim);
    assert!(
        (c.e.irradiance - e).abs() < 1e-12,
        "{} vs {e}",
        c.e.irradiance
    );
    let mut k = 0;
    for px in [0.1, 0.25, 0.5, 0.8] {
        for pz in [0.0, 0.2, 0.3] {
            let q = on(&s, v(px, 0.0, pz));
            let c = check(&s, &q, 130 + k, "open box");
            assert_silhouette_labels(&s, &q, &c.e.instance, "open box");
            k += 1;
        }
    }
}

#[test]
fn folded_pair_of_quads() {
    // A roof: two quads welded along the ridge (0, 0.6, z), eaves at x = +-0.15, y = 0.45.
    let (r, e) = (0.6, 0.45);
    let left = vec![
        v(0.0, r, -0.2),
        v(0.0, r, 0.2),
        v(-0.15, e, 0.2),
        v(-0.15, e, -0.2),
    ];
    let right = vec![
        v(0.0, r, 0.2),
        v(0.0, r, -0.2),
        v(0.15, e, -0.2),
        v(0.15, e, 0.2),
    ];
    let s = build(vec![floor(), poly(&left), poly(&right)], square_light());
    assert_eq!(s.topology().edge_count(), 4 + 7);
    let mut k = 0;
    for px in [0.0, 0.3, 0.9, 1.2] {
        for pz in [0.0, 0.25] {
            let q = on(&s, v(px, 0.0, pz));
            let c = check(&s, &q, 140 + k, "roof");
            assert_silhouette_labels(&s, &q, &c.e.instance, "roof");
            k += 1;
        }
    }
    // From below the ridge both faces are seen from beneath: the ridge is not
    // a silhouette, the two projections only share it.
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&left, &right]);
    let c = check_exact(&s, &q, expected, 150, "roof from below");
    assert_eq!(c.e.instance.loops.len(), 2);
    assert_eq!(
        kinds(&c.e.instance),
        set(&["S", "V"]),
        "{}",
        describe(&c.e.instance)
    );
    // From (0.6, 0, 0) the right face is seen edge-on (its plane contains the
    // point): only the left face hides the light, the ridge bounds it.
    let q = on(&s, v(0.6, 0.0, 0.0));
    let expected = exact_disjoint(&s, &q, &[&left]);
    check_exact(&s, &q, expected, 160, "roof face edge-on");
    for dx in [1e-12, -1e-12, 1e-7, -1e-7] {
        let q = on(&s, v(0.6 + dx, 0.0, 0.0));
        check(&s, &q, 161, "roof face nearly edge-on");
    }
}

#[test]
fn coplanar_adjacent_occluders() {
    // (a) Welded: two plates sharing an edge, one rectangle in projection.
    let a = hplate(-0.1, 0.0, -0.1, 0.1, 0.5);
    let b = hplate(0.0, 0.1, -0.1, 0.1, 0.5);
    let s = build(vec![floor(), a.clone(), b.clone()], square_light());
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.1, 0.0, 0.05), v(0.7, 0.0, 0.2)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&a.vertices, &b.vertices]);
        let c = check_exact(&s, &q, expected, 210 + k as u64, "welded coplanar plates");
        assert_silhouette_labels(&s, &q, &c.e.instance, "welded coplanar plates");
    }
    // (b) A T-junction: B's edge x = 0 is part of A's, not welded.
    let b = hplate(0.0, 0.1, -0.05, 0.05, 0.5);
    let s = build(vec![floor(), a.clone(), b.clone()], square_light());
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.1, 0.0, 0.05), v(0.7, 0.0, 0.2)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&a.vertices, &b.vertices]);
        check_exact(&s, &q, expected, 220 + k as u64, "T-junction");
    }
    // (c) The T-junction resolved: A gets B's corner as an extra vertex on
    // its edge, so that the shared part is one welded edge, and A's edge
    // x = 0 is two collinear edges meeting at a vertex.
    let a = poly(&[
        v(-0.1, 0.5, -0.1),
        v(0.0, 0.5, -0.1),
        v(0.0, 0.5, -0.05),
        v(0.0, 0.5, 0.05),
        v(0.0, 0.5, 0.1),
        v(-0.1, 0.5, 0.1),
    ]);
    let s = build(vec![floor(), a.clone(), b.clone()], square_light());
    assert_eq!(s.topology().edge_count(), 4 + 6 + 3);
    for (k, p) in [
        v(0.0, 0.0, 0.0),
        v(0.1, 0.0, 0.05),
        v(0.7, 0.0, 0.2),
        v(-0.6, 0.0, -0.1),
    ]
    .into_iter()
    .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&a.vertices, &b.vertices]);
        let c = check_exact(&s, &q, expected, 225 + k as u64, "T-vertex welded");
        assert_silhouette_labels(&s, &q, &c.e.instance, "T-vertex welded");
    }
    // (d) A rug lying on the floor (coplanar with the receiver) hides nothing.
    let s = build(
        vec![floor(), hplate(-0.5, 0.5, -0.5, 0.5, 0.0)],
        square_light(),
    );
    for p in [v(0.0, 0.0, 0.0), v(0.5, 0.0, 0.5), v(0.8, 0.0, 0.1)] {
        let c = check(&s, &on(&s, p), 229, "rug");
        assert_eq!(c.e.instance.class, FaceClass::Light);
    }
}

/// The EE label of two scene edges whose projections are collinear (the plane
/// through the point and one edge contains the other) has no direction.
const BUG_EE: &str =
    "regression (fixed): EE label of two edges collinear in projection evaluates to NaN";

#[test]

fn regression_projections_overlapping_exactly_along_an_edge() {
    // From the origin plate A projects to [-0.2, 0] x [-0.2, 0.2] and plate B,
    // lower, to [0, 0.2] x [-0.2, 0.2]: they share the line x = 0, and their
    // top and bottom edges are collinear in projection (not in space).
    let a = hplate(-0.1, 0.0, -0.1, 0.1, 0.5);
    let b = hplate(0.0, 0.05, -0.05, 0.05, 0.25);
    let s = build(vec![floor(), a.clone(), b.clone()], square_light());
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&a.vertices, &b.vertices]);
    let c = check_exact(&s, &q, expected, 200, BUG_EE);
    assert_eq!(c.e.instance.loops.len(), 2);
}

#[test]

fn regression_coplanar_occluders_with_collinear_unwelded_edges() {
    // Coplanar plates overlapping on [0, 0.02] x [-0.1, 0.05]; their bottom
    // edges lie on one line z = -0.1 and share no vertex.
    let a = hplate(-0.1, 0.02, -0.1, 0.1, 0.5);
    let b = hplate(0.0, 0.1, -0.1, 0.05, 0.5);
    let s = build(vec![floor(), a, b], square_light());
    let q = on(&s, DVec3::ZERO);
    let union = on_light(
        &s,
        &[
            (-0.2, -0.2),
            (0.2, -0.2),
            (0.2, 0.1),
            (0.04, 0.1),
            (0.04, 0.2),
            (-0.2, 0.2),
        ],
    );
    let expected = exact_minus_holes(&s, &q, &[union]);
    // Collinear in space, the edges are collinear from every point: the error
    // is not confined to a critical surface. Count the damage at random
    // points whose instance uses that EE label.
    let mut r = common::rng(232);
    let (mut used, mut wrong, mut non_finite) = (0, 0, 0);
    for k in 0..300 {
        let q = on(
            &s,
            v(r.random_range(-0.6..0.6), 0.0, r.random_range(-0.6..0.6)),
        );
        let e = irradiance::at_point(&s, &q);
        if !has_collinear_junction(&s, &q, &e.instance) {
            continue;
        }
        used += 1;
        let positions = e.instance.loops.iter().flat_map(|l| l.positions.iter());
        non_finite += positions.clone().any(|x| !x.is_finite()) as usize;
        wrong += (mc_z(&s, &q, e.irradiance, 1 << 12, 233 + k).0 > Z_MAX) as usize;
    }
    assert!(
        wrong == 0 && non_finite == 0,
        "{BUG_EE}: of {used} random points using the label, {wrong} have an irradiance \
         beyond 5 standard errors and {non_finite} non-finite vertex positions"
    );
    check_exact(&s, &q, expected, 230, BUG_EE);
}

#[test]

fn regression_point_in_the_plane_of_a_box_face() {
    // The point lies in the plane z = 0.15 of the box's face: the face's top
    // and bottom edges project onto one line, and the boundary runs along both.
    let mut polys = vec![floor()];
    polys.extend(closed_box(v(-0.15, 0.4, -0.15), v(0.15, 0.6, 0.15)));
    let s = build(polys, square_light());
    let p = v(0.3, 0.0, 0.15);
    // With the floor's normal the plane of the lost edge terms is vertical and
    // they happen to contribute nothing; with a tilted normal they do.
    let q = Query::new(p, v(0.3, 1.0, 0.4), None).unwrap();
    check(&s, &q, 241, BUG_EE);
    let q = on(&s, p);
    let c = check_instance(&s, &q, BUG_EE);
    assert_silhouette_labels(&s, &q, &c.e.instance, BUG_EE);
}

#[test]
fn one_projection_containing_another() {
    let big = hplate(-0.15, 0.15, -0.15, 0.15, 0.5); // [-0.3, 0.3]^2 from the origin
    let cases = [
        ("smaller, lower", hplate(-0.05, 0.05, -0.05, 0.05, 0.25)),
        ("smaller, higher", hplate(-0.05, 0.05, -0.05, 0.05, 0.75)),
        // Exactly the same projection from the origin, from a different plate.
        (
            "same projection, lower",
            hplate(-0.075, 0.075, -0.075, 0.075, 0.25),
        ),
        (
            "same projection, higher",
            hplate(-0.225, 0.225, -0.225, 0.225, 0.75),
        ),
    ];
    for (k, (what, small)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), big.clone(), small.clone()], square_light());
        let q = on(&s, DVec3::ZERO);
        let expected = exact_disjoint(&s, &q, &[&big.vertices]);
        let c = check_exact(&s, &q, expected, 300 + k as u64, what);
        let inst = &c.e.instance;
        assert_eq!(inst.loops.len(), 2, "{what}: {}", describe(inst));
        let hole = inst
            .loops
            .iter()
            .find(|l| kinds_of(l) == set(&["V"]))
            .expect("a hole");
        assert_eq!(hole.labels.len(), 4, "{what}: {}", describe(inst));
        if k < 2 {
            // Only the big plate's vertices bound the shadow.
            let topo = s.topology();
            for lab in &hole.labels {
                let Label::V(w) = *lab else { unreachable!() };
                assert_eq!(topo.vertex(w).y, 0.5, "{what}: {}", describe(inst));
            }
        }
        // Elsewhere, both plates may bound it.
        for (j, p) in [v(0.2, 0.0, 0.1), v(0.7, 0.0, -0.3), v(1e-12, 0.0, -1e-12)]
            .into_iter()
            .enumerate()
        {
            check(&s, &on(&s, p), 310 + 10 * k as u64 + j as u64, what);
        }
    }
}

#[test]
fn projections_touching_at_a_single_vertex() {
    // (a) Two plates at different heights whose corners (0, 0.5, 0) and
    // (0, 0.25, 0) both project to the light's centre from the origin.
    let a = hplate(-0.1, 0.0, -0.1, 0.0, 0.5);
    let b = hplate(0.0, 0.05, 0.0, 0.05, 0.25);
    // (b) Two coplanar plates sharing (welding) the corner vertex.
    let c = hplate(0.0, 0.1, 0.0, 0.1, 0.5);
    for (k, (what, second)) in [("pinch, two heights", b), ("pinch, welded", c)]
        .into_iter()
        .enumerate()
    {
        let s = build(vec![floor(), a.clone(), second.clone()], square_light());
        let q = on(&s, DVec3::ZERO);
        let expected = exact_disjoint(&s, &q, &[&a.vertices, &second.vertices]);
        let ch = check_exact(&s, &q, expected, 400 + k as u64, what);
        assert_eq!(ch.e.instance.class, FaceClass::Penumbra);
        // Next to the pinch the two shadows overlap or separate.
        for (j, p) in [v(1e-7, 0.0, 1e-7), v(-1e-7, 0.0, 1e-7), v(0.05, 0.0, 0.0)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            if j == 1 || k == 1 {
                // Disjoint shadows (or welded plates): exact.
                let expected = exact_disjoint(&s, &q, &[&a.vertices, &second.vertices]);
                check_exact(&s, &q, expected, 410 + 10 * k as u64 + j as u64, what);
            } else {
                check(&s, &q, 410 + 10 * k as u64 + j as u64, what);
            }
        }
    }
}

#[test]
fn duplicated_occluders() {
    let plate = hplate(-0.1, 0.1, -0.05, 0.15, 0.5);
    let mut reversed = plate.clone();
    reversed.vertices.reverse();
    let mut rotated = plate.clone();
    rotated.vertices.rotate_left(1);
    for (k, (what, twin)) in [
        ("exact duplicate", plate.clone()),
        ("reversed duplicate", reversed),
        ("rotated duplicate", rotated),
    ]
    .into_iter()
    .enumerate()
    {
        let s = build(vec![floor(), plate.clone(), twin], square_light());
        assert_eq!(
            s.topology().edge_count(),
            8,
            "{what}: one set of welded edges"
        );
        for (j, p) in [v(0.0, 0.0, 0.0), v(0.6, 0.0, 0.0), v(-0.3, 0.0, 0.9)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
            check_exact(&s, &q, expected, 450 + 10 * k as u64 + j as u64, what);
        }
    }
    // A closed box with one face given twice.
    let mut polys = vec![floor()];
    polys.extend(closed_box(v(-0.15, 0.4, -0.15), v(0.15, 0.6, 0.15)));
    polys.push(polys[1].clone());
    let s = build(polys, square_light());
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.45, 0.0, 0.2), v(0.9, 0.0, -0.3)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let c = check(&s, &q, 480 + k as u64, "box with a duplicated face");
        assert_silhouette_labels(&s, &q, &c.e.instance, "box with a duplicated face");
    }
}

#[test]
fn projection_equal_to_the_light() {
    // From the origin the plate projects exactly onto the light: umbra, every
    // projected edge on a source edge. Slightly larger plates too; slightly
    // smaller ones leave a thin frame (below the tolerance for 1e-12).
    for (k, grow) in [0.0, 1e-12, 1e-6, -1e-12, -1e-6].into_iter().enumerate() {
        let a = 0.25 + grow;
        let plate = hplate(-a, a, -a, a, 0.5);
        let s = build(vec![floor(), plate.clone()], square_light());
        let q = on(&s, DVec3::ZERO);
        let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
        let what = format!("projection equal to the light, grown by {grow}");
        let c = compare_exact(
            &s,
            &q,
            expected,
            (grow.abs() > 1e-9).then_some(490 + k as u64),
            &what,
        );
        if grow >= 0.0 {
            assert_eq!(
                c.e.instance.class,
                FaceClass::Umbra,
                "{what}: {}",
                describe(&c.e.instance)
            );
        } else if grow < -1e-9 {
            assert_eq!(c.e.instance.loops.len(), 2, "{what}: a frame");
        }
    }
}

#[test]
fn leaning_plate_touching_the_receiver() {
    // A plate leaning on the floor along the line x = 0.3 (y = 0), rising
    // towards the light's side: at its foot the floor sees it edge-on.
    let plate = vec![
        v(0.3, 0.0, -0.3),
        v(0.3, 0.0, 0.3),
        v(0.1, 0.5, 0.3),
        v(0.1, 0.5, -0.3),
    ];
    let s = build(vec![floor(), poly(&plate)], square_light());
    for (k, d) in [0.0, 1e-6, 1e-3, -1e-6, -1e-3].into_iter().enumerate() {
        let q = on(&s, v(0.3 + d, 0.0, 0.1));
        let expected = if d == 0.0 {
            exact_minus_holes(&s, &q, &[]) // the plate's plane contains the point
        } else {
            exact_disjoint(&s, &q, &[&plate])
        };
        let c = check_exact(
            &s,
            &q,
            expected,
            495 + k as u64,
            "at the foot of a leaning plate",
        );
        if d == 0.0 {
            assert_eq!(c.e.instance.class, FaceClass::Light);
        }
    }
}

#[test]
fn tilted_light_with_parallel_and_collinear_edges() {
    // The unit square light turned by 30 degrees about the x axis, facing
    // down-ish; the occluders' edges are parallel to its edges.
    let (c, sn) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    let at = |x: f64, t: f64| v(x, 1.0 + t * sn, t * c); // t along the tilted edge
    let light = Light::new(
        vec![at(-0.5, -0.5), at(0.5, -0.5), at(0.5, 0.5), at(-0.5, 0.5)],
        1.0,
    );
    // Scaled copies of parts of the light through the origin: their edges are
    // parallel to the light's, and a scaled copy of one of the light's edges
    // projects onto it.
    let half = |k: f64, x0: f64, x1: f64, t0: f64, t1: f64| {
        vec![
            at(x0, t0) * k,
            at(x1, t0) * k,
            at(x1, t1) * k,
            at(x0, t1) * k,
        ]
    };
    let cases = [
        ("parallel, inside", half(0.5, -0.2, 0.3, -0.3, 0.1)),
        (
            "collinear with a light edge",
            half(0.6, 0.1, 0.5, -0.2, 0.2),
        ),
        ("crossing two light edges", half(0.4, -0.8, 0.3, 0.2, 0.9)),
    ];
    for (k, (what, occ)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], light.clone());
        for (j, p) in [v(0.0, 0.0, 0.0), v(0.2, 0.0, -0.3), v(-0.5, 0.0, 0.4)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&occ]);
            let ch = check_exact(&s, &q, expected, 1900 + 10 * k as u64 + j as u64, what);
            if j == 0 {
                assert_eq!(ch.e.instance.class, FaceClass::Penumbra, "{what}");
            }
        }
    }
}

#[test]
fn sweeping_across_critical_planes() {
    // Points approaching EV critical planes from both sides, from 1e-15 to
    // 1e-4: the value must follow the exact one (features below the geometric
    // tolerance may be dropped: an error of order the offset is allowed).
    let cases: Vec<(&str, Vec<DVec3>, DVec3)> = vec![
        // Moving along x, the vertex (0, 0.5, 0.25) crosses source edge z = 0.5.
        (
            "vertex across a source edge",
            vec![v(0.0, 0.5, 0.25), v(-0.1, 0.5, 0.0), v(0.1, 0.5, 0.0)],
            v(0.0, 0.0, 1.0),
        ),
        // The edge through the source vertex (0.5, 0.5) sweeps across it.
        (
            "edge across a source vertex",
            vec![v(0.0, 0.5, 0.0), v(0.4, 0.5, 0.4), v(0.4, 0.5, 0.0)],
            v(1.0, 0.0, -1.0).normalize(),
        ),
        // The edge parallel to source edge x = 0.5 sweeps onto it.
        (
            "edge onto a source edge",
            hpoly(&[(0.0, -0.1), (0.25, -0.1), (0.25, 0.1), (0.0, 0.1)], 0.5),
            v(1.0, 0.0, 0.0),
        ),
    ];
    for (k, (what, occ, dir)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], square_light());
        for (j, eps) in [
            1e-15, -1e-15, 1e-13, -1e-13, 1e-11, -1e-11, 1e-9, -1e-9, 1e-7, -1e-7, 1e-4, -1e-4,
        ]
        .into_iter()
        .enumerate()
        {
            let q = on(&s, dir * eps);
            let (e, area) = exact_disjoint(&s, &q, &[&occ]);
            // Within the tolerance band, a boundary piece shorter than the node
            // merge distance (4e-9 of the light's diameter) is merged away, and
            // the vertex that replaces it may lie that far outside the source.
            let c = check_instance_within(&s, &q, 4e-9, what);
            let tol = 1e-12 + 10.0 * eps.abs();
            assert!(
                (c.e.irradiance - e).abs() <= tol * c.unoccluded && (c.area - area).abs() <= tol,
                "{what} at offset {eps}: E = {} expected {e}, area {} expected {area}; {}",
                c.e.irradiance,
                c.area,
                describe(&c.e.instance)
            );
            if eps.abs() >= 1e-7 {
                check(&s, &q, 1950 + 20 * k as u64 + j as u64, what);
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Non-convex occluders, the pyramid's sides, the light's plane
// ---------------------------------------------------------------------------

/// A horizontal polygon at height `y` from (x, z) pairs.
fn hpoly(xz: &[(f64, f64)], y: f64) -> Vec<DVec3> {
    xz.iter().map(|&(x, z)| v(x, y, z)).collect()
}

#[test]
fn non_convex_occluders() {
    let l_inside = hpoly(
        &[
            (-0.2, -0.2),
            (0.1, -0.2),
            (0.1, -0.1),
            (-0.1, -0.1),
            (-0.1, 0.2),
            (-0.2, 0.2),
        ],
        0.5,
    );
    let l_crossing = hpoly(
        &[
            (0.0, -0.1),
            (0.4, -0.1),
            (0.4, 0.0),
            (0.1, 0.0),
            (0.1, 0.4),
            (0.0, 0.4),
        ],
        0.5,
    );
    // A U whose prongs reach far beyond the pyramid: clipping them bridges the
    // prongs along a pyramid side (outside the light).
    let u_bridged = hpoly(
        &[
            (-0.2, -0.1),
            (0.2, -0.1),
            (0.2, 1.0),
            (0.1, 1.0),
            (0.1, 0.0),
            (-0.1, 0.0),
            (-0.1, 1.0),
            (-0.2, 1.0),
        ],
        0.5,
    );
    let cases = [
        ("L inside", l_inside, 2, BackprojectionType::SimpleConcave),
        (
            "L crossing the source edges",
            l_crossing,
            2,
            BackprojectionType::Disconnected,
        ),
        (
            "U with a bridge",
            u_bridged,
            2,
            BackprojectionType::Disconnected,
        ),
    ];
    for (k, (what, occ, loops, kind)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], square_light());
        let q = on(&s, DVec3::ZERO);
        let expected = exact_disjoint(&s, &q, &[&occ]);
        let c = check_exact(&s, &q, expected, 500 + k as u64, what);
        assert_eq!(
            c.e.instance.loops.len(),
            loops,
            "{what}: {}",
            describe(&c.e.instance)
        );
        assert_eq!(c.e.instance.backprojection_type(&s), Some(kind), "{what}");
        for (j, p) in [v(0.13, 0.0, -0.07), v(-0.3, 0.0, 0.25), v(0.45, 0.0, 0.1)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&occ]);
            check_exact(&s, &q, expected, 510 + 10 * k as u64 + j as u64, what);
        }
    }
}

#[test]
fn occluders_crossing_the_pyramid_boundary() {
    let cases = [
        // Half of the scene, edge parallel to the light's.
        (
            "half plane",
            hpoly(&[(0.1, -2.0), (2.0, -2.0), (2.0, 2.0), (0.1, 2.0)], 0.5),
        ),
        // A long skewed bar across the shaft.
        (
            "skewed bar",
            hpoly(&[(-2.0, -0.3), (2.0, 0.1), (2.0, 0.25), (-2.0, -0.15)], 0.6),
        ),
        // A tilted quad reaching below the receiver point's level (through the floor).
        (
            "through the floor",
            vec![
                v(0.15, -0.5, -0.3),
                v(0.15, -0.5, 0.3),
                v(0.1, 0.8, 0.3),
                v(0.1, 0.8, -0.3),
            ],
        ),
    ];
    for (k, (what, occ)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], square_light());
        for (j, p) in [v(0.0, 0.0, 0.0), v(0.3, 0.0, 0.2), v(-0.4, 0.0, -0.1)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&occ]);
            check_exact(&s, &q, expected, 600 + 10 * k as u64 + j as u64, what);
        }
    }
}

#[test]
fn occluders_piercing_the_light() {
    // Vertical plates in the plane x = 0.1 crossing the light's plane y = 1.
    let pierce = |z0: f64, z1: f64| {
        vec![
            v(0.1, 0.5, z0),
            v(0.1, 0.5, z1),
            v(0.1, 1.5, z1),
            v(0.1, 1.5, z0),
        ]
    };
    let p = v(0.5, 0.0, 0.0);
    let cases: Vec<(&str, Vec<DVec3>, BTreeSet<&'static str>)> = vec![
        // The trace is inside the light: a hole bounded by two X and two V.
        ("trace inside", pierce(-0.2, 0.2), set(&["S", "V", "X"])),
        // The trace crosses two source edges: ST labels, two components.
        ("trace across", pierce(-0.8, 0.8), set(&["S", "SE", "ST"])),
        // One piercing edge meets the light's plane on source edge z = -0.5.
        (
            "pierces on a source edge",
            pierce(-0.5, 0.2),
            set(&["S", "SE", "ST", "V", "X"]),
        ),
    ];
    for (k, (what, occ, expect_kinds)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], square_light());
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&occ]);
        let c = check_exact(&s, &q, expected, 700 + k as u64, what);
        let got = kinds(&c.e.instance);
        assert!(
            got.is_subset(&expect_kinds) && got.contains(if k == 0 { "X" } else { "ST" }),
            "{what}: {}",
            describe(&c.e.instance)
        );
        for (j, p) in [
            v(0.3, 0.0, 0.1),
            v(-0.2, 0.0, -0.3),
            v(0.1 + 1e-12, 0.0, 0.0),
        ]
        .into_iter()
        .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&occ]);
            check_exact(&s, &q, expected, 710 + 10 * k as u64 + j as u64, what);
        }
    }
    // A triangle crossing the light's plane at its vertex (0, 1, 0) and
    // through its opposite edge: the trace starts at a vertex in the plane.
    let tri = vec![v(0.0, 1.0, 0.0), v(0.3, 0.7, 0.1), v(-0.1, 1.3, 0.2)];
    let s = build(vec![floor(), poly(&tri)], square_light());
    for (j, p) in [v(0.5, 0.0, 0.5), v(-0.4, 0.0, -0.2), v(0.3, 0.0, -0.6)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&tri]);
        check_exact(
            &s,
            &q,
            expected,
            730 + j as u64,
            "vertex in the light's plane",
        );
    }
    // A plate through the light's corner: its piercing edge meets the light's
    // plane exactly at source vertex (0.5, 1, 0.5).
    let corner = vec![
        v(0.5, 0.5, 0.5),
        v(0.5, 0.5, 0.1),
        v(0.5, 1.5, 0.1),
        v(0.5, 1.5, 0.5),
    ];
    let s = build(vec![floor(), poly(&corner)], square_light());
    for (j, p) in [v(0.8, 0.0, 0.2), v(0.9, 0.0, -0.1)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&corner]);
        check_exact(
            &s,
            &q,
            expected,
            740 + j as u64,
            "pierces at a source vertex",
        );
    }
    // The trace of one plate meets the projection of another's edge: FE labels.
    let wall = pierce(-0.8, 0.8);
    let shelf = hplate(0.2, 0.4, -0.05, 0.05, 0.5);
    let s = build(vec![floor(), poly(&wall), shelf.clone()], square_light());
    let q = on(&s, p);
    // The wall hides the band between its trace x = 0.1 and the projection of
    // its bottom edge x = -0.3; the shelf adds [0.1, 0.3] x [-0.1, 0.1] beyond it.
    let band = projection_of(&s, &q, &wall);
    let bump = on_light(&s, &[(0.1, -0.1), (0.3, -0.1), (0.3, 0.1), (0.1, 0.1)]);
    let expected = exact_minus_holes(&s, &q, &[band, bump]);
    let c = check_exact(&s, &q, expected, 750, "trace meets a projected edge");
    assert!(
        kinds(&c.e.instance).contains("FE"),
        "{}",
        describe(&c.e.instance)
    );
    // Two plates crossing each other and the light: their traces cross (FF).
    let cross = vec![
        v(-0.3, 0.6, 0.1),
        v(0.3, 0.6, 0.1),
        v(0.3, 1.4, 0.1),
        v(-0.3, 1.4, 0.1),
    ];
    let s = build(
        vec![floor(), poly(&pierce(-0.3, 0.3)), poly(&cross)],
        square_light(),
    );
    let mut seen = BTreeSet::new();
    for (j, p) in [
        v(0.5, 0.0, 0.6),
        v(0.4, 0.0, 0.5),
        v(-0.3, 0.0, 0.6),
        v(0.65, 0.0, -0.15),
    ]
    .into_iter()
    .enumerate()
    {
        let c = check(&s, &on(&s, p), 760 + j as u64, "crossing plates");
        seen.extend(kinds(&c.e.instance));
    }
    assert!(seen.contains("FF"), "{seen:?}");
}

#[test]
fn occluders_behind_and_touching_the_light() {
    let light = square_light();
    let cases: Vec<(&str, Vec<DVec3>)> = vec![
        (
            "behind the light",
            hpoly(&[(-0.2, -0.2), (0.2, -0.2), (0.2, 0.2), (-0.2, 0.2)], 1.5),
        ),
        (
            "touching the light's plane outside it",
            vec![v(0.7, 1.0, -0.2), v(0.7, 1.0, 0.2), v(1.0, 1.6, 0.0)],
        ),
        (
            "touching the light at its centre from behind",
            vec![v(0.0, 1.0, 0.0), v(0.3, 1.4, 0.0), v(0.0, 1.4, 0.3)],
        ),
        // In the light's plane: documented never to occlude.
        (
            "in the light's plane",
            hpoly(&[(-0.2, -0.2), (0.2, -0.2), (0.2, 0.2), (-0.2, 0.2)], 1.0),
        ),
    ];
    for (k, (what, occ)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], light.clone());
        for (j, p) in [v(0.0, 0.0, 0.0), v(0.6, 0.0, 0.3)].into_iter().enumerate() {
            let c = check(&s, &on(&s, p), 800 + 10 * k as u64 + j as u64, what);
            assert_eq!(
                c.e.instance.class,
                FaceClass::Light,
                "{what}: {}",
                describe(&c.e.instance)
            );
        }
    }
    // A lamp housing: four walls hanging from the light's edges (y in [0.8, 1]).
    let (a, y0) = (0.5, 0.8);
    let walls = [
        vec![v(-a, y0, -a), v(a, y0, -a), v(a, 1.0, -a), v(-a, 1.0, -a)],
        vec![v(a, y0, -a), v(a, y0, a), v(a, 1.0, a), v(a, 1.0, -a)],
        vec![v(a, y0, a), v(-a, y0, a), v(-a, 1.0, a), v(a, 1.0, a)],
        vec![v(-a, y0, a), v(-a, y0, -a), v(-a, 1.0, -a), v(-a, 1.0, a)],
    ];
    let mut polys = vec![floor()];
    polys.extend(walls.iter().map(|w| poly(w)));
    let s = build(polys, light.clone());
    let q = on(&s, DVec3::ZERO);
    let c = check(&s, &q, 850, "inside the housing");
    assert_eq!(c.e.instance.class, FaceClass::Light);
    // From (1, 0, 0) the wall x = 0.5 hides the strip [0.375, 0.5] x [-0.5, 0.5];
    // the others lie outside, touching the source edges along their lines.
    let q = on(&s, v(1.0, 0.0, 0.0));
    let expected = exact_disjoint(&s, &q, &[&walls[1]]);
    let c = check_exact(&s, &q, expected, 851, "housing from outside");
    assert_eq!(c.e.instance.loops.len(), 1);
    assert_eq!(
        c.e.instance.loops[0].labels.len(),
        4,
        "{}",
        describe(&c.e.instance)
    );
    for (j, p) in [v(0.8, 0.0, 0.6), v(0.0, 0.0, 1.4), v(1.6, 0.0, -1.2)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        check(&s, &q, 852 + j as u64, "housing");
    }
    // The same housing with walls reaching above the light (y in [0.8, 1.2]):
    // their traces lie on the source edges.
    let walls: Vec<Vec<DVec3>> = walls
        .iter()
        .map(|w| {
            w.iter()
                .map(|&x| if x.y == 1.0 { v(x.x, 1.2, x.z) } else { x })
                .collect()
        })
        .collect();
    let mut polys = vec![floor()];
    polys.extend(walls.iter().map(|w| poly(w)));
    let s = build(polys, light.clone());
    let q = on(&s, v(1.0, 0.0, 0.0));
    let expected = exact_disjoint(&s, &q, &[&walls[1]]);
    check_exact(&s, &q, expected, 855, "housing through the light's plane");
    for (j, p) in [
        v(0.8, 0.0, 0.6),
        v(0.0, 0.0, 1.4),
        v(1.6, 0.0, -1.2),
        v(0.3, 0.0, 0.2),
    ]
    .into_iter()
    .enumerate()
    {
        check(
            &s,
            &on(&s, p),
            856 + j as u64,
            "housing through the light's plane",
        );
    }
    // A vertical triangle standing on the light's centre: from (0, 0, 0.3) its
    // apex projects onto itself.
    let fin = vec![v(0.0, 1.0, 0.0), v(-0.1, 0.7, 0.0), v(0.1, 0.7, 0.0)];
    let s = build(vec![floor(), poly(&fin)], light);
    for (j, p) in [v(0.0, 0.0, 0.3), v(0.2, 0.0, -0.4)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&fin]);
        let c = check_exact(&s, &q, expected, 860 + j as u64, "fin touching the light");
        assert_eq!(c.e.instance.loops.len(), 2, "{}", describe(&c.e.instance));
    }
}

// ---------------------------------------------------------------------------
// Occluders touching the receiver; receiver corners
// ---------------------------------------------------------------------------

#[test]
fn box_standing_on_the_floor() {
    // The box [0.2, 0.6] x [0, 0.4] x [-0.2, 0.2] rests on the floor (no bottom face).
    let mut polys = vec![floor()];
    polys.extend(common::boxed(v(0.2, 0.0, -0.2), v(0.6, 0.4, 0.2)));
    let s = build(polys, square_light());
    // At (0.4, 0, 0.2 + d), just outside the face z = 0.2, the box hides
    // everything below the projections of its top edge (z' = 0.2 - 1.5 d,
    // parallel to the source edge) and of its vertical edge at x = 0.2.
    for (k, d) in [0.0, 1e-12, 1e-9, 1e-6, 1e-3].into_iter().enumerate() {
        let q = on(&s, v(0.4, 0.0, 0.2 + d));
        assert_eq!(q.receiver, Some(0), "on the floor");
        let visible = on_light(
            &s,
            &[
                (-0.5, 0.2 - 3.5 * d),
                (-0.1, 0.2 - 1.5 * d),
                (0.5, 0.2 - 1.5 * d),
                (0.5, 0.5),
                (-0.5, 0.5),
            ],
        );
        let e = polygon_irradiance(q.point, q.normal, &visible);
        let area = area2(
            &visible
                .iter()
                .map(|&w| s.light().frame.to_local(w))
                .collect::<Vec<_>>(),
        )
        .abs();
        let what = "next to a box on the floor";
        let c = if d < 1e-8 {
            check_exact_only(&s, &q, (e, area), what)
        } else {
            check_exact(&s, &q, (e, area), 900 + k as u64, what)
        };
        assert_eq!(
            c.e.instance.loops.len(),
            1,
            "d = {d}: {}",
            describe(&c.e.instance)
        );
    }
    // Inside the box's footprint the floor sees only the box's inside: umbra,
    // also right next to a wall.
    for (k, p) in [
        v(0.4, 0.0, 0.0),
        v(0.4, 0.0, 0.2 - 1e-6),
        v(0.2 + 1e-7, 0.0, 0.0),
    ]
    .into_iter()
    .enumerate()
    {
        let c = check(&s, &on(&s, p), 910 + k as u64, "under the box");
        assert_eq!(
            c.e.instance.class,
            FaceClass::Umbra,
            "{p}: {}",
            describe(&c.e.instance)
        );
    }
    // At the base corner (0.6, 0, 0.2) the point lies in the planes of two
    // faces; the top edge and the vertical edge at (0.2, y, 0.2) both project
    // onto z' = 0.2: everything below it is hidden.
    for (k, d) in [0.0, 1e-9, 1e-6].into_iter().enumerate() {
        let q = on(&s, v(0.6 + d, 0.0, 0.2 + d));
        let c = if d < 1e-8 {
            check_instance(&s, &q, "at the box's corner")
        } else {
            check(&s, &q, 920 + k as u64, "at the box's corner")
        };
        if d == 0.0 {
            let visible = on_light(&s, &[(-0.5, 0.2), (0.5, 0.2), (0.5, 0.5), (-0.5, 0.5)]);
            let e = polygon_irradiance(q.point, q.normal, &visible);
            assert!(
                (c.e.irradiance - e).abs() < 1e-12,
                "{} vs {e}; {}",
                c.e.irradiance,
                describe(&c.e.instance)
            );
        }
    }
    // On the box's top face, at its corner: nothing above.
    let q = on(&s, v(0.6, 0.4, 0.2));
    let c = check(&s, &q, 930, "top corner");
    assert_eq!(c.e.instance.class, FaceClass::Light);
    // Elsewhere around the box.
    let mut r = common::rng(931);
    for k in 0..12 {
        let p = v(r.random_range(-0.2..1.2), 0.0, r.random_range(-0.6..0.6));
        check(&s, &on(&s, p), 932 + k, "around the box");
    }
}

#[test]
fn wall_meeting_the_floor() {
    // A wall in the plane z = 0.3, from the floor up to y = 0.6.
    let wall = poly(&[
        v(-1.0, 0.0, 0.3),
        v(1.0, 0.0, 0.3),
        v(1.0, 0.6, 0.3),
        v(-1.0, 0.6, 0.3),
    ]);
    let s = build(vec![floor(), wall], square_light());
    for (k, d) in [1e-12, 1e-9, 1e-6, 1e-3, 0.1].into_iter().enumerate() {
        // Behind the wall: its top edge hides z' < 0.3 - 2d/3.
        let q = on(&s, v(0.1, 0.0, 0.3 + d));
        let visible = on_light(
            &s,
            &[
                (-0.5, 0.3 - 2.0 * d / 3.0),
                (0.5, 0.3 - 2.0 * d / 3.0),
                (0.5, 0.5),
                (-0.5, 0.5),
            ],
        );
        let expected = exact_minus_holes(&s, &q, &[]);
        let hidden = expected.1
            - area2(
                &visible
                    .iter()
                    .map(|&w| s.light().frame.to_local(w))
                    .collect::<Vec<_>>(),
            );
        let e = polygon_irradiance(q.point, q.normal, &visible);
        let what = "behind the wall";
        if d < 1e-8 {
            check_exact_only(&s, &q, (e, expected.1 - hidden), what);
        } else {
            check_exact(&s, &q, (e, expected.1 - hidden), 1000 + k as u64, what);
        }
        // In front of it: it hides z' > 0.3 + 2d/3.
        let q = on(&s, v(0.1, 0.0, 0.3 - d));
        let visible = on_light(
            &s,
            &[
                (-0.5, -0.5),
                (0.5, -0.5),
                (0.5, 0.3 + 2.0 * d / 3.0),
                (-0.5, 0.3 + 2.0 * d / 3.0),
            ],
        );
        let e = polygon_irradiance(q.point, q.normal, &visible);
        let area = area2(
            &visible
                .iter()
                .map(|&w| s.light().frame.to_local(w))
                .collect::<Vec<_>>(),
        );
        let what = "in front of the wall";
        if d < 1e-8 {
            check_exact_only(&s, &q, (e, area), what);
        } else {
            check_exact(&s, &q, (e, area), 1010 + k as u64, what);
        }
        // On the wall, near its foot, facing the light: the horizon keeps z' < 0.3.
        let q = Query::on_polygon(&s, 1, v(0.1, d, 0.3));
        assert_eq!(q.normal, v(0.0, 0.0, -1.0));
        let expected = exact_minus_holes(&s, &q, &[]);
        let c = check_exact(&s, &q, expected, 1020 + k as u64, "on the wall");
        assert_eq!(c.e.instance.class, FaceClass::Light);
    }
    // Exactly at the foot, on the floor: the wall is seen edge-on and hides
    // nothing (the irradiance jumps there).
    let q = on(&s, v(0.1, 0.0, 0.3));
    let c = check(&s, &q, 1030, "at the wall's foot");
    assert_eq!(c.e.instance.class, FaceClass::Light);
}

#[test]
fn receiver_points_at_polygon_corners() {
    let small_floor = hplate(-1.0, 1.0, -1.0, 1.0, 0.0);
    let walls = vec![
        poly(&[
            v(1.0, 0.0, -1.0),
            v(1.0, 0.0, 1.0),
            v(1.0, 2.0, 1.0),
            v(1.0, 2.0, -1.0),
        ]),
        poly(&[
            v(-1.0, 0.0, 1.0),
            v(1.0, 0.0, 1.0),
            v(1.0, 2.0, 1.0),
            v(-1.0, 2.0, 1.0),
        ]),
    ];
    let mut polys = vec![small_floor];
    polys.extend(walls);
    let s = build(polys, square_light());
    for (k, p) in [
        v(1.0, 0.0, 1.0),
        v(1.0 - 1e-9, 0.0, 1.0 - 1e-9),
        v(-1.0, 0.0, -1.0),
        v(1.0, 0.0, 0.0),
    ]
    .into_iter()
    .enumerate()
    {
        let q = on(&s, p);
        let c = check(&s, &q, 1100 + k as u64, "floor corner");
        assert_eq!(c.e.instance.class, FaceClass::Light, "{p}");
    }
    // On a wall, at the room's corners.
    for (k, p) in [
        v(1.0, 0.0, 1.0),
        v(1.0, 2.0, 1.0),
        v(1.0, 0.5, 1.0),
        v(1.0, 1e-9, -1.0),
    ]
    .into_iter()
    .enumerate()
    {
        let q = Query::on_polygon(&s, 1, p);
        let expected = exact_minus_holes(&s, &q, &[]);
        check_exact(&s, &q, expected, 1110 + k as u64, "wall corner");
    }
}

// ---------------------------------------------------------------------------
// The receiver's horizon; points almost in the light's plane
// ---------------------------------------------------------------------------

#[test]
fn wall_receiver_next_to_a_ceiling_light() {
    // A wall in the plane x = 0 under the light's centre line, facing +x: its
    // horizon halves the light. A shelf sticks out of it (touching it).
    let wall = poly(&[
        v(0.0, 1.0, -1.0),
        v(0.0, 1.0, 1.0),
        v(0.0, 0.0, 1.0),
        v(0.0, 0.0, -1.0),
    ]);
    let shelf = hplate(0.0, 0.2, -0.1, 0.1, 0.7);
    // A plate behind the wall, under the light's other half, is below the
    // horizon of every point of the wall and hides nothing.
    let behind = hplate(-0.4, -0.1, -0.3, 0.3, 0.8);
    let s = build(vec![floor(), wall, shelf.clone(), behind], square_light());
    let q = Query::on_polygon(&s, 1, v(0.0, 0.5, 0.0));
    assert_eq!(q.normal, v(1.0, 0.0, 0.0));
    // The shelf's edge x = 0 projects onto the horizon, its edge x = 0.2 onto
    // the source edge x = 0.5: two components remain.
    let expected = exact_disjoint(&s, &q, &[&shelf.vertices]);
    let c = check_exact(&s, &q, expected, 1200, "shelf on the wall");
    assert_eq!(c.e.instance.loops.len(), 2, "{}", describe(&c.e.instance));
    assert_eq!(
        c.e.instance.backprojection_type(&s),
        Some(BackprojectionType::Disconnected)
    );
    for (k, p) in [
        v(0.0, 0.3, 0.2),
        v(0.0, 0.6, -0.3),
        v(0.0, 0.69, 0.05),
        v(0.0, 0.2, 0.9),
    ]
    .into_iter()
    .enumerate()
    {
        let q = Query::on_polygon(&s, 1, p);
        let expected = exact_disjoint(&s, &q, &[&shelf.vertices]);
        check_exact(&s, &q, expected, 1201 + k as u64, "shelf on the wall");
    }
}

#[test]
fn horizon_through_light_vertices() {
    // A diamond light; the wall x = 0 (facing +x) passes through two of its vertices.
    let diamond = Light::new(
        vec![
            v(0.5, 1.0, 0.0),
            v(0.0, 1.0, 0.5),
            v(-0.5, 1.0, 0.0),
            v(0.0, 1.0, -0.5),
        ],
        1.0,
    );
    let wall = poly(&[
        v(0.0, 1.0, -1.0),
        v(0.0, 1.0, 1.0),
        v(0.0, 0.0, 1.0),
        v(0.0, 0.0, -1.0),
    ]);
    // From (0, 0.5, 0) this triangle's vertex (0, 0.75, 0.25) projects onto
    // the horizon vertex (0, 1, 0.5).
    let tri = vec![v(0.0, 0.75, 0.25), v(0.1, 0.75, 0.1), v(0.1, 0.75, 0.25)];
    let s = build(vec![floor(), wall.clone()], diamond.clone());
    let so = build(vec![floor(), wall, poly(&tri)], diamond);
    for (k, p) in [v(0.0, 0.5, 0.0), v(0.0, 0.5, 0.1), v(0.0, 0.9, -0.3)]
        .into_iter()
        .enumerate()
    {
        let q = Query::on_polygon(&s, 1, p);
        let source = EffectiveSource::new(s.light(), &q, s.tolerance()).unwrap();
        assert_eq!(
            source.vertices.len(),
            3,
            "the horizon cuts through two vertices"
        );
        let expected = exact_minus_holes(&s, &q, &[]);
        let c = check_exact(
            &s,
            &q,
            expected,
            1300 + k as u64,
            "horizon through vertices",
        );
        assert_eq!(c.e.instance.class, FaceClass::Light);
        let q = Query::on_polygon(&so, 1, p);
        let expected = exact_disjoint(&so, &q, &[&tri]);
        check_exact(
            &so,
            &q,
            expected,
            1310 + k as u64,
            "vertex onto a horizon vertex",
        );
        // Just off the wall's plane the horizon cuts the two edges next to the vertices.
        for (j, dx) in [1e-12, 1e-9, 1e-6, 1e-4].into_iter().enumerate() {
            let q = Query::new(p + v(dx, 0.0, 0.0), v(1.0, 0.0, 0.0), None).unwrap();
            let expected = exact_disjoint(&so, &q, &[&tri]);
            check_exact(
                &so,
                &q,
                expected,
                1320 + 10 * k as u64 + j as u64,
                "horizon next to vertices",
            );
        }
    }
}

#[test]
fn points_almost_in_the_light_plane() {
    // A wall in the plane x = 0.5 that contains a light edge (the light is
    // flush against it); points on it just below the light's plane.
    let wall = poly(&[
        v(0.5, 0.0, -1.0),
        v(0.5, 0.0, 1.0),
        v(0.5, 1.0, 1.0),
        v(0.5, 1.0, -1.0),
    ]);
    let ceiling = vec![
        hplate(0.5, 1.0, -1.0, 1.0, 1.0),
        hplate(-1.0, -0.5, -1.0, 1.0, 1.0),
        hplate(-0.5, 0.5, 0.5, 1.0, 1.0),
        hplate(-0.5, 0.5, -1.0, -0.5, 1.0),
    ];
    let mut polys = vec![floor(), wall];
    polys.extend(ceiling);
    let s = build(polys, square_light());
    for (k, h) in [0.5, 1e-3, 1e-6, 1e-9].into_iter().enumerate() {
        let q = Query::on_polygon(&s, 1, v(0.5, 1.0 - h, 0.1));
        assert_eq!(q.normal, v(-1.0, 0.0, 0.0));
        // Within 1e-3 of the light the integrand is too peaked for the Monte
        // Carlo estimator's error bars: closed forms only.
        let mc = |seed: u64| (h >= 1e-3).then_some(seed);
        let expected = exact_minus_holes(&s, &q, &[]);
        let what = "on the wall under the light's edge";
        let c = compare_exact(&s, &q, expected, mc(1400 + k as u64), what);
        assert_eq!(c.e.instance.class, FaceClass::Light);
        if h == 1e-9 {
            // The light fills a quarter of the sphere around the point: E -> pi / 2.
            assert!((c.e.irradiance - std::f64::consts::FRAC_PI_2).abs() < 1e-7);
        }
        // Under the light's centre, facing it, at height h: E -> pi.
        let q = Query::new(v(0.0, 1.0 - h, 0.0), v(0.0, 1.0, 0.0), None).unwrap();
        let expected = exact_minus_holes(&s, &q, &[]);
        let what = "under the light's centre";
        let c = compare_exact(&s, &q, expected, mc(1410 + k as u64), what);
        assert!(c.e.irradiance <= std::f64::consts::PI);
        if h == 1e-9 {
            assert!((c.e.irradiance - std::f64::consts::PI).abs() < 1e-7);
        }
        // Beside the light, facing up: grazing.
        let q = Query::new(v(0.0, 1.0 - h, 0.8), v(0.0, 1.0, 0.0), None).unwrap();
        let expected = exact_minus_holes(&s, &q, &[]);
        compare_exact(&s, &q, expected, mc(1420 + k as u64), "beside the light");
    }
    // In the light's plane (on the ceiling) and above it: nothing.
    for p in [v(0.8, 1.0, 0.0), v(0.0, 1.0, 0.0), v(0.0, 1.0 + 1e-12, 0.0)] {
        let q = Query::new(p, v(0.0, 1.0, 0.0), None).unwrap();
        let c = check_instance(&s, &q, "in the light's plane");
        assert_eq!(c.e.instance.class, FaceClass::Umbra);
        assert_eq!(c.e.irradiance, 0.0);
    }
    // A plate just under the light (beyond the planarity tolerance, see
    // `bug_polygon_just_in_front_of_the_light_is_ignored`), seen from the floor.
    let plate = hplate(-0.1, 0.1, -0.1, 0.1, 1.0 - 1e-4);
    let s = build(vec![floor(), plate.clone()], square_light());
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.3, 0.0, 0.2), v(1.2, 0.0, -0.7)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
        check_exact(
            &s,
            &q,
            expected,
            1430 + k as u64,
            "plate just under the light",
        );
    }
}

// ---------------------------------------------------------------------------
// Many-sided and triangular lights
// ---------------------------------------------------------------------------

#[test]
fn twelve_sided_light() {
    let light = ngon_light(12, 0.5, 1.0, 0.0);
    // The plate's edge x = 0 projects through the light's vertices 3 and 9.
    let half = hpoly(&[(0.0, -2.0), (2.0, -2.0), (2.0, 2.0), (0.0, 2.0)], 0.5);
    let s = build(vec![floor(), poly(&half)], light.clone());
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&half]);
    let c = check_exact(&s, &q, expected, 1500, "12-gon halved through two vertices");
    assert!((c.e.irradiance - 0.5 * c.unoccluded).abs() < 1e-12 * c.unoccluded);
    assert_eq!(c.e.instance.loops.len(), 1);
    assert_eq!(
        c.e.instance.loops[0].labels.len(),
        7,
        "{}",
        describe(&c.e.instance)
    );
    // The vertices on the edge's projection may be named S or SE (same point).
    assert!(
        kinds(&c.e.instance).is_subset(&set(&["S", "SE"])),
        "{}",
        describe(&c.e.instance)
    );
    // A triangle whose edge projects onto the light's edge 0-1 (irrational
    // coordinates: collinear to round-off only).
    let (c0, c1) = (light.vertices[0] * 0.5, light.vertices[1] * 0.5);
    let tri = vec![v(c0.x, 0.5, c0.z), v(c1.x, 0.5, c1.z), v(0.1, 0.5, 0.05)];
    let s = build(vec![floor(), poly(&tri)], light.clone());
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&tri]);
    check_exact(&s, &q, expected, 1501, "12-gon, edge on a light edge");
    // A box and a plate, random points.
    let mut polys = vec![floor(), hplate(-0.3, 0.1, 0.05, 0.25, 0.6)];
    polys.extend(closed_box(v(0.1, 0.2, -0.3), v(0.3, 0.4, -0.1)));
    let s = build(polys, light);
    let mut r = common::rng(1502);
    for (k, q) in common::penumbra_points(&s, 10, 4000, &mut r)
        .iter()
        .enumerate()
    {
        check(&s, q, 1503 + k as u64, "12-gon");
    }
}

#[test]
fn light_with_collinear_vertices() {
    // The unit square given with a midpoint on every edge: the collinear
    // vertices are dropped, and everything is as for the square.
    let mut vs = Vec::new();
    let sq = square_light().vertices;
    for k in 0..4 {
        vs.push(sq[k]);
        vs.push(0.5 * (sq[k] + sq[(k + 1) % 4]));
    }
    let plate = hplate(-0.1, 0.6, -0.1, 0.1, 0.5);
    let s8 = build(vec![floor(), plate.clone()], Light::new(vs, 1.0));
    let s4 = build(vec![floor(), plate.clone()], square_light());
    assert_eq!(s8.light().vertices.len(), 4);
    for (k, p) in [v(0.0, 0.0, 0.0), v(0.3, 0.0, -0.2)]
        .into_iter()
        .enumerate()
    {
        let (q8, q4) = (on(&s8, p), on(&s4, p));
        let expected = exact_disjoint(&s8, &q8, &[&plate.vertices]);
        let c8 = check_exact(
            &s8,
            &q8,
            expected,
            1590 + k as u64,
            "collinear light vertices",
        );
        let c4 = check_instance(&s4, &q4, "square light");
        assert_eq!(c8.e.irradiance, c4.e.irradiance);
        assert_eq!(c8.e.instance.structure(), c4.e.instance.structure());
    }
}

#[test]
fn horizon_leaving_a_thin_strip_of_the_light() {
    // Tilted receivers at the origin whose horizon keeps only x > 0.5 - t of
    // the light; a plate crosses the strip.
    let plate = hplate(0.2, 0.3, -0.05, 0.1, 0.5);
    let s = build(vec![floor(), plate.clone()], square_light());
    for (k, t) in [0.3, 1e-3, 1e-6].into_iter().enumerate() {
        let normal = v(1.0, -(0.5 - t), 0.0).normalize();
        let q = Query::new(DVec3::ZERO, normal, None).unwrap();
        let source =
            EffectiveSource::new(s.light(), &q, s.tolerance()).expect("a strip above the horizon");
        assert!((source.area - t).abs() < 1e-12, "{}", source.area);
        let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
        let what = "thin strip above the horizon";
        let c = compare_exact(
            &s,
            &q,
            expected,
            (t >= 1e-3).then_some(1580 + k as u64),
            what,
        );
        assert_eq!(c.e.instance.class, FaceClass::Penumbra, "{what} {t}");
    }
    // A strip 1e-9 wide is below the tolerance (relative to the effective
    // source's diameter): documented to give a degenerate instance; what it
    // drops is negligible.
    let q = Query::new(DVec3::ZERO, v(1.0, -(0.5 - 1e-9), 0.0).normalize(), None).unwrap();
    let e = irradiance::at_point(&s, &q);
    assert!(irradiance::unoccluded(&s, &q) < 1e-15 && e.irradiance.abs() < 1e-15);
}

#[test]
fn triangular_light() {
    let light = Light::new(
        vec![v(-0.5, 1.0, -0.4), v(0.5, 1.0, -0.4), v(0.0, 1.0, 0.5)],
        1.0,
    );
    let cases = [
        // A vertex projects onto the apex (0, 1, 0.5) from inside.
        (
            "vertex on the apex",
            vec![v(0.0, 0.5, 0.25), v(-0.1, 0.5, 0.0), v(0.1, 0.5, 0.0)],
        ),
        // An edge projects onto the light's edge from the apex to (0.5, 1, -0.4).
        (
            "edge on a light edge",
            vec![v(0.0, 0.5, 0.25), v(0.25, 0.5, -0.2), v(0.1, 0.5, 0.0)],
        ),
        // Everything but a corner hidden.
        (
            "all but a corner",
            hpoly(&[(-2.0, -2.0), (0.15, -2.0), (0.15, 2.0), (-2.0, 2.0)], 0.5),
        ),
    ];
    for (k, (what, occ)) in cases.into_iter().enumerate() {
        let s = build(vec![floor(), poly(&occ)], light.clone());
        for (j, p) in [v(0.0, 0.0, 0.0), v(0.05, 0.0, -0.1), v(-0.6, 0.0, 0.4)]
            .into_iter()
            .enumerate()
        {
            let q = on(&s, p);
            let expected = exact_disjoint(&s, &q, &[&occ]);
            check_exact(&s, &q, expected, 1600 + 10 * k as u64 + j as u64, what);
        }
    }
}

/// Two collinear edges sharing a vertex meet elsewhere in the boundary.
const BUG_V: &str =
    "regression (fixed): junction of collinear carriers sharing a vertex is labelled V(shared vertex)";

#[test]

fn regression_coplanar_plates_sharing_a_corner_with_collinear_edges() {
    // A and B share the corner (-0.1, 0.5, -0.1) and overlap; their edges on
    // z = -0.1 are collinear. Along the shadow's straight side the boundary
    // switches from A's edge to B's at B's corner (0.05, 0.5, -0.1), but the
    // junction is labelled V(shared corner): the loop has the shared corner
    // twice (a zero-length edge) and a misplaced vertex. The irradiance is
    // right only because the misplaced vertex stays on the same line.
    let a = hplate(-0.1, 0.1, -0.1, 0.1, 0.5);
    let b = hplate(-0.1, 0.05, -0.1, 0.2, 0.5);
    let s = build(vec![floor(), a, b], square_light());
    let q = on(&s, DVec3::ZERO);
    let union = on_light(
        &s,
        &[
            (-0.2, -0.2),
            (0.2, -0.2),
            (0.2, 0.2),
            (0.1, 0.2),
            (0.1, 0.4),
            (-0.2, 0.4),
        ],
    );
    let expected = exact_minus_holes(&s, &q, &[union]);
    check_exact(&s, &q, expected, 250, BUG_V);
}

/// The trace of a polygon collinear with an edge lying in the light's plane.
const BUG_TRACE: &str =
    "regression (fixed): X/FE label where a trace runs along an edge lying in the light's plane evaluates to NaN";

#[test]

fn regression_x_label_of_an_edge_in_the_light_plane() {
    // A non-convex polygon in the plane x = 0.1 whose edge AB lies in the
    // light's plane y = 1 and which crosses that plane again further on: its
    // trace continues AB, and the junction at B is labelled X(AB) (0 / 0).
    // The error is not confined to critical surfaces.
    let yz = |y: f64, z: f64| v(0.1, y, z);
    let zig = vec![
        yz(1.0, -0.3),
        yz(1.0, -0.1),
        yz(1.3, 0.0),
        yz(0.7, 0.2),
        yz(0.6, -0.3),
    ];
    let s = build(vec![floor(), poly(&zig)], square_light());
    for (k, p) in [v(0.5, 0.0, 0.0), v(0.7, 0.0, 0.3), v(-0.4, 0.0, -0.1)]
        .into_iter()
        .enumerate()
    {
        let q = on(&s, p);
        let expected = exact_disjoint(&s, &q, &[&zig]);
        check_exact(&s, &q, expected, 260 + k as u64, BUG_TRACE);
    }
}

#[test]

fn regression_fe_label_of_an_edge_along_a_trace() {
    // f pierces the light; g hangs from the light's plane, its top edge lying
    // on f's trace (x = 0.1, y = 1), on f's side. Where the boundary passes
    // from f's trace to g's top edge the FE(f, top edge) label solves three
    // planes through one line: NaN, and the irradiance is far off.
    let f = vec![
        v(0.1, 0.5, -0.3),
        v(0.1, 0.5, 0.3),
        v(0.1, 1.5, 0.3),
        v(0.1, 1.5, -0.3),
    ];
    let g = vec![
        v(0.1, 1.0, -0.1),
        v(0.1, 1.0, 0.1),
        v(-0.1, 0.8, 0.1),
        v(-0.1, 0.8, -0.1),
    ];
    let s = build(vec![floor(), poly(&f), poly(&g)], square_light());
    // (From (0.4, 0, -0.1) g's lower edge projects beyond f's, so the
    // f-only oracle does not apply there; the Monte Carlo estimate agrees
    // with the library: 0.46185 +- 0.00016 against 0.46198.)
    for (k, p) in [v(0.5, 0.0, 0.0), v(0.7, 0.0, 0.3)].into_iter().enumerate() {
        let q = on(&s, p);
        // g's projection lies inside f's.
        let expected = exact_disjoint(&s, &q, &[&f]);
        check_exact(&s, &q, expected, 270 + k as u64, BUG_TRACE);
    }
}

/// The receiver-plane and light-plane skips use the planarity tolerance.
const BUG_PLANE: &str =
    "regression (fixed): a polygon within 1e-6 D of the receiver's or light's plane never occludes, even over the point";

#[test]

fn regression_polygon_just_in_front_of_the_light_is_ignored() {
    // A plate parallel to the light, 4e-6 in front of it (4.7e-7 of the
    // scene's diameter: 470 times the weld and ray tolerances): a shadow on
    // the light of area 0.04 is dropped.
    let plate = hplate(-0.1, 0.1, -0.1, 0.1, 1.0 - 4e-6);
    let s = build(vec![floor(), plate.clone()], square_light());
    assert!(4e-6 > 100.0 * s.tolerance().weld && 4e-6 < s.tolerance().planarity);
    let q = on(&s, DVec3::ZERO);
    let expected = exact_disjoint(&s, &q, &[&plate.vertices]);
    check_exact(&s, &q, expected, 1700, BUG_PLANE);
}

#[test]

fn regression_sheet_lying_just_above_the_receiver_is_ignored() {
    // A sheet 4e-6 above the floor (4.7e-7 of the scene's diameter, beyond the
    // point-on-polygon tolerance 1e-7 D): the floor under it is lit as if the
    // sheet were not there.
    let sheet = hplate(-0.3, 0.3, -0.3, 0.3, 4e-6);
    let s = build(vec![floor(), sheet], square_light());
    let q = Query::on_polygon(&s, 0, DVec3::ZERO);
    assert_eq!(
        containing_polygon(&s, q.point),
        Some(0),
        "the point is on the floor only"
    );
    let c = check(&s, &q, 1710, BUG_PLANE);
    assert_eq!(c.e.instance.class, FaceClass::Umbra);
}

// ---------------------------------------------------------------------------
// Scale invariance
// ---------------------------------------------------------------------------

struct ScaleCase {
    what: &'static str,
    polygons: Vec<Polygon>,
    light: Light,
    point: DVec3,
    /// The receiver polygon (the floor, polygon 0, by default).
    receiver: u32,
}

fn scale_cases() -> Vec<ScaleCase> {
    let mut boxed = vec![floor()];
    boxed.extend(closed_box(v(-0.15, 0.4, -0.15), v(0.15, 0.6, 0.15)));
    let mut standing = vec![floor()];
    standing.extend(common::boxed(v(0.2, 0.0, -0.2), v(0.6, 0.4, 0.2)));
    let wall = poly(&[
        v(0.0, 1.0, -1.0),
        v(0.0, 1.0, 1.0),
        v(0.0, 0.0, 1.0),
        v(0.0, 0.0, -1.0),
    ]);
    let pierce = poly(&[
        v(0.1, 0.5, -0.2),
        v(0.1, 0.5, 0.2),
        v(0.1, 1.5, 0.2),
        v(0.1, 1.5, -0.2),
    ]);
    let u = poly(&hpoly(
        &[
            (-0.2, -0.1),
            (0.2, -0.1),
            (0.2, 1.0),
            (0.1, 1.0),
            (0.1, 0.0),
            (-0.1, 0.0),
            (-0.1, 1.0),
            (-0.2, 1.0),
        ],
        0.5,
    ));
    let diamond = Light::new(
        vec![
            v(0.5, 1.0, 0.0),
            v(0.0, 1.0, 0.5),
            v(-0.5, 1.0, 0.0),
            v(0.0, 1.0, -0.5),
        ],
        1.0,
    );
    let case = |what, polygons, light, point, receiver| ScaleCase {
        what,
        polygons,
        light,
        point,
        receiver,
    };
    vec![
        case("closed box", boxed, square_light(), v(0.6, 0.0, 0.1), 0),
        case(
            "pinch",
            vec![
                floor(),
                hplate(-0.1, 0.0, -0.1, 0.0, 0.5),
                hplate(0.0, 0.05, 0.0, 0.05, 0.25),
            ],
            square_light(),
            DVec3::ZERO,
            0,
        ),
        case(
            "trace inside the light",
            vec![floor(), pierce],
            square_light(),
            v(0.5, 0.0, 0.0),
            0,
        ),
        case(
            "next to a box on the floor",
            standing.clone(),
            square_light(),
            v(0.4, 0.0, 0.201),
            0,
        ),
        case(
            "at a box's base corner",
            standing,
            square_light(),
            v(0.6, 0.0, 0.2),
            0,
        ),
        case(
            "shelf on a wall",
            vec![floor(), wall.clone(), hplate(0.0, 0.2, -0.1, 0.1, 0.7)],
            square_light(),
            v(0.0, 0.5, 0.0),
            1,
        ),
        case(
            "horizon through light vertices",
            vec![
                floor(),
                wall,
                poly(&[v(0.0, 0.75, 0.25), v(0.1, 0.75, 0.1), v(0.1, 0.75, 0.25)]),
            ],
            diamond,
            v(0.0, 0.5, 0.0),
            1,
        ),
        case(
            "12-gon halved",
            vec![
                floor(),
                poly(&hpoly(
                    &[(0.0, -2.0), (2.0, -2.0), (2.0, 2.0), (0.0, 2.0)],
                    0.5,
                )),
            ],
            ngon_light(12, 0.5, 1.0, 0.0),
            DVec3::ZERO,
            0,
        ),
        case(
            "U with a bridge",
            vec![floor(), u],
            square_light(),
            v(0.13, 0.0, -0.07),
            0,
        ),
    ]
}

#[test]
fn irradiance_is_scale_invariant() {
    for case in scale_cases() {
        let base = build_scaled(&case.polygons, &case.light, 1.0);
        let q = Query::on_polygon(&base, case.receiver, case.point);
        let reference = check_instance(&base, &q, case.what);
        assert_eq!(
            reference.e.instance.class,
            FaceClass::Penumbra,
            "{}",
            case.what
        );
        for scale in [1e-3, 1e3] {
            let s = build_scaled(&case.polygons, &case.light, scale);
            let q = Query::on_polygon(&s, case.receiver, case.point * scale);
            let c = check_instance(&s, &q, case.what);
            let (a, b) = (&reference.e, &c.e);
            assert!(
                (a.irradiance - b.irradiance).abs() <= 1e-12 * a.irradiance,
                "{} at scale {scale}: {} vs {}",
                case.what,
                b.irradiance,
                a.irradiance
            );
            assert_eq!(
                a.instance.structure(),
                b.instance.structure(),
                "{} at scale {scale}",
                case.what
            );
            assert_eq!(a.instance.class, b.instance.class);
            for (la, lb) in a.instance.loops.iter().zip(&b.instance.loops) {
                for (&pa, &pb) in la.positions.iter().zip(&lb.positions) {
                    assert!(
                        (pa * scale - pb).length() <= 1e-12 * scale,
                        "{} at scale {scale}: {pb} vs {}",
                        case.what,
                        pa * scale
                    );
                }
            }
            // The gradient scales as 1 / length.
            assert!(
                (a.gradient / scale - b.gradient).length() <= 1e-9 * a.gradient.length() / scale,
                "{} at scale {scale}: gradient {} vs {}",
                case.what,
                b.gradient,
                a.gradient / scale
            );
        }
    }
}

// ---------------------------------------------------------------------------
// Random grid-snapped scenes
// ---------------------------------------------------------------------------

/// The grid every coordinate of a snapped scene lies on.
const GRID: f64 = 0.25;

fn grid(r: &mut impl Rng, lo: i32, hi: i32) -> f64 {
    r.random_range(lo..=hi) as f64 * GRID
}

fn grid_vector(r: &mut impl Rng) -> DVec3 {
    v(grid(r, -2, 2), grid(r, -2, 2), grid(r, -2, 2))
}

/// A random scene whose coordinates are all multiples of [`GRID`]: boxes
/// (resting, floating or crossing the light's plane), parallelograms and
/// triangles spanned by grid vectors, and a rectangle, tilted parallelogram or
/// triangle light around y = 2. Coincidences, collinear and parallel edges are
/// the rule.
fn snapped_scene(seed: u64) -> Scene {
    let mut r = common::rng(seed);
    let mut polygons = vec![floor()];
    for _ in 0..r.random_range(1..5) {
        let lo = v(grid(&mut r, -6, 5), grid(&mut r, 0, 3), grid(&mut r, -6, 5));
        let lo = if r.random_bool(0.5) {
            v(lo.x, 0.0, lo.z)
        } else {
            lo
        };
        let mut size = v(grid(&mut r, 1, 4), grid(&mut r, 1, 4), grid(&mut r, 1, 4));
        if r.random_bool(0.15) {
            size.y = 2.5 - lo.y; // a pillar through the light's plane
        }
        polygons.extend(common::boxed(lo, lo + size));
        if r.random_bool(0.5) {
            // A box stacked flush on this one, sharing one side's plane.
            let lo2 = v(lo.x, lo.y + size.y, lo.z + grid(&mut r, -2, 2));
            let size2 = v(grid(&mut r, 1, 4), grid(&mut r, 1, 2), grid(&mut r, 1, 4));
            polygons.extend(common::boxed(lo2, lo2 + size2));
        }
    }
    for _ in 0..r.random_range(0..4) {
        let c = v(grid(&mut r, -6, 6), grid(&mut r, 1, 7), grid(&mut r, -6, 6));
        let (a, b) = (grid_vector(&mut r), grid_vector(&mut r));
        if a.cross(b).length() < 1e-9 {
            continue;
        }
        if r.random_bool(0.3) {
            polygons.push(poly(&[c, c + a, c + b]));
        } else {
            polygons.push(poly(&[c, c + a, c + a + b, c + b]));
        }
    }
    let corner = v(grid(&mut r, -4, 2), 2.0, grid(&mut r, -4, 2));
    let (w, d) = (grid(&mut r, 2, 6), grid(&mut r, 2, 6));
    let mut vertices = match r.random_range(0..3) {
        0 => vec![
            corner,
            corner + v(w, 0.0, 0.0),
            corner + v(w, 0.0, d),
            corner + v(0.0, 0.0, d),
        ],
        1 => {
            let tilt = v(0.0, grid(&mut r, -2, 2), d);
            vec![
                corner,
                corner + v(w, 0.0, 0.0),
                corner + v(w, 0.0, 0.0) + tilt,
                corner + tilt,
            ]
        }
        _ => vec![
            corner,
            corner + v(w, 0.0, 0.0),
            corner + v(grid(&mut r, 0, 6), 0.0, d),
        ],
    };
    if penumbra::geometry::newell_normal(&vertices).y > 0.0 {
        vertices.reverse(); // emit downwards
    }
    let desc = SceneDescription {
        name: format!("snapped-{seed}"),
        polygons,
        light: Light::new(vertices, 1.0),
        views: vec![],
    };
    Scene::build(desc, "snapped").expect("a valid snapped scene")
}

/// Whether the instance shows the known bug at a junction of two collinear
/// carriers (see [`BUG_EE`] and [`BUG_V`]): an EE label of two edges whose
/// projections are collinear, a repeated label, or a loop folding back.
fn has_collinear_junction(scene: &Scene, q: &Query, inst: &Instance) -> bool {
    let topo = scene.topology();
    let normal = |e: u32| {
        let [a, b] = topo.edge(e);
        (topo.vertex(a) - q.point)
            .cross(topo.vertex(b) - q.point)
            .normalize()
    };
    let frame = &scene.light().frame;
    inst.loops.iter().any(|l| {
        let m = l.labels.len();
        let pts: Vec<DVec2> = l.positions.iter().map(|&x| frame.to_local(x)).collect();
        (0..m).any(|k| {
            let (a, x, b) = (pts[(k + m - 1) % m], pts[k], pts[(k + 1) % m]);
            let ee = match l.labels[k] {
                Label::EE(e1, e2) => normal(e1).cross(normal(e2)).length() < 1e-9,
                _ => false,
            };
            let folds = (x - a).dot(b - x) < 0.0 && (x - a).perp_dot(b - x).abs() < 1e-12;
            ee || folds || !x.is_finite() || l.labels[k] == l.labels[(k + 1) % m]
        })
    })
}

/// Random points on the scene, half of them snapped to a 1/8 grid in their
/// polygon's plane when that plane is axis-aligned.
fn snapped_points(scene: &Scene, count: usize, r: &mut impl Rng) -> Vec<Query> {
    let sampler = penumbra::scene::SurfaceSampler::new(scene).expect("a sampleable scene");
    let mut out = Vec::new();
    for k in 0..count {
        let (id, mut p) = sampler.sample(r);
        if k % 2 == 0 {
            let n = scene.geometry(id as usize).plane.normal;
            for axis in 0..3 {
                if n[axis].abs() < 1e-12 {
                    p[axis] = (p[axis] * 8.0).round() / 8.0;
                }
            }
        }
        if let Some(id) = containing_polygon(scene, p) {
            out.push(Query::on_polygon(scene, id, p));
        }
    }
    out
}

/// Exact against Monte Carlo (2^12 samples, then 2^16 if beyond 5 standard
/// errors) and every invariant, on random and grid-snapped points of random
/// grid-snapped scenes. Points whose instance shows the known bug at
/// junctions of collinear carriers are counted and left to the ignored test
/// below.
fn snapped_scenes(skip_known_bug: bool) {
    let (mut penumbra, mut skipped, mut retried, mut classes) = (0, 0, 0, BTreeSet::new());
    let mut labels = BTreeSet::new();
    for seed in 0..200 {
        let scene = snapped_scene(seed);
        let mut r = common::rng(5000 + seed);
        for (k, q) in snapped_points(&scene, 40, &mut r).iter().enumerate() {
            let what = format!("snapped scene {seed}, point {k}");
            let inst = from_point(&scene, q);
            if skip_known_bug && has_collinear_junction(&scene, q, &inst) {
                skipped += 1;
                continue;
            }
            let c = check_instance(&scene, q, &what);
            classes.insert(format!("{:?}", c.e.instance.class));
            labels.extend(kinds(&c.e.instance));
            if c.e.instance.class != FaceClass::Penumbra {
                continue;
            }
            penumbra += 1;
            let seed = 7919 * seed + k as u64;
            // A cheap estimate first; beyond 5 standard errors, a 16 times
            // larger one decides (so only errors below 5 of its standard
            // errors can pass).
            let (z, _) = mc_z(&scene, q, c.e.irradiance, 1 << 12, seed);
            if z > Z_MAX {
                retried += 1;
                let (z, msg) = mc_z(&scene, q, c.e.irradiance, MC, seed + 1);
                assert!(
                    z <= Z_MAX,
                    "{what} at {}: {msg}; loops {}",
                    q.point,
                    describe(&c.e.instance)
                );
            }
        }
    }
    eprintln!(
        "{penumbra} penumbra points checked ({retried} with the larger estimate), \
         {skipped} skipped; classes {classes:?}; labels {labels:?}"
    );
    assert!(penumbra >= 2000, "only {penumbra} penumbra points");
    assert_eq!(classes.len(), 3, "{classes:?}");
    assert!(
        skipped * 20 <= penumbra,
        "{skipped} points skipped for the known bug"
    );
}

#[test]
fn grid_snapped_random_scenes() {
    snapped_scenes(true);
}

#[test]

fn regression_grid_snapped_random_scenes_with_collinear_edges() {
    snapped_scenes(false);
}

// ---------------------------------------------------------------------------
// Gradients of the degenerate labels
// ---------------------------------------------------------------------------

#[test]
fn gradients_of_degenerate_labels() {
    let pierce = |z0: f64, z1: f64| {
        poly(&[
            v(0.1, 0.5, z0),
            v(0.1, 0.5, z1),
            v(0.1, 1.5, z1),
            v(0.1, 1.5, z0),
        ])
    };
    let wall = poly(&[
        v(0.0, 1.0, -1.0),
        v(0.0, 1.0, 1.0),
        v(0.0, 0.0, 1.0),
        v(0.0, 0.0, -1.0),
    ]);
    let cross = poly(&[
        v(-0.3, 0.6, 0.1),
        v(0.3, 0.6, 0.1),
        v(0.3, 1.4, 0.1),
        v(-0.3, 1.4, 0.1),
    ]);
    let housing = poly(&[
        v(0.5, 0.8, -0.5),
        v(0.5, 0.8, 0.5),
        v(0.5, 1.0, 0.5),
        v(0.5, 1.0, -0.5),
    ]);
    let cases: Vec<(&str, Scene, u32, DVec3, &'static str)> = vec![
        (
            "X",
            build(vec![floor(), pierce(-0.2, 0.2)], square_light()),
            0,
            v(0.43, 0.0, 0.07),
            "X",
        ),
        (
            "ST",
            build(vec![floor(), pierce(-0.8, 0.8)], square_light()),
            0,
            v(0.43, 0.0, 0.07),
            "ST",
        ),
        (
            "FE",
            build(
                vec![
                    floor(),
                    pierce(-0.8, 0.8),
                    hplate(0.2, 0.4, -0.05, 0.05, 0.5),
                ],
                square_light(),
            ),
            0,
            v(0.47, 0.0, 0.03),
            "FE",
        ),
        (
            "FF",
            build(vec![floor(), pierce(-0.3, 0.3), cross], square_light()),
            0,
            v(0.41, 0.0, 0.53),
            "FF",
        ),
        (
            "horizon",
            // A detached shelf: the one touching the wall projects onto the
            // horizon from every point of it, a structure no displacement keeps.
            build(
                vec![floor(), wall.clone(), hplate(0.05, 0.25, -0.1, 0.1, 0.7)],
                square_light(),
            ),
            1,
            v(0.0, 0.31, 0.17),
            "S", // horizon vertices move with the point
        ),
        (
            "touching the light",
            build(vec![floor(), housing], square_light()),
            0,
            v(1.03, 0.0, 0.11),
            "SE",
        ),
    ];
    for (what, s, receiver, p, kind) in cases {
        let q = Query::on_polygon(&s, receiver, p);
        let c = check(&s, &q, 1800, what);
        assert!(
            kinds(&c.e.instance).contains(kind),
            "{what}: {}",
            describe(&c.e.instance)
        );
        assert!(
            check_gradient(&s, &q, &c.e, what),
            "{what}: the gradient could not be checked"
        );
    }
}
