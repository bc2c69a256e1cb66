//! A uniform grid over axis-aligned boxes, for finding the boxes that may
//! contain a point: point location among a receiver's faces, and the face
//! around each hole of an arrangement.
//!
//! ```
//! use glam::DVec2;
//! use penumbra::geometry::box_index::BoxIndex;
//! let boxes = [(DVec2::ZERO, DVec2::ONE), (DVec2::splat(2.0), DVec2::splat(3.0))];
//! let index = BoxIndex::new(&boxes);
//! assert!(index.candidates(DVec2::splat(0.5)).contains(&0));
//! assert!(!index.candidates(DVec2::splat(2.5)).contains(&0));
//! ```

use glam::DVec2;

use super::tolerance::TINY;

/// Each cell of an `n x n` grid over the boxes lists the boxes overlapping it.
#[derive(Clone, Debug, Default)]
pub struct BoxIndex {
    lo: DVec2,
    cell: DVec2,
    n: usize,
    cells: Vec<Vec<u32>>,
}

/// The bounding box of some points.
pub fn bounding_box(points: impl IntoIterator<Item = DVec2>) -> (DVec2, DVec2) {
    points
        .into_iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p), hi.max(p))
        })
}

impl BoxIndex {
    /// The index of `boxes` (`(lo, hi)` each): about one cell per box.
    pub fn new(boxes: &[(DVec2, DVec2)]) -> BoxIndex {
        let lo = boxes.iter().fold(DVec2::INFINITY, |a, b| a.min(b.0));
        let hi = boxes.iter().fold(DVec2::NEG_INFINITY, |a, b| a.max(b.1));
        if !(lo.is_finite() && hi.is_finite()) {
            return BoxIndex::default();
        }
        let n = ((boxes.len() as f64).sqrt().ceil() as usize).clamp(1, 1024);
        let cell = ((hi - lo) / n as f64).max(DVec2::splat(TINY));
        let mut index = BoxIndex {
            lo,
            cell,
            n,
            cells: vec![Vec::new(); n * n],
        };
        for (f, (a, b)) in boxes.iter().enumerate() {
            let (x0, y0) = index.cell_of(*a);
            let (x1, y1) = index.cell_of(*b);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    index.cells[y * n + x].push(f as u32);
                }
            }
        }
        index
    }

    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.lo) / self.cell;
        (
            (q.x.max(0.0) as usize).min(self.n - 1),
            (q.y.max(0.0) as usize).min(self.n - 1),
        )
    }

    /// Order every cell's boxes by `key` (e.g. the cost of testing them, cheapest first).
    pub fn sort_cells_by_key<K: Ord>(&mut self, key: impl Fn(u32) -> K) {
        for cell in &mut self.cells {
            cell.sort_by_key(|&b| key(b));
        }
    }

    /// The boxes that may contain `p` (every box that does is listed).
    pub fn candidates(&self, p: DVec2) -> &[u32] {
        if self.cells.is_empty() {
            return &[];
        }
        let (x, y) = self.cell_of(p);
        &self.cells[y * self.n + x]
    }
}
