//! `penumbra plot-line`: irradiance and its derivatives along segments.

use anyhow::{anyhow, bail, Context, Result};
use penumbra::backprojection::{from_point, Query};
use penumbra::plot;
use penumbra::render::{self, Camera, Method, RenderOptions};

use crate::args::PlotLineArgs;
use crate::scene_arg::{self, parse_vec3};
use crate::{meshing, output, progress};

pub fn run(args: &PlotLineArgs) -> Result<()> {
    if args.from.len() != args.to.len() {
        bail!(
            "give one --to for each --from ({} --from, {} --to)",
            args.from.len(),
            args.to.len()
        );
    }
    if !(0.0..=1.0).contains(&args.at_t) {
        bail!("--at-t must be between 0 and 1");
    }
    let svg = match args.output.extension().and_then(|e| e.to_str()) {
        Some("svg") => true,
        Some("png") => false,
        _ => bail!(
            "{}: the plot must be a .png or .svg file",
            args.output.display()
        ),
    };
    output::check_writable(&args.output)?;
    if let Some(path) = &args.render {
        if path.extension().and_then(|e| e.to_str()) != Some("png") {
            bail!("{}: the render must be a .png file", path.display());
        }
        output::check_writable(path)?;
    }
    let scene = scene_arg::load(&args.scene)?;
    crate::meshing::single_light(&scene, "plot-line")?;
    // Resolve the view and its camera before any output is written.
    let view = match &args.view {
        Some(v) => scene.view(v)?,
        None => &scene.views()[0],
    };
    let camera = match &args.render {
        Some(_) => Some(
            Camera::from_view(view, 800, 600).map_err(|e| anyhow!("{}: {e}", args.scene.scene))?,
        ),
        None => None,
    };
    if args.samples < 3 {
        bail!("--samples must be at least 3");
    }
    let mut profiles = Vec::new();
    for (f, t) in args.from.iter().zip(&args.to) {
        // World coordinates on the command line, local in the scene.
        let (a, b) = (parse_vec3("--from", f)?, parse_vec3("--to", t)?);
        let (a, b) = (scene.to_local(a), scene.to_local(b));
        if a == b {
            bail!("--from {f} and --to {t} are the same point");
        }
        let id = plot::segment_receiver(&scene, a, b).map_err(|e| anyhow!(e))?;
        let m = meshing::receiver(&scene, id)?;
        profiles.push(plot::line_profile(&scene, &m, a, b, args.samples));
    }
    let bytes = if svg {
        plot::plot_svg(&profiles, 900, 1100)
            .map_err(|e| anyhow!("drawing the plot: {e}"))?
            .into_bytes()
    } else {
        plot::plot_png(&profiles, 900, 1100).map_err(|e| anyhow!("drawing the plot: {e}"))?
    };
    // Everything is computed in memory first: a failing render writes no plot.
    let render = match (&args.render, &camera) {
        (Some(path), Some(camera)) => Some((path, render_png(args, &scene, camera, &profiles)?)),
        _ => None,
    };
    output::write_atomic(&args.output, &bytes)?;
    eprintln!("wrote {}", args.output.display());
    if let Some((path, png)) = render {
        output::write_atomic(path, &png)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// The ray-cast image with the segments and the backprojection drawn, as PNG bytes.
fn render_png(
    args: &PlotLineArgs,
    scene: &penumbra::scene::Scene,
    camera: &Camera,
    profiles: &[plot::LineProfile],
) -> Result<Vec<u8>> {
    let bar = progress::bar(600, "render");
    let image = render::render(scene, camera, &RenderOptions::new(Method::Exact), &|n| {
        bar.inc(n)
    });
    bar.finish_and_clear();
    let mut rgb = image.to_srgb8(image.auto_exposure);
    let mut lines: Vec<(Vec<glam::DVec3>, bool, [u8; 3])> = profiles
        .iter()
        .map(|p| (vec![p.from, p.to], false, [255, 255, 255]))
        .collect();
    // The backprojection instance at the chosen point of the first segment, on the light.
    let p0 = &profiles[0];
    let at = p0.from + (p0.to - p0.from) * args.at_t;
    let rm_normal = penumbra::events::Receiver::new(scene, p0.receiver)
        .plane
        .normal;
    let instance = from_point(
        scene,
        &Query {
            point: at,
            normal: rm_normal,
            receiver: Some(p0.receiver),
        },
    );
    lines.push((scene.light().vertices.clone(), true, [255, 200, 0]));
    for l in &instance.loops {
        lines.push((l.positions.clone(), true, [230, 30, 30]));
    }
    plot::overlay(&mut rgb, camera, &lines).map_err(|e| anyhow!("drawing on the render: {e}"))?;
    let mut png = Vec::new();
    rgb.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .context("encoding the PNG")?;
    Ok(png)
}
