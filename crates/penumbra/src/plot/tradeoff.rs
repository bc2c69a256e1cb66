//! Plots of the trade-off between an interpolant's size and its error
//! ([`crate::evaluation::tradeoff`]; paper Secs. V-B.1, VI-A, VII): `eps_os`
//! (Eq. 7) and `eps_is` (Eq. 8) against the exact values stored, on log-log
//! axes, one series per swept tolerance from the baseline (tolerance none)
//! on, the paper's settings ringed and labelled.

use plotters::coord::combinators::{LogCoord, WithKeyPoints};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{bitmap_png, log_bounds, log_log_builder, register_font, COLOURS};
use crate::evaluation::tradeoff::{Row, Series, Tradeoff};

/// The series drawn, with their colours and legends.
const SERIES: [(Series, usize, &str); 3] = [
    (Series::AreaTol, 0, "area-tol (mesh reduction, Sec. V-B.1)"),
    (
        Series::LinearTol,
        1,
        "linear-tol (degree selection, Sec. VI-A)",
    ),
    (Series::Combined, 2, "both (a: area-tol, l: linear-tol)"),
];

/// A point's label: its tolerances.
fn label(r: &Row) -> String {
    match (r.area_tol, r.linear_tol) {
        (Some(a), Some(l)) => format!("a {a} + l {l}"),
        (Some(a), None) => format!("a {a}"),
        (None, Some(l)) => format!("l {l}"),
        (None, None) => "none".into(),
    }
}

/// A log axis range around the positive, finite `values`: a tenth wider on
/// each side (in ratio), and `head` of its span (in decades) more above;
/// `1..10` if there are none.
fn tight_range(values: impl Iterator<Item = f64>, head: f64) -> std::ops::Range<f64> {
    let Some((lo, hi)) = log_bounds(values) else {
        return 1.0..10.0;
    };
    let span = (hi / lo).max(1.5);
    (lo / 1.1)..(hi * 1.1 * span.powf(head))
}

/// Round key points of a log axis over `range`: 1, 2 and 5 times powers of
/// ten where at least three fall in it, else finer round mantissas.
fn key_points(range: &std::ops::Range<f64>) -> Vec<f64> {
    let (lo, hi) = (range.start, range.end);
    let decades = (lo.log10().floor() as i32)..=(hi.log10().ceil() as i32);
    let at = |mantissas: &[f64]| -> Vec<f64> {
        decades
            .clone()
            .flat_map(|e| mantissas.iter().map(move |m| m * 10f64.powi(e)))
            .filter(|v| (lo..=hi).contains(v))
            .collect()
    };
    for mantissas in [
        &[1.0, 2.0, 5.0][..],
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
        &[
            1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0, 7.0, 8.0, 9.0,
        ],
    ] {
        let points = at(mantissas);
        if points.len() >= 3 {
            return points;
        }
    }
    let fine: Vec<f64> = (10..100).map(|k| k as f64 / 10.0).collect();
    at(&fine)
}

/// The label of an axis key point, to two significant digits.
fn tick(v: f64) -> String {
    if !(v > 0.0 && v.is_finite()) {
        return String::new();
    }
    if (1e-2..1e5).contains(&v) {
        let decimals = (1.0 - v.log10().floor()).max(0.0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.1e}")
    }
}

/// Where a point's label goes, by series (so that labels of points close
/// together do not overlap): a factor of its position.
fn label_offset(s: Series) -> (f64, f64) {
    match s {
        Series::AreaTol => (1.03, 1.06),
        Series::LinearTol => (1.03, 0.97),
        _ => (0.80, 1.10),
    }
}

/// A panel's log-log chart: both axes with round key points.
type LogLogChart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<WithKeyPoints<LogCoord<f64>>, WithKeyPoints<LogCoord<f64>>>>;

/// What one panel plots: `y` of the rows against their nodes, rows where
/// either is not positive and finite left out.
#[derive(Clone, Copy)]
struct PanelData<'t> {
    t: &'t Tradeoff,
    y: fn(&Row) -> f64,
}

impl<'t> PanelData<'t> {
    /// Whether `r` can be drawn on log axes.
    fn drawable(&self, r: &Row) -> bool {
        let y = (self.y)(r);
        r.nodes > 0 && y > 0.0 && y.is_finite()
    }

    /// The drawable rows of `series`.
    fn series(&self, series: Series) -> Vec<&'t Row> {
        let rows = self.t.series(series).into_iter();
        rows.filter(|r| self.drawable(r)).collect()
    }

    /// `r`'s position: nodes, value.
    fn point(&self, r: &Row) -> (f64, f64) {
        (r.nodes as f64, (self.y)(r))
    }
}

/// One panel: `y` of every row against its nodes, a line per swept
/// tolerance, the baseline and the paper's settings marked, a legend.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    t: &Tradeoff,
    caption: &str,
    y_desc: &str,
    y: fn(&Row) -> f64,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let data = PanelData { t, y };
    let mut chart = axes(area, data, caption, y_desc)?;
    draw_sweeps(&mut chart, data)?;
    draw_marks(&mut chart, data)?;
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", 11))
        .draw()
        .map_err(|e| e.to_string())
}

/// The panel's axes, fitted to the drawable rows, with head room above the
/// points for the legend.
fn axes<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    data: PanelData,
    caption: &str,
    y_desc: &str,
) -> Result<LogLogChart<'a, DB>, String>
where
    DB::ErrorType: 'static,
{
    let rows = || data.t.rows.iter().filter(|r| data.drawable(r));
    let xs = tight_range(rows().map(|r| r.nodes as f64), 0.0);
    let ys = tight_range(rows().map(data.y), 0.8);
    let mut chart = log_log_builder(area, caption)
        .build_cartesian_2d(
            xs.clone().log_scale().with_key_points(key_points(&xs)),
            ys.clone().log_scale().with_key_points(key_points(&ys)),
        )
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .max_light_lines(0)
        .bold_line_style(BLACK.mix(0.12))
        .x_desc("exact values stored (nodes)")
        .y_desc(y_desc)
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(chart)
}

/// A line with dots for every swept series of at least two rows.
fn draw_sweeps<DB: DrawingBackend>(
    chart: &mut LogLogChart<DB>,
    data: PanelData,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    for (series, colour, legend) in SERIES {
        let colour = COLOURS[colour];
        let rows = data.series(series);
        if rows.len() < 2 {
            continue;
        }
        chart
            .draw_series(LineSeries::new(
                rows.iter().map(|r| data.point(r)),
                colour.stroke_width(2),
            ))
            .map_err(|e| e.to_string())?
            .label(legend)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2)));
        chart
            .draw_series(
                rows.iter()
                    .map(|r| Circle::new(data.point(r), 3, colour.filled())),
            )
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The baseline as a black square; the paper's settings ringed and
/// labelled with their tolerances.
fn draw_marks<DB: DrawingBackend>(
    chart: &mut LogLogChart<DB>,
    data: PanelData,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let baseline = data.series(Series::Baseline);
    chart
        .draw_series(baseline.iter().map(|r| {
            let p = data.point(r);
            Rectangle::new([p, p], BLACK.stroke_width(6))
        }))
        .map_err(|e| e.to_string())?
        .label("baseline (Table III interpolant)")
        .legend(|(x, y)| Rectangle::new([(x + 5, y - 3), (x + 11, y + 3)], BLACK.filled()));
    let paper: Vec<&Row> = (data.t.rows.iter())
        .filter(|r| r.paper && data.drawable(r))
        .collect();
    chart
        .draw_series(
            paper
                .iter()
                .map(|r| Circle::new(data.point(r), 7, BLACK.stroke_width(1))),
        )
        .map_err(|e| e.to_string())?
        .label("the paper's settings (Tables IV-VII)")
        .legend(|(x, y)| Circle::new((x + 8, y), 6, BLACK.stroke_width(1)));
    chart
        .draw_series(paper.iter().map(|r| {
            let (dx, dy) = label_offset(r.series);
            let (x, y) = data.point(r);
            Text::new(label(r), (x * dx, y * dy), ("sans-serif", 11))
        }))
        .map_err(|e| e.to_string())?;
    Ok(())
}

fn draw<DB: DrawingBackend>(area: DrawingArea<DB, Shift>, t: &Tradeoff) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let title = format!("{}: interpolant size against error", t.scene);
    let area = area
        .titled(&title, ("sans-serif", 18))
        .map_err(|e| e.to_string())?;
    let panels = area.split_evenly((1, 2));
    panel(
        &panels[0],
        t,
        "object space, eps_os (Eq. 7)",
        "W/m^2",
        |r| r.eps_os,
    )?;
    panel(
        &panels[1],
        t,
        "image space, eps_is (Eq. 8, mean of the views)",
        "8-bit levels",
        |r| r.eps_is,
    )?;
    area.present().map_err(|e| e.to_string())
}

/// The trade-off plot of `t` as SVG text: two log-log panels, `eps_os` and
/// `eps_is` against the nodes, one line per swept tolerance from the
/// baseline, the paper's settings ringed and labelled with their
/// tolerances. Rows with a non-positive value are left out of a panel.
pub fn tradeoff_svg(t: &Tradeoff, width: u32, height: u32) -> Result<String, String> {
    register_font();
    let mut out = String::new();
    draw(
        SVGBackend::with_string(&mut out, (width, height)).into_drawing_area(),
        t,
    )?;
    Ok(out)
}

/// The trade-off plot of [`tradeoff_svg`] as PNG bytes.
pub fn tradeoff_png(t: &Tradeoff, width: u32, height: u32) -> Result<Vec<u8>, String> {
    bitmap_png(width, height, |area| draw(area, t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluation::tradeoff::Settings;

    #[test]
    fn ticks_have_two_significant_digits() {
        assert_eq!(tick(5000.0), "5000");
        assert_eq!(tick(0.45), "0.45");
        assert_eq!(tick(4e-5), "4.0e-5");
        assert_eq!(tick(0.0), "");
        let r = tight_range([2.0, 4.0].into_iter(), 0.0);
        assert!(r.start < 2.0 && r.end > 4.0);
        assert_eq!(
            key_points(&(0.5..60.0)),
            vec![0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0]
        );
        assert_eq!(key_points(&(3.6e3..7.4e3)), vec![4e3, 5e3, 6e3, 7e3]);
    }

    fn row(series: Series, area_tol: Option<f64>, nodes: usize, e: f64) -> Row {
        Row {
            series,
            area_tol,
            linear_tol: None,
            linear_tol_absolute: None,
            paper: area_tol == Some(0.01),
            faces: 10,
            elements: nodes / 2,
            nodes,
            eps_os: e,
            max_error: 10.0 * e,
            eps_is: 100.0 * e,
            eps_is_views: vec![100.0 * e],
            seconds: 0.1,
        }
    }

    #[test]
    fn the_plot_has_its_series_and_marks() {
        let t = Tradeoff {
            scene: "test".into(),
            views: vec!["a".into()],
            irradiance_scale: 1.0,
            settings: Settings::default(),
            rows: vec![
                row(Series::Baseline, None, 1000, 1e-3),
                row(Series::AreaTol, Some(0.01), 800, 2e-3),
                row(Series::AreaTol, Some(0.09), 500, 5e-3),
            ],
        };
        let svg = tradeoff_svg(&t, 1000, 420).unwrap();
        assert!(svg.contains("area-tol") && svg.contains("the paper"));
        assert!(svg.contains("a 0.01") && !svg.contains("linear-tol (degree"));
        let png = tradeoff_png(&t, 500, 210).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }
}
