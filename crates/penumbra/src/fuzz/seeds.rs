//! Seed scenes: small scenes (fewer than 50 polygons) covering the
//! configurations the mesh must handle, and the shapes they are built from.
//!
//! The random scenes are the ones the integration tests use (a floor, random
//! boxes standing or floating, random tilted quads, a random convex light):
//! the tests' helpers call [`random_description`], [`boxed`] and
//! [`random_light`] from here.

use glam::DVec3;
use rand::{Rng, RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::scene::{Light, Polygon, SceneDescription};

/// An axis-aligned quad at height `z` (z up), counter-clockwise seen from above.
pub fn quad(x0: f64, x1: f64, y0: f64, y1: f64, z: f64) -> Polygon {
    Polygon::new(vec![
        DVec3::new(x0, y0, z),
        DVec3::new(x1, y0, z),
        DVec3::new(x1, y1, z),
        DVec3::new(x0, y1, z),
    ])
}

/// A horizontal quad `[x0, x1] x [z0, z1]` at height `y` (y up).
fn floor_quad(x0: f64, x1: f64, z0: f64, z1: f64, y: f64) -> Polygon {
    Polygon::new(vec![
        DVec3::new(x0, y, z0),
        DVec3::new(x0, y, z1),
        DVec3::new(x1, y, z1),
        DVec3::new(x1, y, z0),
    ])
}

/// Faces of an axis-aligned box (y up), outward, without the bottom when it
/// rests on `y = 0`.
pub fn boxed(lo: DVec3, hi: DVec3) -> Vec<Polygon> {
    let c = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    let mut faces = vec![
        vec![
            c(lo.x, hi.y, lo.z),
            c(lo.x, hi.y, hi.z),
            c(hi.x, hi.y, hi.z),
            c(hi.x, hi.y, lo.z),
        ], // top
        vec![
            c(lo.x, lo.y, hi.z),
            c(hi.x, lo.y, hi.z),
            c(hi.x, hi.y, hi.z),
            c(lo.x, hi.y, hi.z),
        ], // +z
        vec![
            c(hi.x, lo.y, lo.z),
            c(lo.x, lo.y, lo.z),
            c(lo.x, hi.y, lo.z),
            c(hi.x, hi.y, lo.z),
        ], // -z
        vec![
            c(hi.x, lo.y, hi.z),
            c(hi.x, lo.y, lo.z),
            c(hi.x, hi.y, lo.z),
            c(hi.x, hi.y, hi.z),
        ], // +x
        vec![
            c(lo.x, lo.y, lo.z),
            c(lo.x, lo.y, hi.z),
            c(lo.x, hi.y, hi.z),
            c(lo.x, hi.y, lo.z),
        ], // -x
    ];
    if lo.y > 0.0 {
        faces.push(vec![
            c(lo.x, lo.y, lo.z),
            c(hi.x, lo.y, lo.z),
            c(hi.x, lo.y, hi.z),
            c(lo.x, lo.y, hi.z),
        ]);
    }
    faces.into_iter().map(Polygon::new).collect()
}

/// A random unit vector (rejection sampling in the unit ball).
pub fn random_unit(r: &mut impl Rng) -> DVec3 {
    loop {
        let v = DVec3::new(
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
        );
        if v.length_squared() > 0.01 && v.length_squared() <= 1.0 {
            return v.normalize();
        }
    }
}

/// A convex light of 3 to 6 vertices at height ~3 (y up), facing roughly down.
pub fn random_light(r: &mut impl Rng) -> Light {
    let n = r.random_range(3..7);
    let mut angles: Vec<f64> = (0..n)
        .map(|_| r.random_range(0.0..std::f64::consts::TAU))
        .collect();
    angles.sort_by(|a, b| a.total_cmp(b));
    let radius = r.random_range(0.3..1.0);
    let stretch = r.random_range(0.3..1.0);
    let tilt = DVec3::new(r.random_range(-0.3..0.3), -1.0, r.random_range(-0.3..0.3)).normalize();
    let centre = DVec3::new(r.random_range(-1.0..1.0), 3.0, r.random_range(-1.0..1.0));
    let u = tilt.any_orthonormal_vector();
    let v = tilt.cross(u);
    // Counter-clockwise about `tilt` (the emission direction).
    let vertices = angles
        .iter()
        .map(|&a| centre + (u * a.cos() * stretch + v * a.sin()) * radius)
        .collect();
    Light::new(vertices, r.random_range(0.5..2.0))
}

/// The random scene of `seed` (y up): a floor, 1 to 4 random boxes (some on
/// the floor, some floating), 0 to 3 random tilted quads, a random convex light.
pub fn random_description(seed: u64) -> SceneDescription {
    let mut r = Pcg64::seed_from_u64(seed);
    let mut polygons = vec![Polygon::new(vec![
        DVec3::new(-4.0, 0.0, -4.0),
        DVec3::new(-4.0, 0.0, 4.0),
        DVec3::new(4.0, 0.0, 4.0),
        DVec3::new(4.0, 0.0, -4.0),
    ])];
    for _ in 0..r.random_range(1..5) {
        let size = DVec3::new(
            r.random_range(0.2..1.2),
            r.random_range(0.2..1.0),
            r.random_range(0.2..1.2),
        );
        let base = DVec3::new(r.random_range(-2.0..2.0), 0.0, r.random_range(-2.0..2.0));
        let lift = if r.random_bool(0.5) {
            0.0
        } else {
            r.random_range(0.1..1.0)
        };
        let lo = base + DVec3::new(0.0, lift, 0.0);
        polygons.extend(boxed(lo, lo + size));
    }
    for _ in 0..r.random_range(0..4) {
        let centre = DVec3::new(
            r.random_range(-2.0..2.0),
            r.random_range(0.3..2.0),
            r.random_range(-2.0..2.0),
        );
        let u = random_unit(&mut r) * r.random_range(0.2..0.8);
        let v = u.cross(random_unit(&mut r)).normalize() * r.random_range(0.2..0.8);
        polygons.push(Polygon::new(vec![
            centre - u - v,
            centre + u - v,
            centre + u + v,
            centre - u + v,
        ]));
    }
    let light = random_light(&mut r);
    SceneDescription {
        name: format!("random-{seed}"),
        polygons,
        lights: vec![light],
        views: vec![],
    }
}

/// A regular `n`-gon light of circumradius `radius` centred at `centre`,
/// emitting along `dir` (counter-clockwise about it).
fn light_ngon(centre: DVec3, radius: f64, dir: DVec3, n: usize) -> Light {
    let dir = dir.normalize();
    let u = dir.any_orthonormal_vector();
    let v = dir.cross(u);
    let vertices = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * (k as f64 + 0.5) / n as f64;
            centre + (u * a.cos() + v * a.sin()) * radius
        })
        .collect();
    Light::new(vertices, 1.0)
}

/// A square light of side 1 at height `h` (y up) above `(x, z)`, facing down.
fn ceiling_light(x: f64, h: f64, z: f64) -> Light {
    let s = 0.5;
    Light::new(
        vec![
            DVec3::new(x - s, h, z - s),
            DVec3::new(x + s, h, z - s),
            DVec3::new(x + s, h, z + s),
            DVec3::new(x - s, h, z + s),
        ],
        1.0,
    )
}

/// A thin horizontal bar at height `h` (y up), of half-length 1.5 and
/// half-width 0.05, turned by `angle` about the vertical.
fn bar(h: f64, angle: f64) -> Polygon {
    let (c, s) = (angle.cos(), angle.sin());
    let p = |u: f64, v: f64| DVec3::new(u * c - v * s, h, u * s + v * c);
    Polygon::new(vec![
        p(-1.5, -0.05),
        p(-1.5, 0.05),
        p(1.5, 0.05),
        p(1.5, -0.05),
    ])
}

/// Names of the fixed seed scenes, in the order of [`seed_scene`].
pub const SEED_NAMES: [&str; 7] = [
    "plate",
    "box-on-floor",
    "crossed-bars",
    "wall-through-light-plane",
    "box-on-table",
    "blade-through-light",
    "triangle-light",
];

/// The polygons (besides the floor) and the light of a fixed seed scene.
type SeedContent = (Vec<Polygon>, Light);

/// The builders of the fixed seed scenes, in the order of [`SEED_NAMES`].
const SEED_BUILDERS: [fn() -> SeedContent; 7] = [
    plate,
    box_on_floor,
    crossed_bars,
    wall_through_light_plane,
    box_on_table,
    blade_through_light,
    triangle_light,
];

/// Fixed seed scene `k` (see [`SEED_NAMES`]; `k` is taken modulo their number).
/// All are y up with a floor at `y = 0`.
pub fn seed_scene(k: usize) -> SceneDescription {
    let k = k % SEED_NAMES.len();
    let (polygons, light) = SEED_BUILDERS[k]();
    let floor = floor_quad(-3.0, 3.0, -3.0, 3.0, 0.0);
    SceneDescription {
        name: SEED_NAMES[k].into(),
        polygons: std::iter::once(floor).chain(polygons).collect(),
        lights: vec![light],
        views: vec![],
    }
}

/// A square plate over the floor under a square light.
fn plate() -> SeedContent {
    let plate = floor_quad(-0.4, 0.4, -0.4, 0.4, 1.0);
    (vec![plate], ceiling_light(0.0, 2.0, 0.0))
}

/// A box standing on the floor (no bottom face): D0 contact edges.
fn box_on_floor() -> SeedContent {
    let p = boxed(DVec3::new(0.2, 0.0, -0.3), DVec3::new(0.8, 0.5, 0.3));
    (p, ceiling_light(-0.2, 2.0, 0.1))
}

/// Two bars at different heights crossing at an angle: EEE events.
fn crossed_bars() -> SeedContent {
    let bars = vec![bar(1.0, 0.3), bar(1.4, 0.3 + 1.4)];
    (bars, ceiling_light(0.0, 2.0, 0.0))
}

/// A wall rising through the light's plane, and a plate.
fn wall_through_light_plane() -> SeedContent {
    let wall = Polygon::new(vec![
        DVec3::new(2.0, 0.0, -2.0),
        DVec3::new(2.0, 3.0, -2.0),
        DVec3::new(2.0, 3.0, 2.0),
        DVec3::new(2.0, 0.0, 2.0),
    ]);
    let plate = floor_quad(0.5, 1.0, -0.5, 0.5, 1.0);
    (vec![wall, plate], ceiling_light(0.0, 2.0, 0.0))
}

/// A table (slab on four legs) with a box standing on it.
fn box_on_table() -> SeedContent {
    let mut p = boxed(DVec3::new(-0.8, 0.7, -0.5), DVec3::new(0.8, 0.75, 0.5));
    for (x, z) in [(-0.75, -0.45), (0.7, -0.45), (-0.75, 0.4), (0.7, 0.4)] {
        p.extend(boxed(
            DVec3::new(x, 0.0, z),
            DVec3::new(x + 0.05, 0.7, z + 0.05),
        ));
    }
    p.extend(boxed(
        DVec3::new(-0.2, 0.75, -0.1),
        DVec3::new(0.1, 0.95, 0.2),
    ));
    (p, ceiling_light(0.3, 2.2, 0.2))
}

/// A blade passing through the light, above a plate.
fn blade_through_light() -> SeedContent {
    let blade = Polygon::new(vec![
        DVec3::new(-0.1, 0.8, -0.6),
        DVec3::new(-0.1, 1.3, -0.6),
        DVec3::new(0.1, 1.3, 0.6),
        DVec3::new(0.1, 0.8, 0.6),
    ]);
    let plate = Polygon::new(vec![
        DVec3::new(-0.3, 0.5, -0.25),
        DVec3::new(-0.3, 0.5, 0.25),
        DVec3::new(0.3, 0.5, 0.3),
        DVec3::new(0.35, 0.5, -0.3),
    ]);
    (vec![blade, plate], ceiling_light(0.0, 1.0, 0.0))
}

/// A tilted triangle light over a tilted plate and a box.
fn triangle_light() -> SeedContent {
    let mut p = vec![Polygon::new(vec![
        DVec3::new(-0.5, 0.9, -0.3),
        DVec3::new(-0.4, 1.1, 0.4),
        DVec3::new(0.3, 1.2, 0.35),
        DVec3::new(0.2, 1.0, -0.35),
    ])];
    p.extend(boxed(
        DVec3::new(-1.0, 0.0, 0.5),
        DVec3::new(-0.6, 0.3, 0.9),
    ));
    let light = light_ngon(
        DVec3::new(0.1, 2.0, 0.1),
        0.5,
        DVec3::new(0.2, -1.0, 0.1),
        3,
    );
    (p, light)
}

/// Every seed scene: the fixed ones, then random ones of seeds `0..random`.
pub fn seed_scenes(random: u64) -> Vec<SceneDescription> {
    let mut out: Vec<SceneDescription> = (0..SEED_NAMES.len()).map(seed_scene).collect();
    out.extend((0..random).map(random_description));
    out
}
