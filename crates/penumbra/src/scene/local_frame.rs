//! The local frame of a scene (module documentation of `scene`, *World and
//! local coordinates*): its origin, and a description moved into it.

use glam::DVec3;

use super::SceneDescription;

/// The origin of the local frame of a scene with bounding box `lo..hi` and
/// diameter `d` (module documentation, "World and local coordinates").
pub(super) fn local_origin(lo: DVec3, hi: DVec3, d: f64) -> DVec3 {
    // The smallest power of two at or above 2 d (d is a normal number).
    let mut g = (2.0 * d).log2().ceil().exp2();
    while g < 2.0 * d {
        g *= 2.0;
    }
    while g * 0.5 >= 2.0 * d {
        g *= 0.5;
    }
    let centre = lo * 0.5 + hi * 0.5;
    DVec3::from_array(centre.to_array().map(|c| {
        if c.abs() <= g {
            0.0
        } else {
            (c / g).round_ties_even() * g
        }
    }))
}

/// Move every position of `desc` (polygon and light vertices, the eye and
/// target of every view) into the local frame whose origin is the world
/// point `frame_origin`: `world - frame_origin`; nothing moves for origin 0.
pub(super) fn move_to_local(desc: &mut SceneDescription, frame_origin: DVec3) {
    if frame_origin != DVec3::ZERO {
        let vertices = desc
            .polygons
            .iter_mut()
            .flat_map(|p| p.vertices.iter_mut())
            .chain(desc.lights.iter_mut().flat_map(|l| l.vertices.iter_mut()));
        for v in vertices {
            *v -= frame_origin;
        }
        for view in &mut desc.views {
            view.eye -= frame_origin;
            view.target -= frame_origin;
        }
    }
}
