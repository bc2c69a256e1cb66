//! The uniform grid of an arrangement's segments, for finding the segments
//! near a segment or a point.

use glam::DVec2;

use crate::geometry::tolerance::TINY;

/// Uniform grid over the segments: each cell lists the segments passing
/// within `pad` of it (each segment is entered row by row, in the cells its
/// padded piece in that row spans, not in every cell of its bounding box, so
/// a long diagonal trace costs cells in proportion to its length).
pub(super) struct Grid {
    lo: DVec2,
    cell: f64,
    pub(super) nx: usize,
    ny: usize,
    pub(super) cells: Vec<Vec<u32>>,
}

impl Grid {
    /// A grid over `[lo, hi]` sized for about `expected` segments. Segments
    /// and points beyond it fall in its border cells, which extend to
    /// infinity.
    pub(super) fn new(lo: DVec2, hi: DVec2, expected: usize) -> Grid {
        let (lo, hi) = if lo.cmple(hi).all() {
            (lo, hi)
        } else {
            (DVec2::ZERO, DVec2::ONE)
        };
        let ext = (hi - lo).max(DVec2::splat(TINY));
        let n = expected.max(1) as f64;
        let cell = (ext.x * ext.y / n)
            .sqrt()
            .max(ext.max_element() / 1024.0)
            .max(TINY)
            * 2.0;
        let nx = ((ext.x / cell).ceil() as usize).clamp(1, 1024);
        let ny = ((ext.y / cell).ceil() as usize).clamp(1, 1024);
        Grid {
            lo,
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        }
    }

    /// The cells segment `ab` passes within `pad` of, row by row.
    pub(super) fn cells_of(
        &self,
        a: DVec2,
        b: DVec2,
        pad: f64,
    ) -> impl Iterator<Item = usize> + '_ {
        let (_, y0) = self.index(a.min(b) - pad);
        let (_, y1) = self.index(a.max(b) + pad);
        (y0..=y1).flat_map(move |y| {
            let (xl, xh) = self.row_span(a, b, y, pad);
            let (x0, _) = self.index(DVec2::new(xl, self.lo.y));
            let (x1, _) = self.index(DVec2::new(xh, self.lo.y));
            (x0..=x1).map(move |x| y * self.nx + x)
        })
    }

    /// Enter segment `k` in the cells it passes within `pad` of.
    pub(super) fn insert(&mut self, k: u32, a: DVec2, b: DVec2, pad: f64) {
        let cells: Vec<usize> = self.cells_of(a, b, pad).collect();
        for c in cells {
            self.cells[c].push(k);
        }
    }

    /// The x extent of the part of segment `ab` within `pad` of row `y`'s band,
    /// widened by `pad`.
    fn row_span(&self, a: DVec2, b: DVec2, y: usize, pad: f64) -> (f64, f64) {
        // Border rows reach to infinity, like the points `index` clamps into them.
        let band_lo = if y == 0 {
            f64::NEG_INFINITY
        } else {
            self.lo.y + y as f64 * self.cell - pad
        };
        let band_hi = if y + 1 == self.ny {
            f64::INFINITY
        } else {
            self.lo.y + (y + 1) as f64 * self.cell + pad
        };
        let d = b - a;
        let (t0, t1) = if d.y == 0.0 {
            (0.0, 1.0)
        } else {
            let (u, v) = ((band_lo - a.y) / d.y, (band_hi - a.y) / d.y);
            (u.min(v).clamp(0.0, 1.0), u.max(v).clamp(0.0, 1.0))
        };
        let (x0, x1) = (a.x + d.x * t0, a.x + d.x * t1);
        (x0.min(x1) - pad, x0.max(x1) + pad)
    }

    pub(super) fn index(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.lo) / self.cell;
        (
            (q.x.max(0.0) as usize).min(self.nx - 1),
            (q.y.max(0.0) as usize).min(self.ny - 1),
        )
    }
}
