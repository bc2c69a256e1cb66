//! Scene construction, the checks of an instance (its invariants, the Monte
//! Carlo estimate, gradients) and the scenes shared by the sections of the suite.

#![allow(unused_imports)]

pub use std::collections::BTreeSet;

pub use glam::{DVec2, DVec3};
pub use penumbra::backprojection::{
    containing_polygon, from_point, BackprojectionType, EffectiveSource, FaceClass, Instance,
    Label, Query,
};
pub use penumbra::geometry::polygon2d;
pub use penumbra::irradiance::{self, PointIrradiance};
pub use penumbra::montecarlo;
pub use penumbra::scene::{Light, Polygon, Scene, SceneDescription};
pub use rand::{Rng, RngExt};

/// Monte Carlo samples for the explicit scenes.
pub const MC: usize = 1 << 16;
/// Largest allowed |exact - MC| in standard errors.
pub const Z_MAX: f64 = 5.0;

pub(crate) use crate::common;
pub use crate::common::oracles::*;

// ---------------------------------------------------------------------------
// Scene construction
// ---------------------------------------------------------------------------

pub fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

pub fn poly(vs: &[DVec3]) -> Polygon {
    Polygon::new(vs.to_vec())
}

/// A scene from polygons and a light, every coordinate multiplied by `scale`.
pub fn build_scaled(polygons: &[Polygon], light: &Light, scale: f64) -> Scene {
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
        lights: vec![light],
        views: vec![],
    };
    Scene::build(desc, "degenerate").expect("a valid scene")
}

pub fn build(polygons: Vec<Polygon>, light: Light) -> Scene {
    build_scaled(&polygons, &light, 1.0)
}

/// The axis-aligned rectangle light `[x0, x1] x [z0, z1]` at height `h` (y up),
/// radiance 1, emitting downwards.
pub fn rect_light(x0: f64, x1: f64, z0: f64, z1: f64, h: f64) -> Light {
    Light::new(
        vec![v(x0, h, z0), v(x1, h, z0), v(x1, h, z1), v(x0, h, z1)],
        1.0,
    )
}

/// The unit square light `[-0.5, 0.5]^2` at height 1, emitting downwards.
pub fn square_light() -> Light {
    rect_light(-0.5, 0.5, -0.5, 0.5, 1.0)
}

/// The unit square light turned by 45 degrees about the vertical: vertices
/// on the x and z axes at distance 0.5, height 1, emitting downwards.
pub fn diamond_light() -> Light {
    Light::new(
        vec![
            v(0.5, 1.0, 0.0),
            v(0.0, 1.0, 0.5),
            v(-0.5, 1.0, 0.0),
            v(0.0, 1.0, -0.5),
        ],
        1.0,
    )
}

/// A U at height `y`: a bar `|x| <= 0.2`, `-0.1 <= z <= 0`, with two prongs
/// `0.1 <= |x| <= 0.2` reaching to `z = 1`.
pub fn long_u(y: f64) -> Vec<DVec3> {
    hpoly(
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
        y,
    )
}

/// A regular `n`-gon of circumradius `r` at height `h`, first vertex at angle
/// `phase` from +x towards +z, emitting downwards.
pub fn ngon_light(n: usize, r: f64, h: f64, phase: f64) -> Light {
    let vs = (0..n)
        .map(|k| {
            let a = phase + std::f64::consts::TAU * k as f64 / n as f64;
            v(r * a.cos(), h, r * a.sin())
        })
        .collect();
    Light::new(vs, 1.0)
}

/// Horizontal quad `[x0, x1] x [z0, z1]` at height `y`.
pub fn hplate(x0: f64, x1: f64, z0: f64, z1: f64, y: f64) -> Polygon {
    poly(&[v(x0, y, z0), v(x1, y, z0), v(x1, y, z1), v(x0, y, z1)])
}

/// The floor `[-3, 3]^2` at y = 0.
pub fn floor() -> Polygon {
    hplate(-3.0, 3.0, -3.0, 3.0, 0.0)
}

/// A query at a point lying on some scene polygon.
pub fn on(scene: &Scene, p: DVec3) -> Query {
    Query::on_scene(scene, p).unwrap_or_else(|e| panic!("{e}"))
}

// ---------------------------------------------------------------------------
// Invariants of an instance and the Monte Carlo check
// ---------------------------------------------------------------------------

pub struct Checked {
    pub e: PointIrradiance,
    pub unoccluded: f64,
    /// Sum of the signed areas of the loops in the light's frame.
    pub area: f64,
}

pub fn kinds(inst: &Instance) -> BTreeSet<&'static str> {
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

pub fn set(items: &[&'static str]) -> BTreeSet<&'static str> {
    items.iter().copied().collect()
}

pub fn describe(inst: &Instance) -> String {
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
pub fn crosses(a: DVec2, b: DVec2, c: DVec2, d: DVec2, tol: f64) -> bool {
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
pub fn check_instance(scene: &Scene, q: &Query, what: &str) -> Checked {
    check_instance_within(scene, q, 1e-9, what)
}

/// As [`check_instance`], vertex positions allowed `inside_tol` times the
/// light's diameter off the light's plane and outside the source.
pub fn check_instance_within(scene: &Scene, q: &Query, inside_tol: f64, what: &str) -> Checked {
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
pub fn mc_z(scene: &Scene, q: &Query, exact: f64, samples: usize, seed: u64) -> (f64, String) {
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
pub fn check_gradient(scene: &Scene, q: &Query, e: &PointIrradiance, what: &str) -> bool {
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
pub fn check(scene: &Scene, q: &Query, seed: u64, what: &str) -> Checked {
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
pub fn check_exact(
    scene: &Scene,
    q: &Query,
    expected: (f64, f64),
    seed: u64,
    what: &str,
) -> Checked {
    compare_exact(scene, q, expected, Some(seed), what)
}

/// As [`check_exact`], without Monte Carlo: for points closer to an occluder
/// than the shadow rays' epsilon (`1e-9` of the scene's diameter), where the
/// estimator sees through it.
pub fn check_exact_only(scene: &Scene, q: &Query, expected: (f64, f64), what: &str) -> Checked {
    compare_exact(scene, q, expected, None, what)
}

pub fn compare_exact(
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
pub fn assert_silhouette_labels(scene: &Scene, q: &Query, inst: &Instance, what: &str) {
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
// Scenes and constants shared by several sections
// ---------------------------------------------------------------------------

/// The six faces of the box `[lo, hi]`.
pub fn closed_box(lo: DVec3, hi: DVec3) -> Vec<Polygon> {
    assert!(lo.y > 0.0);
    common::boxed(lo, hi)
}

/// The EE label of two scene edges whose projections are collinear (the plane
/// through the point and one edge contains the other) has no direction.
pub const BUG_EE: &str =
    "regression (fixed): EE label of two edges collinear in projection evaluates to NaN";

/// A horizontal polygon at height `y` from (x, z) pairs.
pub fn hpoly(xz: &[(f64, f64)], y: f64) -> Vec<DVec3> {
    xz.iter().map(|&(x, z)| v(x, y, z)).collect()
}

/// Two collinear edges sharing a vertex meet elsewhere in the boundary.
pub const BUG_V: &str =
    "regression (fixed): junction of collinear carriers sharing a vertex is labelled V(shared vertex)";

/// Whether the instance shows the known bug at a junction of two collinear
/// carriers (see [`BUG_EE`] and [`BUG_V`]): an EE label of two edges whose
/// projections are collinear, a repeated label, or a loop folding back.
pub fn has_collinear_junction(scene: &Scene, q: &Query, inst: &Instance) -> bool {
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
