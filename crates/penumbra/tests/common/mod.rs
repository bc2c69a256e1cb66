//! Shared helpers for integration tests: random scenes and penumbra points.
#![allow(dead_code)]

use glam::DVec3;
use penumbra::backprojection::{from_point, FaceClass, Query};
use penumbra::scene::{Light, Polygon, Scene, SceneDescription};
use rand::{Rng, RngExt, SeedableRng};
use rand_pcg::Pcg64;

pub fn rng(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed)
}

/// An axis-aligned quad at height `z` (z up), counter-clockwise seen from above.
pub fn quad(x0: f64, x1: f64, y0: f64, y1: f64, z: f64) -> Polygon {
    Polygon::new(vec![
        DVec3::new(x0, y0, z),
        DVec3::new(x1, y0, z),
        DVec3::new(x1, y1, z),
        DVec3::new(x0, y1, z),
    ])
}

/// Faces of an axis-aligned box, outward, without the bottom when it rests on y = 0.
pub fn boxed(lo: DVec3, hi: DVec3) -> Vec<Polygon> {
    let c = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    let mut faces = vec![
        vec![
            c(lo.x, hi.y, lo.z),
            c(lo.x, hi.y, hi.z),
            c(hi.x, hi.y, hi.z),
            c(hi.x, hi.y, lo.z),
        ], // top
        vec![
            c(lo.x, lo.y, hi.z),
            c(hi.x, lo.y, hi.z),
            c(hi.x, hi.y, hi.z),
            c(lo.x, hi.y, hi.z),
        ], // +z
        vec![
            c(hi.x, lo.y, lo.z),
            c(lo.x, lo.y, lo.z),
            c(lo.x, hi.y, lo.z),
            c(hi.x, hi.y, lo.z),
        ], // -z
        vec![
            c(hi.x, lo.y, hi.z),
            c(hi.x, lo.y, lo.z),
            c(hi.x, hi.y, lo.z),
            c(hi.x, hi.y, hi.z),
        ], // +x
        vec![
            c(lo.x, lo.y, lo.z),
            c(lo.x, lo.y, hi.z),
            c(lo.x, hi.y, hi.z),
            c(lo.x, hi.y, lo.z),
        ], // -x
    ];
    if lo.y > 0.0 {
        faces.push(vec![
            c(lo.x, lo.y, lo.z),
            c(hi.x, lo.y, lo.z),
            c(hi.x, lo.y, hi.z),
            c(lo.x, lo.y, hi.z),
        ]);
    }
    faces.into_iter().map(Polygon::new).collect()
}

/// A random scene: a floor (y = 0), random boxes (some on the floor, some
/// floating), random tilted quads, and a random convex light facing down-ish.
pub fn random_scene(seed: u64) -> Scene {
    let mut r = rng(seed);
    let mut polygons = vec![Polygon::new(vec![
        DVec3::new(-4.0, 0.0, -4.0),
        DVec3::new(-4.0, 0.0, 4.0),
        DVec3::new(4.0, 0.0, 4.0),
        DVec3::new(4.0, 0.0, -4.0),
    ])];
    for _ in 0..r.random_range(1..5) {
        let size = DVec3::new(
            r.random_range(0.2..1.2),
            r.random_range(0.2..1.0),
            r.random_range(0.2..1.2),
        );
        let base = DVec3::new(r.random_range(-2.0..2.0), 0.0, r.random_range(-2.0..2.0));
        let lift = if r.random_bool(0.5) {
            0.0
        } else {
            r.random_range(0.1..1.0)
        };
        let lo = base + DVec3::new(0.0, lift, 0.0);
        polygons.extend(boxed(lo, lo + size));
    }
    for _ in 0..r.random_range(0..4) {
        let centre = DVec3::new(
            r.random_range(-2.0..2.0),
            r.random_range(0.3..2.0),
            r.random_range(-2.0..2.0),
        );
        let u = random_unit(&mut r) * r.random_range(0.2..0.8);
        let v = u.cross(random_unit(&mut r)).normalize() * r.random_range(0.2..0.8);
        polygons.push(Polygon::new(vec![
            centre - u - v,
            centre + u - v,
            centre + u + v,
            centre - u + v,
        ]));
    }
    let light = random_light(&mut r);
    Scene::build(
        SceneDescription {
            name: format!("random-{seed}"),
            polygons,
            light,
            views: vec![],
        },
        "random",
    )
    .unwrap()
}

pub fn random_unit(r: &mut impl Rng) -> DVec3 {
    loop {
        let v = DVec3::new(
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
        );
        if v.length_squared() > 0.01 && v.length_squared() <= 1.0 {
            return v.normalize();
        }
    }
}

/// A convex light of 3 to 6 vertices at height ~3, facing roughly down.
pub fn random_light(r: &mut impl Rng) -> Light {
    let n = r.random_range(3..7);
    let mut angles: Vec<f64> = (0..n)
        .map(|_| r.random_range(0.0..std::f64::consts::TAU))
        .collect();
    angles.sort_by(|a, b| a.total_cmp(b));
    let radius = r.random_range(0.3..1.0);
    let stretch = r.random_range(0.3..1.0);
    let tilt = DVec3::new(r.random_range(-0.3..0.3), -1.0, r.random_range(-0.3..0.3)).normalize();
    let centre = DVec3::new(r.random_range(-1.0..1.0), 3.0, r.random_range(-1.0..1.0));
    let u = tilt.any_orthonormal_vector();
    let v = tilt.cross(u);
    // Counter-clockwise about `tilt` (the emission direction).
    let vertices = angles
        .iter()
        .map(|&a| centre + (u * a.cos() * stretch + v * a.sin()) * radius)
        .collect();
    Light::new(vertices, r.random_range(0.5..2.0))
}

/// Up to `count` random penumbra queries on a scene (area-weighted polygons),
/// giving up after `tries` attempts.
pub fn penumbra_points(scene: &Scene, count: usize, tries: usize, r: &mut impl Rng) -> Vec<Query> {
    let sampler = penumbra::scene::SurfaceSampler::new(scene).expect("a sampleable scene");
    let mut out = Vec::new();
    for _ in 0..tries {
        if out.len() == count {
            break;
        }
        let (id, p) = sampler.sample(r);
        let q = Query::on_polygon(scene, id, p);
        if from_point(scene, &q).class == FaceClass::Penumbra {
            out.push(q);
        }
    }
    out
}
