//! Generated scenes of any size, for measuring how meshing scales: a family
//! name and a size, `tables-K` (a `K x K` grid of small tables on a floor
//! against a wall: 36 K² + 2 polygons) and `clutter-N` (`N` boxes of random
//! sizes and heights resting on a floor, seeded, overlapping freely:
//! 5 N + 1 polygons). Both are lit by one 0.4 x 0.3 m light facing down.
//!
//! ```
//! use penumbra::scene::builtin;
//! let scene = builtin::load("tables-2", 0).unwrap();
//! assert_eq!(scene.polygons().len(), 146);
//! assert_eq!(builtin::load("clutter-10", 0).unwrap().polygons().len(), 51);
//! ```

use glam::DVec3;
use rand::{RngExt, SeedableRng};

use super::room::{ceiling_light, Source, FLOOR, WALL};
use super::shapes::{Face, Parts};
use super::view;
use crate::scene::{Light, Rgb, SceneDescription};

/// Largest size a generated family accepts (`tables-60` has 129,602 polygons).
pub const MAX_SIZE: usize = 60_000;

/// Table spacing of `tables-K` (m).
const TABLE_PITCH: f64 = 0.6;
const TABLE_WOOD: Rgb = [0.55, 0.4, 0.3];
const BOX_COLOUR: Rgb = [0.3, 0.45, 0.6];

/// A generated family: its name prefix, what one unit is, and its builder.
pub(super) struct Family {
    pub(super) prefix: &'static str,
    pub(super) description: &'static str,
    build: fn(usize) -> SceneDescription,
}

/// Every generated family.
pub(super) const FAMILIES: [Family; 2] = [
    Family {
        prefix: "tables",
        description: "tables-K: a K x K grid of tables (top on four legs, a box on it) on a floor against a wall (36 K^2 + 2 polygons); 0.4 x 0.3 m light",
        build: tables,
    },
    Family {
        prefix: "clutter",
        description: "clutter-N: N random boxes resting on a 4 x 4 m floor, overlapping freely (5 N + 1 polygons); 0.4 x 0.3 m light",
        build: clutter,
    },
];

/// The family and size a name like `tables-8` asks for: `None` if it names
/// no family, `Some(Err)` with a message if the size is not a number in
/// `1..=MAX_SIZE`.
pub(super) fn parse(name: &str) -> Option<Result<SceneDescription, String>> {
    let (prefix, size) = name.rsplit_once('-')?;
    let family = FAMILIES.iter().find(|f| f.prefix == prefix)?;
    Some(match size.parse::<usize>() {
        Ok(k) if (1..=MAX_SIZE).contains(&k) => {
            let mut d = (family.build)(k);
            d.name = name.into();
            Ok(d)
        }
        _ => Err(format!(
            "'{name}': the size after '{prefix}-' must be a whole number from 1 to {MAX_SIZE}"
        )),
    })
}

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
        light: light_at(1.2 + 0.1 * size),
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
        light: light_at(2.0),
        views: vec![
            view("overview", [0.0, 3.5, 4.0], [0.0, 0.0, 0.0], 55.0),
            view("detail", [0.8, 0.7, 1.2], [0.0, 0.1, 0.0], 55.0),
            view("back", [0.0, 3.5, -4.0], [0.0, 0.0, 0.0], 55.0),
        ],
    }
}
