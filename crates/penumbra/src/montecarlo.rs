//! An independent Monte Carlo estimate of irradiance: the oracle of the tests.
//!
//! It shares nothing with the exact path but the scene and its BVH: the light is
//! sampled by stratified area sampling (2 samples in each of `k x k` strata of
//! the unit square, mapped onto the light by an area-preserving map), every
//! sample casts a shadow ray, and the integrand is the textbook
//! `L cos(theta_p) cos(theta_l) / r^2`. The standard error is the stratified
//! one, estimated from the two samples of each stratum.

use glam::DVec3;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::backprojection::Query;
use crate::scene::Scene;

/// A Monte Carlo estimate with its standard error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Estimated irradiance.
    pub mean: f64,
    /// Standard error of the estimate.
    pub stderr: f64,
    /// Number of shadow rays cast.
    pub samples: usize,
}

/// Estimate irradiance at a point with about `samples` shadow rays (rounded
/// down to `2 k^2`, at least 2), deterministically from `seed`.
///
/// ```
/// use penumbra::{montecarlo, irradiance, scene::builtin};
/// let scene = builtin::load("cornell-box", 0).unwrap();
/// let q = irradiance::Query::on_scene(&scene, glam::DVec3::new(150.0, 0.0, 450.0)).unwrap();
/// let est = montecarlo::irradiance(&scene, &q, 2048, 7);
/// let exact = irradiance::value_at_point(&scene, &q);
/// assert!((est.mean - exact).abs() < 6.0 * est.stderr.max(1e-12 * exact));
/// ```
pub fn irradiance(scene: &Scene, q: &Query, samples: usize, seed: u64) -> Estimate {
    let light = scene.light();
    let k = ((samples / 2) as f64).sqrt().floor().max(1.0) as usize;
    let strata = k * k;
    let sampler = LightSampler::new(&light.vertices);
    let mut rng = Pcg64::seed_from_u64(seed);
    let (mut sum, mut var_sum) = (0.0, 0.0);
    for sy in 0..k {
        for sx in 0..k {
            let mut y = [0.0; 2];
            for value in &mut y {
                let u = (sx as f64 + rng.random::<f64>()) / k as f64;
                let v = (sy as f64 + rng.random::<f64>()) / k as f64;
                *value = integrand(scene, q, sampler.sample(u, v)) * light.area;
            }
            sum += y[0] + y[1];
            // Unbiased within-stratum variance from two samples: (y1 - y2)^2 / 2.
            let s2 = 0.5 * (y[0] - y[1]) * (y[0] - y[1]);
            var_sum += s2 / 2.0;
        }
    }
    let m = strata as f64;
    Estimate {
        mean: sum / (2.0 * m),
        stderr: (var_sum / (m * m)).sqrt(),
        samples: 2 * strata,
    }
}

/// Estimate irradiance from every light of the scene: an independent
/// [`irradiance`] estimate per light (about `samples` rays each, seeds
/// `seed + k`), summed; the standard errors add in quadrature.
///
/// ```
/// use penumbra::{montecarlo, irradiance, scene::{builtin, Scene}};
/// let mut desc = builtin::description("simple-desk", 0).unwrap();
/// desc.lights.extend(builtin::description("simple-desk", 4).unwrap().lights);
/// let scene = Scene::build(desc, "two lights").unwrap();
/// // A lit point of the floor, away from the desk.
/// let q = irradiance::Query::on_polygon(&scene, 0, glam::DVec3::new(2.0, 0.0, 1.0));
/// let est = montecarlo::total_irradiance(&scene, &q, 2048, 7);
/// let exact = irradiance::total_value_at_point(&scene, &q);
/// assert!(exact > 0.0 && (est.mean - exact).abs() < 6.0 * est.stderr.max(1e-12 * exact));
/// ```
pub fn total_irradiance(scene: &Scene, q: &Query, samples: usize, seed: u64) -> Estimate {
    Estimate::sum(&per_light(scene, q, samples, seed))
}

/// The independent estimates [`total_irradiance`] adds up, in light order.
pub fn per_light(scene: &Scene, q: &Query, samples: usize, seed: u64) -> Vec<Estimate> {
    scene
        .each_light()
        .enumerate()
        .map(|(k, lit)| irradiance(&lit, q, samples, seed.wrapping_add(k as u64)))
        .collect()
}

impl Estimate {
    /// The estimate of the sum of independent estimates: means add, and
    /// variances add.
    pub fn sum(parts: &[Estimate]) -> Estimate {
        let variance: f64 = parts.iter().map(|e| e.stderr * e.stderr).sum();
        Estimate {
            mean: parts.iter().map(|e| e.mean).sum(),
            stderr: variance.sqrt(),
            samples: parts.iter().map(|e| e.samples).sum(),
        }
    }
}

/// `L V cos(theta_p) cos(theta_l) / r^2` for one light point `w`.
fn integrand(scene: &Scene, q: &Query, w: DVec3) -> f64 {
    let light = scene.light();
    let d = w - q.point;
    let r2 = d.length_squared();
    if r2 == 0.0 {
        return 0.0;
    }
    let dir = d / r2.sqrt();
    let cos_p = q.normal.dot(dir);
    let cos_l = -light.plane.normal.dot(dir);
    if cos_p <= 0.0 || cos_l <= 0.0 {
        return 0.0;
    }
    if scene.segment_blocked(q.point, w, q.receiver) {
        return 0.0;
    }
    light.radiance * cos_p * cos_l / r2
}

/// Area-preserving map from the unit square onto a convex polygon: the first
/// coordinate picks a fan triangle by area and is rescaled within it, then the
/// square-root map covers the triangle uniformly.
struct LightSampler {
    triangles: Vec<[DVec3; 3]>,
    cdf: Vec<f64>,
}

impl LightSampler {
    fn new(vertices: &[DVec3]) -> Self {
        let triangles: Vec<[DVec3; 3]> = (1..vertices.len() - 1)
            .map(|i| [vertices[0], vertices[i], vertices[i + 1]])
            .collect();
        let areas: Vec<f64> = triangles
            .iter()
            .map(|t| 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length())
            .collect();
        let total: f64 = areas.iter().sum();
        let mut acc = 0.0;
        let cdf = areas
            .iter()
            .map(|a| {
                acc += a / total;
                acc
            })
            .collect();
        LightSampler { triangles, cdf }
    }

    fn sample(&self, u: f64, v: f64) -> DVec3 {
        let i = self
            .cdf
            .iter()
            .position(|&c| u <= c)
            .unwrap_or(self.cdf.len() - 1);
        let lo = if i == 0 { 0.0 } else { self.cdf[i - 1] };
        let u = ((u - lo) / (self.cdf[i] - lo)).clamp(0.0, 1.0);
        let [a, b, c] = self.triangles[i];
        let s = u.sqrt();
        a * (1.0 - s) + b * (s * (1.0 - v)) + c * (s * v)
    }
}
