//! `penumbra render`: ray-cast PNG images.

use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use glam::DVec3;
use penumbra::interpolation::{Interpolant, Options};
use penumbra::mesh::{LightsMesh, SceneMesh};
use penumbra::render::{self, Camera, Method, RenderOptions};
use penumbra::scene::{Scene, View};
use serde::Deserialize;

use crate::args::{PointMethod, RenderArgs};
use crate::{interpolating, meshing, output, progress, scene_arg};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    eye: [f64; 3],
    target: [f64; 3],
    up: Option<[f64; 3]>,
    fov_y_deg: Option<f64>,
}

fn camera_view(path: &std::path::Path) -> Result<View> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).with_context(|| format!("{file}: cannot read"))?;
    let c: CameraFile =
        serde_json::from_str(&text).with_context(|| format!("{file}: invalid camera JSON"))?;
    let fov = c.fov_y_deg.unwrap_or(45.0);
    if !(fov > 0.0 && fov < 180.0) {
        bail!("{file}: fov_y_deg must be in (0, 180), got {fov}");
    }
    let (eye, target) = (DVec3::from(c.eye), DVec3::from(c.target));
    if !(eye.is_finite() && target.is_finite()) || eye == target {
        bail!("{file}: eye and target must be finite and distinct");
    }
    Ok(View {
        name: file,
        eye,
        target,
        up: c.up.map_or(DVec3::Y, DVec3::from),
        fov_y_deg: fov,
    })
}

/// Refuse image sizes, sampling and exposure out of range.
fn check_args(args: &RenderArgs) -> Result<()> {
    if args.width == 0 || args.height == 0 || args.width > 16384 || args.height > 16384 {
        bail!("--width and --height must be between 1 and 16384");
    }
    if args.supersample == 0 || args.supersample > 16 {
        bail!("--supersample must be between 1 and 16");
    }
    if let Some(x) = args.exposure {
        if !(x > 0.0 && x.is_finite()) {
            bail!("--exposure must be positive and finite, got {x}");
        }
    }
    if args.method == PointMethod::Montecarlo && args.spp < 2 {
        bail!("--spp must be at least 2");
    }
    Ok(())
}

/// The view asked for (`--camera` file, `--view` name, or the scene's
/// first) in the scene's local frame, and its camera.
fn view_and_camera(args: &RenderArgs, scene: &Scene) -> Result<(View, Camera)> {
    let view = match (&args.camera, &args.view) {
        (Some(path), _) => {
            // The camera file is in world coordinates; the scene is local.
            let mut view = camera_view(path)?;
            view.eye = scene.to_local(view.eye);
            view.target = scene.to_local(view.target);
            view
        }
        (None, Some(name)) => scene.view(name)?.clone(),
        (None, None) => scene.views()[0].clone(),
    };
    let camera =
        Camera::from_view(&view, args.width, args.height).map_err(|e| match &args.camera {
            Some(path) => anyhow!("{}: {}", path.display(), e.problem),
            None => anyhow!("{}: {e}", args.scene.scene),
        })?;
    Ok((view, camera))
}

/// What the method renders through, built before rendering: the mesh (and
/// its interpolant), or every light's mesh in a scene with several.
struct Through {
    mesh: Option<SceneMesh>,
    lights_mesh: Option<LightsMesh>,
    interpolant: Option<Interpolant>,
}

impl Through {
    fn build(args: &RenderArgs, scene: &Scene, interpolation: &Options) -> Result<Through> {
        let mesh_start = Instant::now();
        let several = scene.lights().len() > 1;
        if args.method == PointMethod::Interpolant
            || (several && args.interpolant.area_tol.is_some())
        {
            meshing::single_light(scene, "the interpolant (and --area-tol)")?;
        }
        let lights_mesh =
            (several && args.method == PointMethod::Mesh).then(|| meshing::build_lights(scene));
        let needs_mesh =
            !several && matches!(args.method, PointMethod::Mesh | PointMethod::Interpolant);
        let mesh = needs_mesh.then(|| interpolating::mesh_for(scene, &args.interpolant).0);
        let interpolation = interpolating::for_scene(interpolation, &args.interpolant, scene);
        if mesh.is_some() || lights_mesh.is_some() {
            eprintln!(
                "meshed {} in {:.3} s",
                scene.name(),
                mesh_start.elapsed().as_secs_f64()
            );
        }
        let interpolant = match (&mesh, args.method) {
            (Some(m), PointMethod::Interpolant) => {
                Some(interpolating::build(scene, m, &interpolation).0)
            }
            _ => None,
        };
        Ok(Through {
            mesh,
            lights_mesh,
            interpolant,
        })
    }

    /// The renderer's method for `--method`, through what was built.
    fn method(&self, args: &RenderArgs) -> Method<'_> {
        match (args.method, &self.mesh, &self.interpolant) {
            (PointMethod::Montecarlo, _, _) => Method::MonteCarlo { spp: args.spp },
            (PointMethod::Mesh, None, _) if self.lights_mesh.is_some() => {
                Method::Meshes(self.lights_mesh.as_ref().expect("meshed"))
            }
            (PointMethod::Mesh, Some(m), _) => Method::Mesh(m),
            (PointMethod::Interpolant, Some(m), Some(i)) => Method::Interpolant(m, i),
            _ => Method::Exact,
        }
    }

    /// Fail (after the image is written) if the mesh failed somewhere.
    fn check(&self, scene: &Scene) -> Result<()> {
        if let Some(m) = &self.mesh {
            meshing::check(scene, m)?;
        }
        if let Some(m) = &self.lights_mesh {
            meshing::check_lights(scene, m)?;
        }
        Ok(())
    }
}

pub fn run(args: &RenderArgs) -> Result<()> {
    check_args(args)?;
    let interpolation = interpolating::options(&args.interpolant)?;
    // Fail before rendering if the output cannot be written.
    output::check_writable(&args.output)?;
    let scene = scene_arg::load(&args.scene)?;
    let (view, camera) = view_and_camera(args, &scene)?;
    let through = Through::build(args, &scene, &interpolation)?;
    let method = through.method(args);
    let bar = progress::bar(args.height as u64, "render");
    let start = Instant::now();
    let options = RenderOptions {
        method,
        supersample: args.supersample,
    };
    let image = render::render(&scene, &camera, &options, &|n| bar.inc(n));
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    let exposure = args.exposure.unwrap_or(image.auto_exposure);
    let png = image.encode_png(exposure).context("encoding the PNG")?;
    output::write_atomic(&args.output, &png)?;
    eprintln!(
        "wrote {} ({}x{}, {}, view '{}', {:.2} s, exposure {:.6})",
        args.output.display(),
        args.width,
        args.height,
        match method {
            Method::Exact => "exact".to_string(),
            Method::Mesh(_) | Method::Meshes(_) => "mesh".to_string(),
            Method::Interpolant(..) => "interpolant".to_string(),
            Method::MonteCarlo { spp } => format!("montecarlo {spp} spp"),
        },
        view.name,
        seconds,
        exposure
    );
    through.check(&scene)
}
