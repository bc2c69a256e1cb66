//! Irradiance along lines on a receiver, and its plots (paper Sec. III,
//! Figs. 4-6 and 12): irradiance, its analytic first derivative and
//! numerically differentiated second and third derivatives, with the
//! crossings of mesh edges marked; and the log-log plots of how meshing
//! scales with the size of a scene ([`scaling_svg`], [`scaling_png`]); the
//! trade-off between an interpolant's size and its error
//! ([`tradeoff_svg`], [`tradeoff_png`]).

mod scaling;
mod tradeoff;

use glam::{DVec2, DVec3};
use plotters::prelude::*;

pub use scaling::{scaling_png, scaling_svg, ScalingPoint};
pub use tradeoff::{tradeoff_png, tradeoff_svg};

use crate::backprojection::{containing_polygon, Query};
use crate::geometry::tolerance::{RELATIVE_EQUAL, TINY};
use crate::irradiance;
use crate::mesh::ReceiverMesh;
use crate::render::Camera;
use crate::scene::Scene;
use crate::topology::PolygonId;

/// One sample along a line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineSample {
    /// Distance from the line's start.
    pub s: f64,
    /// Irradiance.
    pub irradiance: f64,
    /// First derivative along the line (analytic).
    pub d1: f64,
    /// Second derivative (central differences of `d1`).
    pub d2: f64,
    /// Third derivative (central differences of `d2`).
    pub d3: f64,
}

/// Irradiance along a segment of one receiver.
#[derive(Clone, Debug)]
pub struct LineProfile {
    /// The receiver polygon.
    pub receiver: PolygonId,
    /// Start.
    pub from: DVec3,
    /// End.
    pub to: DVec3,
    /// Samples, evenly spaced.
    pub samples: Vec<LineSample>,
    /// Distances along the line where it crosses mesh edges.
    pub crossings: Vec<f64>,
}

/// Central differences of `y` over evenly spaced samples `h` apart (one-sided at the ends).
fn differentiate(y: &[f64], h: f64) -> Vec<f64> {
    let n = y.len();
    (0..n)
        .map(|i| match i {
            0 => (y[1] - y[0]) / h,
            _ if i == n - 1 => (y[n - 1] - y[n - 2]) / h,
            _ => (y[i + 1] - y[i - 1]) / (2.0 * h),
        })
        .collect()
}

/// Sample irradiance along `from -> to` (both on one receiver polygon) at `n`
/// points, and find where the segment crosses the receiver's mesh edges.
pub fn line_profile(
    scene: &Scene,
    mesh: &ReceiverMesh,
    from: DVec3,
    to: DVec3,
    n: usize,
) -> LineProfile {
    let id = mesh.receiver.polygon;
    let len = from.distance(to);
    let dir = (to - from) / len.max(f64::MIN_POSITIVE);
    let n = n.max(3);
    let h = len / (n - 1) as f64;
    let (mut e, mut d1) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for k in 0..n {
        let p = from + dir * (h * k as f64);
        let q = Query {
            point: p,
            normal: mesh.receiver.plane.normal,
            receiver: Some(id),
        };
        let r = irradiance::at_point(scene, &q);
        e.push(r.irradiance);
        d1.push(r.gradient.dot(dir));
    }
    let d2 = differentiate(&d1, h);
    let d3 = differentiate(&d2, h);
    let samples = (0..n)
        .map(|k| LineSample {
            s: h * k as f64,
            irradiance: e[k],
            d1: d1[k],
            d2: d2[k],
            d3: d3[k],
        })
        .collect();
    let (a, b) = (
        mesh.receiver.frame.to_local(from),
        mesh.receiver.frame.to_local(to),
    );
    let mut crossings: Vec<f64> = mesh
        .edges
        .iter()
        .filter_map(|edge| {
            let (p, q) = (
                mesh.nodes[edge.nodes[0] as usize],
                mesh.nodes[edge.nodes[1] as usize],
            );
            crossing(a, b, p, q).map(|t| t * len)
        })
        .collect();
    crossings.sort_by(|x, y| x.total_cmp(y));
    crossings.dedup_by(|x, y| (*x - *y).abs() <= RELATIVE_EQUAL * len);
    LineProfile {
        receiver: id,
        from,
        to,
        samples,
        crossings,
    }
}

/// Parameter along `ab` where it crosses segment `pq`, if it does.
fn crossing(a: DVec2, b: DVec2, p: DVec2, q: DVec2) -> Option<f64> {
    let (d, e) = (b - a, q - p);
    let den = d.perp_dot(e);
    if den == 0.0 {
        return None;
    }
    let t = (p - a).perp_dot(e) / den;
    let u = (p - a).perp_dot(d) / den;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then_some(t)
}

/// The receiver polygon holding both ends of a segment (local coordinates), or
/// an error naming the end (in world coordinates).
pub fn segment_receiver(scene: &Scene, from: DVec3, to: DVec3) -> Result<PolygonId, String> {
    let (wf, wt) = (scene.to_world(from), scene.to_world(to));
    let a = containing_polygon(scene, from)
        .ok_or_else(|| format!("the start {wf} lies on no polygon"))?;
    let b =
        containing_polygon(scene, to).ok_or_else(|| format!("the end {wt} lies on no polygon"))?;
    if a != b {
        return Err(format!(
            "the segment {wf} -> {wt} starts on {} and ends on {}: give both ends on one receiver",
            scene.polygon_label(a as usize),
            scene.polygon_label(b as usize)
        ));
    }
    // A non-convex receiver may not hold the segment's middle.
    let g = scene.geometry(a as usize);
    let (la, lb) = (g.frame.to_local(from), g.frame.to_local(to));
    let tol = scene.tolerance().point_on_polygon;
    let off = (1..64)
        .map(|k| la + (lb - la) * (k as f64 / 64.0))
        .find(|&p| {
            crate::geometry::polygon2d::winding_number(&g.local, p) == 0
                && crate::geometry::polygon2d::distance_to_boundary(&g.local, p) > tol
        });
    if let Some(p) = off {
        return Err(format!(
            "the segment {wf} -> {wt} leaves {} (at {}): keep it on one receiver",
            scene.polygon_label(a as usize),
            scene.to_world(g.frame.to_world(p))
        ));
    }
    Ok(a)
}

/// The smallest and largest of the finite `values`, if there are any.
fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.filter(|v| v.is_finite()).fold(None, |b, v| match b {
        None => Some((v, v)),
        Some((lo, hi)) => Some((v.min(lo), v.max(hi))),
    })
}

/// The smallest and largest of the positive, finite `values` (the ones a
/// log axis can show), if there are any.
fn log_bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    bounds(values.filter(|v| *v > 0.0))
}

/// The chart builder of a log-log panel: its caption, margins and label
/// areas, shared by the scaling and trade-off plots.
fn log_log_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, plotters::coord::Shift>,
    caption: &str,
) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(caption, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(70);
    builder
}

/// Register the bundled DejaVu Sans as `sans-serif` for plotters (once).
pub(crate) fn register_font() {
    static FONT: std::sync::Once = std::sync::Once::new();
    FONT.call_once(|| {
        // DejaVu Sans ships with the crate, so no system font library is needed.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../assets/fonts/DejaVuSans.ttf"),
        );
    });
}

/// A plotted quantity: its name and how to read it off a sample.
type Quantity = (&'static str, fn(&LineSample) -> f64);

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 96, 196),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Draw the four panels (E, E', E'', E''') of the profiles on a drawing area.
fn draw<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    profiles: &[LineProfile],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let panels = area.split_evenly((4, 1));
    let quantities: [Quantity; 4] = [
        ("irradiance E", |s| s.irradiance),
        ("dE/ds (analytic)", |s| s.d1),
        ("d2E/ds2 (numerical)", |s| s.d2),
        ("d3E/ds3 (numerical)", |s| s.d3),
    ];
    let s_max = profiles
        .iter()
        .flat_map(|p| p.samples.last())
        .map(|s| s.s)
        .fold(0.0, f64::max)
        .max(TINY);
    for (panel, quantity) in panels.iter().zip(quantities) {
        draw_panel(panel, profiles, quantity, s_max)?;
    }
    area.present().map_err(|e| e.to_string())
}

/// One panel: quantity `get` of every profile against the distance along
/// its segment, with the profile's mesh crossings as faint vertical lines.
fn draw_panel<DB: DrawingBackend>(
    panel: &DrawingArea<DB, plotters::coord::Shift>,
    profiles: &[LineProfile],
    (name, get): Quantity,
    s_max: f64,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let values: Vec<f64> = profiles
        .iter()
        .flat_map(|p| p.samples.iter().map(get))
        .filter(|v| v.is_finite())
        .collect();
    let (mut lo, mut hi) = bounds(values.iter().copied()).unwrap_or((0.0, 0.0));
    if !(hi > lo) {
        (lo, hi) = (lo.min(0.0) - 1.0, hi.max(0.0) + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    let mut chart = ChartBuilder::on(panel)
        .caption(name, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(28)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..s_max, (lo - pad)..(hi + pad))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("distance along the segment")
        .y_desc(name.split(' ').next().unwrap_or(name))
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(|e| e.to_string())?;
    for (k, p) in profiles.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        for &c in &p.crossings {
            chart
                .draw_series(LineSeries::new(
                    [(c, lo - pad), (c, hi + pad)],
                    colour.mix(0.25),
                ))
                .map_err(|e| e.to_string())?;
        }
        let series = chart
            .draw_series(LineSeries::new(
                p.samples.iter().map(|s| (s.s, get(s))),
                colour.stroke_width(2),
            ))
            .map_err(|e| e.to_string())?;
        series
            .label(format!("segment {} (receiver {})", k + 1, p.receiver))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 11))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}

/// The plot as SVG text.
pub fn plot_svg(profiles: &[LineProfile], width: u32, height: u32) -> Result<String, String> {
    register_font();
    let mut out = String::new();
    draw(
        SVGBackend::with_string(&mut out, (width, height)).into_drawing_area(),
        profiles,
    )?;
    Ok(out)
}

/// The plot as PNG bytes.
pub fn plot_png(profiles: &[LineProfile], width: u32, height: u32) -> Result<Vec<u8>, String> {
    bitmap_png(width, height, |area| draw(area, profiles))
}

/// PNG bytes of a `width x height` drawing made by `paint` on a bitmap.
fn bitmap_png(
    width: u32,
    height: u32,
    paint: impl FnOnce(DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>) -> Result<(), String>,
) -> Result<Vec<u8>, String> {
    register_font();
    let mut buf = vec![0u8; (width * height * 3) as usize];
    paint(BitMapBackend::with_buffer(&mut buf, (width, height)).into_drawing_area())?;
    let img = image::RgbImage::from_raw(width, height, buf).ok_or("image size")?;
    let mut png = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    Ok(png)
}

/// Draw 3D polylines (closed when `closed`) over a rendered image through its camera.
pub fn overlay(
    image: &mut image::RgbImage,
    camera: &Camera,
    lines: &[(Vec<DVec3>, bool, [u8; 3])],
) -> Result<(), String> {
    let (w, h) = image.dimensions();
    {
        let area = BitMapBackend::with_buffer(image.as_mut(), (w, h)).into_drawing_area();
        for (points, closed, rgb) in lines {
            let mut px: Vec<(i32, i32)> = points
                .iter()
                .filter_map(|&p| camera.project(p))
                .map(|(x, y)| (x.round() as i32, y.round() as i32))
                .collect();
            if *closed && !px.is_empty() {
                px.push(px[0]);
            }
            area.draw(&PathElement::new(
                px,
                RGBColor(rgb[0], rgb[1], rgb[2]).stroke_width(3),
            ))
            .map_err(|e| e.to_string())?;
        }
        area.present().map_err(|e| e.to_string())?;
    }
    Ok(())
}
