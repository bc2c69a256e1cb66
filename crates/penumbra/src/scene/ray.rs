//! Ray queries against the scene's polygons, through the BVH.

use glam::DVec3;

use super::Scene;
use crate::geometry::polygon2d::winding_number;
use crate::topology::PolygonId;

impl Scene {
    /// Parameter `t` where the ray `o + t d` meets polygon `id`, if it does with
    /// `t` in `(t_min, t_max)`. Rays parallel to the polygon's plane miss.
    pub fn intersect_polygon(
        &self,
        id: PolygonId,
        o: DVec3,
        d: DVec3,
        t_min: f64,
        t_max: f64,
    ) -> Option<f64> {
        let g = self.geometry(id as usize);
        let denom = g.plane.normal.dot(d);
        if denom == 0.0 {
            return None;
        }
        let t = -g.plane.signed_distance(o) / denom;
        if !(t > t_min && t < t_max) {
            return None;
        }
        let local = g.frame.to_local(o + d * t);
        (winding_number(&g.local, local) != 0).then_some(t)
    }

    /// The first polygon hit by `o + t d`, `t` in `(t_min, t_max)`, skipping `skip`.
    pub fn first_hit(
        &self,
        o: DVec3,
        d: DVec3,
        t_min: f64,
        t_max: f64,
        skip: Option<PolygonId>,
    ) -> Option<(PolygonId, f64)> {
        self.bvh().closest_hit(o, d, t_min, t_max, |id, t_max| {
            if Some(id) == skip {
                return None;
            }
            self.intersect_polygon(id, o, d, t_min, t_max)
        })
    }

    /// Whether the open segment from `a` to `b` is blocked by some polygon other
    /// than `skip` (hits within the ray tolerance of either end are ignored).
    pub fn segment_blocked(&self, a: DVec3, b: DVec3, skip: Option<PolygonId>) -> bool {
        let d = b - a;
        let len = d.length();
        if len == 0.0 {
            return false;
        }
        let eps = self.tolerance().ray_epsilon / len;
        self.first_hit(a, d, eps, 1.0 - eps, skip).is_some()
    }
}
