//! Uniform random points on the scene's surfaces.

use glam::{DVec2, DVec3};
use rand::{Rng, RngExt};

use super::Scene;
use crate::geometry::polygon2d::winding_number;
use crate::topology::PolygonId;

/// Draws points uniformly by area over all polygons of a scene.
///
/// ```
/// use rand::SeedableRng;
/// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
/// let sampler = penumbra::scene::SurfaceSampler::new(&scene);
/// let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
/// let (id, p) = sampler.sample(&mut rng);
/// assert!(scene.geometry(id as usize).plane.signed_distance(p).abs() < 1e-9);
/// ```
#[derive(Clone, Debug)]
pub struct SurfaceSampler<'a> {
    scene: &'a Scene,
    cdf: Vec<f64>,
}

impl<'a> SurfaceSampler<'a> {
    /// A sampler over every polygon of `scene`.
    pub fn new(scene: &'a Scene) -> Self {
        let mut acc = 0.0;
        let cdf = scene
            .geometries()
            .iter()
            .map(|g| {
                acc += g.area;
                acc
            })
            .collect();
        SurfaceSampler { scene, cdf }
    }

    /// A polygon chosen by area and a uniform point on it.
    pub fn sample(&self, rng: &mut impl Rng) -> (PolygonId, DVec3) {
        let total = *self.cdf.last().expect("a scene has polygons");
        let pick = rng.random_range(0.0..total);
        let id = self
            .cdf
            .partition_point(|&c| c <= pick)
            .min(self.cdf.len() - 1);
        (id as PolygonId, self.point_on(id as PolygonId, rng))
    }

    /// A uniform point on polygon `id` (rejection sampling in its bounding rectangle).
    pub fn point_on(&self, id: PolygonId, rng: &mut impl Rng) -> DVec3 {
        let g = self.scene.geometry(id as usize);
        let lo = g.local.iter().fold(DVec2::INFINITY, |a, &p| a.min(p));
        let hi = g.local.iter().fold(DVec2::NEG_INFINITY, |a, &p| a.max(p));
        loop {
            let q = DVec2::new(rng.random_range(lo.x..=hi.x), rng.random_range(lo.y..=hi.y));
            if winding_number(&g.local, q) != 0 {
                return g.frame.to_world(q);
            }
        }
    }
}
