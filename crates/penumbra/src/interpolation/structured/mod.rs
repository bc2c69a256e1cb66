//! Structured sampling of the unoccluded irradiance of a receiver (paper
//! Sec. IV, after Drettakis & Fiume \[11\]; see also Sec. II-A and Fig. 10(a);
//! `docs/ARCHITECTURE.md`, *Interpolants*).
//!
//! Before the discontinuity mesh is taken into account, the receiver is
//! treated as if nothing occluded it: its irradiance is Lambert's formula over
//! its effective source alone (the light clipped by the receiver's plane).
//! That function is conjectured unimodal for a convex light (Sec. II-A), so
//! it is segmented by
//!
//! 1. its **maximum** over the receiver polygon: the critical point where the
//!    gradient vanishes if it lies inside, else the maximum on the boundary;
//! 2. its **inflection points** along the two axes of the receiver's frame
//!    through the maximum: where the second derivative along the axis
//!    changes sign, so that the function is convex or concave between them;
//! 3. the **subdivision lines**: `u = const` and `v = const` through the
//!    maximum and through every inflection point, clipped to the receiver
//!    (Fig. 10(a)).
//!
//! Gradient and Hessian are exact: the same Lambert evaluation as
//! [`crate::irradiance`], in second-order dual numbers
//! ([`Hyper3`](crate::geometry::real::Hyper3), `geometry::real`), the analytic derivatives the
//! paper takes from the irradiance Jacobian (Sec. II-C) instead of \[11\]'s
//! numerical ones.
//!
//! Lengths are relative to the **receiver size**, the larger side of the
//! receiver's bounding box in its frame ([`receiver_size`]).
//!
//! The stages, in data-flow order: the field and its derivatives
//! (`field`: [`UnoccludedField`]), the receiver polygon (`polygon`: its
//! size and the lines clipped to it), the maximum (`maximum`), the
//! inflection points (`inflections`, both through the bracketed zeros of
//! `roots`), and the refinement of the lines (`refinement`).
//!
//! ```
//! use penumbra::events::Receiver;
//! use penumbra::interpolation::structured::structured_sampling;
//! use penumbra::scene::builtin;
//! let scene = builtin::load("simple-desk", 0).unwrap();
//! let r = Receiver::new(&scene, 0);
//! let s = structured_sampling(&scene, &r).unwrap();
//! assert!(s.max_value > 0.0);
//! assert!(s.u_lines.contains(&s.maximum.x) && s.v_lines.contains(&s.maximum.y));
//! assert!(s.u_lines.windows(2).all(|w| w[0] < w[1]));
//! ```

mod field;
mod inflections;
mod maximum;
mod polygon;
mod refinement;
mod roots;

use glam::DVec2;

use crate::events::Receiver;
use crate::scene::Scene;
pub use field::{Local2, UnoccludedField};
use inflections::axis_inflections;
pub use polygon::{line_intervals, receiver_size};
use refinement::refine;

/// The structured sampling of one receiver (paper Sec. IV, Fig. 10(a)):
/// the maximum of its unoccluded irradiance, the inflection points along the
/// frame's axes through it, and the subdivision lines. Everything is in the
/// receiver's 2D frame ([`Receiver::frame`]).
///
/// ```
/// use penumbra::events::Receiver;
/// use penumbra::interpolation::structured::structured_sampling;
/// use penumbra::scene::builtin;
/// let scene = builtin::load("cornell-box", 0).unwrap();
/// let floor = Receiver::new(&scene, 0);
/// let s = structured_sampling(&scene, &floor).unwrap();
/// // The lines through the maximum are among the subdivision lines.
/// assert!(s.u_lines.contains(&s.maximum.x));
/// assert_eq!(s.u_lines.len(), s.u_inflections.len() + 1);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct StructuredSampling {
    /// Where the unoccluded irradiance is largest over the receiver polygon.
    pub maximum: DVec2,
    /// The unoccluded irradiance there.
    pub max_value: f64,
    /// Whether the maximum is the interior critical point (the gradient
    /// vanishes there) rather than a point of the boundary.
    pub interior_maximum: bool,
    /// `u` of the inflection points on the line `v = maximum.y`, sorted.
    pub u_inflections: Vec<f64>,
    /// `v` of the inflection points on the line `u = maximum.x`, sorted.
    pub v_inflections: Vec<f64>,
    /// `u` of the lines added by refinement ([`refined_structured_sampling`]), sorted.
    pub u_refined: Vec<f64>,
    /// `v` of the lines added by refinement, sorted.
    pub v_refined: Vec<f64>,
    /// The subdivision lines `u = const`: `maximum.x`,
    /// [`Self::u_inflections`] and [`Self::u_refined`], sorted.
    pub u_lines: Vec<f64>,
    /// The subdivision lines `v = const`: `maximum.y`,
    /// [`Self::v_inflections`] and [`Self::v_refined`], sorted.
    pub v_lines: Vec<f64>,
}

impl StructuredSampling {
    /// The subdivision lines clipped to the receiver polygon (Fig. 10(a)):
    /// the `u = const` lines first, then the `v = const` ones, each as the
    /// segments of it inside the polygon (several where it is not convex).
    ///
    /// ```
    /// use penumbra::events::Receiver;
    /// use penumbra::interpolation::structured::structured_sampling;
    /// use penumbra::scene::builtin;
    /// let scene = builtin::load("simple-desk", 0).unwrap();
    /// let r = Receiver::new(&scene, 0);
    /// let s = structured_sampling(&scene, &r).unwrap();
    /// let segments = s.segments(&r);
    /// assert!(segments.len() >= s.u_lines.len() + s.v_lines.len());
    /// ```
    pub fn segments(&self, receiver: &Receiver) -> Vec<(DVec2, DVec2)> {
        let poly = &receiver.local;
        let along = |origin: DVec2, dir: DVec2| {
            line_intervals(poly, origin, dir)
                .into_iter()
                .map(move |(t0, t1)| (origin + dir * t0, origin + dir * t1))
        };
        let verticals = self
            .u_lines
            .iter()
            .flat_map(|&u| along(DVec2::new(u, 0.0), DVec2::Y));
        let horizontals = self
            .v_lines
            .iter()
            .flat_map(|&v| along(DVec2::new(0.0, v), DVec2::X));
        verticals.chain(horizontals).collect()
    }
}

/// The structured sampling of `receiver` (paper Sec. IV, Fig. 10(a)): the
/// maximum of its unoccluded irradiance, the inflection points along the
/// frame's axes through it and the subdivision lines; `None` when no light
/// reaches the receiver.
///
/// ```
/// use penumbra::events::Receiver;
/// use penumbra::interpolation::structured::{structured_sampling, UnoccludedField};
/// use penumbra::scene::builtin;
/// let scene = builtin::load("simple-desk", 4).unwrap();
/// let top = Receiver::new(&scene, 0);
/// let s = structured_sampling(&scene, &top).unwrap();
/// if s.interior_maximum {
///     // The gradient vanishes at the interior maximum.
///     let f = UnoccludedField::new(&scene, &top).unwrap();
///     let g = f.derivatives(s.maximum).gradient;
///     assert!(g.length() <= 1e-9 * s.max_value);
/// }
/// ```
pub fn structured_sampling(scene: &Scene, receiver: &Receiver) -> Option<StructuredSampling> {
    refined_structured_sampling(scene, receiver, None)
}

/// The largest unoccluded irradiance over every receiver of the scene (the
/// maximum of [`structured_sampling`] without its inflections and lines):
/// the scene's irradiance scale, of which the tolerances of degree
/// selection are shares (Sec. VI-A; the paper's irradiance unit is its own).
///
/// ```
/// use penumbra::interpolation::structured::irradiance_scale;
/// let scene = penumbra::scene::builtin::load("simple-desk", 0).unwrap();
/// let scale = irradiance_scale(&scene);
/// assert!(scale > 0.0 && scale < 1.0); // W/m^2, a light of radiance 1
/// ```
pub fn irradiance_scale(scene: &Scene) -> f64 {
    use rayon::prelude::*;
    (0..scene.polygons().len() as u32)
        .into_par_iter()
        .filter_map(|id| {
            let receiver = Receiver::new(scene, id);
            let field = UnoccludedField::new(scene, &receiver)?;
            let size = receiver_size(&receiver.local);
            (size > 0.0).then(|| maximum::over_polygon(&field, &receiver.local, size).1)
        })
        .filter(|v| v.is_finite())
        .fold(|| 0.0, f64::max)
        .reduce(|| 0.0, f64::max)
}

/// [`structured_sampling`], with the lines refined (if `tol` is given)
/// until the bi-quadratic interpolant of the unoccluded irradiance over
/// every cell of the grid is within `tol` times its maximum
/// ([`StructuredSampling::max_value`]) of it, as \[11\]'s structured
/// sampling refines its cells until an error bound holds. The refinement
/// halves the intervals between lines that fail (the lines of the maximum
/// and inflections stay), at most 8 times, never below `1/512` of the
/// receiver size.
///
/// ```
/// use penumbra::events::Receiver;
/// use penumbra::interpolation::structured::refined_structured_sampling;
/// use penumbra::scene::builtin;
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let floor = Receiver::new(&scene, 0);
/// let coarse = refined_structured_sampling(&scene, &floor, None).unwrap();
/// let fine = refined_structured_sampling(&scene, &floor, Some(1e-3)).unwrap();
/// assert!(coarse.u_refined.is_empty());
/// assert!(fine.u_lines.len() > coarse.u_lines.len());
/// // The lines of the maximum and inflections are all kept.
/// assert!(coarse.u_lines.iter().all(|u| fine.u_lines.contains(u)));
/// ```
pub fn refined_structured_sampling(
    scene: &Scene,
    receiver: &Receiver,
    tol: Option<f64>,
) -> Option<StructuredSampling> {
    let field = UnoccludedField::new(scene, receiver)?;
    let poly = &receiver.local;
    let size = receiver_size(poly);
    if !(size > 0.0) {
        return None;
    }
    let (maximum, max_value, interior_maximum) = maximum::over_polygon(&field, poly, size);
    if !(max_value > 0.0) {
        return None;
    }
    let u_inflections = axis_inflections(&field, poly, maximum, DVec2::X, size);
    let v_inflections = axis_inflections(&field, poly, maximum, DVec2::Y, size);
    let lines = |through: f64, inflections: &[f64], refined: &[f64]| {
        let mut l = inflections.to_vec();
        l.extend_from_slice(refined);
        l.push(through);
        l.sort_by(f64::total_cmp);
        l.dedup();
        l
    };
    let [u_refined, v_refined] = match tol {
        Some(tol) => {
            let (u, v) = (
                lines(maximum.x, &u_inflections, &[]),
                lines(maximum.y, &v_inflections, &[]),
            );
            refine(&field, poly, [&u, &v], tol * max_value, size)
        }
        None => [Vec::new(), Vec::new()],
    };
    Some(StructuredSampling {
        maximum,
        max_value,
        interior_maximum,
        u_lines: lines(maximum.x, &u_inflections, &u_refined),
        v_lines: lines(maximum.y, &v_inflections, &v_refined),
        u_inflections,
        v_inflections,
        u_refined,
        v_refined,
    })
}
