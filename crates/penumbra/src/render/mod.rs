//! Ray-cast images of a scene lit by its area light (paper Sec. VII).
//!
//! One ray per pixel centre (or `s x s` stratified sub-pixel rays), shading the
//! first hit with `reflectance * E / pi` (a Lambertian surface's radiance),
//! where `E` comes from the chosen [`Method`]. The light itself shows its
//! radiance from its emitting side. Pixels are rendered in parallel (rayon).
//!
//! **Exposure.** Linear radiance is multiplied by an exposure and encoded as
//! 8-bit sRGB. Unless given, the exposure is automatic and *independent of the
//! shading method*: it maps the 98th percentile of the *unshadowed* surface
//! radiance in view (shadows ignored) to 85% white, so exact, Monte Carlo and
//! later interpolated images of one view are directly comparable.
//!
//! ```
//! use penumbra::render::{self, Camera, Method, RenderOptions};
//! use penumbra::scene::builtin;
//! let scene = builtin::load("cornell-box", 0).unwrap();
//! let camera = Camera::from_view(&scene.views()[0], 16, 16).unwrap();
//! let image = render::render(&scene, &camera, &RenderOptions::new(Method::Exact), &|_| {});
//! assert_eq!(image.to_srgb8(image.auto_exposure).dimensions(), (16, 16));
//! ```

mod camera;

pub use camera::{Camera, CameraError};

use glam::DVec3;
use rayon::prelude::*;

use crate::backprojection::Query;
use crate::geometry::polygon2d;
use crate::scene::{LightGeometry, Scene};
use crate::{irradiance, montecarlo};

/// How irradiance is computed at each visible point.
#[derive(Clone, Copy, Debug)]
pub enum Method<'a> {
    /// Exact, from the from-point backprojection of every light.
    Exact,
    /// Exact, from the backprojections stored in the discontinuity mesh of
    /// the scene's light [`Scene::light`] (no visibility query): one light only.
    Mesh(&'a crate::mesh::SceneMesh),
    /// Exact, from the backprojections stored in the meshes of every light.
    Meshes(&'a crate::mesh::LightsMesh),
    /// Through an interpolant of the mesh (Secs. V-VI): what a lightmap or
    /// a baked renderer would show.
    Interpolant(
        &'a crate::mesh::SceneMesh,
        &'a crate::interpolation::Interpolant,
    ),
    /// The Monte Carlo oracle with this many shadow rays per shading point
    /// and light.
    MonteCarlo {
        /// Shadow rays per shading point.
        spp: usize,
    },
}

/// Rendering options.
#[derive(Clone, Copy, Debug)]
pub struct RenderOptions<'a> {
    /// Shading method.
    pub method: Method<'a>,
    /// Sub-pixel rays per axis (1 = one ray through each pixel centre).
    pub supersample: u32,
}

impl<'a> RenderOptions<'a> {
    /// One ray per pixel with the given method.
    pub fn new(method: Method<'a>) -> Self {
        RenderOptions {
            method,
            supersample: 1,
        }
    }
}

/// A rendered image: linear RGB radiance per pixel, row-major from the top.
#[derive(Clone, Debug)]
pub struct RenderedImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear radiance per pixel.
    pub radiance: Vec<[f64; 3]>,
    /// The automatic exposure of this view (see the module documentation).
    pub auto_exposure: f64,
}

/// What a camera ray sees.
struct Shade {
    radiance: [f64; 3],
    /// Surface radiance with shadows ignored (for the automatic exposure).
    unshadowed: Option<f64>,
}

/// Render the scene through `camera`; `progress(rows)` is called as rows finish.
pub fn render(
    scene: &Scene,
    camera: &Camera,
    options: &RenderOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> RenderedImage {
    let (w, h) = (camera.width, camera.height);
    let s = options.supersample.max(1);
    let rows: Vec<Vec<([f64; 3], Vec<f64>)>> = (0..h)
        .into_par_iter()
        .map(|y| {
            let row = (0..w)
                .map(|x| {
                    let mut sum = [0.0; 3];
                    let mut unshadowed = Vec::new();
                    for sy in 0..s {
                        for sx in 0..s {
                            let px = x as f64 + (sx as f64 + 0.5) / s as f64;
                            let py = y as f64 + (sy as f64 + 0.5) / s as f64;
                            let (o, d) = camera.ray(px, py);
                            let seed = ((y as u64 * w as u64 + x as u64) * (s * s) as u64)
                                + (sy * s + sx) as u64;
                            let shade = shade(scene, o, d, options.method, seed);
                            for (acc, value) in sum.iter_mut().zip(shade.radiance) {
                                *acc += value;
                            }
                            unshadowed.extend(shade.unshadowed);
                        }
                    }
                    let n = (s * s) as f64;
                    ([sum[0] / n, sum[1] / n, sum[2] / n], unshadowed)
                })
                .collect();
            progress(1);
            row
        })
        .collect();
    let mut radiance = Vec::with_capacity((w * h) as usize);
    let mut unshadowed = Vec::new();
    for row in rows {
        for (rgb, u) in row {
            radiance.push(rgb);
            unshadowed.extend(u);
        }
    }
    RenderedImage {
        width: w,
        height: h,
        radiance,
        auto_exposure: auto_exposure(unshadowed, 0.85 / scene.light().radiance),
    }
}

/// Exposure mapping the 98th percentile of the positive radiances `values`
/// to 0.85 (`fallback` if there are none): the automatic exposure of renders
/// (of unshadowed radiance) and of exported meshes.
pub(crate) fn auto_exposure(mut values: Vec<f64>, fallback: f64) -> f64 {
    values.retain(|v| *v > 0.0 && v.is_finite());
    if values.is_empty() {
        return fallback;
    }
    values.sort_by(|a, b| a.total_cmp(b));
    let p = values[((values.len() - 1) as f64 * 0.98) as usize];
    0.85 / p
}

/// Radiance along one camera ray.
fn shade(scene: &Scene, o: DVec3, d: DVec3, method: Method, seed: u64) -> Shade {
    let eps = scene.tolerance().ray_epsilon;
    let hit = scene.first_hit(o, d, eps, f64::INFINITY, None);
    let light_t = scene
        .lights()
        .iter()
        .filter_map(|light| light_hit(scene, light, o, d))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    // The light wins ties: it may lie in a ceiling's plane (the Cornell box).
    if let Some((t_light, emitted)) = light_t {
        if hit.is_none_or(|(_, t)| t_light <= t + eps) {
            return Shade {
                radiance: [emitted; 3],
                unshadowed: None,
            };
        }
    }
    let Some((id, t)) = hit else {
        return Shade {
            radiance: [0.0; 3],
            unshadowed: None,
        };
    };
    let p = o + d * t;
    let n = scene.geometry(id as usize).plane.normal;
    let normal = if n.dot(d) < 0.0 { n } else { -n };
    let q = Query {
        point: p,
        normal,
        receiver: Some(id),
    };
    let e = match method {
        Method::Exact => irradiance::total_value_at_point(scene, &q),
        Method::Mesh(mesh) => mesh.irradiance_value(scene, &q),
        Method::Meshes(meshes) => meshes.irradiance_value(scene, &q),
        Method::Interpolant(mesh, i) => i.irradiance_value(scene, mesh, &q),
        Method::MonteCarlo { spp } => montecarlo::total_irradiance(scene, &q, spp, seed).mean,
    };
    let rho = scene.polygons()[id as usize].reflectance;
    let k = std::f64::consts::FRAC_1_PI;
    let luminance = 0.2126 * rho[0] + 0.7152 * rho[1] + 0.0722 * rho[2];
    Shade {
        radiance: [rho[0] * e * k, rho[1] * e * k, rho[2] * e * k],
        unshadowed: Some(luminance * irradiance::total_unoccluded(scene, &q) * k),
    }
}

/// Where the ray meets `light`, and the radiance it sees there (none from
/// the back).
fn light_hit(scene: &Scene, light: &LightGeometry, o: DVec3, d: DVec3) -> Option<(f64, f64)> {
    let denom = light.plane.normal.dot(d);
    if denom == 0.0 {
        return None;
    }
    let t = -light.plane.signed_distance(o) / denom;
    if !(t > scene.tolerance().ray_epsilon) {
        return None;
    }
    let local = light.frame.to_local(o + d * t);
    let pts: Vec<_> = light
        .vertices
        .iter()
        .map(|&v| light.frame.to_local(v))
        .collect();
    let emitted = if denom < 0.0 { light.radiance } else { 0.0 };
    (polygon2d::winding_number(&pts, local) != 0).then_some((t, emitted))
}

impl RenderedImage {
    /// Encode as 8-bit sRGB with the given exposure (radiance multiplier).
    pub fn to_srgb8(&self, exposure: f64) -> image::RgbImage {
        let mut img = image::RgbImage::new(self.width, self.height);
        for (k, px) in img.pixels_mut().enumerate() {
            let rgb = self.radiance[k];
            *px = image::Rgb([
                srgb8(rgb[0] * exposure),
                srgb8(rgb[1] * exposure),
                srgb8(rgb[2] * exposure),
            ]);
        }
        img
    }

    /// Encode as an 8-bit sRGB PNG file's bytes with the given exposure.
    pub fn encode_png(&self, exposure: f64) -> Result<Vec<u8>, image::ImageError> {
        let mut png = Vec::new();
        self.to_srgb8(exposure)
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)?;
        Ok(png)
    }
}

/// The sRGB transfer function, quantised to 8 bits.
pub fn srgb8(linear: f64) -> u8 {
    let x = if linear.is_finite() {
        linear.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = if x <= 0.0031308 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}
