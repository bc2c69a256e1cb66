//! The desk of the paper's test scenes (Sec. III-B, Figs. 6-9): a top slab on
//! four legs with a modesty panel, things on the top and optionally a drawer
//! pedestal whose drawers are pulled out by different amounts.
//!
//! Desk coordinates (before placement): centred on x = z = 0, 1.6 m wide along
//! x, 0.8 m deep along z, the user's side (front) towards +z, the top surface at
//! y = 0.75. Nothing has a face coplanar with the floor or with the surface it
//! rests on: legs and boards stop at y = 0 with no bottom face, things on the top
//! have no bottom face, posts have neither top nor bottom.

use glam::DVec3;

use super::shapes::{Face, Parts};
use crate::scene::Rgb;

/// Height of the desk's top surface (m).
pub(super) const TOP_Y: f64 = 0.75;
/// Underside of the top slab (m).
const UNDER_Y: f64 = TOP_Y - 0.03;
/// Half width (x) and half depth (z) of the top (m).
const HALF_WIDTH: f64 = 0.8;
const HALF_DEPTH: f64 = 0.4;
/// Leg cross-section (m) and inset of the legs from the top's edges (m).
const LEG: f64 = 0.05;
const LEG_INSET: f64 = 0.03;

const WOOD: Rgb = [0.6, 0.45, 0.3];
const LEG_METAL: Rgb = [0.35, 0.35, 0.38];
const DRAWER_WOOD: Rgb = [0.66, 0.52, 0.36];
const HANDLE: Rgb = [0.2, 0.2, 0.2];
const MONITOR: Rgb = [0.15, 0.15, 0.17];
const KEYBOARD: Rgb = [0.8, 0.8, 0.78];
const MOUSE: Rgb = [0.25, 0.25, 0.25];
const BOOK_RED: Rgb = [0.6, 0.15, 0.1];
const BOOK_BLUE: Rgb = [0.15, 0.25, 0.55];
const PEN_BOX: Rgb = [0.3, 0.5, 0.3];
const PAPER: Rgb = [0.9, 0.9, 0.88];
const LAMP: Rgb = [0.8, 0.78, 0.7];

/// What stands on the desk top.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Items {
    /// Monitor, keyboard, mouse, two stacked books, a pen box and a folded
    /// name card: 42 polygons.
    Office,
    /// Monitor, keyboard, mouse, a desk lamp with an open shade and a desk
    /// calendar (a triangular prism): 43 polygons.
    Lamp,
}

/// A drawer pedestal under the top: a carcass of boards and four drawers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Pedestal {
    /// Extent along x, in desk coordinates; must clear the legs
    /// (|x| < 0.72) and leave knee room.
    pub(super) x: [f64; 2],
    /// How far each drawer is pulled out (m), bottom drawer first (at most
    /// 0.45: the drawer boxes stay inside the carcass).
    pub(super) extensions: [f64; 4],
}

/// One desk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Desk {
    /// Prefix of every polygon name ("desk", "desk A").
    pub(super) name: &'static str,
    /// Things on the top.
    pub(super) items: Items,
    /// The drawer pedestal, if any.
    pub(super) pedestal: Option<Pedestal>,
}

impl Desk {
    /// Add the desk to `parts` with its centre (at floor level) at `centre`.
    pub(super) fn build(&self, parts: &mut Parts, centre: DVec3) {
        let mut local = Parts::new();
        frame(&mut local, self.name);
        match self.items {
            Items::Office => office_items(&mut local, self.name),
            Items::Lamp => lamp_items(&mut local, self.name),
        }
        if let Some(pedestal) = &self.pedestal {
            pedestal.build(&mut local, self.name);
        }
        parts.place(local, 0.0, centre);
    }
}

/// Top slab (6), four legs (4 sides each) and the modesty panel (3): 25 polygons.
fn frame(parts: &mut Parts, name: &str) {
    parts.cuboid(
        name,
        DVec3::new(-HALF_WIDTH, UNDER_Y, -HALF_DEPTH),
        DVec3::new(HALF_WIDTH, TOP_Y, HALF_DEPTH),
        &Face::ALL,
        WOOD,
    );
    // Legs 1, 2 at the back (left, right), 3, 4 at the front; they touch the
    // floor and the slab's underside, so only their four sides exist.
    let (x_out, z_out) = (HALF_WIDTH - LEG_INSET, HALF_DEPTH - LEG_INSET);
    let corners = [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)];
    for (i, (sx, sz)) in corners.into_iter().enumerate() {
        let (x0, x1) = if sx < 0.0 {
            (-x_out, -x_out + LEG)
        } else {
            (x_out - LEG, x_out)
        };
        let (z0, z1) = if sz < 0.0 {
            (-z_out, -z_out + LEG)
        } else {
            (z_out - LEG, z_out)
        };
        parts.cuboid(
            &format!("{name} leg {}", i + 1),
            DVec3::new(x0, 0.0, z0),
            DVec3::new(x1, UNDER_Y, z1),
            &Face::SIDES,
            LEG_METAL,
        );
    }
    // Modesty panel between the back legs: its ends touch the legs' inner
    // faces and its top the slab, so only back, front and bottom exist.
    let inner = x_out - LEG;
    let z_mid = -z_out + 0.5 * LEG;
    parts.cuboid(
        &format!("{name} modesty panel"),
        DVec3::new(-inner, 0.30, z_mid - 0.01),
        DVec3::new(inner, UNDER_Y, z_mid + 0.01),
        &[Face::Bottom, Face::Back, Face::Front],
        WOOD,
    );
}

/// A box resting on the desk top (no bottom face).
fn on_top(parts: &mut Parts, name: &str, x: [f64; 2], height: f64, z: [f64; 2], reflectance: Rgb) {
    parts.cuboid(
        name,
        DVec3::new(x[0], TOP_Y, z[0]),
        DVec3::new(x[1], TOP_Y + height, z[1]),
        &Face::NO_BOTTOM,
        reflectance,
    );
}

/// Base (5), neck (4) and closed screen box (6): 15 polygons.
fn monitor(parts: &mut Parts, name: &str) {
    let base_top = TOP_Y + 0.015;
    let screen_bottom = TOP_Y + 0.11;
    on_top(
        parts,
        &format!("{name} monitor base"),
        [-0.12, 0.12],
        0.015,
        [-0.30, -0.14],
        MONITOR,
    );
    parts.cuboid(
        &format!("{name} monitor neck"),
        DVec3::new(-0.025, base_top, -0.245),
        DVec3::new(0.025, screen_bottom, -0.215),
        &Face::SIDES,
        MONITOR,
    );
    parts.cuboid(
        &format!("{name} monitor screen"),
        DVec3::new(-0.28, screen_bottom, -0.255),
        DVec3::new(0.28, screen_bottom + 0.32, -0.205),
        &Face::ALL,
        MONITOR,
    );
}

/// Keyboard (5) and mouse (5).
fn keyboard_and_mouse(parts: &mut Parts, name: &str) {
    on_top(
        parts,
        &format!("{name} keyboard"),
        [-0.22, 0.22],
        0.025,
        [0.05, 0.20],
        KEYBOARD,
    );
    on_top(
        parts,
        &format!("{name} mouse"),
        [0.30, 0.36],
        0.035,
        [0.08, 0.18],
        MOUSE,
    );
}

/// The simple desk's things: 42 polygons.
fn office_items(parts: &mut Parts, name: &str) {
    monitor(parts, name);
    keyboard_and_mouse(parts, name);
    // Two books, the smaller lying on the larger (no bottom: it rests on the
    // larger one's top, which stays whole).
    let book_top = TOP_Y + 0.04;
    on_top(
        parts,
        &format!("{name} book 1"),
        [-0.65, -0.40],
        0.04,
        [-0.15, 0.17],
        BOOK_RED,
    );
    parts.cuboid(
        &format!("{name} book 2"),
        DVec3::new(-0.62, book_top, -0.10),
        DVec3::new(-0.44, book_top + 0.03, 0.14),
        &Face::NO_BOTTOM,
        BOOK_BLUE,
    );
    on_top(
        parts,
        &format!("{name} pen box"),
        [0.50, 0.58],
        0.11,
        [-0.25, -0.17],
        PEN_BOX,
    );
    // A folded name card: two slanted quads meeting at the ridge (2 polygons).
    let (x0, x1, z0, z1, h) = (0.45, 0.65, 0.10, 0.20, 0.08);
    let zm = 0.5 * (z0 + z1);
    let inside = DVec3::new(0.5 * (x0 + x1), TOP_Y + 0.01, zm);
    for (side, z) in [("front", z1), ("back", z0)] {
        parts.convex(
            format!("{name} name card {side}"),
            vec![
                DVec3::new(x0, TOP_Y, z),
                DVec3::new(x1, TOP_Y, z),
                DVec3::new(x1, TOP_Y + h, zm),
                DVec3::new(x0, TOP_Y + h, zm),
            ],
            inside,
            PAPER,
        );
    }
}

/// The second desk's things: 43 polygons.
fn lamp_items(parts: &mut Parts, name: &str) {
    monitor(parts, name);
    keyboard_and_mouse(parts, name);
    // Desk lamp: base (5), pole (4: it enters the open shade and ends at the
    // shade's top), shade open at the bottom (5).
    let (cx, cz) = (0.525, -0.225);
    let base_top = TOP_Y + 0.02;
    let shade = [TOP_Y + 0.35, TOP_Y + 0.50];
    on_top(
        parts,
        &format!("{name} lamp base"),
        [cx - 0.075, cx + 0.075],
        0.02,
        [cz - 0.075, cz + 0.075],
        LAMP,
    );
    parts.cuboid(
        &format!("{name} lamp pole"),
        DVec3::new(cx - 0.01, base_top, cz - 0.01),
        DVec3::new(cx + 0.01, shade[1], cz + 0.01),
        &Face::SIDES,
        LAMP,
    );
    parts.cuboid(
        &format!("{name} lamp shade"),
        DVec3::new(cx - 0.085, shade[0], cz - 0.085),
        DVec3::new(cx + 0.085, shade[1], cz + 0.085),
        &Face::NO_BOTTOM,
        LAMP,
    );
    // Desk calendar: a triangular prism lying on a rectangular face (two
    // slanted quads and two triangular ends, 4 polygons).
    let (x0, x1, z0, z1, h) = (-0.55, -0.40, 0.0, 0.10, 0.11);
    let zm = 0.5 * (z0 + z1);
    let inside = DVec3::new(0.5 * (x0 + x1), TOP_Y + 0.03, zm);
    let apex = |x: f64| DVec3::new(x, TOP_Y + h, zm);
    let foot = |x: f64, z: f64| DVec3::new(x, TOP_Y, z);
    for (side, z) in [("front", z1), ("back", z0)] {
        let vertices = vec![foot(x0, z), foot(x1, z), apex(x1), apex(x0)];
        parts.convex(format!("{name} calendar {side}"), vertices, inside, PAPER);
    }
    for (side, x) in [("left", x0), ("right", x1)] {
        let vertices = vec![foot(x, z0), foot(x, z1), apex(x)];
        parts.convex(format!("{name} calendar {side}"), vertices, inside, PAPER);
    }
}

/// The back of a pedestal's carcass (z).
const PEDESTAL_BACK: f64 = -0.30;
/// The front of a pedestal's carcass (z), where closed drawers sit.
const PEDESTAL_FRONT: f64 = 0.35;
/// The thickness of a pedestal's side boards.
const PEDESTAL_BOARD: f64 = 0.018;
/// The height of a pedestal's plinth, under its bottom panel.
const PEDESTAL_PLINTH: f64 = 0.05;
/// The height of a pedestal's inner ceiling, 2 cm under the slab.
const PEDESTAL_CEILING: f64 = UNDER_Y - 0.02;

impl Pedestal {
    /// Carcass (12 polygons) and four drawers of 15 polygons: 72 polygons.
    fn build(&self, parts: &mut Parts, name: &str) {
        let [x0, x1] = self.x;
        debug_assert!(x0.abs().max(x1.abs()) < HALF_WIDTH - LEG_INSET - LEG);
        self.carcass(parts, name);
        // Four drawer slots between the plinth and the ceiling.
        let slot = (PEDESTAL_CEILING - PEDESTAL_PLINTH) / 4.0;
        for (k, &pulled) in self.extensions.iter().enumerate() {
            debug_assert!((0.0..=0.45).contains(&pulled));
            let y0 = PEDESTAL_PLINTH + k as f64 * slot;
            self.drawer(parts, &format!("{name} drawer {}", k + 1), y0, slot, pulled);
        }
    }

    /// The inner x range, between the side boards.
    fn inner(&self) -> [f64; 2] {
        let [x0, x1] = self.x;
        [x0 + PEDESTAL_BOARD, x1 - PEDESTAL_BOARD]
    }

    /// Side boards (4 faces each) and four thin panels: 12 polygons.
    fn carcass(&self, parts: &mut Parts, name: &str) {
        let [x0, x1] = self.x;
        let board = PEDESTAL_BOARD;
        // Side boards from the floor to the slab's underside.
        for (side, bx) in [("left", [x0, x0 + board]), ("right", [x1 - board, x1])] {
            parts.cuboid(
                &format!("{name} pedestal {side} side"),
                DVec3::new(bx[0], 0.0, PEDESTAL_BACK),
                DVec3::new(bx[1], UNDER_Y, PEDESTAL_FRONT),
                &Face::SIDES,
                DRAWER_WOOD,
            );
        }
        // Thin panels between the side boards: back, carcass top, bottom (on
        // the plinth) and the recessed kick plate.
        let [ix0, ix1] = self.inner();
        let (back, front) = (PEDESTAL_BACK + 0.01, PEDESTAL_FRONT);
        let (ceiling, plinth) = (PEDESTAL_CEILING, PEDESTAL_PLINTH);
        let panels = [
            ("back", [ix0, 0.0, back], [ix1, ceiling, back], Face::Back),
            (
                "top",
                [ix0, ceiling, back],
                [ix1, ceiling, front],
                Face::Top,
            ),
            (
                "bottom",
                [ix0, plinth, back],
                [ix1, plinth, front],
                Face::Bottom,
            ),
            (
                "kick plate",
                [ix0, 0.0, front - 0.02],
                [ix1, plinth, front - 0.02],
                Face::Front,
            ),
        ];
        for (what, lo, hi, face) in panels {
            let label = format!("{name} pedestal {what}");
            parts.panel(
                label,
                DVec3::from_array(lo),
                DVec3::from_array(hi),
                face,
                DRAWER_WOOD,
            );
        }
    }

    /// One drawer in the slot from `y0`, `slot` high, pulled out by
    /// `pulled`: a front board (closed box), an open-top box of four thin
    /// quads behind it and a handle in front of it (15 polygons).
    fn drawer(&self, parts: &mut Parts, drawer: &str, y0: f64, slot: f64, pulled: f64) {
        let [ix0, ix1] = self.inner();
        let gap = 0.003;
        let xm = 0.5 * (ix0 + ix1);
        let face_z = PEDESTAL_FRONT + pulled;
        parts.cuboid(
            &format!("{drawer} panel"),
            DVec3::new(ix0 + gap, y0 + gap, face_z),
            DVec3::new(ix1 - gap, y0 + slot - gap, face_z + 0.02),
            &Face::ALL,
            DRAWER_WOOD,
        );
        parts.cuboid(
            &format!("{drawer} box"),
            DVec3::new(ix0 + 0.012, y0 + 0.015, face_z - 0.55),
            DVec3::new(ix1 - 0.012, y0 + 0.13, face_z),
            &[Face::Left, Face::Right, Face::Bottom, Face::Back],
            DRAWER_WOOD,
        );
        let ym = y0 + 0.5 * slot;
        parts.cuboid(
            &format!("{drawer} handle"),
            DVec3::new(xm - 0.06, ym - 0.01, face_z + 0.02),
            DVec3::new(xm + 0.06, ym + 0.01, face_z + 0.045),
            &[
                Face::Left,
                Face::Right,
                Face::Bottom,
                Face::Top,
                Face::Front,
            ],
            HANDLE,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(desk: Desk) -> usize {
        let mut parts = Parts::new();
        desk.build(&mut parts, DVec3::ZERO);
        parts.len()
    }

    #[test]
    fn part_counts() {
        let plain = Desk {
            name: "desk",
            items: Items::Office,
            pedestal: None,
        };
        assert_eq!(count(plain), 25 + 42);
        assert_eq!(
            count(Desk {
                items: Items::Lamp,
                ..plain
            }),
            25 + 43
        );
        let pedestal = Pedestal {
            x: [0.25, 0.68],
            extensions: [0.0; 4],
        };
        assert_eq!(
            count(Desk {
                pedestal: Some(pedestal),
                ..plain
            }),
            25 + 42 + 72
        );
    }
}
