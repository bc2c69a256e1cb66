//! Small geometric helpers the built-in scenes are assembled from: quads,
//! chosen faces of axis-aligned boxes, convex polygons oriented away from a
//! point, and rigid placement (rotation about the vertical axis, translation).

use glam::DVec3;

use crate::geometry::newell_normal;
use crate::scene::{Polygon, Rgb};

/// One face of an axis-aligned box, named after the direction its outward normal
/// points to: `Left` = -x, `Right` = +x, `Bottom` = -y, `Top` = +y, `Back` = -z,
/// `Front` = +z.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Face {
    Left,
    Right,
    Bottom,
    Top,
    Back,
    Front,
}

impl Face {
    /// All six faces: a closed box.
    pub(super) const ALL: [Face; 6] = [
        Face::Left,
        Face::Right,
        Face::Bottom,
        Face::Top,
        Face::Back,
        Face::Front,
    ];
    /// Everything but the bottom: a box resting on another surface.
    pub(super) const NO_BOTTOM: [Face; 5] =
        [Face::Left, Face::Right, Face::Top, Face::Back, Face::Front];
    /// The four vertical faces: a post touching something above and below.
    pub(super) const SIDES: [Face; 4] = [Face::Left, Face::Right, Face::Back, Face::Front];

    /// The axis of the outward normal (0 = x, 1 = y, 2 = z) and whether it points
    /// the positive way.
    fn axis(self) -> (usize, bool) {
        match self {
            Face::Left => (0, false),
            Face::Right => (0, true),
            Face::Bottom => (1, false),
            Face::Top => (1, true),
            Face::Back => (2, false),
            Face::Front => (2, true),
        }
    }

    fn label(self) -> &'static str {
        match self {
            Face::Left => "left",
            Face::Right => "right",
            Face::Bottom => "bottom",
            Face::Top => "top",
            Face::Back => "back",
            Face::Front => "front",
        }
    }
}

/// The four corners of face `face` of the box `[lo, hi]`, counter-clockwise seen
/// from outside (the Newell normal points out of the box).
pub(super) fn box_face(lo: DVec3, hi: DVec3, face: Face) -> Vec<DVec3> {
    let (a, positive) = face.axis();
    // (u, v, a) is a cyclic permutation of (x, y, z), so u x v = +a.
    let (u, v) = ((a + 1) % 3, (a + 2) % 3);
    let level = if positive { hi[a] } else { lo[a] };
    let corner = |pu: f64, pv: f64| {
        let mut p = DVec3::ZERO;
        p[a] = level;
        p[u] = pu;
        p[v] = pv;
        p
    };
    let mut vs = vec![
        corner(lo[u], lo[v]),
        corner(hi[u], lo[v]),
        corner(hi[u], hi[v]),
        corner(lo[u], hi[v]),
    ];
    if !positive {
        vs.reverse();
    }
    vs
}

/// `vertices` in the order whose Newell normal points away from `inside`
/// (a point strictly on the inner side of the polygon's plane).
pub(super) fn facing_away_from(mut vertices: Vec<DVec3>, inside: DVec3) -> Vec<DVec3> {
    let normal = newell_normal(&vertices);
    if normal.dot(vertices[0] - inside) < 0.0 {
        vertices.reverse();
    }
    vertices
}

/// A growing list of named polygons.
#[derive(Default)]
pub(super) struct Parts {
    pub(super) polygons: Vec<Polygon>,
}

impl Parts {
    pub(super) fn new() -> Self {
        Parts::default()
    }

    /// One polygon, vertices as given.
    pub(super) fn polygon(
        &mut self,
        name: impl Into<String>,
        vertices: Vec<DVec3>,
        reflectance: Rgb,
    ) {
        self.polygons.push(
            Polygon::new(vertices)
                .named(name)
                .with_reflectance(reflectance),
        );
    }

    /// The chosen faces of the box `[lo, hi]`, normals outward, named
    /// `"{name} {face}"` (e.g. "leg 2 front").
    pub(super) fn cuboid(
        &mut self,
        name: &str,
        lo: DVec3,
        hi: DVec3,
        faces: &[Face],
        reflectance: Rgb,
    ) {
        debug_assert!(lo.cmplt(hi).all(), "{name}: empty box {lo} .. {hi}");
        for &face in faces {
            self.polygon(
                format!("{name} {}", face.label()),
                box_face(lo, hi, face),
                reflectance,
            );
        }
    }

    /// A zero-thickness rectangular panel: face `face` of the flat box `[lo, hi]`
    /// (`lo` and `hi` agree on the face's axis), its normal pointing along `face`.
    pub(super) fn panel(
        &mut self,
        name: impl Into<String>,
        lo: DVec3,
        hi: DVec3,
        face: Face,
        reflectance: Rgb,
    ) {
        let (a, _) = face.axis();
        debug_assert_eq!(lo[a], hi[a], "a panel is flat along its normal");
        self.polygon(name, box_face(lo, hi, face), reflectance);
    }

    /// A convex polygon oriented so that its normal points away from `inside`.
    pub(super) fn convex(
        &mut self,
        name: impl Into<String>,
        vertices: Vec<DVec3>,
        inside: DVec3,
        reflectance: Rgb,
    ) {
        self.polygon(name, facing_away_from(vertices, inside), reflectance);
    }

    /// Append `other` rotated by `angle_deg` about the vertical axis (right-handed
    /// about +y, i.e. counter-clockwise seen from above: +z turns towards +x),
    /// then translated by `offset`. Heights are not touched, so a part
    /// resting on the floor (y = 0) still touches it exactly.
    pub(super) fn place(&mut self, other: Parts, angle_deg: f64, offset: DVec3) {
        let (sin, cos) = if angle_deg == 0.0 {
            (0.0, 1.0)
        } else {
            angle_deg.to_radians().sin_cos()
        };
        for mut polygon in other.polygons {
            for v in &mut polygon.vertices {
                let (x, z) = (v.x * cos + v.z * sin, -v.x * sin + v.z * cos);
                *v = DVec3::new(x + offset.x, v.y + offset.y, z + offset.z);
            }
            self.polygons.push(polygon);
        }
    }

    pub(super) fn len(&self) -> usize {
        self.polygons.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_faces_point_outward() {
        let (lo, hi) = (DVec3::new(-1.0, 0.0, 2.0), DVec3::new(1.0, 0.5, 3.0));
        let centre = 0.5 * (lo + hi);
        for face in Face::ALL {
            let vs = box_face(lo, hi, face);
            let n = newell_normal(&vs);
            let (a, positive) = face.axis();
            assert!(n.dot(vs[0] - centre) > 0.0, "{face:?}");
            assert_eq!(n[a] > 0.0, positive, "{face:?}");
            assert_eq!(n.length(), n.abs().max_element(), "{face:?} axis-aligned");
        }
    }

    #[test]
    fn facing_away_from_reverses_when_needed() {
        let tri = vec![DVec3::ZERO, DVec3::X, DVec3::Z];
        // Newell normal of (0, x, z) is -y.
        assert!(newell_normal(&tri).y < 0.0);
        assert!(newell_normal(&facing_away_from(tri.clone(), DVec3::new(0.1, -1.0, 0.1))).y > 0.0);
        assert_eq!(
            facing_away_from(tri.clone(), DVec3::new(0.1, 1.0, 0.1)),
            tri
        );
    }

    #[test]
    fn place_keeps_heights_and_rotates_counter_clockwise() {
        let mut a = Parts::new();
        a.polygon(
            "t",
            vec![
                DVec3::new(0.0, 0.0, 1.0),
                DVec3::new(1.0, 0.0, 1.0),
                DVec3::new(0.0, 2.0, 1.0),
            ],
            [0.5; 3],
        );
        let mut b = Parts::new();
        b.place(a, 90.0, DVec3::new(10.0, 0.0, 0.0));
        let v = b.polygons[0].vertices[0];
        assert!((v - DVec3::new(11.0, 0.0, 0.0)).length() < 1e-12);
        assert_eq!(b.polygons[0].vertices[2].y, 2.0);
    }
}
