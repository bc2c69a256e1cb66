//! Closed solids as the light sees them (module documentation of `scene`,
//! *Lights*): a solid wholly in front of the light's plane receives no
//! light inside it, so the sides of its polygons facing in, and polygons
//! buried in it, are sealed.

use glam::DVec3;

use super::Scene;

impl Scene {
    /// Whether closed solid `s`
    /// ([`Topology::solid`](crate::topology::Topology::solid)) lies wholly on
    /// the lit side of the light's plane, beyond the weld distance: then the
    /// light is outside it, and every segment from a point inside it to the
    /// light leaves it through one of its polygons.
    pub fn solid_before_light(&self, s: u32) -> bool {
        let [lo, hi] = self.topology().solid_bounds(s);
        let weld = self.shared.tolerance.weld;
        (0..8).all(|k| {
            let corner = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            self.light().plane.signed_distance(corner) > weld
        })
    }
    /// Whether polygon `id` lies strictly inside a convex closed solid in
    /// front of the light
    /// ([`Topology::buried_in`](crate::topology::Topology::buried_in),
    /// [`Self::solid_before_light`]): it receives no light on either side,
    /// hides nothing that solid does not, and every event of its edges and
    /// vertices is hidden by that solid.
    pub fn buried(&self, id: u32) -> bool {
        self.topology()
            .buried_in(id)
            .is_some_and(|s| self.solid_before_light(s))
    }
    /// Whether the side of polygon `id` whose normal is `normal` lies inside
    /// a closed solid in front of the light ([`Self::solid_before_light`]):
    /// the side faces into its own solid, or the polygon is
    /// [buried](Self::buried) in another; no light reaches it.
    pub fn sealed_side(&self, id: u32, normal: DVec3) -> bool {
        if self.buried(id) {
            return true;
        }
        let Some((s, sign)) = self.solid_side(id) else {
            return false;
        };
        let outward = self.geometry(id as usize).plane.normal * sign;
        normal.dot(outward) < 0.0 && self.solid_before_light(s)
    }
    /// The closed solid of polygon `id` and the sign that turns the polygon's
    /// right-hand normal outward
    /// ([`Topology::solid_faces_out`](crate::topology::Topology::solid_faces_out)).
    pub fn solid_side(&self, id: u32) -> Option<(u32, f64)> {
        let topo = self.topology();
        let s = topo.solid(id)?;
        Some((s, if topo.solid_faces_out(s) { 1.0 } else { -1.0 }))
    }
}
