//! Uniform random points on the scene's surfaces.
//!
//! Every polygon is triangulated once (ear clipping, `earcut`; polygons are
//! simple, possibly non-convex), and one cumulative table of triangle areas over
//! all polygons picks a triangle with probability proportional to its area. A
//! uniform point in the triangle follows from two uniform numbers by the
//! parallelogram reflection (Turk, "Generating random points in triangles",
//! Graphics Gems I, 1990). A sample costs one binary search: no rejection loop.

use glam::{DVec2, DVec3};
use rand::{Rng, RngExt};

use super::{Scene, SceneError};
use crate::geometry::polygon2d;
use crate::geometry::tolerance::SAMPLER_COVERAGE;
use crate::topology::PolygonId;

/// One triangle of a polygon, in the polygon's frame coordinates.
#[derive(Clone, Copy, Debug)]
struct Triangle {
    polygon: PolygonId,
    a: DVec2,
    b: DVec2,
    c: DVec2,
}

/// Draws points uniformly by area over all polygons of a scene (points in the
/// scene's local frame, like every scene geometry).
///
/// ```
/// use rand::SeedableRng;
/// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
/// let sampler = penumbra::scene::SurfaceSampler::new(&scene).unwrap();
/// let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
/// let (id, p) = sampler.sample(&mut rng);
/// assert!(scene.geometry(id as usize).plane.signed_distance(p).abs() < 1e-9);
/// ```
#[derive(Clone, Debug)]
pub struct SurfaceSampler<'a> {
    scene: &'a Scene,
    triangles: Vec<Triangle>,
    /// `cdf[k]`: total area of triangles `0..=k`.
    cdf: Vec<f64>,
    /// Per polygon, the range of its triangles in `triangles`.
    ranges: Vec<std::ops::Range<usize>>,
}

/// The triangles of a simple polygon given by its frame coordinates.
fn triangulate(points: &[DVec2]) -> Vec<[DVec2; 3]> {
    let mut indices: Vec<u32> = Vec::new();
    earcut::Earcut::new().earcut(points.iter().map(|p| [p.x, p.y]), &[], &mut indices);
    indices
        .chunks_exact(3)
        .map(|t| [0, 1, 2].map(|k| points[t[k] as usize]))
        .collect()
}

impl<'a> SurfaceSampler<'a> {
    /// A sampler over every polygon of `scene`.
    ///
    /// Fails (naming the polygon) if a polygon's triangulation does not cover its
    /// area, or (naming the scene) if the total area is not positive and finite.
    pub fn new(scene: &'a Scene) -> Result<Self, SceneError> {
        let mut triangles = Vec::new();
        let mut cdf = Vec::new();
        let mut ranges = Vec::with_capacity(scene.polygons().len());
        let mut total = 0.0;
        for (i, g) in scene.geometries().iter().enumerate() {
            let start = triangles.len();
            let mut covered = 0.0;
            for [a, b, c] in triangulate(&g.local) {
                let area = 0.5 * polygon2d::orient(a, b, c).abs();
                if area > 0.0 {
                    covered += area;
                    total += area;
                    triangles.push(Triangle {
                        polygon: i as PolygonId,
                        a,
                        b,
                        c,
                    });
                    cdf.push(total);
                }
            }
            if triangles.len() == start || !((covered - g.area).abs() <= SAMPLER_COVERAGE * g.area)
            {
                return Err(SceneError::Polygon {
                    origin: scene.name().to_string(),
                    polygon: scene.polygon_label(i),
                    problem: format!(
                        "cannot be sampled: its triangulation covers an area of {covered:.6e}, not its area {:.6e}",
                        g.area
                    ),
                });
            }
            ranges.push(start..triangles.len());
        }
        if !(total > 0.0 && total.is_finite()) {
            return Err(SceneError::invalid(
                scene.name(),
                format!("cannot sample the surfaces: their total area is {total:e}, not positive and finite"),
            ));
        }
        Ok(SurfaceSampler {
            scene,
            triangles,
            cdf,
            ranges,
        })
    }

    /// Total area of the triangles of `range`, from the cumulative table.
    fn area_of(&self, range: &std::ops::Range<usize>) -> (f64, f64) {
        let before = if range.start == 0 {
            0.0
        } else {
            self.cdf[range.start - 1]
        };
        (before, self.cdf[range.end - 1])
    }

    /// The triangle of `range` whose cumulative interval holds a uniform pick.
    fn pick(&self, range: std::ops::Range<usize>, rng: &mut impl Rng) -> &Triangle {
        let (lo, hi) = self.area_of(&range);
        let x = lo + rng.random::<f64>() * (hi - lo);
        let k = range.start + self.cdf[range.clone()].partition_point(|&c| c <= x);
        &self.triangles[k.min(range.end - 1)]
    }

    /// A uniform point of a triangle, mapped to the scene.
    fn point_in(&self, t: &Triangle, rng: &mut impl Rng) -> DVec3 {
        let (mut u, mut v) = (rng.random::<f64>(), rng.random::<f64>());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        let q = t.a + (t.b - t.a) * u + (t.c - t.a) * v;
        self.scene.geometry(t.polygon as usize).frame.to_world(q)
    }

    /// A polygon chosen by area and a uniform point on it.
    pub fn sample(&self, rng: &mut impl Rng) -> (PolygonId, DVec3) {
        let t = self.pick(0..self.triangles.len(), rng);
        (t.polygon, self.point_in(t, rng))
    }

    /// A uniform point on polygon `id`.
    pub fn point_on(&self, id: PolygonId, rng: &mut impl Rng) -> DVec3 {
        let t = self.pick(self.ranges[id as usize].clone(), rng);
        self.point_in(t, rng)
    }
}
