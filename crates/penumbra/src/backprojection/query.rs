use glam::DVec3;
use thiserror::Error;

use crate::geometry::{normalize_robust, polygon2d};
use crate::scene::Scene;
use crate::topology::PolygonId;

/// A receiver point: where irradiance is wanted, the receiver's unit normal,
/// and the polygon it lies on (excluded from the occluders), if any.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Query {
    /// The point.
    pub point: DVec3,
    /// Unit normal of the receiving surface at the point.
    pub normal: DVec3,
    /// The polygon the point lies on.
    pub receiver: Option<PolygonId>,
}

/// Why a query could not be formed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum QueryError {
    /// No polygon contains the point and no normal was given (coordinates: world).
    #[error("point ({x}, {y}, {z}) lies on no polygon of scene '{scene}'{hint}; give its normal with --normal nx,ny,nz")]
    NotOnSurface {
        /// x
        x: f64,
        /// y
        y: f64,
        /// z
        z: f64,
        /// Scene name.
        scene: String,
        /// Where the nearest polygon is.
        hint: String,
    },
    /// A coordinate or the normal is not usable.
    #[error("invalid query: {0}")]
    Invalid(String),
}

impl Query {
    /// A query with an explicit normal (normalised here, robustly: any finite
    /// normal with a component of at least `f64::MIN_POSITIVE` in magnitude
    /// gives its direction); `receiver` is optional.
    pub fn new(
        point: DVec3,
        normal: DVec3,
        receiver: Option<PolygonId>,
    ) -> Result<Query, QueryError> {
        if !point.is_finite() {
            return Err(QueryError::Invalid(format!(
                "point {point} has a NaN or infinite coordinate"
            )));
        }
        let Some(unit) = normalize_robust(normal) else {
            return Err(QueryError::Invalid(format!(
                "normal {normal} is zero, subnormal, NaN or infinite"
            )));
        };
        Ok(Query {
            point,
            normal: unit,
            receiver,
        })
    }

    /// A query at a point on a scene polygon, with that polygon's normal turned
    /// towards the light's side (receivers are two-sided). The point is in the
    /// scene's local frame (`crate::scene` module documentation); the error
    /// names it in world coordinates.
    pub fn on_scene(scene: &Scene, point: DVec3) -> Result<Query, QueryError> {
        if !point.is_finite() {
            return Err(QueryError::Invalid(format!(
                "point {point} has a NaN or infinite coordinate"
            )));
        }
        match containing_polygon(scene, point) {
            Some(id) => Ok(Self::on_polygon(scene, id, point)),
            None => {
                let hint = nearest_polygon(scene, point)
                    .map(|(id, d)| {
                        format!(
                            " (nearest: {} at distance {d:.3e})",
                            scene.polygon_label(id as usize)
                        )
                    })
                    .unwrap_or_default();
                let world = scene.to_world(point);
                Err(QueryError::NotOnSurface {
                    x: world.x,
                    y: world.y,
                    z: world.z,
                    scene: scene.name().into(),
                    hint,
                })
            }
        }
    }

    /// A query at a point of polygon `id`, normal turned towards the light's side.
    pub fn on_polygon(scene: &Scene, id: PolygonId, point: DVec3) -> Query {
        let n = scene.geometry(id as usize).plane.normal;
        let towards_light = (scene.light().centroid - point).dot(n) >= 0.0;
        Query {
            point,
            normal: if towards_light { n } else { -n },
            receiver: Some(id),
        }
    }
}

/// The polygon containing `p` within the scene's point-on-polygon tolerance,
/// preferring the nearest plane, then the lowest id.
pub fn containing_polygon(scene: &Scene, p: DVec3) -> Option<PolygonId> {
    let tol = scene.tolerance().point_on_polygon;
    let mut best: Option<(f64, PolygonId)> = None;
    scene.bvh().for_each_candidate(
        |b| (p.cmpge(b.min - tol) & p.cmple(b.max + tol)).all(),
        |id| {
            let g = scene.geometry(id as usize);
            let d = g.plane.signed_distance(p).abs();
            if d > tol || best.is_some_and(|(bd, bid)| (bd, bid) < (d, id)) {
                return;
            }
            let local = g.frame.to_local(p);
            if polygon2d::winding_number(&g.local, local) != 0
                || polygon2d::distance_to_boundary(&g.local, local) <= tol
            {
                best = Some((d, id));
            }
        },
    );
    best.map(|b| b.1)
}

/// Brute-force nearest polygon (only for error messages).
fn nearest_polygon(scene: &Scene, p: DVec3) -> Option<(PolygonId, f64)> {
    (0..scene.polygons().len())
        .map(|i| {
            let g = scene.geometry(i);
            let local = g.frame.to_local(p);
            let in_plane = if polygon2d::winding_number(&g.local, local) != 0 {
                0.0
            } else {
                polygon2d::distance_to_boundary(&g.local, local)
            };
            let d = g.plane.signed_distance(p);
            (i as PolygonId, (d * d + in_plane * in_plane).sqrt())
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_tiny_normals_keep_their_direction() {
        for scale in [1.0, 1e155, 1e300, 1e-300, f64::MIN_POSITIVE] {
            let q = Query::new(DVec3::ZERO, DVec3::new(0.0, scale, 0.0), None).unwrap();
            assert_eq!(q.normal, DVec3::Y, "scale {scale}");
            let q = Query::new(DVec3::ZERO, DVec3::new(scale, 0.0, scale), None).unwrap();
            assert!((q.normal - DVec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-15);
        }
        let n = Query::new(DVec3::ZERO, DVec3::new(3e200, -4e200, 0.0), None).unwrap();
        assert!((n.normal - DVec3::new(0.6, -0.8, 0.0)).length() < 1e-15);
    }

    #[test]
    fn unusable_normals_are_errors() {
        for n in [
            DVec3::ZERO,
            DVec3::new(0.0, 1e-310, 0.0),
            DVec3::new(f64::NAN, 1.0, 0.0),
            DVec3::new(0.0, f64::INFINITY, 0.0),
        ] {
            assert!(
                matches!(Query::new(DVec3::ZERO, n, None), Err(QueryError::Invalid(m)) if m.contains("normal")),
                "{n}"
            );
        }
    }
}
