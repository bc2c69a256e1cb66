//! Which part of a receiver a drawing shows (Figs. 13d, 14d): the whole
//! receiver or a detail window, mapped to 1000 drawing units across.

use glam::DVec2;

use crate::geometry::tolerance::TINY;
use crate::mesh::ReceiverMesh;

/// Which part of a receiver a drawing shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum View {
    /// The whole receiver, 1000 units along its longer side, with a margin.
    Whole,
    /// A window of the receiver frame (lower and upper corners), enlarged
    /// to 1000 units along its longer side and clipped: a detail view
    /// (Figs. 13d, 14d).
    Detail([DVec2; 2]),
}

/// Share of a receiver's longer side that the automatic detail window spans.
pub const DETAIL_SHARE: f64 = 0.25;

/// The detail window of a receiver (Figs. 13d, 14d): the square of side
/// [`DETAIL_SHARE`] of the receiver's longer extent, inside its bounding
/// box, holding the most faces (counted by their sample points), among the
/// squares centred on a face's sample point. The whole bounding box for a
/// receiver without faces.
///
/// ```
/// let scene = penumbra::scene::builtin::load("simple-desk", 0).unwrap();
/// let m = penumbra::mesh::mesh_receiver(&scene, 0);
/// let [lo, hi] = penumbra::export::detail_window(&m);
/// assert!(hi.x > lo.x && hi.y > lo.y);
/// ```
pub fn detail_window(m: &ReceiverMesh) -> [DVec2; 2] {
    let (lo, hi) = receiver_bounds(m);
    let side = DETAIL_SHARE * (hi - lo).max_element();
    let size = DVec2::splat(side).min(hi - lo);
    let square = |c: DVec2| {
        let a = (c - 0.5 * size).clamp(lo, (hi - size).max(lo));
        [a, a + size]
    };
    let inside = |[a, b]: [DVec2; 2], p: DVec2| p.cmpge(a).all() && p.cmple(b).all();
    m.faces
        .iter()
        .map(|f| square(f.sample))
        .map(|w| (m.faces.iter().filter(|f| inside(w, f.sample)).count(), w))
        // The first of the fullest, for a deterministic choice.
        .fold(
            None,
            |best: Option<(usize, [DVec2; 2])>, (n, w)| match best {
                Some((b, _)) if b >= n => best,
                _ => Some((n, w)),
            },
        )
        .map_or([lo, hi], |(_, w)| w)
}

/// The bounding box of a receiver (receiver frame).
fn receiver_bounds(m: &ReceiverMesh) -> (DVec2, DVec2) {
    bounds(&m.receiver.local)
}

/// The corners of the bounding box of `points`.
fn bounds(points: &[DVec2]) -> (DVec2, DVec2) {
    (
        points.iter().fold(DVec2::INFINITY, |a, &p| a.min(p)),
        points.iter().fold(DVec2::NEG_INFINITY, |a, &p| a.max(p)),
    )
}

/// The part of a receiver's frame a drawing shows, mapped to 1000 units
/// across (drawing y points down: flipped).
pub(crate) struct Viewport {
    lo: DVec2,
    hi: DVec2,
    scale: f64,
    /// Width and height in drawing units.
    pub(crate) w: f64,
    pub(crate) h: f64,
}

impl Viewport {
    /// The viewport of `view` of the receiver of mesh `m`.
    pub(super) fn new(m: &ReceiverMesh, view: View) -> Viewport {
        match view {
            View::Whole => Viewport::around(&m.receiver.local),
            View::Detail([a, b]) => Viewport::of(a, b),
        }
    }

    /// The bounding box of `points` (a receiver's outline).
    pub(crate) fn around(points: &[DVec2]) -> Viewport {
        let (lo, hi) = bounds(points);
        Viewport::of(lo, hi)
    }

    /// The box from `lo` to `hi`.
    fn of(lo: DVec2, hi: DVec2) -> Viewport {
        let size = (hi - lo).max(DVec2::splat(TINY));
        let scale = 1000.0 / size.max_element();
        Viewport {
            lo,
            hi,
            scale,
            w: size.x * scale,
            h: size.y * scale,
        }
    }

    /// Point `p` of the receiver's frame in drawing units.
    pub(super) fn map(&self, p: DVec2) -> [f64; 2] {
        [
            (p.x - self.lo.x) * self.scale,
            (self.hi.y - p.y) * self.scale,
        ]
    }

    /// A ring of points of the receiver's frame in drawing units.
    pub(super) fn ring(&self, r: &[DVec2]) -> Vec<[f64; 2]> {
        r.iter().map(|&p| self.map(p)).collect()
    }
}
