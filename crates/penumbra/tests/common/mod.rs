//! Shared helpers for integration tests: random scenes, penumbra points, and
//! the independent oracles of backprojections (`oracles`).
#![allow(dead_code)]

pub mod continuity;
pub mod oracles;

use glam::DVec3;
use penumbra::backprojection::{from_point, FaceClass, Query};
use penumbra::scene::{Light, Polygon, Scene, SceneDescription};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// A square light of side `side` and radiance 1 centred above the origin at
/// height `h` (z up), facing down.
pub fn square_light(side: f64, h: f64) -> Light {
    let s = 0.5 * side;
    Light::new(
        vec![
            DVec3::new(-s, -s, h),
            DVec3::new(-s, s, h),
            DVec3::new(s, s, h),
            DVec3::new(s, -s, h),
        ],
        1.0,
    )
}

/// The scene of `polygons` under `light`, named "test".
pub fn scene_of(polygons: Vec<Polygon>, light: Light) -> Scene {
    Scene::build(
        SceneDescription {
            name: "test".into(),
            polygons,
            lights: vec![light],
            views: vec![],
        },
        "test",
    )
    .unwrap()
}

pub fn rng(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed)
}

/// The scene shapes and random scenes of the fuzz harness's seeds.
#[allow(unused_imports)]
pub use penumbra::fuzz::seeds::{boxed, quad, random_light, random_unit};

/// A random scene: a floor (y = 0), random boxes (some on the floor, some
/// floating), random tilted quads, and a random convex light facing down-ish.
pub fn random_scene(seed: u64) -> Scene {
    Scene::build(penumbra::fuzz::seeds::random_description(seed), "random").unwrap()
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

/// The triangles of a GLB's first primitive, read with the independent
/// `gltf` reader: positions and vertex colours, one of each per vertex,
/// three vertices per triangle, every colour channel in `[0, 1]`.
pub fn glb_triangles(glb: &[u8]) -> (Vec<[f32; 3]>, Vec<[f32; 3]>) {
    let gltf = gltf::Gltf::from_slice(glb).expect("a valid GLB");
    let blob = gltf.blob.as_deref().expect("binary chunk");
    let prim = gltf.meshes().next().unwrap().primitives().next().unwrap();
    let reader = prim.reader(|_| Some(blob));
    let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
    let colours: Vec<[f32; 3]> = reader.read_colors(0).unwrap().into_rgb_f32().collect();
    assert_eq!(positions.len(), colours.len());
    assert_eq!(positions.len() % 3, 0);
    assert!(colours.iter().flatten().all(|c| (0.0..=1.0).contains(c)));
    (positions, colours)
}
