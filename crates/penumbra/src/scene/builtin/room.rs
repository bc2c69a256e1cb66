//! The room around the desk scenes and their ceiling lights.

use glam::DVec3;

use super::shapes::{box_face, Face, Parts};
use crate::scene::{Light, Rgb};

/// Floor reflectance (a mid grey).
pub(super) const FLOOR: Rgb = [0.5, 0.5, 0.5];
/// Wall reflectance.
pub(super) const WALL: Rgb = [0.7, 0.7, 0.7];
/// Ceiling reflectance.
pub(super) const CEILING: Rgb = [0.8, 0.8, 0.8];

/// Height of every room's ceiling (m).
pub(super) const CEILING_Y: f64 = 2.8;
/// How far the lights hang below the ceiling (m): never coplanar with it.
pub(super) const LIGHT_DROP: f64 = 0.03;
/// Radiance of every desk-scene light.
pub(super) const RADIANCE: f64 = 1.0;

/// The six single-quad surfaces of the room `[lo, hi]` (floor at `lo.y`),
/// normals pointing into the room.
pub(super) fn room(parts: &mut Parts, lo: DVec3, hi: DVec3) {
    let surfaces = [
        (Face::Bottom, "floor", FLOOR),
        (Face::Top, "ceiling", CEILING),
        (Face::Left, "left wall", WALL),
        (Face::Right, "right wall", WALL),
        (Face::Back, "back wall", WALL),
        (Face::Front, "front wall", WALL),
    ];
    for (face, name, reflectance) in surfaces {
        // The box face seen from outside, reversed: seen from inside.
        let mut vertices = box_face(lo, hi, face);
        vertices.reverse();
        parts.polygon(name, vertices, reflectance);
    }
}

/// The shape of a desk scene's light source.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Source {
    /// The normal source, 0.4 m (x) by 0.3 m (z).
    Normal,
    /// A small square source, 0.15 m by 0.15 m.
    Small,
    /// An elongated, almost linear source, 1.2 m (x) by 0.05 m (z).
    Long,
}

impl Source {
    /// Side lengths along x and z (m).
    pub(super) fn size(self) -> (f64, f64) {
        match self {
            Source::Normal => (0.4, 0.3),
            Source::Small => (0.15, 0.15),
            Source::Long => (1.2, 0.05),
        }
    }
}

/// A horizontal rectangular light centred at (`x`, `CEILING_Y - LIGHT_DROP`, `z`),
/// emitting downwards: its vertices are counter-clockwise seen from below
/// (Newell normal along -y).
pub(super) fn ceiling_light(source: Source, x: f64, z: f64) -> Light {
    let (sx, sz) = source.size();
    horizontal_light(sx, sz, CEILING_Y - LIGHT_DROP, x, z)
}

/// A horizontal `sx` x `sz` light centred at (`x`, `y`, `z`), emitting
/// downwards (vertices counter-clockwise seen from below), radiance 1.
pub(super) fn horizontal_light(sx: f64, sz: f64, y: f64, x: f64, z: f64) -> Light {
    let (x0, x1, z0, z1) = (x - 0.5 * sx, x + 0.5 * sx, z - 0.5 * sz, z + 0.5 * sz);
    // +x then +z: (x, z) is clockwise seen from above, counter-clockwise from below.
    let vertices = vec![
        DVec3::new(x0, y, z0),
        DVec3::new(x1, y, z0),
        DVec3::new(x1, y, z1),
        DVec3::new(x0, y, z1),
    ];
    Light::new(vertices, RADIANCE)
}

/// Number of light positions of a desk scene: a 3 x 3 grid.
pub(super) const GRID_POSITIONS: usize = 9;

/// Light position `index` (0..=8) of the 3 x 3 grid `xs` x `zs`: `index % 3`
/// picks the column along x (left to right), `index / 3` the row along z (back
/// to front), so 0 is back-left, 4 the centre and 8 front-right.
pub(super) fn grid_light(source: Source, index: usize, xs: [f64; 3], zs: [f64; 3]) -> Light {
    ceiling_light(source, xs[index % 3], zs[index / 3])
}
