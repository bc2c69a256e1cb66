//! Log-log plots of how meshing scales: time and peak memory against the
//! number of polygons, one point per measured scene size.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{bitmap_png, log_bounds, log_log_builder, register_font, COLOURS};

/// One measured scene size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScalingPoint {
    /// Number of polygons of the scene.
    pub polygons: f64,
    /// Time of the measurement (s).
    pub time_s: f64,
    /// Peak memory (bytes), if known.
    pub memory_bytes: Option<f64>,
}

/// A log axis range of whole decades covering `values` (the positive, finite
/// ones) with a margin of at least a twelfth of a decade; `1..10` if there
/// are none. (The axis' key points start at a power of ten: a range starting
/// between two would leave its first values unlabelled.)
fn log_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let Some((lo, hi)) = log_bounds(values) else {
        return 1.0..10.0;
    };
    let pad = 10f64.powf(1.0 / 12.0);
    let decade = |v: f64, round: fn(f64) -> f64| 10f64.powf(round(v.log10()));
    // A hair wider: the axis finds its first power of ten by rounding a
    // logarithm up, which must not skip the decade the range starts on.
    let hair = 1.0 + 1e-9;
    (decade(lo / pad, f64::floor) / hair)..(decade(hi * pad, f64::ceil) * hair)
}

/// The label of a log axis key point: `v` if it is 1, 2 or 5 times a power
/// of ten (with as many decimals as it needs), else nothing.
fn log_tick(v: f64) -> String {
    if !(v > 0.0 && v.is_finite()) {
        return String::new();
    }
    let e = v.log10().floor();
    let m = v / 10f64.powf(e);
    // `m` may come out as 9.999..: round it, and the exponent with it.
    let (m, e) = if m.round() >= 10.0 {
        (1.0, e + 1.0)
    } else {
        (m.round(), e)
    };
    if (v / 10f64.powf(e) - m).abs() > 1e-6 * m || ![1.0, 2.0, 5.0].contains(&m) {
        return String::new();
    }
    let decimals = if e < 0.0 { -e as usize } else { 0 };
    format!("{:.*}", decimals, m * 10f64.powf(e))
}

/// Draw one log-log panel of `(x, y)` points (those with both positive),
/// joined in order of `x`.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    y_desc: &str,
    mut points: Vec<(f64, f64)>,
    colour: RGBColor,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    points.retain(|&(x, y)| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite());
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let xs = log_range(points.iter().map(|p| p.0));
    let ys = log_range(points.iter().map(|p| p.1));
    let mut chart = log_log_builder(area, caption)
        .build_cartesian_2d(xs.log_scale(), ys.log_scale())
        .map_err(|e| e.to_string())?;
    // Many key points (1, 2, ..., 9 per decade while they fit), labelled only
    // at 1, 2 and 5 times a power of ten.
    chart
        .configure_mesh()
        .x_labels(40)
        .y_labels(40)
        .x_label_formatter(&|v| log_tick(*v))
        .y_label_formatter(&|v| log_tick(*v))
        .max_light_lines(0)
        .bold_line_style(BLACK.mix(0.12))
        .x_desc("polygons")
        .y_desc(y_desc)
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(LineSeries::new(
            points.iter().copied(),
            colour.stroke_width(2),
        ))
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))
        .map_err(|e| e.to_string())?;
    Ok(())
}

/// Draw the two panels (time, peak memory) on a drawing area.
fn draw<DB: DrawingBackend>(
    area: DrawingArea<DB, Shift>,
    title: &str,
    points: &[ScalingPoint],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let area = area
        .titled(title, ("sans-serif", 18))
        .map_err(|e| e.to_string())?;
    let panels = area.split_evenly((1, 2));
    let time = points.iter().map(|p| (p.polygons, p.time_s)).collect();
    panel(&panels[0], "time (log-log)", "seconds", time, COLOURS[0])?;
    let memory = points
        .iter()
        .filter_map(|p| Some((p.polygons, p.memory_bytes? / (1024.0 * 1024.0))))
        .collect();
    panel(
        &panels[1],
        "peak memory (log-log)",
        "MiB",
        memory,
        COLOURS[1],
    )?;
    area.present().map_err(|e| e.to_string())
}

/// The scaling plot as SVG text: time and peak memory against polygons, on
/// log-log axes, under `title`. Points with a non-positive value are left out
/// of their panel.
///
/// ```
/// use penumbra::plot::{scaling_svg, ScalingPoint};
/// let points = [
///     ScalingPoint { polygons: 38.0, time_s: 0.02, memory_bytes: Some(9e6) },
///     ScalingPoint { polygons: 146.0, time_s: 0.3, memory_bytes: None },
/// ];
/// let svg = scaling_svg("tables", &points, 900, 420).unwrap();
/// assert!(svg.starts_with("<svg") && svg.contains("polygons"));
/// ```
pub fn scaling_svg(
    title: &str,
    points: &[ScalingPoint],
    width: u32,
    height: u32,
) -> Result<String, String> {
    register_font();
    let mut out = String::new();
    draw(
        SVGBackend::with_string(&mut out, (width, height)).into_drawing_area(),
        title,
        points,
    )?;
    Ok(out)
}

/// The scaling plot of [`scaling_svg`] as PNG bytes.
pub fn scaling_png(
    title: &str,
    points: &[ScalingPoint],
    width: u32,
    height: u32,
) -> Result<Vec<u8>, String> {
    bitmap_png(width, height, |area| draw(area, title, points))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_range_covers_the_values_or_defaults() {
        let r = log_range([0.5, 20.0, 0.0, f64::NAN].into_iter());
        let near = |r: std::ops::Range<f64>, lo: f64, hi: f64| {
            assert!((r.start / lo - 1.0).abs() < 1e-8 && r.start < lo, "{r:?}");
            assert!((r.end / hi - 1.0).abs() < 1e-8 && r.end > hi, "{r:?}");
        };
        near(r, 0.1, 100.0);
        near(log_range([38.0, 146.0].into_iter()), 10.0, 1000.0);
        // A value on a decade gets a margin.
        near(log_range([10.0].into_iter()), 1.0, 100.0);
        assert_eq!(log_range(std::iter::empty()), 1.0..10.0);
        assert_eq!(log_range([-1.0, 0.0].into_iter()), 1.0..10.0);
    }

    #[test]
    fn log_ticks_label_one_two_five() {
        let labels: Vec<String> = [
            1.0,
            2.0,
            3.0,
            5.0,
            10.0,
            200.0,
            0.05,
            0.02,
            0.3,
            9.999_999_999,
        ]
        .map(log_tick)
        .into();
        assert_eq!(
            labels,
            ["1", "2", "", "5", "10", "200", "0.05", "0.02", "", "10"]
        );
        assert_eq!(log_tick(0.0), "");
        assert_eq!(log_tick(f64::NAN), "");
    }

    #[test]
    fn png_has_the_size_asked_for() {
        let points = [ScalingPoint {
            polygons: 10.0,
            time_s: 1.0,
            memory_bytes: Some(1e6),
        }];
        let png = scaling_png("one point", &points, 300, 200).unwrap();
        let img = image::load_from_memory(&png).unwrap();
        assert_eq!((img.width(), img.height()), (300, 200));
    }
}
