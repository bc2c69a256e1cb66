//! The Cornell box, from the published Cornell University measurements
//! ("Cornell Box Data", Program of Computer Graphics), in millimetres.
//!
//! One departure from the published numbers, forced by the scene rules
//! (planar polygons): the published left (red) wall is not planar (its vertices
//! are about 3 mm off a common plane), so it is split along a diagonal into two
//! triangles. The light keeps its published place in the ceiling's plane
//! (y = 548.8): a degenerate configuration the backprojection and the renderer
//! handle (polygons in the light's plane never hide it; the light wins depth
//! ties).

use glam::DVec3;

use super::shapes::Parts;
use crate::scene::{Light, Rgb, SceneDescription, View};

const WHITE: Rgb = [0.73, 0.73, 0.73];
const RED: Rgb = [0.63, 0.065, 0.05];
const GREEN: Rgb = [0.14, 0.45, 0.091];

/// The published light (mm), counter-clockwise seen from below.
const LIGHT: [[f64; 3]; 4] = [
    [343.0, 548.8, 227.0],
    [343.0, 548.8, 332.0],
    [213.0, 548.8, 332.0],
    [213.0, 548.8, 227.0],
];

type Quad = [[f64; 3]; 4];

/// Published room surfaces (the left wall comes separately), normals inward.
const ROOM: [(&str, Rgb, Quad); 4] = [
    (
        "floor",
        WHITE,
        [
            [552.8, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 559.2],
            [549.6, 0.0, 559.2],
        ],
    ),
    (
        "ceiling",
        WHITE,
        [
            [556.0, 548.8, 0.0],
            [556.0, 548.8, 559.2],
            [0.0, 548.8, 559.2],
            [0.0, 548.8, 0.0],
        ],
    ),
    (
        "back wall",
        WHITE,
        [
            [549.6, 0.0, 559.2],
            [0.0, 0.0, 559.2],
            [0.0, 548.8, 559.2],
            [556.0, 548.8, 559.2],
        ],
    ),
    (
        "right wall",
        GREEN,
        [
            [0.0, 0.0, 559.2],
            [0.0, 0.0, 0.0],
            [0.0, 548.8, 0.0],
            [0.0, 548.8, 559.2],
        ],
    ),
];

/// The published left wall, not planar: used as two triangles (0, 1, 2) and (0, 2, 3).
const LEFT_WALL: Quad = [
    [552.8, 0.0, 0.0],
    [549.6, 0.0, 559.2],
    [556.0, 548.8, 559.2],
    [556.0, 548.8, 0.0],
];

/// Published block faces (top and four sides; no bottom), normals outward.
const SHORT_BLOCK: [Quad; 5] = [
    [
        [130.0, 165.0, 65.0],
        [82.0, 165.0, 225.0],
        [240.0, 165.0, 272.0],
        [290.0, 165.0, 114.0],
    ],
    [
        [290.0, 0.0, 114.0],
        [290.0, 165.0, 114.0],
        [240.0, 165.0, 272.0],
        [240.0, 0.0, 272.0],
    ],
    [
        [130.0, 0.0, 65.0],
        [130.0, 165.0, 65.0],
        [290.0, 165.0, 114.0],
        [290.0, 0.0, 114.0],
    ],
    [
        [82.0, 0.0, 225.0],
        [82.0, 165.0, 225.0],
        [130.0, 165.0, 65.0],
        [130.0, 0.0, 65.0],
    ],
    [
        [240.0, 0.0, 272.0],
        [240.0, 165.0, 272.0],
        [82.0, 165.0, 225.0],
        [82.0, 0.0, 225.0],
    ],
];
const TALL_BLOCK: [Quad; 5] = [
    [
        [423.0, 330.0, 247.0],
        [265.0, 330.0, 296.0],
        [314.0, 330.0, 456.0],
        [472.0, 330.0, 406.0],
    ],
    [
        [423.0, 0.0, 247.0],
        [423.0, 330.0, 247.0],
        [472.0, 330.0, 406.0],
        [472.0, 0.0, 406.0],
    ],
    [
        [472.0, 0.0, 406.0],
        [472.0, 330.0, 406.0],
        [314.0, 330.0, 456.0],
        [314.0, 0.0, 456.0],
    ],
    [
        [314.0, 0.0, 456.0],
        [314.0, 330.0, 456.0],
        [265.0, 330.0, 296.0],
        [265.0, 0.0, 296.0],
    ],
    [
        [265.0, 0.0, 296.0],
        [265.0, 330.0, 296.0],
        [423.0, 330.0, 247.0],
        [423.0, 0.0, 247.0],
    ],
];
const BLOCK_FACES: [&str; 5] = ["top", "side 1", "side 2", "side 3", "side 4"];

fn points(quad: &Quad) -> Vec<DVec3> {
    quad.iter().map(|&p| DVec3::from_array(p)).collect()
}

/// The Cornell box: 5 room surfaces (the left wall as two triangles, 6
/// polygons), two blocks of 5 faces: 16 polygons, one light.
pub(super) fn cornell_box() -> SceneDescription {
    let mut parts = Parts::new();
    for (name, reflectance, quad) in &ROOM {
        parts.polygon(*name, points(quad), *reflectance);
    }
    let left = points(&LEFT_WALL);
    parts.polygon(
        "left wall (near triangle)",
        vec![left[0], left[1], left[2]],
        RED,
    );
    parts.polygon(
        "left wall (far triangle)",
        vec![left[0], left[2], left[3]],
        RED,
    );
    for (block, faces) in [("short block", &SHORT_BLOCK), ("tall block", &TALL_BLOCK)] {
        for (label, quad) in BLOCK_FACES.iter().zip(faces.iter()) {
            parts.polygon(format!("{block} {label}"), points(quad), WHITE);
        }
    }
    let light = LIGHT.iter().map(|&p| DVec3::from_array(p)).collect();
    let view = |name: &str, eye: [f64; 3], target: [f64; 3], fov_y_deg: f64| View {
        name: name.into(),
        eye: DVec3::from_array(eye),
        target: DVec3::from_array(target),
        up: DVec3::Y,
        fov_y_deg,
    };
    SceneDescription {
        name: "cornell-box".into(),
        polygons: parts.polygons,
        lights: vec![Light::new(light, 1.0)],
        views: vec![
            // The published camera: 35 mm focal length, 25 mm film: 2 atan(12.5 / 35).
            view("front", [278.0, 273.0, -800.0], [278.0, 273.0, 0.0], 39.3),
            // Inside the box, high above its open side, looking down at the blocks.
            view("top", [278.0, 520.0, 20.0], [278.0, 60.0, 330.0], 65.0),
            // From the front of the red wall's side, at the floor between the blocks.
            view("corner", [500.0, 330.0, 20.0], [200.0, 30.0, 300.0], 60.0),
        ],
    }
}
