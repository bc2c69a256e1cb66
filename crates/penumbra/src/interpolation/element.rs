//! The elements of an interpolant (Sec. VI-B): a Lagrange triangle of a
//! face, linear, quadratic or mixed (Fig. 16), with its error estimate
//! (Sec. VI-D), and the bi-quadratic element of a cell of the structured
//! sampling (Sec. IV).

use super::{basis, grid, Degree, Triangle};

/// One element: a triangle of a face, its degree and its node values.
#[derive(Clone, Copy, Debug)]
pub struct Element {
    /// The triangle (node ids of the receiver's map) and its face.
    pub triangle: Triangle,
    /// Linear or quadratic.
    pub degree: Degree,
    /// Exact irradiance at the nodes: vertices 0, 1, 2, then (quadratic) the
    /// midpoints of sides 01, 12, 20.
    pub values: [f64; 6],
    /// Which sides (01, 12, 20) are quadratic (Sec. VI-B, Fig. 16): all for a
    /// quadratic element, none for a linear one, some for a mixed one, whose
    /// midpoint value on a linear side is the mean of its ends.
    pub quadratic_sides: [bool; 3],
    /// The bi-quadratic cell the triangle is half of, if any (an index into
    /// [`ReceiverInterpolant::cells`](super::ReceiverInterpolant::cells)):
    /// its value is then the cell's.
    pub cell: Option<u32>,
    /// The singular element of the triangle, if it is at a singular vertex
    /// in penumbra (an index into
    /// [`ReceiverInterpolant::singular`](super::ReceiverInterpolant::singular)):
    /// its value is then that element's.
    pub singular: Option<u32>,
}

/// A bi-quadratic tensor-product element on a cell of the structured
/// sampling entirely in light (Sec. IV), covering two triangles.
#[derive(Clone, Copy, Debug)]
pub struct CellElement {
    /// The cell's corners and triangles.
    pub grid_cell: grid::GridCell,
    /// Its geometry.
    pub cell: basis::Cell,
    /// Exact irradiance at its nine nodes, in [`basis::CELL_NODES`] order.
    pub values: [f64; 9],
}

impl Element {
    /// The element's error estimate (Sec. VI-D): for a linear element the
    /// bound `B` of Eq. 6, the spread of its vertex values (a bound where
    /// irradiance is monotone along its sides and extreme at its vertices);
    /// for a quadratic one the larger of `B` and the differences between each
    /// side's midpoint value and its end values.
    ///
    /// ```
    /// use penumbra::interpolation::{Degree, Element, Triangle};
    /// let e = Element {
    ///     triangle: Triangle { nodes: [0, 1, 2], face: 0 },
    ///     degree: Degree::Linear,
    ///     values: [1.0, 0.5, 0.75, 0.0, 0.0, 0.0],
    ///     quadratic_sides: [false; 3],
    ///     cell: None,
    ///     singular: None,
    /// };
    /// assert_eq!(e.error_bound(), 0.5);
    /// ```
    pub fn error_bound(&self) -> f64 {
        let v = self.values;
        match self.degree {
            Degree::Linear => basis::vertex_bound([v[0], v[1], v[2]]),
            Degree::Quadratic => basis::midpoint_estimate(&v, self.quadratic_sides),
        }
    }
}
