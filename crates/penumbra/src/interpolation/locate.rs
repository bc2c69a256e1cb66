//! Point location in a receiver's triangulation: which triangle contains a
//! point, fast enough to evaluate an interpolant at millions of points per
//! second, with the same verdict as testing every triangle exactly.
//!
//! [`TriangleLocator`] is an adaptive grid built once from the node positions
//! and the triangles:
//!
//! * a root grid over the triangles' bounding box with about one cell per
//!   triangle;
//! * every cell lists the triangles whose *shape* (not only bounding box)
//!   meets it, the one covering most of the cell first; a cell where a query
//!   would take several triangle tests is split into a finer grid of its own,
//!   recursively, where that saves enough tests for the memory it costs: the
//!   triangulations of receivers are very non-uniform (tiny triangles in
//!   penumbrae, slivers fanning out of mesh vertices, large triangles in full
//!   light), so a uniform grid fine enough for the penumbra would waste
//!   memory everywhere else;
//! * the grids, the cells and the lists are flat arrays (the lists in CSR
//!   form), the triangles' corners are copied next to each other so that
//!   a query reads a few cache lines and follows no pointer.
//!
//! A query walks down to its leaf cell and tests the listed triangles in
//! order (on the Big Scene's receivers, 1.3 tests a query on average). The test is the one of
//! [`basis::barycentric`](super::basis::barycentric) with a slack of
//! [`SIDE_SLACK`], computed bit for bit the same way: each sub-triangle area
//! from exact differences and error-free products (a few ulps of the
//! area, so slivers keep accurate coordinates). A triangle is listed in
//! every cell that a point it accepts can fall into (cells are grown by a
//! margin that covers the rounding of a point's cell index and the slack), so
//! the locator finds a triangle exactly when a test of every triangle would.
//!
//! ```
//! use glam::DVec2;
//! use penumbra::interpolation::locate::TriangleLocator;
//! // The unit square as two triangles.
//! let nodes = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
//! let locator = TriangleLocator::new(&nodes, &[[0, 1, 2], [0, 2, 3]]);
//! assert_eq!(locator.locate(DVec2::new(0.7, 0.2)), Some(0));
//! assert_eq!(locator.locate(DVec2::new(0.2, 0.7)), Some(1));
//! assert!(locator.locate(DVec2::splat(0.5)).is_some()); // on the shared side
//! assert_eq!(locator.locate(DVec2::new(1.5, 0.5)), None);
//! ```

use glam::DVec2;

use super::basis::area2;

/// Barycentric slack within which a point on a side (or just off it by
/// rounding) belongs to a triangle: a point belongs to a triangle when each
/// of its barycentric coordinates is at least `-SIDE_SLACK`. This is the slack
/// of [`ReceiverInterpolant::element_at`](super::ReceiverInterpolant::element_at).
///
/// ```
/// use glam::DVec2;
/// use penumbra::interpolation::locate::{TriangleLocator, SIDE_SLACK};
/// let locator = TriangleLocator::new(&[DVec2::ZERO, DVec2::X, DVec2::Y], &[[0, 1, 2]]);
/// let (_, l) = locator.locate_barycentric(DVec2::new(0.5, 0.0)).unwrap();
/// assert!(l.iter().all(|&x| x >= -SIDE_SLACK));
/// assert_eq!(locator.locate(DVec2::new(0.5, -1e-9)), None);
/// ```
pub const SIDE_SLACK: f64 = 1e-12;

/// Root cells per (non-degenerate) triangle.
const ROOT_CELLS_PER_TRIANGLE: f64 = 1.0;
/// A leaf is split into a finer grid when a uniformly random point in it is
/// expected to take more triangle tests than this...
const MIN_SPLIT_COST: f64 = 3.0;
/// ... its sub-cells bring that down to this fraction, or less...
const SPLIT_GAIN: f64 = 0.7;
/// ... counting a level of grid as this many tests (one more cell read) ...
const LEVEL_COST: f64 = 0.5;
/// ... and each list entry or cell it adds saves at least this many tests
/// per query, for queries uniform over the receiver, per triangle of the
/// receiver (so that doubling the memory must save 0.02 tests a query). The
/// criterion weighs a cell by its area: without it, cells around fans of
/// slivers, where splitting saves little, would be split down to the
/// maximum depth (over ten times the memory and build time for the Big Scene's
/// receivers, to save under 0.01 tests a query).
const TESTS_PER_ENTRY: f64 = 0.02;
/// Triangles per sub-cell aimed at when splitting a leaf...
const SUB_TARGET: f64 = 2.0;
/// ... with at most this many sub-cells a side ...
const MAX_SUB_SIDE: usize = 16;
/// ... and at most this deep. A cell around a point where many triangles
/// meet (a fan of slivers at a mesh vertex) lists them all however small it
/// is, so splitting it again and again would only cost memory; such cells
/// are tiny, so they are rarely hit.
const MAX_DEPTH: u32 = 4;
/// Largest root grid, in cells (bounds memory for huge triangulations).
const MAX_ROOT_CELLS: f64 = 4_194_304.0;
/// Marks a cell with no sub-grid (a leaf).
const LEAF: u32 = u32::MAX;

/// The corners of a triangle and its doubled signed area, as
/// [`basis::barycentric`](super::basis::barycentric) computes it; one cache line.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
struct Corners {
    a: DVec2,
    b: DVec2,
    c: DVec2,
    whole: f64,
}

/// One grid: its cells are `first .. first + nx * ny`, row by row.
#[derive(Clone, Copy, Debug)]
struct Grid {
    origin: DVec2,
    /// Cells per unit length along x and y.
    inv_cell: DVec2,
    nx: u32,
    ny: u32,
    first: u32,
}

/// Point location in a triangulation (triangles given by node ids): the
/// triangle containing a point, or none, with the verdict of an exact test
/// of every triangle (see the [module documentation](self)).
///
/// Built once per receiver; queries take `&self`, so one locator serves many
/// threads.
///
/// ```
/// use glam::DVec2;
/// use penumbra::interpolation::locate::TriangleLocator;
/// use rayon::prelude::*;
/// let nodes = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(0.0, 2.0)];
/// let locator = TriangleLocator::new(&nodes, &[[0, 1, 2]]);
/// let inside = (0..1000)
///     .into_par_iter()
///     .filter(|&i| locator.locate(DVec2::new(i as f64 * 0.001, 0.5)).is_some())
///     .count();
/// assert_eq!(inside, 1000);
/// ```
#[derive(Clone, Debug)]
pub struct TriangleLocator {
    /// Per input triangle (degenerate ones are in no list).
    corners: Vec<Corners>,
    /// Grid 0 is the root.
    grids: Vec<Grid>,
    /// Per cell: its sub-grid, or [`LEAF`].
    child: Vec<u32>,
    /// Per cell `k`: its triangles are `ids[start[k] .. start[k + 1]]`
    /// (none for a cell with a sub-grid).
    start: Vec<u32>,
    ids: Vec<u32>,
    /// The root grid's box: nothing outside can be in any triangle.
    lo: DVec2,
    hi: DVec2,
}

impl TriangleLocator {
    /// The locator of `triangles` (node ids into `nodes`, counter-clockwise
    /// as the receiver triangulations are; clockwise ones work too).
    /// Degenerate (zero-area) triangles are never returned: no point is in
    /// them under the barycentric test.
    ///
    /// # Panics
    ///
    /// If a node id is out of range, or there are `u32::MAX` triangles or more.
    ///
    /// ```
    /// use glam::DVec2;
    /// use penumbra::interpolation::locate::TriangleLocator;
    /// let nodes = [DVec2::ZERO, DVec2::X, DVec2::Y, DVec2::new(2.0, 0.0)];
    /// // Triangle 1 is degenerate (collinear corners).
    /// let locator = TriangleLocator::new(&nodes, &[[0, 1, 2], [0, 1, 3]]);
    /// assert_eq!(locator.locate(DVec2::new(0.5, 0.0)), Some(0));
    /// assert_eq!(locator.locate(DVec2::new(1.5, 0.0)), None);
    /// ```
    pub fn new(nodes: &[DVec2], triangles: &[[u32; 3]]) -> TriangleLocator {
        assert!(triangles.len() < u32::MAX as usize, "too many triangles");
        let corners: Vec<Corners> = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|n| nodes[n as usize]);
                Corners {
                    a,
                    b,
                    c,
                    whole: area2(a, b, c),
                }
            })
            .collect();
        let valid: Vec<u32> = (0..corners.len() as u32)
            .filter(|&t| {
                let k = &corners[t as usize];
                k.whole != 0.0 && [k.a, k.b, k.c].iter().all(|p| p.is_finite())
            })
            .collect();
        Builder::new(corners, &valid).finish()
    }

    /// The triangle containing `p`, `None` if no triangle does. A point on a
    /// side or a vertex shared by several triangles (within [`SIDE_SLACK`] in
    /// barycentric coordinates) gets any one of them.
    ///
    /// ```
    /// use glam::DVec2;
    /// use penumbra::interpolation::locate::TriangleLocator;
    /// let nodes = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
    /// let locator = TriangleLocator::new(&nodes, &[[0, 1, 2], [0, 2, 3]]);
    /// assert!(matches!(locator.locate(DVec2::ONE), Some(0 | 1))); // a shared vertex
    /// assert_eq!(locator.locate(DVec2::new(f64::NAN, 0.5)), None);
    /// ```
    #[inline]
    pub fn locate(&self, p: DVec2) -> Option<u32> {
        self.locate_barycentric(p).map(|(t, _)| t)
    }

    /// The triangle containing `p` (as [`locate`](Self::locate)) and the
    /// barycentric coordinates of `p` in it, of its corners in the order
    /// given: bit for bit those of
    /// [`basis::barycentric`](super::basis::barycentric).
    ///
    /// ```
    /// use glam::DVec2;
    /// use penumbra::interpolation::{basis, locate::TriangleLocator};
    /// let nodes = [DVec2::ZERO, DVec2::new(4.0, 0.0), DVec2::new(0.0, 2.0)];
    /// let locator = TriangleLocator::new(&nodes, &[[0, 1, 2]]);
    /// let p = DVec2::new(1.0, 0.5);
    /// let (t, l) = locator.locate_barycentric(p).unwrap();
    /// assert_eq!(t, 0);
    /// assert_eq!(l, basis::barycentric([nodes[0], nodes[1], nodes[2]], p));
    /// assert_eq!(l, [0.5, 0.25, 0.25]);
    /// ```
    #[inline]
    pub fn locate_barycentric(&self, p: DVec2) -> Option<(u32, [f64; 3])> {
        // Also rejects NaN coordinates.
        if !(p.x >= self.lo.x && p.x <= self.hi.x && p.y >= self.lo.y && p.y <= self.hi.y) {
            return None;
        }
        let mut grid = self.grids[0];
        let cell = loop {
            // `as usize` saturates (a point a rounding below a grid's origin
            // goes to its first cell) and `min` clamps at the other end; the
            // cells were grown at build time to cover both.
            let ix = (((p.x - grid.origin.x) * grid.inv_cell.x) as usize).min(grid.nx as usize - 1);
            let iy = (((p.y - grid.origin.y) * grid.inv_cell.y) as usize).min(grid.ny as usize - 1);
            let cell = grid.first as usize + iy * grid.nx as usize + ix;
            match self.child[cell] {
                LEAF => break cell,
                g => grid = self.grids[g as usize],
            }
        };
        let (s, e) = (self.start[cell] as usize, self.start[cell + 1] as usize);
        self.ids[s..e].iter().find_map(|&t| {
            let k = &self.corners[t as usize];
            barycentric_within(k, p).map(|l| (t, l))
        })
    }
}

/// The barycentric coordinates of `p` in `k` if all are at least
/// `-SIDE_SLACK`: the same operations as `basis::barycentric`, stopping at
/// the first coordinate too far below zero.
#[inline(always)]
fn barycentric_within(k: &Corners, p: DVec2) -> Option<[f64; 3]> {
    let l0 = area2(p, k.b, k.c) / k.whole;
    if !(l0 >= -SIDE_SLACK) {
        return None;
    }
    let l1 = area2(k.a, p, k.c) / k.whole;
    if !(l1 >= -SIDE_SLACK) {
        return None;
    }
    let l2 = area2(k.a, k.b, p) / k.whole;
    if !(l2 >= -SIDE_SLACK) {
        return None;
    }
    Some([l0, l1, l2])
}

#[inline(never)]
fn orient_exact(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    crate::geometry::polygon2d::orient(a, b, c)
}

/// Whether triangle `k` (non-degenerate) meets the closed box `[lo, hi]`,
/// exactly for the given coordinates: the boxes overlap and no side of the
/// triangle has the whole box strictly outside (separating axes; for two
/// convex polygons the box's axes and the triangle's side normals suffice).
fn meets_box(k: &Corners, lo: DVec2, hi: DVec2) -> bool {
    let tlo = k.a.min(k.b).min(k.c);
    let thi = k.a.max(k.b).max(k.c);
    if tlo.x > hi.x || tlo.y > hi.y || thi.x < lo.x || thi.y < lo.y {
        return false;
    }
    let box_corners = [lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)];
    let sign = k.whole.signum();
    [(k.a, k.b), (k.b, k.c), (k.c, k.a)].iter().all(|&(u, v)| {
        box_corners
            .iter()
            .any(|&q| orient_exact(u, v, q) * sign >= 0.0)
    })
}

/// Area of triangle `k` inside the box `[lo, hi]` (floating point: it only
/// orders a cell's triangles, the one most likely to hold a point first, and
/// estimates the cost of queries).
fn area_in_box(k: &Corners, lo: DVec2, hi: DVec2) -> f64 {
    // Sutherland-Hodgman against the four sides, each as `coord * s >= bound`;
    // a triangle cut by four half-planes has at most 7 corners.
    let mut poly = [DVec2::ZERO; 8];
    let mut next = [DVec2::ZERO; 8];
    poly[..3].copy_from_slice(&[k.a, k.b, k.c]);
    let mut n = 3;
    for (axis, s, bound) in [
        (0, 1.0, lo.x),
        (0, -1.0, -hi.x),
        (1, 1.0, lo.y),
        (1, -1.0, -hi.y),
    ] {
        let inside = |p: DVec2| p[axis] * s >= bound;
        let mut m = 0;
        for i in 0..n {
            let (p, q) = (poly[i], poly[(i + 1) % n]);
            if inside(p) {
                next[m] = p;
                m += 1;
            }
            if inside(p) != inside(q) {
                let t = (bound * s - p[axis]) / (q[axis] - p[axis]);
                next[m] = p + (q - p) * t;
                m += 1;
            }
        }
        std::mem::swap(&mut poly, &mut next);
        n = m;
        if n == 0 {
            return 0.0;
        }
    }
    crate::geometry::polygon2d::signed_area(&poly[..n]).abs()
}

/// A cell's triangles with their areas in it, largest first.
type List = Vec<(f64, u32)>;

/// Expected triangle tests for a uniformly random point in a cell of area
/// `area` listing `list`: a point in the `i`-th triangle takes `i + 1`, one
/// in none takes them all.
fn cost(list: &List, area: f64) -> f64 {
    let mut covered = 0.0;
    let mut tests = 0.0;
    for (i, &(a, _)) in list.iter().enumerate() {
        let f = a / area;
        tests += (i + 1) as f64 * f;
        covered += f;
    }
    tests + list.len() as f64 * (1.0 - covered).max(0.0)
}

/// Builds the grids depth first; each cell's list lives in `lists` until
/// [`Builder::finish`] flattens them.
struct Builder {
    corners: Vec<Corners>,
    grids: Vec<Grid>,
    /// Per grid: its cell size (build time only).
    cell_size: Vec<DVec2>,
    child: Vec<u32>,
    lists: Vec<Vec<u32>>,
    /// How far every cell is grown when deciding which triangles meet it.
    margin: f64,
    lo: DVec2,
    hi: DVec2,
    root_area: f64,
    n_valid: f64,
}

impl Builder {
    fn new(corners: Vec<Corners>, valid: &[u32]) -> Builder {
        let (mut lo, mut hi) = (DVec2::INFINITY, DVec2::NEG_INFINITY);
        for &t in valid {
            let k = &corners[t as usize];
            lo = lo.min(k.a).min(k.b).min(k.c);
            hi = hi.max(k.a).max(k.b).max(k.c);
        }
        let mut builder = Builder {
            corners,
            grids: Vec::new(),
            cell_size: Vec::new(),
            child: Vec::new(),
            lists: Vec::new(),
            margin: 0.0,
            lo: DVec2::ONE,
            hi: DVec2::ZERO,
            root_area: 1.0,
            n_valid: valid.len() as f64,
        };
        if valid.is_empty() {
            // An empty box rejects every point before any grid is read.
            return builder;
        }
        // The margin covers, with a wide safety factor: the rounding of a
        // point's cell index (a few ulps of the coordinates and of the grid's
        // extent), and how far outside a triangle a point it accepts can be
        // (`SIDE_SLACK` of a height, twice that for the filter's rounding).
        let extent = (hi - lo).max_element();
        let scale = lo.abs().max(hi.abs()).max_element();
        builder.margin = 1e-9 * (extent + scale);
        // Points farther than the margin outside the box are in no triangle.
        builder.lo = lo - DVec2::splat(builder.margin);
        builder.hi = hi + DVec2::splat(builder.margin);
        let size = builder.hi - builder.lo;
        builder.root_area = size.x * size.y;
        let cells = (valid.len() as f64 * ROOT_CELLS_PER_TRIANGLE).clamp(1.0, MAX_ROOT_CELLS);
        // Square cells: nx / ny = size.x / size.y, nx * ny = cells.
        let nx = (cells * size.x / size.y).sqrt().round().clamp(1.0, cells) as usize;
        let ny = (cells / nx as f64).round().max(1.0) as usize;
        let lists = builder.bin(builder.lo, size, nx, ny, valid.iter().copied());
        builder.add_grid(builder.lo, size, nx, ny, 0, lists);
        builder
    }

    /// The lists of the cells of an `nx x ny` grid over the box at `origin`
    /// of `size`: the `candidates` meeting each cell (grown by the margin).
    fn bin(
        &self,
        origin: DVec2,
        size: DVec2,
        nx: usize,
        ny: usize,
        candidates: impl Iterator<Item = u32>,
    ) -> Vec<List> {
        let cell = size / DVec2::new(nx as f64, ny as f64);
        let m = DVec2::splat(self.margin);
        let index = |x: f64, n: usize| (x.max(0.0) as usize).min(n - 1);
        let mut lists = vec![List::new(); nx * ny];
        for t in candidates {
            let k = &self.corners[t as usize];
            // Only the cells whose grown box meets the triangle's bounding box.
            let tlo = (k.a.min(k.b).min(k.c) - m - origin) / cell;
            let thi = (k.a.max(k.b).max(k.c) + m - origin) / cell;
            for iy in index(tlo.y, ny)..=index(thi.y, ny) {
                for ix in index(tlo.x, nx)..=index(thi.x, nx) {
                    let clo = origin + cell * DVec2::new(ix as f64, iy as f64);
                    let chi = clo + cell;
                    if meets_box(k, clo - m, chi + m) {
                        lists[iy * nx + ix].push((area_in_box(k, clo, chi), t));
                    }
                }
            }
        }
        for list in &mut lists {
            list.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
        }
        lists
    }

    /// Adds the grid of `lists` (as [`Builder::bin`] made them), splitting
    /// the cells where that pays (recursively); returns its id.
    fn add_grid(
        &mut self,
        origin: DVec2,
        size: DVec2,
        nx: usize,
        ny: usize,
        depth: u32,
        lists: Vec<List>,
    ) -> u32 {
        let id = self.grids.len() as u32;
        let cell = size / DVec2::new(nx as f64, ny as f64);
        let first = self.child.len();
        self.grids.push(Grid {
            origin,
            inv_cell: DVec2::ONE / cell,
            nx: nx as u32,
            ny: ny as u32,
            first: first as u32,
        });
        self.cell_size.push(cell);
        self.child.resize(first + nx * ny, LEAF);
        self.lists.resize(first + nx * ny, Vec::new());
        let area = cell.x * cell.y;
        for (c, list) in lists.into_iter().enumerate() {
            let here = cost(&list, area);
            if depth < MAX_DEPTH && here > MIN_SPLIT_COST {
                let (clo, chi) = self.cell_box(id, c % nx, c / nx);
                let side = ((list.len() as f64 / SUB_TARGET).sqrt().ceil() as usize)
                    .clamp(2, MAX_SUB_SIDE);
                let sub = self.bin(clo, chi - clo, side, side, list.iter().map(|&(_, t)| t));
                let sub_area = area / (side * side) as f64;
                let there = sub.iter().map(|l| cost(l, sub_area)).sum::<f64>() / sub.len() as f64;
                let added = (side * side) as f64 + sub.iter().map(Vec::len).sum::<usize>() as f64
                    - list.len() as f64;
                // Tests saved per query over the whole receiver (uniform
                // points), times the triangle count, against the entries added.
                let gain = (here - there - LEVEL_COST) * area / self.root_area * self.n_valid;
                if there <= SPLIT_GAIN * here && gain >= TESTS_PER_ENTRY * added {
                    let g = self.add_grid(clo, chi - clo, side, side, depth + 1, sub);
                    self.child[first + c] = g;
                    continue;
                }
            }
            self.lists[first + c] = list.into_iter().map(|(_, t)| t).collect();
        }
        id
    }

    /// The box of cell `(ix, iy)` of grid `g`.
    fn cell_box(&self, g: u32, ix: usize, iy: usize) -> (DVec2, DVec2) {
        let grid = &self.grids[g as usize];
        let cell = self.cell_size[g as usize];
        let lo = grid.origin + cell * DVec2::new(ix as f64, iy as f64);
        (lo, lo + cell)
    }

    fn finish(self) -> TriangleLocator {
        let mut start = Vec::with_capacity(self.lists.len() + 1);
        let mut ids = Vec::with_capacity(self.lists.iter().map(Vec::len).sum());
        start.push(0);
        for list in &self.lists {
            ids.extend_from_slice(list);
            start.push(u32::try_from(ids.len()).expect("too many cell entries"));
        }
        let grids = if self.grids.is_empty() {
            // Never read: the empty box rejects every point first.
            vec![Grid {
                origin: DVec2::ZERO,
                inv_cell: DVec2::ZERO,
                nx: 1,
                ny: 1,
                first: 0,
            }]
        } else {
            self.grids
        };
        TriangleLocator {
            corners: self.corners,
            grids,
            child: self.child,
            start,
            ids,
            lo: self.lo,
            hi: self.hi,
        }
    }
}
