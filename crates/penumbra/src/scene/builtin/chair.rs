//! A simple wooden chair: seat, four legs with side stretchers, two back posts
//! and a back rest (44 polygons).
//!
//! Chair coordinates (before placement): centred on x = z = 0, the sitter
//! facing -z (the back rest is on the +z side), seat top at y = 0.45. Legs
//! touch the floor and the seat with no top or bottom face; the posts stand on
//! the seat and carry the back rest the same way.

use glam::DVec3;

use super::shapes::{Face, Parts};
use crate::scene::Rgb;

const FRAME: Rgb = [0.45, 0.3, 0.2];
const CUSHION: Rgb = [0.25, 0.35, 0.55];

/// Half width and half depth of the (square) seat (m).
const HALF: f64 = 0.225;
/// Underside and top of the seat (m).
const SEAT: [f64; 2] = [0.41, 0.45];
/// Leg cross-section (m) and inset from the seat's edges (m).
const LEG: f64 = 0.04;
const LEG_INSET: f64 = 0.02;
/// Back rest: from the posts' tops to its top (m) and its extent along z.
const BACK: [f64; 2] = [0.70, 0.92];
const BACK_Z: [f64; 2] = [0.17, 0.215];

/// Add a chair named `name` ("chair 1") to `parts`, rotated by `angle_deg`
/// about the vertical axis and with its centre (at floor level) at `centre`.
pub(super) fn chair(parts: &mut Parts, name: &str, angle_deg: f64, centre: DVec3) {
    let mut local = Parts::new();
    // Seat: a closed box (6).
    local.cuboid(
        &format!("{name} seat"),
        DVec3::new(-HALF, SEAT[0], -HALF),
        DVec3::new(HALF, SEAT[1], HALF),
        &Face::ALL,
        CUSHION,
    );
    // Legs 1, 2 at the front (-z), 3, 4 at the back: 4 sides each (16).
    let outer = HALF - LEG_INSET;
    let span = |s: f64| {
        if s < 0.0 {
            [-outer, -outer + LEG]
        } else {
            [outer - LEG, outer]
        }
    };
    for (i, (sx, sz)) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)]
        .into_iter()
        .enumerate()
    {
        let (x, z) = (span(sx), span(sz));
        local.cuboid(
            &format!("{name} leg {}", i + 1),
            DVec3::new(x[0], 0.0, z[0]),
            DVec3::new(x[1], SEAT[0], z[1]),
            &Face::SIDES,
            FRAME,
        );
    }
    // Side stretchers between the front and back legs, thinner than the legs
    // and centred on them; their ends touch the legs (4 each, 8).
    let inner_z = outer - LEG;
    for (i, sx) in [-1.0, 1.0].into_iter().enumerate() {
        let xm = sx * (outer - 0.5 * LEG);
        local.cuboid(
            &format!("{name} stretcher {}", i + 1),
            DVec3::new(xm - 0.01, 0.12, -inner_z),
            DVec3::new(xm + 0.01, 0.15, inner_z),
            &[Face::Left, Face::Right, Face::Bottom, Face::Top],
            FRAME,
        );
    }
    // Back posts from the seat top to the back rest, inside the back rest's
    // outline (4 each, 8).
    for (i, sx) in [-1.0, 1.0].into_iter().enumerate() {
        let x = if sx < 0.0 {
            [-0.19, -0.155]
        } else {
            [0.155, 0.19]
        };
        local.cuboid(
            &format!("{name} post {}", i + 1),
            DVec3::new(x[0], SEAT[1], 0.18),
            DVec3::new(x[1], BACK[0], 0.205),
            &Face::SIDES,
            FRAME,
        );
    }
    // Back rest: a closed box (6); its shadow is the point of the chair.
    local.cuboid(
        &format!("{name} back rest"),
        DVec3::new(-HALF, BACK[0], BACK_Z[0]),
        DVec3::new(HALF, BACK[1], BACK_Z[1]),
        &Face::ALL,
        CUSHION,
    );
    debug_assert_eq!(local.len(), 44);
    parts.place(local, angle_deg, centre);
}
