//! Generated scenes of any size, for measuring how meshing scales: a family
//! name and a size, `tables-K` (a `K x K` grid of small tables on a floor
//! against a wall: 36 K² + 2 polygons), `clutter-N` (`N` boxes of random
//! sizes and heights resting on a floor, seeded, overlapping freely:
//! 5 N + 1 polygons) and `sphere-N` (a smooth occluder: a UV sphere of about
//! `N` planar convex polygons floating over a floor, `2 s² + 1` polygons for
//! `s = max(2, round(sqrt(N / 2)))` latitude bands). All are lit by one
//! 0.4 x 0.3 m light facing down.
//!
//! ```
//! use penumbra::scene::builtin;
//! let scene = builtin::load("tables-2", 0).unwrap();
//! assert_eq!(scene.polygons().len(), 146);
//! assert_eq!(builtin::load("clutter-10", 0).unwrap().polygons().len(), 51);
//! assert_eq!(builtin::load("sphere-200", 0).unwrap().polygons().len(), 201);
//! ```

use glam::DVec3;
use rand::{RngExt, SeedableRng};

use super::family::Family;
use super::room::{ceiling_light, Source, FLOOR, WALL};
use super::shapes::{Face, Parts};
use super::view;
use crate::scene::{Light, Rgb, SceneDescription};

/// Table spacing of `tables-K` (m).
const TABLE_PITCH: f64 = 0.6;
const TABLE_WOOD: Rgb = [0.55, 0.4, 0.3];
const BOX_COLOUR: Rgb = [0.3, 0.45, 0.6];

/// The generated families of boxes and of `sphere-N`.
pub(super) const FAMILIES: [Family; 3] = [
    Family {
        prefix: "tables",
        description: "tables-K: a K x K grid of tables (top on four legs, a box on it) on a floor against a wall (36 K^2 + 2 polygons); 0.4 x 0.3 m light",
        light_positions: 1,
        build: |n, _| tables(n),
    },
    Family {
        prefix: "clutter",
        description: "clutter-N: N random boxes resting on a 4 x 4 m floor, overlapping freely (5 N + 1 polygons); 0.4 x 0.3 m light",
        light_positions: 1,
        build: |n, _| clutter(n),
    },
    Family {
        prefix: "sphere",
        description: "sphere-N: a UV sphere of radius 0.3 m, about N polygons (2 s^2 for s = max(2, round(sqrt(N/2))) bands), floating 5 cm above a 3 x 3 m floor (2 s^2 + 1 polygons); 0.4 x 0.3 m light",
        light_positions: 1,
        build: |n, _| sphere(n),
    },
];

/// The light over the middle of a floor centred at the origin.
fn light_at(height: f64) -> Light {
    let mut light = ceiling_light(Source::Normal, 0.0, 0.0);
    for v in &mut light.vertices {
        v.y = height;
    }
    light
}

/// A floor quad `[-hx, hx] x [-hz, hz]` at y = 0, facing up.
fn floor(parts: &mut Parts, hx: f64, hz: f64) {
    parts.panel(
        "floor",
        DVec3::new(-hx, 0.0, -hz),
        DVec3::new(hx, 0.0, hz),
        Face::Top,
        FLOOR,
    );
}

/// `tables-K`: tables of a 0.4 m square top 0.3 m high on four 3 cm legs,
/// each with a 10 cm box on it, every part a closed box (36 polygons a table).
fn tables(k: usize) -> SceneDescription {
    let mut parts = Parts::new();
    let half = 0.5 * TABLE_PITCH * k as f64 + 0.5;
    floor(&mut parts, half, half);
    parts.panel(
        "wall",
        DVec3::new(-half, 0.0, -half),
        DVec3::new(half, 2.0, -half),
        Face::Front,
        WALL,
    );
    for i in 0..k {
        for j in 0..k {
            let x = (i as f64 - 0.5 * (k - 1) as f64) * TABLE_PITCH;
            let z = (j as f64 - 0.5 * (k - 1) as f64) * TABLE_PITCH;
            table(&mut parts, &format!("table {i},{j}"), DVec3::new(x, 0.0, z));
        }
    }
    let size = 2.0 * half;
    SceneDescription {
        name: format!("tables-{k}"),
        polygons: parts.polygons,
        lights: vec![light_at(1.2 + 0.1 * size)],
        views: vec![
            view(
                "overview",
                [0.0, 0.8 * size + 1.0, 1.2 * half + 1.0],
                [0.0, 0.0, 0.0],
                55.0,
            ),
            view("detail", [0.6, 0.6, 1.0], [0.0, 0.1, 0.0], 55.0),
            view(
                "back",
                [0.0, 0.8 * size + 1.0, -0.9 * half],
                [0.0, 0.0, 0.0],
                55.0,
            ),
        ],
    }
}

/// One table standing on the floor at `at` (its centre).
fn table(parts: &mut Parts, name: &str, at: DVec3) {
    let (half_top, leg, height, thick) = (0.2, 0.03, 0.3, 0.03);
    let top_lo = at + DVec3::new(-half_top, height, -half_top);
    let top_hi = at + DVec3::new(half_top, height + thick, half_top);
    parts.cuboid(
        &format!("{name} top"),
        top_lo,
        top_hi,
        &Face::ALL,
        TABLE_WOOD,
    );
    for (n, (sx, sz)) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .into_iter()
        .enumerate()
    {
        let c = at + DVec3::new(sx * (half_top - leg), 0.0, sz * (half_top - leg));
        let lo = c + DVec3::new(-0.5 * leg, 0.0, -0.5 * leg);
        let hi = c + DVec3::new(0.5 * leg, height, 0.5 * leg);
        parts.cuboid(&format!("{name} leg {n}"), lo, hi, &Face::ALL, TABLE_WOOD);
    }
    let lo = at + DVec3::new(-0.05, height + thick, -0.05);
    let hi = at + DVec3::new(0.05, height + thick + 0.1, 0.05);
    parts.cuboid(&format!("{name} box"), lo, hi, &Face::ALL, BOX_COLOUR);
}

/// `clutter-N`: boxes of sides 2-20 cm and heights 2-40 cm at uniform random
/// places and angles on a 4 x 4 m floor (seeded by `N`), without bottoms:
/// they rest on the floor, touching it, and pierce one another freely.
fn clutter(n: usize) -> SceneDescription {
    let mut parts = Parts::new();
    let half = 2.0;
    floor(&mut parts, half, half);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(n as u64);
    for b in 0..n {
        let (sx, sz) = (rng.random_range(0.02..0.2), rng.random_range(0.02..0.2));
        let h = rng.random_range(0.02..0.4);
        let mut one = Parts::new();
        let lo = DVec3::new(-0.5 * sx, 0.0, -0.5 * sz);
        let hi = DVec3::new(0.5 * sx, h, 0.5 * sz);
        one.cuboid(&format!("box {b}"), lo, hi, &Face::NO_BOTTOM, BOX_COLOUR);
        let at = DVec3::new(
            rng.random_range(-half + 0.2..half - 0.2),
            0.0,
            rng.random_range(-half + 0.2..half - 0.2),
        );
        parts.place(one, rng.random_range(0.0..90.0), at);
    }
    SceneDescription {
        name: format!("clutter-{n}"),
        polygons: parts.polygons,
        lights: vec![light_at(2.0)],
        views: vec![
            view("overview", [0.0, 3.5, 4.0], [0.0, 0.0, 0.0], 55.0),
            view("detail", [0.8, 0.7, 1.2], [0.0, 0.1, 0.0], 55.0),
            view("back", [0.0, 3.5, -4.0], [0.0, 0.0, 0.0], 55.0),
        ],
    }
}

/// Radius of the sphere of `sphere-N` (m).
const SPHERE_RADIUS: f64 = 0.3;
/// Gap between the sphere's lowest point and the floor (m).
const SPHERE_GAP: f64 = 0.05;
/// Where the sphere's centre is over the floor (x, z; m): off the light's
/// axis, so no shadow edge of one side coincides with another by symmetry.
const SPHERE_AT: [f64; 2] = [0.11, 0.07];
/// Longitude of the first meridian (rad): no meridian plane is parallel to
/// an edge of the light.
const SPHERE_TWIST: f64 = 0.1;
const SPHERE_COLOUR: Rgb = [0.6, 0.5, 0.35];

/// Latitude bands `s` of `sphere-N`: `max(2, round(sqrt(N / 2)))`. The sphere
/// has `2 s` meridian slices, so `2 s²` polygons: `2 s` triangles at each pole
/// and `2 s (s - 2)` quads.
pub(super) fn sphere_bands(n: usize) -> usize {
    ((n as f64 / 2.0).sqrt().round() as usize).max(2)
}

/// `sphere-N`: a UV sphere of radius 0.3 m floating 5 cm above a 3 x 3 m
/// floor, `2 s²` polygons for `s = sphere_bands(N)`, outward facing.
///
/// Each quad spans two parallels and two meridians: an isosceles trapezoid,
/// symmetric about the plane of its middle meridian, hence planar and convex
/// (the poles are exact points, so the cap triangles have no sliver).
///
/// The sphere floats rather than rests, for robustness at every size: a
/// tessellated sphere touches a plane either at its pole vertex (a lone
/// vertex on the floor's interior, with the pole triangles tilted only about
/// 90°/s from the floor, so ever closer to grazing it as `s` grows) or,
/// truncated, along a ring of edges, which changes the shape and the polygon
/// count. Resting on the pole does mesh and verify at sizes 50 and 200, but
/// a scaling family must not depend on a contact that gets more degenerate
/// with size; with a 5 cm gap every sphere polygon stays 5 cm or more from
/// the floor. The floor still gets an umbra and a penumbra from a smooth
/// occluder, and the sphere's polygons shadow one another near the terminator.
fn sphere(n: usize) -> SceneDescription {
    let mut parts = Parts::new();
    floor(&mut parts, 1.5, 1.5);
    let s = sphere_bands(n);
    let slices = 2 * s;
    let centre = DVec3::new(SPHERE_AT[0], SPHERE_GAP + SPHERE_RADIUS, SPHERE_AT[1]);
    let point = |band: usize, slice: usize| {
        if band == 0 || band == s {
            let y = if band == 0 { 1.0 } else { -1.0 };
            return centre + DVec3::new(0.0, y * SPHERE_RADIUS, 0.0);
        }
        let theta = std::f64::consts::PI * band as f64 / s as f64;
        let phi = SPHERE_TWIST + std::f64::consts::TAU * (slice % slices) as f64 / slices as f64;
        let (st, ct) = theta.sin_cos();
        centre + SPHERE_RADIUS * DVec3::new(st * phi.cos(), ct, st * phi.sin())
    };
    for band in 0..s {
        for slice in 0..slices {
            let mut vertices = vec![point(band, slice)];
            if band != 0 {
                vertices.push(point(band, slice + 1));
            }
            vertices.push(point(band + 1, slice + 1));
            if band + 1 != s {
                vertices.push(point(band + 1, slice));
            }
            let name = format!("sphere band {band} slice {slice}");
            parts.convex(name, vertices, centre, SPHERE_COLOUR);
        }
    }
    SceneDescription {
        name: format!("sphere-{n}"),
        polygons: parts.polygons,
        lights: vec![light_at(1.5)],
        views: vec![
            view("overview", [0.0, 1.6, 2.2], [0.0, 0.2, 0.0], 55.0),
            view("detail", [0.9, 0.3, 1.0], [0.1, 0.05, 0.0], 55.0),
            view("back", [0.0, 1.6, -2.2], [0.0, 0.2, 0.0], 55.0),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::newell_normal;
    use crate::scene::{builtin, Polygon, Scene};

    use crate::scene::builtin::parse_generated as parse;

    fn build(name: &str) -> SceneDescription {
        let (family, n) = parse(name).expect("a family").expect("a valid size");
        (family.build)(n, 0)
    }

    /// Largest distance of a vertex from the plane through the vertex
    /// centroid with the Newell normal.
    fn planarity_error(p: &Polygon) -> f64 {
        let n = newell_normal(&p.vertices).normalize();
        let c = p.vertices.iter().sum::<DVec3>() / p.vertices.len() as f64;
        p.vertices
            .iter()
            .map(|v| n.dot(*v - c).abs())
            .fold(0.0, f64::max)
    }

    /// Every turn of the boundary is to the same side as the Newell normal
    /// (strictly: no collinear or reflex vertex).
    fn is_strictly_convex(p: &Polygon) -> bool {
        let n = newell_normal(&p.vertices).normalize();
        let vs = &p.vertices;
        (0..vs.len()).all(|i| {
            let (a, b, c) = (vs[i], vs[(i + 1) % vs.len()], vs[(i + 2) % vs.len()]);
            n.dot((b - a).cross(c - b)) > 1e-12 * (b - a).length() * (c - b).length()
        })
    }

    #[test]
    fn polygon_counts_are_as_documented() {
        for k in [1, 2, 3, 5] {
            assert_eq!(build(&format!("tables-{k}")).polygons.len(), 36 * k * k + 2);
        }
        for n in [1, 10, 77] {
            assert_eq!(build(&format!("clutter-{n}")).polygons.len(), 5 * n + 1);
        }
        for (n, s) in [(1, 2), (8, 2), (18, 3), (200, 10), (800, 20), (3200, 40)] {
            assert_eq!(sphere_bands(n), s, "sphere-{n}");
            assert_eq!(build(&format!("sphere-{n}")).polygons.len(), 2 * s * s + 1);
        }
    }

    #[test]
    fn every_polygon_is_planar_and_convex() {
        for name in [
            "tables-2",
            "clutter-40",
            "sphere-1",
            "sphere-200",
            "sphere-3200",
        ] {
            for p in build(name).polygons {
                let label = p.name.clone().unwrap_or_default();
                assert!(planarity_error(&p) < 1e-14, "{name} {label}: not planar");
                assert!(is_strictly_convex(&p), "{name} {label}: not convex");
            }
        }
    }

    #[test]
    fn sphere_polygons_face_outward_and_lie_on_the_sphere() {
        let d = build("sphere-800");
        let centre = DVec3::new(SPHERE_AT[0], SPHERE_GAP + SPHERE_RADIUS, SPHERE_AT[1]);
        for p in &d.polygons[1..] {
            let n = newell_normal(&p.vertices);
            let c = p.vertices.iter().sum::<DVec3>() / p.vertices.len() as f64;
            assert!(n.dot(c - centre) > 0.0, "{:?} faces inward", p.name);
            for v in &p.vertices {
                assert!((v.distance(centre) - SPHERE_RADIUS).abs() < 1e-12);
            }
        }
        let lowest = d.polygons[1..]
            .iter()
            .flat_map(|p| p.vertices.iter().map(|v| v.y))
            .fold(f64::INFINITY, f64::min);
        assert!((lowest - SPHERE_GAP).abs() < 1e-12, "{lowest}");
        let highest = d
            .polygons
            .iter()
            .flat_map(|p| p.vertices.iter().map(|v| v.y));
        assert!(highest.fold(0.0, f64::max) < d.lights[0].vertices[0].y);
    }

    #[test]
    fn generated_scenes_load_and_validate() {
        for name in ["tables-1", "clutter-20", "sphere-200", "sphere-2"] {
            let scene = builtin::load(name, 0).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(scene.name(), name);
            // Validation keeps every polygon (none is degenerate or merged away).
            assert_eq!(scene.polygons().len(), build(name).polygons.len());
            assert!(Scene::build(build(name), name).is_ok());
        }
        let scene = builtin::load("sphere-200", 0).unwrap();
        // A closed sphere of s = 10 bands (welded: Euler's V - E + F = 2 gives
        // 4 s² - 2 s edges) and the floor's 4.
        assert_eq!(scene.topology().edge_count(), 4 * 100 - 2 * 10 + 4);
    }

    #[test]
    fn bad_sizes_are_errors() {
        for name in ["sphere-0", "sphere-x", "tables-60001"] {
            let err = parse(name).expect("a family").unwrap_err();
            assert!(err.contains("must be a whole number"), "{name}: {err}");
        }
        assert!(parse("spheres-3").is_none());
    }
}
