//! Random grid-snapped scenes.

use crate::support::*;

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
        lights: vec![Light::new(vertices, 1.0)],
        views: vec![],
    };
    Scene::build(desc, "snapped").expect("a valid snapped scene")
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
