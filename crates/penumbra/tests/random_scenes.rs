//! Exact irradiance against the Monte Carlo oracle and gradients against
//! finite differences, on random scenes.

mod common;

use glam::DVec3;
use penumbra::backprojection::from_point;
use penumbra::irradiance::{self, Query};
use penumbra::montecarlo;

#[test]
fn exact_matches_monte_carlo_on_random_scenes() {
    let mut within4 = 0;
    let mut total = 0;
    let mut worst: f64 = 0.0;
    for seed in 0..30 {
        let scene = common::random_scene(seed);
        let mut r = common::rng(1000 + seed);
        for q in common::penumbra_points(&scene, 12, 3000, &mut r) {
            let exact = irradiance::value_at_point(&scene, &q);
            let est = montecarlo::irradiance(&scene, &q, 4096, seed * 7919 + total as u64);
            // When (almost) every sample agrees, the sample variance says nothing:
            // the estimator cannot resolve less than one sample's worth of light.
            let resolution = irradiance::unoccluded(&scene, &q) / est.samples as f64;
            let z = (exact - est.mean).abs() / est.stderr.max(resolution);
            total += 1;
            if z <= 4.0 {
                within4 += 1;
            }
            if z > worst {
                worst = z;
            }
            assert!(
                z <= 6.0,
                "scene {seed} at {:?}: exact {exact} vs MC {} +- {} (z = {z})",
                q.point,
                est.mean,
                est.stderr
            );
        }
    }
    eprintln!("{within4} of {total} within 4 sigma, worst z {worst:.2}");
    assert!(total >= 150, "only {total} penumbra points found");
    assert!(
        within4 as f64 >= 0.99 * total as f64,
        "{within4} of {total} within 4 sigma (worst z {worst})"
    );
}

/// `E(p)` for the same receiver with the point moved (normal and receiver kept).
fn e_at(scene: &penumbra::scene::Scene, q: &Query, p: DVec3) -> f64 {
    irradiance::value_at_point(scene, &Query { point: p, ..*q })
}

#[test]
fn gradient_matches_central_differences() {
    let mut checked = 0;
    for seed in 0..30 {
        let scene = common::random_scene(seed);
        let mut r = common::rng(2000 + seed);
        for q in common::penumbra_points(&scene, 8, 2000, &mut r) {
            let exact = irradiance::at_point(&scene, &q);
            let h = 1e-6;
            let structure = exact.instance.structure();
            let mut fd = DVec3::ZERO;
            let mut smooth = true;
            for axis in 0..3 {
                let mut d = DVec3::ZERO;
                d[axis] = h;
                // Central differences are only meaningful inside one face of
                // constant structure: skip points within h of a mesh edge.
                for s in [q.point + d, q.point - d] {
                    if from_point(&scene, &Query { point: s, ..q }).structure() != structure {
                        smooth = false;
                    }
                }
                fd[axis] =
                    (e_at(&scene, &q, q.point + d) - e_at(&scene, &q, q.point - d)) / (2.0 * h);
            }
            if !smooth {
                continue;
            }
            checked += 1;
            let scale = exact.gradient.length().max(1e-3 * exact.irradiance.abs());
            let err = (exact.gradient - fd).length() / scale;
            assert!(
                err < 1e-5,
                "scene {seed} at {:?}: grad {:?} vs fd {:?} (rel {err})",
                q.point,
                exact.gradient,
                fd
            );
        }
    }
    eprintln!("{checked} gradients checked");
    assert!(checked >= 100, "only {checked} points checked");
}
