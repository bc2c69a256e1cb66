//! Independent oracles for backprojections: Lambert's formula written apart
//! from the library, polygon clipping (3D half-spaces, Sutherland-Hodgman in
//! 2D), and the exact visible part of a light behind disjoint occluders.

use glam::{DVec2, DVec3};
use penumbra::backprojection::Query;
use penumbra::geometry::polygon2d;
use penumbra::scene::Scene;

/// Lambert's formula, written independently of the library: irradiance at `p`
/// (normal `n`) from the polygon `verts` (either orientation), radiance 1. The
/// polygon must lie above the horizon of `p`.
pub fn polygon_irradiance(p: DVec3, n: DVec3, verts: &[DVec3]) -> f64 {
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
pub fn clip3(poly: &[DVec3], normal: DVec3, offset: f64) -> Vec<DVec3> {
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
pub fn clip2(subject: &[DVec2], clip: &[DVec2]) -> Vec<DVec2> {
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

pub fn area2(points: &[DVec2]) -> f64 {
    polygon2d::signed_area(points)
}

/// The exact visible part of the light: the light clipped by the receiver's
/// horizon (computed here, not by the library), minus `holes`, polygons on the
/// light's plane (any orientation) whose parts inside the source are pairwise
/// disjoint. Returns the irradiance and the visible area.
pub fn exact_minus_holes(scene: &Scene, q: &Query, holes: &[Vec<DVec3>]) -> (f64, f64) {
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
pub fn project(scene: &Scene, p: DVec3, x: DVec3) -> DVec3 {
    let plane = scene.light().plane;
    let d = x - p;
    p + d * (-plane.signed_distance(p) / plane.normal.dot(d))
}

/// The projection of an occluder: clipped in 3D to the lit side of the light's
/// plane and to the pyramid of `q` and the light (so every remaining point lies
/// strictly in front of `q`), then projected onto the light's plane.
pub fn projection_of(scene: &Scene, q: &Query, occluder: &[DVec3]) -> Vec<DVec3> {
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
pub fn exact_disjoint(scene: &Scene, q: &Query, occluders: &[&[DVec3]]) -> (f64, f64) {
    let holes: Vec<Vec<DVec3>> = occluders
        .iter()
        .map(|o| projection_of(scene, q, o))
        .collect();
    exact_minus_holes(scene, q, &holes)
}

/// Points on the light's plane given by their x and z (the light is horizontal).
pub fn on_light(scene: &Scene, xz: &[(f64, f64)]) -> Vec<DVec3> {
    let light = scene.light();
    let n = light.plane.normal;
    assert!(n.x == 0.0 && n.z == 0.0, "a horizontal light");
    let h = light.vertices[0].y;
    xz.iter().map(|&(x, z)| DVec3::new(x, h, z)).collect()
}
