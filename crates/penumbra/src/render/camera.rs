use glam::DVec3;
use thiserror::Error;

use crate::geometry::normalize_robust;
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

/// Why a view cannot be made into a camera.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("view '{view}': {problem}")]
pub struct CameraError {
    /// The view's name.
    pub view: String,
    /// What is wrong with it.
    pub problem: String,
}

use crate::geometry::tolerance::VIEW_UP_SINE as MIN_UP_SINE;

impl Camera {
    /// The camera of a view for an image of `width x height` pixels (at least 1).
    ///
    /// Fails if the field of view is not in (0, 180) degrees, a vector is not
    /// finite, the eye is the target, `up` is zero or parallel to the view
    /// direction (within an angle of `1e-6`).
    pub fn from_view(view: &View, width: u32, height: u32) -> Result<Camera, CameraError> {
        let fail = |problem: String| CameraError {
            view: view.name.clone(),
            problem,
        };
        let fov = view.fov_y_deg;
        if !(fov > 0.0 && fov < 180.0) {
            return Err(fail(format!(
                "fov_y_deg must be in (0, 180) degrees, got {fov}"
            )));
        }
        for (what, v) in [("eye", view.eye), ("target", view.target), ("up", view.up)] {
            if !v.is_finite() {
                return Err(fail(format!("{what} {v} is not finite")));
            }
        }
        if view.eye == view.target {
            return Err(fail(format!(
                "eye and target are the same point {}",
                view.eye
            )));
        }
        let forward = normalize_robust(view.target - view.eye).ok_or_else(|| {
            fail(format!(
                "eye {} and target {} give no view direction",
                view.eye, view.target
            ))
        })?;
        let up =
            normalize_robust(view.up).ok_or_else(|| fail(format!("up {} is zero", view.up)))?;
        let right = forward.cross(up);
        if !(right.length() >= MIN_UP_SINE) {
            return Err(fail(format!(
                "up {} is parallel to the view direction {forward}",
                view.up
            )));
        }
        let right = right.normalize();
        let up = right.cross(forward);
        Ok(Camera {
            eye: view.eye,
            forward,
            right,
            up,
            tan_half_fov: (0.5 * fov.to_radians()).tan(),
            width: width.max(1),
            height: height.max(1),
        })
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

#[cfg(test)]
mod tests {
    use super::*;

    fn view(eye: DVec3, target: DVec3, up: DVec3, fov_y_deg: f64) -> View {
        View {
            name: "v".into(),
            eye,
            target,
            up,
            fov_y_deg,
        }
    }

    #[test]
    fn a_valid_view_looks_at_its_target() {
        let c =
            Camera::from_view(&view(DVec3::Z * 5.0, DVec3::ZERO, DVec3::Y, 45.0), 10, 10).unwrap();
        let (px, py) = c.project(DVec3::ZERO).unwrap();
        assert!((px - 5.0).abs() < 1e-12 && (py - 5.0).abs() < 1e-12);
        // A huge up vector is as good as a unit one.
        let d = Camera::from_view(
            &view(DVec3::Z * 5.0, DVec3::ZERO, DVec3::Y * 1e300, 45.0),
            10,
            10,
        )
        .unwrap();
        assert_eq!(c, d);
    }

    #[test]
    fn every_built_in_view_makes_a_camera() {
        for info in crate::scene::builtin::list() {
            let scene = crate::scene::builtin::load(info.name, 0).unwrap();
            for v in scene.views() {
                assert!(
                    Camera::from_view(v, 64, 48).is_ok(),
                    "{} {}",
                    info.name,
                    v.name
                );
            }
        }
    }

    #[test]
    fn invalid_views_are_errors() {
        let (e, t, y) = (DVec3::Z * 5.0, DVec3::ZERO, DVec3::Y);
        let cases = [
            (view(e, t, y, 0.0), "fov_y_deg"),
            (view(e, t, y, -10.0), "fov_y_deg"),
            (view(e, t, y, 180.0), "fov_y_deg"),
            (view(e, t, y, f64::NAN), "fov_y_deg"),
            (view(e, e, y, 45.0), "same point"),
            (view(e, t, DVec3::Z, 45.0), "parallel"),
            (view(e, t, DVec3::NEG_Z * 3.0, 45.0), "parallel"),
            (view(e, t, DVec3::ZERO, 45.0), "up"),
            (view(e, DVec3::splat(f64::NAN), y, 45.0), "target"),
            (
                view(DVec3::X * 1e308, DVec3::X * -1e308, y, 45.0),
                "view direction",
            ),
        ];
        for (v, needle) in cases {
            let err = Camera::from_view(&v, 10, 10).unwrap_err();
            let text = err.to_string();
            assert!(
                text.starts_with("view 'v': ") && text.contains(needle),
                "{text}"
            );
        }
    }
}
