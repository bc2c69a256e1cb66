//! Tessellated smooth objects on a floor, the kind of geometry real models are
//! made of: every family is a triangle mesh of about `N` triangles over a
//! 3 x 3 m floor, resting on it (`ball-N`, `torus-N`, ...) or floating 5 cm
//! above it (`ball-float-N`, ...), under one of four lights (position 0: the
//! 0.4 x 0.3 m light 1.5 m up; 1: a small 0.1 x 0.1 m light; 2: a large
//! 1.2 x 0.9 m light 1.6 m up, whose penumbra swallows the object; 3: a
//! 0.4 x 0.3 m light off to one side, 1.4 m up, for scenes of several lights
//! such as `--light 0 --light 1 --light 2 --light 3`).
//!
//! A smooth surface tessellated finely has many silhouette edges seen nearly
//! edge-on from the light, whose EV and EEE events are close to tangent to one
//! another: the families exist to mesh that at every size (see the README's
//! section on smooth objects). The shapes:
//!
//! * `ball`: a UV sphere, each quad split in two, resting on its pole vertex;
//! * `torus`: a ring lying flat, resting on a ring of its edges;
//! * `cylinder`: lying on its side, axis turned in the floor's plane, resting
//!   on one line of edges, with fan-tessellated end caps;
//! * `vase`: a teapot-like closed surface of revolution (a foot, a bulging
//!   body, a waisted shoulder, a domed lid with a knob), standing on its foot
//!   (the foot's disc lies in the floor's plane);
//! * `figure`: a character-like union of interpenetrating parts (an
//!   ellipsoid body, a head, two legs standing on their caps, two arms held
//!   out and down).
//!
//! ```
//! use penumbra::scene::builtin;
//! let scene = builtin::load("torus-400", 0).unwrap();
//! assert!(scene.polygons().iter().skip(1).all(|p| p.vertices.len() == 3));
//! assert!(builtin::load("figure-float-2000", 2).is_ok());
//! ```

use std::f64::consts::{PI, TAU};

use glam::DVec3;

use super::family::Family;
use super::shapes::{Face, Parts};
use super::view;
use crate::geometry::newell_normal;
use crate::scene::{Light, Rgb, SceneDescription};

const COLOUR: Rgb = [0.6, 0.5, 0.35];
/// Gap between a floating object's lowest point and the floor (m).
const FLOAT_GAP: f64 = 0.05;
/// Where an object's centre is over the floor (x, z; m): off the light's axis,
/// so no shadow edge of one side coincides with another by symmetry.
const AT: [f64; 2] = [0.11, 0.07];
/// Longitude of the first meridian (rad) of a surface of revolution whose
/// contact with the floor does not depend on it: no meridian plane is parallel
/// to an edge of the light.
const TWIST: f64 = 0.1;

/// The light of position `light` (see the module's documentation).
fn light(position: usize) -> Light {
    let (sx, sz, y, x, z) = match position {
        0 => (0.4, 0.3, 1.5, 0.0, 0.0),
        1 => (0.1, 0.1, 1.5, 0.0, 0.0),
        2 => (1.2, 0.9, 1.6, 0.15, -0.1),
        _ => (0.4, 0.3, 1.4, -0.6, 0.45),
    };
    super::room::horizontal_light(sx, sz, y, x, z)
}

/// A solid of revolution: a profile in the (radius, height) half-plane,
/// traversed counter-clockwise around the solid's cross-section (so its
/// outward normal is the tangent turned clockwise), swept around an axis.
struct Revolution {
    /// Profile points `(r, h)`; a point with `r = 0` is a pole. A closed
    /// profile (a torus) repeats its first point last.
    profile: Vec<(f64, f64)>,
    /// Meridians around the axis.
    slices: usize,
    /// Longitude of the first meridian (rad).
    twist: f64,
    centre: DVec3,
    /// Unit axis `a` and two unit radial directions `u`, `w` (with `u x w =
    /// a`), each radial one scaled by the solid's stretch along it.
    a: DVec3,
    u: DVec3,
    w: DVec3,
}

impl Revolution {
    /// A solid of revolution about the vertical axis through `centre`.
    fn upright(profile: Vec<(f64, f64)>, slices: usize, centre: DVec3) -> Self {
        Revolution {
            profile,
            slices,
            twist: TWIST,
            centre,
            a: DVec3::Y,
            u: DVec3::Z,
            w: DVec3::X,
        }
    }

    /// The same solid with its axis along the unit vector `axis`.
    fn along(mut self, axis: DVec3) -> Self {
        let axis = axis.normalize();
        let helper = if axis.y.abs() < 0.9 {
            DVec3::Y
        } else {
            DVec3::X
        };
        self.u = helper.cross(axis).normalize();
        self.w = axis.cross(self.u);
        self.a = axis;
        self
    }

    fn point(&self, i: usize, j: usize) -> DVec3 {
        let (r, h) = self.profile[i];
        if r == 0.0 {
            return self.centre + h * self.a;
        }
        let phi = self.twist + TAU * (j % self.slices) as f64 / self.slices as f64;
        let (s, c) = phi.sin_cos();
        self.centre + r * (c * self.u + s * self.w) + h * self.a
    }

    /// The outward normal of profile segment `i` at the middle of slice `j`.
    fn outward(&self, i: usize, j: usize) -> DVec3 {
        let ((r0, h0), (r1, h1)) = (self.profile[i], self.profile[i + 1]);
        let phi = self.twist + TAU * (j as f64 + 0.5) / self.slices as f64;
        let (s, c) = phi.sin_cos();
        (h1 - h0) * (c * self.u + s * self.w) - (r1 - r0) * self.a
    }

    /// Every triangle of the tessellation, facing outward: each quad between
    /// two profile points and two meridians split along one diagonal, the
    /// triangle that would collapse onto a pole left out.
    fn triangles(&self) -> Vec<[DVec3; 3]> {
        let mut out = Vec::new();
        for i in 0..self.profile.len() - 1 {
            let (r0, r1) = (self.profile[i].0, self.profile[i + 1].0);
            for j in 0..self.slices {
                let (p00, p10) = (self.point(i, j), self.point(i + 1, j));
                let (p11, p01) = (self.point(i + 1, j + 1), self.point(i, j + 1));
                let outward = self.outward(i, j);
                let mut push = |mut t: [DVec3; 3]| {
                    if newell_normal(&t).dot(outward) < 0.0 {
                        t.swap(1, 2);
                    }
                    out.push(t);
                };
                if r1 != 0.0 {
                    push([p00, p10, p11]);
                }
                if r0 != 0.0 {
                    push([p00, p11, p01]);
                }
            }
        }
        out
    }
}

/// `m + 1` points from `(r0, h0)` to `(r1, h1)` on a straight segment, the
/// first left out (for chaining).
fn segment(out: &mut Vec<(f64, f64)>, to: (f64, f64), m: usize) {
    let from = *out.last().expect("a profile starts with a point");
    for k in 1..=m {
        let t = k as f64 / m as f64;
        out.push((from.0 + t * (to.0 - from.0), from.1 + t * (to.1 - from.1)));
    }
}

/// The profile of a sphere of radius `radius` centred at height 0, in `m`
/// segments from the bottom pole to the top one.
fn sphere_profile(radius: f64, m: usize) -> Vec<(f64, f64)> {
    (0..=m)
        .map(|k| {
            let theta = PI * k as f64 / m as f64;
            if k == 0 || k == m {
                return (0.0, if k == 0 { -radius } else { radius });
            }
            (radius * theta.sin(), -radius * theta.cos())
        })
        .collect()
}

/// Profile segments `m` of a revolution with `2 m` slices and about `n`
/// triangles (`4 m²` less the poles'), at least 3.
fn bands_for(n: usize, share: f64) -> usize {
    ((n as f64 * share / 4.0).sqrt().round() as usize).max(3)
}

fn ball(n: usize) -> Vec<Revolution> {
    let m = bands_for(n, 1.0);
    vec![Revolution::upright(
        sphere_profile(0.3, m),
        2 * m,
        DVec3::ZERO,
    )]
}

fn torus(n: usize) -> Vec<Revolution> {
    // The tube: 4 k profile segments (so one lies at the very bottom), the
    // ring about 2.5 times as many meridians, for about n triangles.
    let k = ((n as f64 / 80.0).sqrt().round() as usize).max(1);
    let slices = ((n as f64 / (8 * k) as f64).round() as usize).max(3);
    let (major, minor) = (0.25, 0.08);
    let profile = (0..=4 * k)
        .map(|s| {
            let t = -PI / 2.0 + TAU * s as f64 / (4 * k) as f64;
            let (sin, cos) = if s % (4 * k) == 0 {
                (-1.0, 0.0)
            } else {
                t.sin_cos()
            };
            (major + minor * cos, minor * sin)
        })
        .collect();
    vec![Revolution::upright(profile, slices, DVec3::ZERO)]
}

fn cylinder(n: usize) -> Vec<Revolution> {
    let (radius, length) = (0.12, 0.7);
    // Slices: an even number, so one meridian is at the very bottom; length
    // segments so the side triangles are about as long as they are wide.
    let slices = 2 * ((n as f64 / 6.0).sqrt().round() as usize).max(2);
    let along = ((n as f64 / slices as f64 - 2.0) / 2.0).round().max(1.0) as usize;
    let mut profile = vec![(0.0, -0.5 * length)];
    segment(&mut profile, (radius, -0.5 * length), 1);
    segment(&mut profile, (radius, 0.5 * length), along);
    segment(&mut profile, (0.0, 0.5 * length), 1);
    let axis = DVec3::new(0.3f64.cos(), 0.0, 0.3f64.sin());
    let mut solid = Revolution::upright(profile, slices, DVec3::ZERO).along(axis);
    // Meridian `slices / 2` points straight down: the cylinder rests on it.
    solid.twist = 0.0;
    solid.u = DVec3::Y;
    solid.w = axis.cross(DVec3::Y);
    vec![solid]
}

/// The vase's profile above its foot: radius and height at parameter `t` in
/// [0, 1], a body bulging to 0.2 m radius up to `t = 0.7`, then a domed lid
/// narrowing to the knob's 2 cm.
fn vase_body(t: f64) -> (f64, f64) {
    let h = 0.02 + 0.38 * t;
    let r = if t <= 0.7 {
        0.1 + 0.1 * (PI * t / 0.7).sin()
    } else {
        let s = (t - 0.7) / 0.3;
        (0.1 * (1.0 - s * s).max(0.0).sqrt()).max(0.02)
    };
    (r, h)
}

fn vase(n: usize) -> Vec<Revolution> {
    let m = bands_for(n, 1.0);
    let mut profile = vec![(0.0, 0.0)];
    segment(&mut profile, (0.1, 0.0), 1);
    for k in 0..=m - 3 {
        profile.push(vase_body(k as f64 / (m - 3) as f64));
    }
    // The knob: a small cylinder on the lid, closed by a pole.
    let top = vase_body(1.0).1;
    profile.push((0.02, top + 0.03));
    profile.push((0.0, top + 0.03));
    vec![Revolution::upright(profile, 2 * m, DVec3::ZERO)]
}

/// A closed cylinder of radius `r` from `from` to `to` with about `n`
/// triangles.
fn limb(from: DVec3, to: DVec3, r: f64, n: usize) -> Revolution {
    let slices = 2 * ((n as f64 / 8.0).sqrt().round() as usize).max(2);
    let along = ((n as f64 / slices as f64 - 2.0) / 2.0).round().max(1.0) as usize;
    let length = from.distance(to);
    let mut profile = vec![(0.0, 0.0)];
    segment(&mut profile, (r, 0.0), 1);
    segment(&mut profile, (r, length), along);
    segment(&mut profile, (0.0, length), 1);
    Revolution::upright(profile, slices, from).along(to - from)
}

fn figure(n: usize) -> Vec<Revolution> {
    let body_m = bands_for(n, 0.4);
    let mut body = Revolution::upright(
        sphere_profile(0.22, body_m),
        2 * body_m,
        DVec3::new(0.0, 0.58, 0.0),
    );
    // An ellipsoid: 0.15 m across, 0.1 m deep, 0.22 m tall.
    body.u *= 0.1 / 0.22;
    body.w *= 0.15 / 0.22;
    let head_m = bands_for(n, 0.2);
    let head = Revolution::upright(
        sphere_profile(0.1, head_m),
        2 * head_m,
        DVec3::new(0.0, 0.88, 0.0),
    );
    let mut parts = vec![body, head];
    for side in [-1.0, 1.0] {
        let hip = DVec3::new(side * 0.07, 0.0, 0.0);
        parts.push(limb(hip, hip + DVec3::new(0.0, 0.46, 0.0), 0.05, n / 10));
        let shoulder = DVec3::new(side * 0.12, 0.7, 0.0);
        let hand = DVec3::new(side * 0.32, 0.42, 0.06);
        parts.push(limb(shoulder, hand, 0.035, n / 10));
    }
    parts
}

/// Builds family member `shape-N` (resting) or `shape-float-N`.
fn build(
    shape: &str,
    solids: Vec<Revolution>,
    float: bool,
    n: usize,
    position: usize,
) -> SceneDescription {
    let mut parts = Parts::new();
    parts.panel(
        "floor",
        DVec3::new(-1.5, 0.0, -1.5),
        DVec3::new(1.5, 0.0, 1.5),
        Face::Top,
        super::room::FLOOR,
    );
    let triangles: Vec<(usize, [DVec3; 3])> = solids
        .iter()
        .enumerate()
        .flat_map(|(s, solid)| solid.triangles().into_iter().map(move |t| (s, t)))
        .collect();
    let lowest = triangles
        .iter()
        .flat_map(|(_, t)| t.iter().map(|v| v.y))
        .fold(f64::INFINITY, f64::min);
    let lift = if float { FLOAT_GAP } else { 0.0 } - lowest;
    let shift = DVec3::new(AT[0], 0.0, AT[1]);
    for (k, (s, t)) in triangles.into_iter().enumerate() {
        // Exact lift: a vertex at the lowest height lands on y = lift + lowest.
        let place = |v: DVec3| DVec3::new(v.x + shift.x, v.y + lift, v.z + shift.z);
        let vertices = t.iter().map(|&v| place(v)).collect();
        parts.polygon(format!("{shape} part {s} triangle {k}"), vertices, COLOUR);
    }
    let float = if float { "-float" } else { "" };
    SceneDescription {
        name: format!("{shape}{float}-{n}"),
        polygons: parts.polygons,
        lights: vec![light(position)],
        views: vec![
            view("overview", [0.0, 1.6, 2.2], [0.0, 0.2, 0.0], 55.0),
            view("detail", [0.9, 0.5, 1.0], [0.1, 0.2, 0.0], 55.0),
            view("back", [0.0, 1.6, -2.2], [0.0, 0.2, 0.0], 55.0),
        ],
    }
}

macro_rules! smooth_families {
    ($($shape:ident: $what:literal),* $(,)?) => {
        /// Every smooth family, resting and floating.
        pub(super) const FAMILIES: [Family; 10] = [$(
            Family {
                prefix: stringify!($shape),
                description: concat!(stringify!($shape), "-N: ", $what,
                    " of about N triangles resting on a 3 x 3 m floor; light positions 0 (0.4 x 0.3 m), 1 (small), 2 (large), 3 (to one side)"),
                light_positions: 4,
                build: |n, light| build(stringify!($shape), $shape(n), false, n, light),
            },
            Family {
                prefix: concat!(stringify!($shape), "-float"),
                description: concat!(stringify!($shape), "-float-N: ", $what,
                    " of about N triangles floating 5 cm over a 3 x 3 m floor; light positions 0 to 3"),
                light_positions: 4,
                build: |n, light| build(stringify!($shape), $shape(n), true, n, light),
            },
        )*];
    };
}

smooth_families! {
    ball: "a tessellated sphere (0.3 m radius)",
    torus: "a torus lying flat (0.25 m ring, 0.08 m tube)",
    cylinder: "a cylinder lying on its side (0.12 m radius, 0.7 m long)",
    vase: "a teapot-like surface of revolution (0.45 m tall)",
    figure: "a character-like union of ellipsoid, sphere and cylinders (0.98 m tall)",
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::builtin;

    fn all() -> Vec<String> {
        FAMILIES
            .iter()
            .map(|f| format!("{}-500", f.prefix))
            .collect()
    }

    #[test]
    fn triangle_counts_are_near_the_size_asked() {
        for name in all() {
            for n in [200, 2000, 20000] {
                let name = name.replace("500", &n.to_string());
                let d = builtin::description(&name, 0).unwrap();
                let count = d.polygons.len() - 1;
                assert!(
                    count as f64 > 0.7 * n as f64 && (count as f64) < 1.3 * n as f64,
                    "{name}: {count} triangles"
                );
                assert!(d.polygons[1..].iter().all(|p| p.vertices.len() == 3));
            }
        }
    }

    #[test]
    fn solids_are_closed_and_face_outward() {
        for name in all() {
            let scene = builtin::load(&name, 0).unwrap();
            let topo = scene.topology();
            // Every edge of the object is a fold: closed and consistently
            // oriented (the floor's four edges are its boundary).
            let open = (0..topo.edge_count() as u32)
                .filter(|&e| topo.fold(e).is_none())
                .count();
            assert_eq!(open, 4, "{name}");
            // The signed volume enclosed is positive: normals point out.
            let volume: f64 = scene.polygons()[1..]
                .iter()
                .map(|p| p.vertices[0].dot(p.vertices[1].cross(p.vertices[2])) / 6.0)
                .sum();
            assert!(volume > 1e-3, "{name}: volume {volume}");
        }
    }

    #[test]
    fn resting_objects_touch_the_floor_and_floating_ones_clear_it() {
        for name in all() {
            let d = builtin::description(&name, 0).unwrap();
            let lowest = d.polygons[1..]
                .iter()
                .flat_map(|p| p.vertices.iter().map(|v| v.y))
                .fold(f64::INFINITY, f64::min);
            // Exactly on the floor, or the gap above it up to rounding.
            if name.contains("-float") {
                assert!((lowest - FLOAT_GAP).abs() < 1e-15, "{name}: {lowest}");
            } else {
                assert_eq!(lowest, 0.0, "{name}");
            }
            let light = &d.lights[0];
            let highest = d
                .polygons
                .iter()
                .flat_map(|p| p.vertices.iter().map(|v| v.y));
            assert!(highest.fold(0.0, f64::max) < light.vertices[0].y, "{name}");
        }
    }

    #[test]
    fn four_light_positions() {
        for light in 0..4 {
            assert!(builtin::load("torus-300", light).is_ok());
        }
        let err = builtin::load("torus-300", 4).unwrap_err().to_string();
        assert!(err.contains("light positions 0..3"), "{err}");
    }
}
