//! How an interpolant is built: the element degree (Sec. VI-B) and the
//! stages the options switch on (structured sampling, Sec. IV; adaptive
//! subdivision, Sec. IV-A; singular elements, Sec. VI-C; degree selection,
//! Sec. VI-A; a bound on the error, Secs. IV-A, VI-C, VI-D).

use serde::Serialize;

use super::{DegreeSelection, Subdivision};

/// Polynomial degree of an element (Sec. VI-B).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Degree {
    /// Three nodes, the vertices.
    Linear,
    /// Six nodes, the vertices and the side midpoints.
    Quadratic,
}

/// How an interpolant is built.
///
/// ```
/// use penumbra::interpolation::{Degree, Options, Subdivision};
/// let o = Options { subdivision: Some(Subdivision { eps: 0.05, max_passes: 4 }), ..Options::default() };
/// assert_eq!(o.degree, Degree::Quadratic);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Degree of every element (Sec. VI-B).
    pub degree: Degree,
    /// Adaptive subdivision of the domains (Sec. IV-A), none if `None`.
    pub subdivision: Option<Subdivision>,
    /// Structured sampling of the light faces (Sec. IV): the lines through
    /// the unoccluded maximum and inflection points inserted in them, the
    /// cells entirely in light bi-quadratic.
    pub structured: bool,
    /// Refinement of the structured sampling's lines (Sec. IV, after
    /// \[11\]): until the bi-quadratic interpolant of the unoccluded
    /// irradiance is within this share of its maximum on every cell of the
    /// grid
    /// ([`structured::refined_structured_sampling`](super::structured::refined_structured_sampling));
    /// `None`: the lines of the maximum and inflection points only.
    pub structured_tol: Option<f64>,
    /// Degenerate tensor-product elements on the penumbra triangles at
    /// singular vertices (Sec. VI-C, [`singular`](super::singular)); quadratic elements only.
    pub singular: bool,
    /// Degree selection (Sec. VI-A, [`degree`](super::degree)), quadratic elements only:
    /// each side of every triangle is constant, linear or quadratic by the
    /// irradiance along it, and each triangle gets the mixed basis its sides
    /// call for (Fig. 16); the sides of cells and of triangles at singular
    /// vertices stay quadratic. None: every side of `degree`.
    pub degree_selection: Option<DegreeSelection>,
    /// A bound on the interpolant's error (W/m^2, absolute irradiance) at
    /// every point of every receiver: [`build`](super::build) and
    /// [`ReceiverInterpolant::with_options`](super::ReceiverInterpolant::with_options)
    /// then build through [`bounded`](super::bounded), refining the
    /// elements whose sampled error against the exact irradiance exceeds
    /// it (Secs. IV-A, VI-C, VI-D). None: the
    /// interpolant the other options describe, unchecked.
    pub max_error: Option<f64>,
}

/// The default [`Options::structured_tol`]: 0.2% of the receiver's
/// unoccluded maximum, about half an 8-bit level of a render exposed for it.
pub const STRUCTURED_TOL: f64 = 0.002;

impl Default for Options {
    /// Quadratic elements on the mesh with its structured sampling, the
    /// paper's combined algorithm of Table III.
    fn default() -> Options {
        Options {
            degree: Degree::Quadratic,
            subdivision: None,
            structured: true,
            structured_tol: Some(STRUCTURED_TOL),
            singular: true,
            degree_selection: None,
            max_error: None,
        }
    }
}
