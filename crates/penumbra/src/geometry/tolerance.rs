use serde::Serialize;
use thiserror::Error;

/// Largest allowed absolute value of a scene coordinate (world coordinates).
///
/// Together with [`MIN_DIAMETER`] and [`MAX_DIAMETER`] this is the numeric
/// range of the geometry. Every stage works in the scene's local frame
/// (`crate::scene::Scene::origin`), where coordinates are below `5 D`; the
/// largest products formed there are eighth powers of lengths (the squared
/// norm of a cross product of two cross products, as for the transversal of
/// two lines in EEE events). With `D <= MAX_DIAMETER = 1e31`, `(5 D)^8 < 4e252`
/// stays finite, and so does every product of world coordinates within this limit.
pub const MAX_COORDINATE: f64 = 1e30;

/// Largest allowed scene diameter; a scene within [`MAX_COORDINATE`] has a
/// diameter of at most `2 sqrt(3) 1e30`, below this.
pub const MAX_DIAMETER: f64 = 1e31;

/// Smallest allowed scene diameter: the smallest tolerance, `1e-10 D`, squared,
/// and the eighth power of `D` stay normal numbers (`1e-80`, `1e-240`), so no
/// tolerance or product of lengths underflows.
pub const MIN_DIAMETER: f64 = 1e-30;

/// A scene diameter outside [`MIN_DIAMETER`, `MAX_DIAMETER`] (or not a number).
#[derive(Clone, Copy, Debug, Error, PartialEq)]
#[error("the scene's diameter (bounding-box diagonal) {diameter:e} is outside the supported range [{MIN_DIAMETER:e}, {MAX_DIAMETER:e}]")]
pub struct DiameterError {
    /// The rejected diameter.
    pub diameter: f64,
}

/// The tolerance policy, one for the whole scene (DEVELOPERS.md "Robust geometry").
///
/// Every length tolerance is a fixed fraction of the scene's *diameter* `D` (the
/// diagonal of the bounding box of all polygons and the light), so results do not
/// change when a scene is uniformly scaled:
///
/// | field | value | used for |
/// |---|---|---|
/// | `weld` | `1e-9 D` | two vertices closer than this are one geometric vertex |
/// | `planarity` | `1e-6 D` | largest allowed distance of a polygon vertex from its plane |
/// | `point_on_polygon` | `1e-7 D` | a query point is "on" a polygon within this distance |
/// | `ray_epsilon` | `1e-9 D` | shadow and camera rays ignore hits closer than this |
///
/// `D` must lie in [`MIN_DIAMETER`, `MAX_DIAMETER`] and every coordinate within
/// [`MAX_COORDINATE`] (checked by scene validation), so that no tolerance
/// underflows and no product of coordinates overflows.
///
/// Orientation questions (which side of a line or plane) are never answered with a
/// tolerance: they use the adaptive exact predicates of the `robust` crate.
///
/// ```
/// let tol = penumbra::geometry::Tolerance::for_diameter(10.0).unwrap();
/// assert_eq!(tol.weld, 1e-8);
/// assert!(penumbra::geometry::Tolerance::for_diameter(f64::INFINITY).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tolerance {
    /// The scene diameter `D` the tolerances are scaled to.
    pub diameter: f64,
    /// Vertex welding distance.
    pub weld: f64,
    /// Planarity tolerance of polygons.
    pub planarity: f64,
    /// Distance within which a point counts as lying on a polygon.
    pub point_on_polygon: f64,
    /// Minimum hit distance along rays.
    pub ray_epsilon: f64,
}

impl Tolerance {
    /// The policy for a scene of the given diameter; a diameter outside
    /// [`MIN_DIAMETER`, `MAX_DIAMETER`] (zero, infinite or NaN included) is an error.
    pub fn for_diameter(diameter: f64) -> Result<Self, DiameterError> {
        if !(MIN_DIAMETER..=MAX_DIAMETER).contains(&diameter) {
            return Err(DiameterError { diameter });
        }
        let d = diameter;
        Ok(Tolerance {
            diameter: d,
            weld: 1e-9 * d,
            planarity: 1e-6 * d,
            point_on_polygon: 1e-7 * d,
            ray_epsilon: 1e-9 * d,
        })
    }
}
