//! Results do not depend on where a scene sits: the same scene translated far
//! from the world origin, or scaled, gives the same exact irradiance at
//! corresponding points, and its mesh verifies (the local frame of
//! `penumbra::scene`, "World and local coordinates").

mod common;

use glam::DVec3;
use penumbra::backprojection::Query;
use penumbra::irradiance;
use penumbra::mesh;
use penumbra::scene::{json, Light, Scene, SceneDescription, View};

/// The description of a built scene (near the world origin: local = world).
fn description(scene: &Scene) -> SceneDescription {
    assert_eq!(scene.origin(), DVec3::ZERO);
    SceneDescription {
        name: scene.name().into(),
        polygons: scene.polygons().to_vec(),
        lights: vec![Light::new(
            scene.light().vertices.clone(),
            scene.light().radiance,
        )],
        views: scene.views().to_vec(),
    }
}

/// `desc` with every position `p` moved to `p * scale + offset`.
fn transformed(desc: &SceneDescription, scale: f64, offset: DVec3) -> Scene {
    let t = |p: DVec3| p * scale + offset;
    let mut d = desc.clone();
    for p in &mut d.polygons {
        for v in &mut p.vertices {
            *v = t(*v);
        }
    }
    for v in &mut d.lights[0].vertices {
        *v = t(*v);
    }
    d.views = d
        .views
        .iter()
        .map(|v| View {
            eye: t(v.eye),
            target: t(v.target),
            ..v.clone()
        })
        .collect();
    Scene::build(d, "transformed").expect("the transformed scene is valid")
}

fn square() -> Scene {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/square.json");
    Scene::build(
        json::read(std::path::Path::new(path)).unwrap(),
        "square.json",
    )
    .unwrap()
}

/// Penumbra points of a scene plus a lit point on its first polygon.
fn points(scene: &Scene, seed: u64) -> Vec<Query> {
    let mut r = common::rng(seed);
    let mut qs = common::penumbra_points(scene, 40, 40_000, &mut r);
    assert!(qs.len() >= 20, "only {} penumbra points", qs.len());
    let g = scene.geometry(0);
    let lit = g.frame.to_world(g.local[0] * 0.9 + g.local[2] * 0.1);
    qs.push(Query::on_polygon(scene, 0, lit));
    qs
}

/// Largest difference of exact irradiance between corresponding points of
/// `base` and of `moved` (= `base` under `p * scale + offset`), relative to the
/// unoccluded irradiance at the point (as `mesh::verify` measures exactness)
/// and relative to the irradiance itself; and
/// (if `mesh_too`) checks of the mesh of `moved`: no failures, `verify` passes,
/// irradiance through the mesh equals exact.
fn compare(
    base: &Scene,
    queries: &[Query],
    scale: f64,
    offset: DVec3,
    mesh_too: bool,
) -> (f64, f64) {
    let moved = transformed(&description(base), scale, offset);
    if offset == DVec3::ZERO {
        assert_eq!(moved.origin(), DVec3::ZERO);
    } else {
        // The local frame is near the scene, exactly representing its vertices.
        let d = moved.tolerance().diameter;
        assert!((moved.origin() - offset).abs().max_element() <= 4.0 * d);
    }
    let (mut worst, mut worst_own) = (0.0f64, 0.0f64);
    let mut moved_queries = Vec::new();
    for q in queries {
        let e0 = irradiance::value_at_point(base, q);
        let world = q.point * scale + offset;
        let qm = Query::on_scene(&moved, moved.to_local(world))
            .unwrap_or_else(|e| panic!("scale {scale} offset {offset}: {e}"));
        assert_eq!(qm.receiver, q.receiver, "scale {scale} offset {offset}");
        assert!(qm.normal.dot(q.normal) > 0.999);
        let e1 = irradiance::value_at_point(&moved, &qm);
        assert!(e0 > 0.0, "reference irradiance {e0}");
        worst = worst.max((e1 - e0).abs() / irradiance::unoccluded(base, q));
        worst_own = worst_own.max((e1 - e0).abs() / e0);
        moved_queries.push(qm);
    }
    if mesh_too {
        let m = mesh::mesh_scene(&moved);
        assert!(
            m.failures.is_empty(),
            "scale {scale} offset {offset}: {:?}",
            m.failures
        );
        let v = mesh::verify(&moved, &m, 4000, 3).unwrap();
        assert!(v.passed, "scale {scale} offset {offset}: {v:?}");
        for qm in &moved_queries {
            let rm = &m.receivers[qm.receiver.unwrap() as usize];
            let e_mesh = rm
                .irradiance_value(&moved, rm.receiver.frame.to_local(qm.point))
                .expect("the point is on its receiver's mesh");
            let e = irradiance::value_at_point(&moved, qm);
            assert!(
                (e_mesh - e).abs() <= 1e-9 * e.max(1e-300),
                "scale {scale} offset {offset}: mesh {e_mesh} exact {e}"
            );
        }
    }
    (worst, worst_own)
}

/// The transformations (scale, offset along (1, -0.7, 0.4)), the difference
/// allowed for each (relative to the unoccluded irradiance) and whether the
/// mesh is checked too.
const CASES: [(f64, f64, f64, bool); 7] = [
    (1.0, 1e3, 1e-9, true),
    (1.0, 1e6, 1e-6, true),
    (1.0, 1e8, 1e-3, true),
    (1e-6, 0.0, 1e-9, true),
    (1e6, 0.0, 1e-9, true),
    (1e-6, 1e-3, 1e-6, true),
    (1e6, 1e12, 1e-6, true),
];

fn check(name: &str, base: &Scene, seed: u64) {
    let queries = points(base, seed);
    let direction = DVec3::new(1.0, -0.7, 0.4);
    for (scale, offset, allowed, mesh_too) in CASES {
        let (worst, own) = compare(base, &queries, scale, direction * offset, mesh_too);
        eprintln!(
            "{name}: scale {scale:e}, offset {offset:e}: largest difference {worst:.3e} of the unoccluded irradiance, {own:.3e} of the irradiance, over {} points",
            queries.len()
        );
        assert!(
            worst <= allowed,
            "{name}: scale {scale}, offset {offset}: relative difference {worst:e} > {allowed:e}"
        );
    }
}

#[test]
fn square_anywhere() {
    check("square", &square(), 1);
}

#[test]
fn random_scene_anywhere() {
    check("random-3", &common::random_scene(3), 2);
}

#[test]
fn scenes_near_the_origin_keep_origin_zero() {
    for info in penumbra::scene::builtin::list() {
        let s = penumbra::scene::builtin::load(info.name, 0).unwrap();
        assert_eq!(s.origin(), DVec3::ZERO, "{}", info.name);
    }
    assert_eq!(square().origin(), DVec3::ZERO);
}

#[test]
fn far_scene_is_stored_exactly_translated() {
    let base = description(&square());
    let offset = DVec3::new(1e8, -3.25e6, 7.5e5);
    let moved = transformed(&base, 1.0, offset);
    for (p, q) in base.polygons.iter().zip(moved.polygons()) {
        for (a, b) in p.vertices.iter().zip(&q.vertices) {
            // (a + offset) is rounded once; subtracting the origin adds no error.
            assert_eq!(*b, (*a + offset) - moved.origin());
            assert!((*b + moved.origin() - offset - *a).abs().max_element() < 1e-7);
        }
    }
    // Views move with the scene.
    let v = &moved.views()[0];
    assert!((moved.to_world(v.eye) - (base.views[0].eye + offset)).length() < 1e-7);
}

#[test]
fn gltf_and_mesh_json_are_in_world_coordinates() {
    let base = description(&square());
    let offset = DVec3::new(2e6, 0.0, 0.0);
    let moved = transformed(&base, 1.0, offset);
    let m = mesh::mesh_scene(&moved);
    let j = penumbra::export::mesh_json(&moved, &m);
    let v = &j["receivers"][0]["vertices"][0];
    let x = v[0].as_f64().unwrap();
    assert!((x - 2e6).abs() <= 6.0, "mesh.json vertex x {x}");
    let light_x = j["light"]["vertices"][0][0].as_f64().unwrap();
    assert!((light_x - (2e6 - 0.5)).abs() < 1e-6, "{light_x}");
    let glb = penumbra::export::scene_glb(&moved, &m);
    // The origin is the node's translation, in full precision in the JSON chunk.
    let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let doc: serde_json::Value = serde_json::from_slice(&glb[20..20 + json_len]).unwrap();
    let t: Vec<f64> = doc["nodes"][0]["translation"]
        .as_array()
        .expect("a translation")
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(t, moved.origin().to_array().to_vec());
    let gltf = gltf::Gltf::from_slice(&glb).expect("a valid GLB");
    let blob = gltf.blob.as_deref().expect("binary chunk");
    let prim = gltf.meshes().next().unwrap().primitives().next().unwrap();
    let reader = prim.reader(|_| Some(blob));
    let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
    // Local positions keep the scene's detail in single precision.
    assert!(positions.iter().all(|p| p[0].abs() <= 30.0));
}
