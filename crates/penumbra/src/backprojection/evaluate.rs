//! Placing a labelled backprojection vertex for any receiver point.
//!
//! This is what makes a backprojection a *structure*: within a face of the
//! discontinuity mesh the labels stay the same and only these formulas are
//! re-evaluated (paper Sec. II-B). Everything is generic over [`Real`], so the
//! same code yields the gradient with respect to the receiver point when run
//! on [`Dual3`](crate::geometry::real::Dual3).

use glam::DVec3;

use super::{EffectiveSource, Label, SourceVertex};
use crate::geometry::real::{Real, V3};
use crate::scene::Scene;

/// The effective source's vertices as functions of the receiver point: light
/// vertices are constant, horizon vertices move with the receiver's plane.
pub fn source_vertices<T: Real>(
    scene: &Scene,
    source: &EffectiveSource,
    p: &V3<T>,
    normal: DVec3,
) -> Vec<V3<T>> {
    let light = &scene.light().vertices;
    let n = light.len();
    source
        .kinds
        .iter()
        .map(|k| match *k {
            SourceVertex::Light(i) => V3::constant(light[i as usize]),
            SourceVertex::Horizon(i) => {
                let (a, b) = (light[i as usize], light[(i as usize + 1) % n]);
                // a + (b - a) t with (x - p) . n = 0
                let t = (p.dot_c(normal) + (-a.dot(normal))) * (1.0 / (b - a).dot(normal));
                V3::constant(a) + V3::constant(b - a).scale(t)
            }
        })
        .collect()
}

/// Normal of the plane through `p` and scene edge `e`: `(a - p) x (b - p)`.
#[inline]
fn edge_plane_normal<T: Real>(scene: &Scene, e: u32, p: &V3<T>) -> V3<T> {
    let topo = scene.topology();
    let [a, b] = topo.edge(e);
    (V3::constant(topo.vertex(a)) - *p).cross(&(V3::constant(topo.vertex(b)) - *p))
}

/// Point of the line `w0 + t (w1 - w0)` on the plane with normal `n` through `p`.
#[inline]
fn line_meets_plane<T: Real>(w0: V3<T>, w1: V3<T>, n: V3<T>, p: &V3<T>) -> V3<T> {
    let d = w1 - w0;
    let t = n.dot(&(*p - w0)) / n.dot(&d);
    w0 + d.scale(t)
}

/// Intersection of three planes `n_k . x = c_k`.
#[inline]
fn three_planes<T: Real>(n: [V3<T>; 3], c: [T; 3]) -> V3<T> {
    let (c12, c20, c01) = (n[1].cross(&n[2]), n[2].cross(&n[0]), n[0].cross(&n[1]));
    let det = n[0].dot(&c12);
    (c12.scale(c[0]) + c20.scale(c[1]) + c01.scale(c[2])).scale(T::constant(1.0) / det)
}

/// Direction from the receiver point `p` towards the vertex with label `label`
/// (not normalised; its length is the distance to the vertex on the source plane,
/// except for `EE` vertices, whose direction is computed without meeting the plane).
pub fn direction<T: Real>(scene: &Scene, src: &[V3<T>], p: &V3<T>, label: &Label) -> V3<T> {
    let light = scene.light();
    let (ns, cs) = (light.plane.normal, light.plane.offset);
    let topo = scene.topology();
    let n_src = src.len();
    let src_edge = |j: u32| (src[j as usize], src[(j as usize + 1) % n_src]);
    match *label {
        Label::S(i) => src[i as usize] - *p,
        Label::SE(j, e) => {
            let (w0, w1) = src_edge(j);
            line_meets_plane(w0, w1, edge_plane_normal(scene, e, p), p) - *p
        }
        Label::V(v) => V3::constant(topo.vertex(v)) - *p,
        Label::EE(e1, e2) => {
            let d = edge_plane_normal(scene, e1, p).cross(&edge_plane_normal(scene, e2, p));
            // Towards the light's plane, which faces the receiver point.
            if d.dot_c(ns).value() > 0.0 {
                V3 {
                    x: -d.x,
                    y: -d.y,
                    z: -d.z,
                }
            } else {
                d
            }
        }
        Label::X(e) => {
            let [a, b] = topo.edge(e);
            let (a, b) = (topo.vertex(a), topo.vertex(b));
            let (da, db) = (ns.dot(a) - cs, ns.dot(b) - cs);
            V3::constant(a + (b - a) * (da / (da - db))) - *p
        }
        Label::ST(j, f) => {
            let (w0, w1) = src_edge(j);
            let plane = scene.geometry(f as usize).plane;
            let n = V3::constant(plane.normal);
            let on_plane = V3::constant(plane.normal * plane.offset);
            line_meets_plane(w0, w1, n, &on_plane) - *p
        }
        Label::FE(f, e) => {
            let plane = scene.geometry(f as usize).plane;
            let ne = edge_plane_normal(scene, e, p);
            let ce = ne.dot(p);
            three_planes(
                [V3::constant(ns), V3::constant(plane.normal), ne],
                [T::constant(cs), T::constant(plane.offset), ce],
            ) - *p
        }
        Label::FF(f, g) => {
            let (pf, pg) = (
                scene.geometry(f as usize).plane,
                scene.geometry(g as usize).plane,
            );
            let x = three_planes(
                [
                    V3::constant(ns),
                    V3::constant(pf.normal),
                    V3::constant(pg.normal),
                ],
                [
                    T::constant(cs),
                    T::constant(pf.offset),
                    T::constant(pg.offset),
                ],
            );
            x - *p
        }
    }
}

/// Position on the source plane of the vertex with label `label`, seen from `p`.
pub fn position(scene: &Scene, source: &EffectiveSource, p: DVec3, label: &Label) -> DVec3 {
    let pv = V3::<f64>::constant(p);
    let normal_hint = scene.light().plane.normal;
    // The horizon vertices need the receiver normal; positions of S labels are
    // the effective source's own vertices, so take them directly.
    if let Label::S(i) = label {
        return source.vertices[*i as usize];
    }
    let src: Vec<V3<f64>> = source.vertices.iter().map(|&w| V3::constant(w)).collect();
    let d = direction(scene, &src, &pv, label).value();
    let plane = scene.light().plane;
    let t = -plane.signed_distance(p) / normal_hint.dot(d);
    p + d * t
}
