//! The numeric range of scenes (`geometry::MAX_COORDINATE`, `MIN_DIAMETER`):
//! coordinates whose products would overflow, and scenes so small that their
//! tolerances would underflow, are clear errors, not a silent fallback.

mod common;

use common::quad;
use glam::DVec3;
use penumbra::geometry::{Tolerance, MAX_COORDINATE, MIN_DIAMETER};
use penumbra::scene::{Light, Polygon, Scene, SceneDescription, SceneError};

fn light(s: f64) -> Light {
    Light::new(
        vec![
            DVec3::new(-0.5, -0.5, 1.0) * s,
            DVec3::new(-0.5, 0.5, 1.0) * s,
            DVec3::new(0.5, 0.5, 1.0) * s,
            DVec3::new(0.5, -0.5, 1.0) * s,
        ],
        1.0,
    )
}

fn build(polygons: Vec<Polygon>, light: Light) -> Result<Scene, SceneError> {
    Scene::build(
        SceneDescription {
            name: "limits".into(),
            polygons,
            lights: vec![light],
            views: vec![],
        },
        "limits.json",
    )
}

#[test]
fn huge_polygon_vertex_is_named() {
    let huge = Polygon::new(vec![
        DVec3::new(0.0, 0.0, 0.5),
        DVec3::new(1.0, 0.0, 0.5),
        DVec3::new(0.0, 1e308, 0.5),
    ])
    .named("far");
    let err = build(vec![quad(-5.0, 5.0, -5.0, 5.0, 0.0), huge], light(1.0)).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.starts_with("limits.json: polygon 1 (\"far\"): vertex 2"),
        "{msg}"
    );
    assert!(
        msg.contains("vertex 2 has y = 1e308, beyond the limit |coordinate| <= 1e30"),
        "{msg}"
    );
}

#[test]
fn huge_light_vertex_is_named() {
    let mut l = light(1.0);
    l.vertices[3].x = -2.0 * MAX_COORDINATE;
    let err = build(vec![quad(-5.0, 5.0, -5.0, 5.0, 0.0)], l).unwrap_err();
    let msg = err.to_string();
    assert!(msg.starts_with("limits.json: light: vertex 3"), "{msg}");
    assert!(msg.contains("has x = -2e30, beyond the limit"), "{msg}");
}

#[test]
fn coordinates_at_the_limit_are_accepted() {
    // The largest scene allowed: a floor of half-width 1e30 under a light.
    let s = 1e30;
    let scene = build(vec![quad(-s, s, -s, s, 0.0)], light(0.5e30)).unwrap();
    let tol = scene.tolerance();
    assert!(tol.diameter.is_finite() && tol.diameter > 2e30);
    assert_eq!(tol.weld, 1e-9 * tol.diameter);
    // The mesh and its verification run without overflow.
    let m = penumbra::mesh::mesh_scene(&scene);
    assert!(m.failures.is_empty());
    let v = penumbra::mesh::verify(&scene, &m, 2000, 1).unwrap();
    assert!(v.passed, "{v:?}");
}

#[test]
fn tiny_scene_is_rejected_not_given_tolerance_one() {
    let s = 1e-32;
    let err = build(
        vec![quad(-5.0 * s, 5.0 * s, -5.0 * s, 5.0 * s, 0.0)],
        light(s),
    )
    .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.starts_with("limits.json: the scene's diameter"),
        "{msg}"
    );
    assert!(
        msg.contains("outside the supported range [1e-30, 1e31]"),
        "{msg}"
    );
    // Just above the limit the scene builds with tolerances scaled to it.
    let s = 1e-29;
    let scene = build(
        vec![quad(-5.0 * s, 5.0 * s, -5.0 * s, 5.0 * s, 0.0)],
        light(s),
    )
    .unwrap();
    assert!(scene.tolerance().diameter > MIN_DIAMETER);
    assert!(scene.tolerance().weld < 1e-36);
}

#[test]
fn tolerance_refuses_unusable_diameters() {
    for d in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-31, 1e32] {
        assert!(Tolerance::for_diameter(d).is_err(), "diameter {d}");
    }
    assert_eq!(Tolerance::for_diameter(6.0).unwrap().planarity, 6e-6);
}

/// A random scene (occluders in general position: EV and EEE events) scaled by `s`.
fn scaled_random(seed: u64, s: f64) -> Scene {
    let base = common::random_scene(seed);
    let polygons = base
        .polygons()
        .iter()
        .map(|p| Polygon {
            vertices: p.vertices.iter().map(|&v| v * s).collect(),
            ..p.clone()
        })
        .collect();
    let l = base.light();
    build(
        polygons,
        Light::new(l.vertices.iter().map(|&v| v * s).collect(), l.radiance),
    )
    .unwrap()
}

#[test]
fn meshes_verify_at_both_ends_of_the_range() {
    for s in [1e29, 1e-29] {
        let scene = scaled_random(3, s);
        let m = penumbra::mesh::mesh_scene(&scene);
        assert!(m.failures.is_empty(), "scale {s}: {:?}", m.failures);
        let eee = m
            .receivers
            .iter()
            .flat_map(|r| &r.edges)
            .flat_map(|e| &e.events)
            .filter(|e| e.kind() == "EEE")
            .count();
        assert!(eee > 0, "scale {s}: no EEE events");
        let v = penumbra::mesh::verify(&scene, &m, 4000, 2).unwrap();
        assert!(v.passed, "scale {s}: {v:?}");
        eprintln!(
            "scale {s:e}: {} faces, {eee} EEE edge events, purity {}",
            v.faces, v.purity
        );
    }
}
