//! Closed-form checks of exact irradiance (`docs/ARCHITECTURE.md`, *Irradiance and
//! gradient*).

mod common;

use common::{quad, square_light};
use glam::DVec3;
use penumbra::backprojection::{FaceClass, Label};
use penumbra::irradiance::{self, Query};
use penumbra::scene::{Light, Polygon, Scene, SceneDescription};

fn scene(polygons: Vec<Polygon>, light: Light) -> Scene {
    let desc = SceneDescription {
        name: "test".into(),
        polygons,
        lights: vec![light],
        views: vec![],
    };
    Scene::build(desc, "test").unwrap()
}

fn floor() -> Polygon {
    quad(-5.0, 5.0, -5.0, 5.0, 0.0)
}

/// Independent oracle: Gauss-Legendre quadrature (tensor product, 48 x 48 points
/// per cell of a 4 x 4 split) of `L cos cos / r^2` over the axis-aligned
/// rectangle light `[x0, x1] x [y0, y1]` at height `h`, facing down.
fn quadrature(p: DVec3, n: DVec3, x0: f64, x1: f64, y0: f64, y1: f64, h: f64) -> f64 {
    // Nodes and weights by Newton iteration on Legendre polynomials.
    let m = 48;
    let mut nodes = vec![0.0; m];
    let mut weights = vec![0.0; m];
    for i in 0..m {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (m as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=m {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let dp = m as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                let w = 2.0 / ((1.0 - x * x) * dp * dp);
                nodes[i] = x;
                weights[i] = w;
                break;
            }
        }
    }
    let cells = 4;
    let mut sum = 0.0;
    for cx in 0..cells {
        for cy in 0..cells {
            let (ax, bx) = (
                x0 + (x1 - x0) * cx as f64 / cells as f64,
                x0 + (x1 - x0) * (cx + 1) as f64 / cells as f64,
            );
            let (ay, by) = (
                y0 + (y1 - y0) * cy as f64 / cells as f64,
                y0 + (y1 - y0) * (cy + 1) as f64 / cells as f64,
            );
            for i in 0..m {
                for j in 0..m {
                    let x = 0.5 * (ax + bx) + 0.5 * (bx - ax) * nodes[i];
                    let y = 0.5 * (ay + by) + 0.5 * (by - ay) * nodes[j];
                    let d = DVec3::new(x, y, h) - p;
                    let r2 = d.length_squared();
                    let cos_p = (n.dot(d) / r2.sqrt()).max(0.0);
                    let cos_l = (d.z / r2.sqrt()).max(0.0);
                    sum +=
                        weights[i] * weights[j] * 0.25 * (bx - ax) * (by - ay) * cos_p * cos_l / r2;
                }
            }
        }
    }
    sum
}

#[test]
fn unit_square_light_at_height_one() {
    let s = scene(vec![floor()], square_light(1.0, 1.0));
    let q = Query::on_scene(&s, DVec3::ZERO).unwrap();
    let e = irradiance::at_point(&s, &q);
    assert!(
        (e.irradiance - 0.7522747).abs() < 1e-6,
        "E = {}",
        e.irradiance
    );
    assert!((e.irradiance / std::f64::consts::PI - 0.2394565).abs() < 1e-6);
    assert_eq!(e.instance.class, FaceClass::Light);
    // By symmetry the gradient vanishes in the plane.
    assert!(
        e.gradient.x.abs() < 1e-12 && e.gradient.y.abs() < 1e-12,
        "{:?}",
        e.gradient
    );
    // And agrees with the quadrature oracle.
    let oracle = quadrature(DVec3::ZERO, DVec3::Z, -0.5, 0.5, -0.5, 0.5, 1.0);
    assert!((oracle - 0.7522747).abs() < 1e-7, "oracle {oracle}");
}

#[test]
fn off_centre_points_match_quadrature() {
    let s = scene(vec![floor()], square_light(1.0, 1.0));
    for p in [
        DVec3::new(0.3, -0.2, 0.0),
        DVec3::new(1.7, 0.9, 0.0),
        DVec3::new(-3.0, 2.0, 0.0),
    ] {
        let e = irradiance::value_at_point(&s, &Query::on_scene(&s, p).unwrap());
        let oracle = quadrature(p, DVec3::Z, -0.5, 0.5, -0.5, 0.5, 1.0);
        assert!(
            (e - oracle).abs() < 1e-9 * oracle.max(1e-3),
            "at {p}: {e} vs {oracle}"
        );
    }
}

#[test]
fn symmetric_half_occluder_gives_exactly_half() {
    // A plate at height 0.5 covering x > 0: seen from the origin its edge
    // projects onto the light's centre line x = 0.
    let plate = quad(0.0, 3.0, -3.0, 3.0, 0.5);
    let s = scene(vec![floor(), plate], square_light(1.0, 1.0));
    let q = Query::on_scene(&s, DVec3::ZERO).unwrap();
    let e = irradiance::at_point(&s, &q);
    let full = 0.7522747;
    assert!(
        (e.irradiance - 0.5 * full).abs() < 1e-6,
        "E = {}",
        e.irradiance
    );
    assert_eq!(e.instance.class, FaceClass::Penumbra);
    let labels = &e.instance.loops[0].labels;
    assert_eq!(e.instance.loops.len(), 1);
    assert_eq!(
        labels.len(),
        4,
        "two source vertices and two SE crossings: {labels:?}"
    );
    assert_eq!(
        labels.iter().filter(|l| matches!(l, Label::SE(..))).count(),
        2
    );
    // Moving towards the lit side increases irradiance.
    assert!(e.gradient.x < 0.0);
}

#[test]
fn receiver_tilted_away_sees_part_of_the_light() {
    let s = scene(vec![floor()], square_light(1.0, 1.0));
    for angle_deg in [30.0f64, 60.0, 90.0, 120.0] {
        let a = angle_deg.to_radians();
        let n = DVec3::new(a.sin(), 0.0, a.cos());
        let q = Query::new(DVec3::ZERO, n, None).unwrap();
        let e = irradiance::at_point(&s, &q).irradiance;
        // The quadrature clamps cos(theta_p) at zero: it integrates over the part above the horizon.
        let oracle = quadrature(DVec3::ZERO, n, -0.5, 0.5, -0.5, 0.5, 1.0);
        // Clamping makes the integrand non-smooth, so the oracle is less accurate there.
        let tol = if angle_deg > 45.0 { 2e-4 } else { 1e-9 };
        assert!(
            (e - oracle).abs() < tol * oracle.max(1e-3),
            "{angle_deg} deg: {e} vs {oracle}"
        );
    }
    // Tilted 90 degrees: the horizon halves the light; exactly the x > 0 half remains.
    let q = Query::new(DVec3::ZERO, DVec3::X, None).unwrap();
    let e = irradiance::at_point(&s, &q).irradiance;
    let half = quadrature(DVec3::ZERO, DVec3::X, 0.0, 0.5, -0.5, 0.5, 1.0);
    assert!((e - half).abs() < 1e-9, "{e} vs {half}");
}

#[test]
fn light_behind_the_receiver_gives_zero() {
    let s = scene(vec![floor()], square_light(1.0, 1.0));
    // The receiver faces down: the light is entirely below its horizon.
    let q = Query::new(DVec3::ZERO, -DVec3::Z, None).unwrap();
    assert_eq!(irradiance::at_point(&s, &q).irradiance, 0.0);
    // The point is behind the one-sided light (above it).
    let q = Query::new(DVec3::new(0.0, 0.0, 2.0), DVec3::Z, None).unwrap();
    assert_eq!(irradiance::at_point(&s, &q).irradiance, 0.0);
    let q = Query::new(DVec3::new(0.0, 0.0, 2.0), -DVec3::Z, None).unwrap();
    assert_eq!(irradiance::at_point(&s, &q).irradiance, 0.0);
    // A light facing up lights nothing below it.
    let mut up = square_light(1.0, 1.0);
    up.vertices.reverse();
    let s = scene(vec![floor()], up);
    let q = Query::on_scene(&s, DVec3::ZERO).unwrap();
    assert_eq!(irradiance::at_point(&s, &q).irradiance, 0.0);
}

#[test]
fn full_occluder_gives_umbra_and_hole_subtracts() {
    let big = quad(-2.0, 2.0, -2.0, 2.0, 0.5);
    let s = scene(vec![floor(), big], square_light(1.0, 1.0));
    let e = irradiance::at_point(&s, &Query::on_scene(&s, DVec3::ZERO).unwrap());
    assert_eq!(e.instance.class, FaceClass::Umbra);
    assert_eq!(e.irradiance, 0.0);
    // A small plate whose shadow on the light is strictly inside it: a hole.
    let small = quad(-0.1, 0.1, -0.1, 0.1, 0.5);
    let s = scene(vec![floor(), small], square_light(1.0, 1.0));
    let e = irradiance::at_point(&s, &Query::on_scene(&s, DVec3::ZERO).unwrap());
    assert_eq!(e.instance.loops.len(), 2, "outer loop and hole");
    // The hole is the square [-0.2, 0.2]^2 on the light: light minus hole.
    let outer = quadrature(DVec3::ZERO, DVec3::Z, -0.5, 0.5, -0.5, 0.5, 1.0);
    let hole = quadrature(DVec3::ZERO, DVec3::Z, -0.2, 0.2, -0.2, 0.2, 1.0);
    assert!(
        (e.irradiance - (outer - hole)).abs() < 1e-9,
        "{} vs {}",
        e.irradiance,
        outer - hole
    );
}
