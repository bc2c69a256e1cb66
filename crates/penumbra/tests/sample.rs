//! The area-based surface sampler: uniform over non-convex polygons, by area
//! across polygons, and constant time per sample on thin triangles.

mod common;

use common::{quad, square_light};
use glam::{DVec2, DVec3};
use penumbra::geometry::polygon2d::winding_number;
use penumbra::scene::{Polygon, Scene, SceneDescription, SurfaceSampler};

fn scene(polygons: Vec<Polygon>) -> Scene {
    Scene::build(
        SceneDescription {
            name: "sampler".into(),
            polygons,
            lights: vec![square_light(1.0, 3.0)],
            views: vec![],
        },
        "sampler",
    )
    .unwrap()
}

/// The L of the squares [0,2]x[0,1] and [0,1]x[1,2] (area 3) on z = 0.
fn l_shape() -> Polygon {
    let v = |x: f64, y: f64| DVec3::new(x, y, 0.0);
    Polygon::new(vec![
        v(0.0, 0.0),
        v(2.0, 0.0),
        v(2.0, 1.0),
        v(1.0, 1.0),
        v(1.0, 2.0),
        v(0.0, 2.0),
    ])
}

#[test]
fn l_shape_is_uniform_and_polygons_are_picked_by_area() {
    // The L (area 3) and a unit square away from it (area 1).
    let s = scene(vec![l_shape(), quad(4.0, 5.0, 0.0, 1.0, 0.0)]);
    let sampler = SurfaceSampler::new(&s).unwrap();
    let mut r = common::rng(7);
    let n = 130_000;
    // Cells of 0.5 x 0.5 over [0,2]^2 (12 of the 16 lie in the L) plus the square.
    let mut counts = [0usize; 17];
    let mut sum = DVec2::ZERO;
    let mut on_l = 0usize;
    for _ in 0..n {
        let (id, p) = sampler.sample(&mut r);
        assert!(p.z.abs() < 1e-12, "point {p} off the plane z = 0");
        if id == 0 {
            assert!(
                p.x >= 0.0 && p.y >= 0.0 && p.x <= 2.0 && p.y <= 2.0 && (p.x <= 1.0 || p.y <= 1.0),
                "point {p} outside the L"
            );
            let (cx, cy) = (
                (p.x / 0.5).floor().min(3.0) as usize,
                (p.y / 0.5).floor().min(3.0) as usize,
            );
            counts[cy * 4 + cx] += 1;
            sum += p.truncate();
            on_l += 1;
        } else {
            assert!(
                (4.0..=5.0).contains(&p.x) && (0.0..=1.0).contains(&p.y),
                "point {p} outside the square"
            );
            counts[16] += 1;
        }
    }
    // Cells of the L's missing square get nothing.
    for (cy, cx) in [(2, 2), (2, 3), (3, 2), (3, 3)] {
        assert_eq!(counts[cy * 4 + cx], 0);
    }
    // Chi-square over the 13 cells of equal area 0.25 (the square counts as 4 cells).
    let cell = n as f64 / 16.0;
    let mut chi2 = 0.0;
    for (k, &c) in counts.iter().enumerate() {
        let expected = match k {
            16 => 4.0 * cell,
            k if (k / 4 >= 2 && k % 4 >= 2) => continue,
            _ => cell,
        };
        chi2 += (c as f64 - expected).powi(2) / expected;
    }
    // 12 degrees of freedom: the 0.999 quantile is 32.9.
    assert!(chi2 < 32.9, "chi-square {chi2} over 12 degrees of freedom");
    // The mean point of the L is its area centroid (5/6, 5/6); the standard
    // error of the mean is about 0.55 / sqrt(n_L) = 0.0018.
    let mean = sum / on_l as f64;
    assert!(
        (mean - DVec2::splat(5.0 / 6.0)).abs().max_element() < 0.008,
        "mean {mean}"
    );
    assert!(
        (on_l as f64 / n as f64 - 0.75).abs() < 0.006,
        "share on the L {}",
        on_l as f64 / n as f64
    );
}

#[test]
fn point_on_stays_on_its_polygon() {
    let s = scene(vec![l_shape(), quad(4.0, 5.0, 0.0, 1.0, 0.0)]);
    let sampler = SurfaceSampler::new(&s).unwrap();
    let mut r = common::rng(8);
    let g = s.geometry(0);
    for _ in 0..5000 {
        let p = sampler.point_on(0, &mut r);
        assert_ne!(winding_number(&g.local, g.frame.to_local(p)), 0, "{p}");
        let q = sampler.point_on(1, &mut r);
        assert!((4.0..=5.0).contains(&q.x), "{q}");
    }
}

#[test]
fn thin_triangle_samples_without_rejection() {
    let v = |x: f64, y: f64| DVec3::new(x, y, 0.5);
    let thin = Polygon::new(vec![v(-3.0, -3.0), v(3.0, 3.0), v(3.0, 3.0000001)]);
    let s = scene(vec![thin]);
    let sampler = SurfaceSampler::new(&s).unwrap();
    let mut r = common::rng(9);
    let points: Vec<DVec3> = (0..10_000).map(|_| sampler.sample(&mut r).1).collect();
    assert_eq!(points.len(), 10_000);
    let g = s.geometry(0);
    let tol = s.tolerance().point_on_polygon;
    for p in &points {
        assert!((p.z - 0.5).abs() < 1e-12, "{p}");
        let l = g.frame.to_local(*p);
        let inside = winding_number(&g.local, l) != 0
            || penumbra::geometry::polygon2d::distance_to_boundary(&g.local, l) <= tol;
        assert!(inside, "{p} is not on the thin triangle");
    }
    // Spread along the whole triangle, not stuck at one end.
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.x), b.max(p.x))
        });
    assert!(lo < -2.0 && hi > 2.9, "x range {lo}..{hi}");
}
