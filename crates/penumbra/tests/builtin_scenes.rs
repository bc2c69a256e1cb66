//! Exact irradiance on the built-in scenes against the Monte Carlo oracle, and
//! gradients against central differences.

mod common;

use glam::DVec3;
use penumbra::backprojection::from_point;
use penumbra::irradiance::{self, Query};
use penumbra::montecarlo;
use penumbra::scene::{builtin, Scene};

/// Every built-in scene, with a spread of light positions.
fn scenes() -> Vec<Scene> {
    let mut out = Vec::new();
    for info in builtin::list() {
        let lights: Vec<usize> = if info.light_positions > 1 {
            vec![0, 4, 8]
        } else {
            vec![0]
        };
        for k in lights {
            out.push(builtin::load(info.name, k).unwrap());
        }
    }
    out
}

#[test]
fn exact_matches_monte_carlo_on_every_built_in_scene() {
    let (mut total, mut within4, mut worst) = (0usize, 0usize, 0.0f64);
    let mut per_scene = Vec::new();
    for (s, scene) in scenes().iter().enumerate() {
        let mut r = common::rng(31 + s as u64);
        let points = common::penumbra_points(scene, 16, 20_000, &mut r);
        per_scene.push((scene.name().to_string(), points.len()));
        for (k, q) in points.iter().enumerate() {
            let exact = irradiance::value_at_point(scene, q);
            let est = montecarlo::irradiance(scene, q, 4096, (s * 1000 + k) as u64);
            // Below one sample's worth of light the sample variance says nothing.
            let resolution = irradiance::unoccluded(scene, q) / est.samples as f64;
            let z = (exact - est.mean).abs() / est.stderr.max(resolution);
            assert!(
                z <= 6.0,
                "{} at {:?}: exact {exact} vs Monte Carlo {} +- {} (z = {z:.1})",
                scene.name(),
                q.point,
                est.mean,
                est.stderr
            );
            total += 1;
            within4 += (z <= 4.0) as usize;
            worst = worst.max(z);
        }
    }
    eprintln!("{within4} of {total} within 4 standard errors (worst {worst:.2}); points per scene: {per_scene:?}");
    assert!(total >= 300, "only {total} penumbra points: {per_scene:?}");
    assert!(
        per_scene.iter().all(|(_, n)| *n >= 8),
        "every scene contributes: {per_scene:?}"
    );
    assert!(
        within4 as f64 >= 0.99 * total as f64,
        "{within4} of {total} within 4 standard errors"
    );
}

#[test]
fn gradients_match_central_differences_on_built_in_scenes() {
    let mut checked = 0;
    for (s, scene) in scenes().iter().enumerate() {
        let mut r = common::rng(77 + s as u64);
        for q in common::penumbra_points(scene, 10, 20_000, &mut r) {
            let exact = irradiance::at_point(scene, &q);
            let structure = exact.instance.structure();
            let h = 1e-6 * scene.tolerance().diameter;
            let (mut fd, mut smooth) = (DVec3::ZERO, true);
            for axis in 0..3 {
                let mut d = DVec3::ZERO;
                d[axis] = h;
                let (qp, qm) = (
                    Query {
                        point: q.point + d,
                        ..q
                    },
                    Query {
                        point: q.point - d,
                        ..q
                    },
                );
                // Only inside one face of constant structure is E smooth.
                smooth &= from_point(scene, &qp).structure() == structure;
                smooth &= from_point(scene, &qm).structure() == structure;
                fd[axis] = (irradiance::value_at_point(scene, &qp)
                    - irradiance::value_at_point(scene, &qm))
                    / (2.0 * h);
            }
            if !smooth {
                continue;
            }
            checked += 1;
            let err = (exact.gradient - fd).length() / exact.gradient.length().max(1e-300);
            assert!(
                err < 1e-5,
                "{} at {:?}: {:?} vs {fd:?} (relative {err:.2e})",
                scene.name(),
                q.point,
                exact.gradient
            );
        }
    }
    eprintln!("{checked} gradients checked");
    assert!(checked >= 150, "only {checked} gradients checked");
}
