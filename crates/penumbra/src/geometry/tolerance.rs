use serde::Serialize;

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
/// | `horizon` | `1e-12 D` | a light vertex this close to a receiver's plane lies in it |
///
/// Orientation questions (which side of a line or plane) are never answered with a
/// tolerance: they use the adaptive exact predicates of the `robust` crate.
///
/// ```
/// let tol = penumbra::geometry::Tolerance::for_diameter(10.0);
/// assert_eq!(tol.weld, 1e-8);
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
    /// Distance within which a light vertex lies in a receiver's plane (on its horizon).
    pub horizon: f64,
}

impl Tolerance {
    /// The policy for a scene of the given diameter (a non-positive diameter is taken as 1).
    pub fn for_diameter(diameter: f64) -> Self {
        let d = if diameter.is_finite() && diameter > 0.0 {
            diameter
        } else {
            1.0
        };
        Tolerance {
            diameter: d,
            weld: 1e-9 * d,
            planarity: 1e-6 * d,
            point_on_polygon: 1e-7 * d,
            ray_epsilon: 1e-9 * d,
            horizon: 1e-12 * d,
        }
    }
}
