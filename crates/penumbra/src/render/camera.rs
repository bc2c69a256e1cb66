use glam::DVec3;

use crate::scene::View;

/// A pinhole camera producing one ray per image-plane position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    tan_half_fov: f64,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

impl Camera {
    /// The camera of a view for an image of `width x height` pixels.
    pub fn from_view(view: &View, width: u32, height: u32) -> Camera {
        let forward = (view.target - view.eye).normalize_or(DVec3::NEG_Z);
        let mut right = forward.cross(view.up);
        if right.length_squared() < 1e-20 {
            right = forward.any_orthonormal_vector();
        }
        let right = right.normalize();
        let up = right.cross(forward);
        Camera {
            eye: view.eye,
            forward,
            right,
            up,
            tan_half_fov: (0.5 * view.fov_y_deg.to_radians()).tan(),
            width: width.max(1),
            height: height.max(1),
        }
    }

    /// Image position (pixels) of a 3D point in front of the camera.
    pub fn project(&self, p: DVec3) -> Option<(f64, f64)> {
        let d = p - self.eye;
        let z = d.dot(self.forward);
        if !(z > 0.0) {
            return None;
        }
        let aspect = self.width as f64 / self.height as f64;
        let sx = d.dot(self.right) / (z * self.tan_half_fov * aspect);
        let sy = d.dot(self.up) / (z * self.tan_half_fov);
        Some((
            (sx + 1.0) * 0.5 * self.width as f64,
            (1.0 - sy) * 0.5 * self.height as f64,
        ))
    }

    /// The ray through image position `(px, py)` (pixels, origin at the top left).
    pub fn ray(&self, px: f64, py: f64) -> (DVec3, DVec3) {
        let aspect = self.width as f64 / self.height as f64;
        let sx = (2.0 * px / self.width as f64 - 1.0) * self.tan_half_fov * aspect;
        let sy = (1.0 - 2.0 * py / self.height as f64) * self.tan_half_fov;
        (
            self.eye,
            (self.forward + self.right * sx + self.up * sy).normalize(),
        )
    }
}
