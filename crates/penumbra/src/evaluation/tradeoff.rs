//! The trade-off between an interpolant's size and its error (paper Secs.
//! V-B.1, VI-A, VII): the mesh reduction's area tolerance and the degree
//! selection's linear tolerance swept, each alone and a few together, each
//! setting's interpolant measured with `eps_os` (Eq. 7) and `eps_is` (Eq. 8,
//! every view of the scene) against the exact irradiance, and its size
//! (exact values stored, elements).
//!
//! The paper measures two settings of each tolerance (Tables IV-VII: area
//! 0.01 and 0.09, linear 0.001 and 0.008); a sweep shows where those sit on
//! the curve of error against size, and how the two reductions compare at
//! equal size.
//!
//! ```no_run
//! use penumbra::evaluation::tradeoff::{self, Settings};
//! use penumbra::{interpolation::Options, mesh, scene::builtin};
//! let scene = builtin::load("simple-desk", 0).unwrap();
//! let m = mesh::mesh_scene(&scene);
//! let t = tradeoff::sweep(&scene, &m, &Options::default(), &Settings::default(), &|_| {}).unwrap();
//! println!("{}", t.csv());
//! ```

use std::time::Instant;

use serde::Serialize;

use super::runs::{PAPER_AREA_TOLS, PAPER_LINEAR_TOLS};
use super::{image_space_views, object_space, ViewRenders};
use crate::interpolation::{self, structured, DegreeSelection, Interpolant, Options};
use crate::mesh::SceneMesh;
use crate::reduction;
use crate::render::{CameraError, Method, RenderedImage};
use crate::scene::Scene;

/// What a sweep measures.
#[derive(Clone, Debug, Serialize)]
pub struct Settings {
    /// Area tolerances of the mesh reduction swept alone (Sec. V-B.1; a
    /// share of each receiver's largest penumbral face).
    pub area_tols: Vec<f64>,
    /// Linear tolerances of the degree selection swept alone (Sec. VI-A; a
    /// share of the scene's irradiance scale,
    /// [`structured::irradiance_scale`]).
    pub linear_tols: Vec<f64>,
    /// Settings of both together, `(area_tol, linear_tol)`.
    pub combined: Vec<(f64, f64)>,
    /// Sample points per face of `eps_os` (Eq. 7).
    pub points: usize,
    /// Image size of `eps_is` (Eq. 8).
    pub size: (u32, u32),
}

impl Default for Settings {
    /// Area tolerances 0.005 to 0.2, linear tolerances 0.0005 to 0.05, the
    /// paper's two pairs combined, 16 points per face, 320 x 240 images.
    fn default() -> Settings {
        Settings {
            area_tols: vec![0.005, 0.01, 0.03, 0.09, 0.2],
            linear_tols: vec![0.0005, 0.001, 0.002, 0.008, 0.02, 0.05],
            combined: vec![(0.01, 0.001), (0.09, 0.008)],
            points: 16,
            size: (320, 240),
        }
    }
}

impl Settings {
    /// Interpolants a sweep builds: the baseline, then every setting.
    ///
    /// ```
    /// assert_eq!(penumbra::evaluation::tradeoff::Settings::default().variants(), 14);
    /// ```
    pub fn variants(&self) -> usize {
        1 + self.area_tols.len() + self.linear_tols.len() + self.combined.len()
    }
}

/// Which tolerance a row sweeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Series {
    /// Neither: the interpolant of Table III.
    Baseline,
    /// The area tolerance alone.
    AreaTol,
    /// The linear tolerance alone.
    LinearTol,
    /// Both.
    Combined,
}

impl Series {
    /// Its name in files and legends.
    pub fn name(self) -> &'static str {
        match self {
            Series::Baseline => "baseline",
            Series::AreaTol => "area-tol",
            Series::LinearTol => "linear-tol",
            Series::Combined => "combined",
        }
    }
}

/// One setting and its measurements.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// What it sweeps.
    pub series: Series,
    /// The area tolerance, if the mesh was reduced.
    pub area_tol: Option<f64>,
    /// The linear tolerance (share of the irradiance scale), if degrees
    /// were selected.
    pub linear_tol: Option<f64>,
    /// The same in W/m^2.
    pub linear_tol_absolute: Option<f64>,
    /// Whether the setting is one of the paper's (Tables IV-VII).
    pub paper: bool,
    /// Mesh faces the interpolant is built on.
    pub faces: usize,
    /// Elements.
    pub elements: usize,
    /// Exact values the elements use ([`crate::interpolation::DegreeStats::node_values`]).
    pub nodes: usize,
    /// `eps_os` (Eq. 7, W/m^2) against the exact irradiance.
    pub eps_os: f64,
    /// The largest difference at the sample points of `eps_os` (W/m^2).
    pub max_error: f64,
    /// `eps_is` (Eq. 8, 8-bit levels) against the exact render, the mean
    /// over the views.
    pub eps_is: f64,
    /// `eps_is` per view.
    pub eps_is_views: Vec<f64>,
    /// Seconds to reduce the mesh and build the interpolant.
    pub seconds: f64,
}

/// A sweep's rows, baseline first.
#[derive(Clone, Debug, Serialize)]
pub struct Tradeoff {
    /// The scene's name.
    pub scene: String,
    /// Its views, in the order of [`Row::eps_is_views`].
    pub views: Vec<String>,
    /// The irradiance scale the linear tolerances are shares of (W/m^2).
    pub irradiance_scale: f64,
    /// What was swept.
    pub settings: Settings,
    /// The measurements.
    pub rows: Vec<Row>,
}

/// The CSV columns of [`Tradeoff::csv`].
pub const CSV_HEADER: &str = "series,area_tol,linear_tol,linear_tol_absolute,paper,faces,elements,nodes,eps_os,max_error,eps_is,seconds";

impl Tradeoff {
    /// The rows as CSV ([`CSV_HEADER`]; an unset tolerance is empty).
    pub fn csv(&self) -> String {
        let opt = |v: Option<f64>| v.map_or_else(String::new, |v| format!("{v}"));
        let mut out = String::from(CSV_HEADER);
        out.push('\n');
        for r in &self.rows {
            out.push_str(&format!(
                "{},{},{},{},{},{},{},{},{:e},{:e},{},{}\n",
                r.series.name(),
                opt(r.area_tol),
                opt(r.linear_tol),
                opt(r.linear_tol_absolute),
                r.paper,
                r.faces,
                r.elements,
                r.nodes,
                r.eps_os,
                r.max_error,
                r.eps_is,
                r.seconds
            ));
        }
        out
    }

    /// The rows of one series in sweep order, the baseline (tolerance none)
    /// first.
    pub fn series(&self, s: Series) -> Vec<&Row> {
        let mut out: Vec<&Row> = self
            .rows
            .iter()
            .filter(|r| r.series == Series::Baseline)
            .collect();
        out.extend(self.rows.iter().filter(|r| r.series == s));
        out
    }
}

/// Sweep `settings` on `scene` and its exact `mesh`: the interpolant of
/// `options` (the baseline), then one per area tolerance (on the reduced
/// mesh, Sec. V-B.1), per linear tolerance (Sec. VI-A) and per combined
/// pair, each measured against the exact irradiance (the renders of the
/// views through `mesh`, computed once). `progress` is called with each
/// row as it is measured. Fails if a view's camera is invalid.
pub fn sweep(
    scene: &Scene,
    mesh: &SceneMesh,
    options: &Options,
    settings: &Settings,
    progress: &(dyn Fn(&Row) + Sync),
) -> Result<Tradeoff, CameraError> {
    let scale = structured::irradiance_scale(scene);
    let views = ViewRenders::new(scene, settings.size)?;
    let draw = |method: Method| views.render(method);
    let references = draw(Method::Mesh(mesh));
    let mut settings_list: Vec<(Series, Option<f64>, Option<f64>)> =
        vec![(Series::Baseline, None, None)];
    settings_list.extend(
        settings
            .area_tols
            .iter()
            .map(|&a| (Series::AreaTol, Some(a), None)),
    );
    settings_list.extend(
        settings
            .linear_tols
            .iter()
            .map(|&l| (Series::LinearTol, None, Some(l))),
    );
    settings_list.extend(
        settings
            .combined
            .iter()
            .map(|&(a, l)| (Series::Combined, Some(a), Some(l))),
    );
    let mut rows = Vec::with_capacity(settings_list.len());
    for (series, area_tol, linear_tol) in settings_list {
        let start = Instant::now();
        let reduced = area_tol.map(|t| reduction::reduce_scene(mesh, t).0);
        let m = reduced.as_ref().unwrap_or(mesh);
        let with = Options {
            degree_selection: linear_tol.map(|t| DegreeSelection {
                linear_tol: t * scale,
            }),
            ..*options
        };
        let (i, _) = interpolation::build(scene, m, &with);
        let seconds = start.elapsed().as_secs_f64();
        let row = measure(scene, m, &i, settings, &references, &draw);
        let paper = match series {
            Series::Baseline => false,
            Series::AreaTol => area_tol.is_some_and(|a| PAPER_AREA_TOLS.contains(&a)),
            Series::LinearTol => linear_tol.is_some_and(|l| PAPER_LINEAR_TOLS.contains(&l)),
            Series::Combined => PAPER_AREA_TOLS
                .iter()
                .zip(PAPER_LINEAR_TOLS)
                .any(|(&a, l)| area_tol == Some(a) && linear_tol == Some(l)),
        };
        let row = Row {
            series,
            area_tol,
            linear_tol,
            linear_tol_absolute: with.degree_selection.map(|d| d.linear_tol),
            paper,
            faces: m.receivers.iter().map(|r| r.faces.len()).sum(),
            seconds,
            ..row
        };
        progress(&row);
        rows.push(row);
    }
    Ok(Tradeoff {
        scene: scene.name().to_string(),
        views: scene.views().iter().map(|v| v.name.clone()).collect(),
        irradiance_scale: scale,
        settings: settings.clone(),
        rows,
    })
}

/// The errors and size of interpolant `i` on `m` (the settings' fields
/// left at their defaults).
fn measure(
    scene: &Scene,
    m: &SceneMesh,
    i: &Interpolant,
    settings: &Settings,
    references: &[RenderedImage],
    draw: &dyn Fn(Method) -> Vec<RenderedImage>,
) -> Row {
    let os = object_space(scene, m, i, settings.points);
    let images = draw(Method::Interpolant(m, i));
    let exposures: Vec<f64> = references.iter().map(|r| r.auto_exposure).collect();
    let eps_is_views = image_space_views(references, &images, &exposures);
    Row {
        series: Series::Baseline,
        area_tol: None,
        linear_tol: None,
        linear_tol_absolute: None,
        paper: false,
        faces: 0,
        elements: i.receivers.iter().map(|r| r.elements.len()).sum(),
        nodes: i.degree_stats().node_values,
        eps_os: os.eps_os,
        max_error: os.max_error,
        eps_is: eps_is_views.iter().sum::<f64>() / eps_is_views.len().max(1) as f64,
        eps_is_views,
        seconds: 0.0,
    }
}
