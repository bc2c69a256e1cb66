//! Exact irradiance and its gradient (paper Sec. II-C; `docs/ARCHITECTURE.md`,
//! *Irradiance and gradient*).
//!
//! Irradiance at a receiver point is Lambert's formula summed over the loops of
//! the backprojection instance: with `u_k` the unit directions from the point
//! to a loop's vertices (visible region on the left, i.e. counter-clockwise
//! seen from the point for outer loops) and `n` the receiver normal,
//!
//! `E = (L / 2) sum_k theta_k n . normalize(u_{k+1} x u_k)`, `theta_k` the angle
//! between `u_k` and `u_{k+1}`.
//!
//! Holes are clockwise and subtract by themselves. The gradient is the exact
//! derivative of the same evaluation with respect to the point (forward-mode
//! automatic differentiation through [`real::Dual3`]): every vertex moves with
//! the point as its [`Label`](crate::backprojection::Label) says (Arvo 1994).
//!
//! ```
//! use penumbra::irradiance::{lambert_polygon};
//! use glam::DVec3;
//! // Unit square light of radiance 1 at height 1, centred above the point.
//! let square = [
//!     DVec3::new(-0.5, -0.5, 1.0), DVec3::new(-0.5, 0.5, 1.0),
//!     DVec3::new(0.5, 0.5, 1.0), DVec3::new(0.5, -0.5, 1.0),
//! ];
//! let e = lambert_polygon(DVec3::ZERO, DVec3::Z, &square, 1.0);
//! assert!((e - 0.7522747).abs() < 1e-6);
//! ```

pub use crate::geometry::real;

use glam::DVec3;

pub use crate::backprojection::Query;
use crate::backprojection::{evaluate, from_point, EffectiveSource, Instance, Structure};
use crate::scene::Scene;
use real::{point_variable, Real, V3};

/// Irradiance at a point with its gradient and the instance it came from.
#[derive(Clone, Debug)]
pub struct PointIrradiance {
    /// Irradiance `E` (radiance units times steradians).
    pub irradiance: f64,
    /// `grad E` with respect to the receiver point (receiver normal held fixed).
    pub gradient: DVec3,
    /// The backprojection instance.
    pub instance: Instance,
}

/// The point-to-light form factor `E / (pi L)` of irradiance `E` from a light
/// of radiance `L`.
///
/// ```
/// // A point under an infinite light of radiance 2 receives E = 2 pi: form factor 1.
/// let f = penumbra::irradiance::form_factor(2.0 * std::f64::consts::PI, 2.0);
/// assert!((f - 1.0).abs() < 1e-15);
/// ```
pub fn form_factor(irradiance: f64, radiance: f64) -> f64 {
    irradiance / (std::f64::consts::PI * radiance)
}

/// One edge's term of Lambert's formula: `theta n . normalize(u_b x u_a)`.
#[inline]
fn edge_term<T: Real>(ua: &V3<T>, ub: &V3<T>, normal: DVec3) -> T {
    let c = ub.cross(ua);
    let s = c.length();
    if !(s.value() > 0.0) {
        return T::constant(0.0);
    }
    let theta = s.atan2(ua.dot(ub));
    c.dot_c(normal) * theta / s
}

/// Lambert's formula over loops of directions from the receiver point (each
/// loop oriented with the visible region on its left).
pub fn lambert<T: Real>(loops: &[Vec<V3<T>>], normal: DVec3, radiance: f64) -> T {
    let mut sum = T::constant(0.0);
    for dirs in loops {
        let units: Vec<V3<T>> = dirs.iter().map(|d| d.normalize()).collect();
        let n = units.len();
        for k in 0..n {
            sum = sum + edge_term(&units[k], &units[(k + 1) % n], normal);
        }
    }
    sum * (0.5 * radiance)
}

/// Irradiance at `p` (normal `normal`) from a whole unoccluded polygon given by
/// its vertices, counter-clockwise seen from `p`.
pub fn lambert_polygon(p: DVec3, normal: DVec3, vertices: &[DVec3], radiance: f64) -> f64 {
    let dirs: Vec<V3<f64>> = vertices.iter().map(|&w| V3::constant(w - p)).collect();
    lambert(&[dirs], normal.normalize(), radiance)
}

/// Irradiance from a backprojection structure, evaluated at `p` from its labels
/// alone (no visibility query): the face evaluation of paper Sec. II-B.
pub fn from_structure<T: Real>(
    scene: &Scene,
    source: &EffectiveSource,
    structure: &Structure,
    p: &V3<T>,
    normal: DVec3,
) -> T {
    let src = evaluate::source_vertices(scene, source, p, normal);
    let loops: Vec<Vec<V3<T>>> = structure
        .iter()
        .map(|labels| {
            labels
                .iter()
                .map(|l| evaluate::direction(scene, &src, p, l))
                .collect()
        })
        .collect();
    lambert(&loops, normal, scene.light().radiance)
}

/// Exact irradiance, its gradient and the backprojection instance at a point.
///
/// ```
/// use penumbra::{irradiance, scene::builtin};
/// let scene = builtin::load("cornell-box", 0).unwrap();
/// let q = irradiance::Query::on_scene(&scene, glam::DVec3::new(150.0, 0.0, 450.0)).unwrap();
/// let e = irradiance::at_point(&scene, &q);
/// assert!(e.irradiance > 0.0);
/// ```
pub fn at_point(scene: &Scene, q: &Query) -> PointIrradiance {
    let instance = from_point(scene, q);
    let Some(source) = EffectiveSource::for_query(scene, q) else {
        return PointIrradiance {
            irradiance: 0.0,
            gradient: DVec3::ZERO,
            instance,
        };
    };
    let e = from_structure(
        scene,
        &source,
        &instance.structure(),
        &point_variable(q.point),
        q.normal,
    );
    PointIrradiance {
        irradiance: e.v,
        gradient: e.d,
        instance,
    }
}

/// Exact irradiance at a point, without the gradient (the fast path for images).
pub fn value_at_point(scene: &Scene, q: &Query) -> f64 {
    let Some(source) = EffectiveSource::for_query(scene, q) else {
        return 0.0;
    };
    let instance = from_point(scene, q);
    from_structure(
        scene,
        &source,
        &instance.structure(),
        &V3::constant(q.point),
        q.normal,
    )
}

/// Irradiance at a point from every light of the scene: the sum of
/// [`at_point`] over [`Scene::lit_by`] each light (irradiance is additive over
/// lights, and over the convex pieces of an emitter).
#[derive(Clone, Debug)]
pub struct TotalIrradiance {
    /// Total irradiance.
    pub irradiance: f64,
    /// Gradient of the total.
    pub gradient: DVec3,
    /// Each light's share, in [`Scene::lights`] order.
    pub per_light: Vec<PointIrradiance>,
}

impl TotalIrradiance {
    /// The total of per-light values (their sum, in light order).
    pub fn of(per_light: Vec<PointIrradiance>) -> TotalIrradiance {
        let irradiance = per_light.iter().map(|e| e.irradiance).sum();
        let gradient = per_light.iter().map(|e| e.gradient).sum();
        TotalIrradiance {
            irradiance,
            gradient,
            per_light,
        }
    }
}

/// Exact irradiance and gradient at a point from every light, with each
/// light's share and backprojection.
///
/// ```
/// use penumbra::{irradiance, scene::{builtin, Scene}};
/// // The simple desk lit from two light positions at once.
/// let mut desc = builtin::description("simple-desk", 0).unwrap();
/// desc.lights.extend(builtin::description("simple-desk", 4).unwrap().lights);
/// let scene = Scene::build(desc, "two lights").unwrap();
/// // A lit point of the floor, away from the desk.
/// let q = irradiance::Query::on_polygon(&scene, 0, glam::DVec3::new(2.0, 0.0, 1.0));
/// let total = irradiance::total_at_point(&scene, &q);
/// let each: f64 = scene.each_light().map(|s| irradiance::value_at_point(&s, &q)).sum();
/// assert!(each > 0.0 && (total.irradiance - each).abs() <= 1e-12 * each);
/// ```
pub fn total_at_point(scene: &Scene, q: &Query) -> TotalIrradiance {
    TotalIrradiance::of(scene.each_light().map(|s| at_point(&s, q)).collect())
}

/// Exact irradiance at a point from every light, without the gradient.
pub fn total_value_at_point(scene: &Scene, q: &Query) -> f64 {
    scene.each_light().map(|s| value_at_point(&s, q)).sum()
}

/// Irradiance at a point from every light if nothing occluded them.
pub fn total_unoccluded(scene: &Scene, q: &Query) -> f64 {
    scene.each_light().map(|s| unoccluded(&s, q)).sum()
}

/// Irradiance at a point if nothing occluded the light (the effective source
/// only: the part of the light above the receiver's horizon).
pub fn unoccluded(scene: &Scene, q: &Query) -> f64 {
    match EffectiveSource::for_query(scene, q) {
        Some(source) => {
            lambert_polygon(q.point, q.normal, &source.vertices, scene.light().radiance)
        }
        None => 0.0,
    }
}
