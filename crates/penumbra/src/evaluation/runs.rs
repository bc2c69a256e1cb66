//! One run of the numerical evaluation of Sec. VII: a scene meshed once,
//! the interpolant of Table III on it, and the variants of Tables IV-VII
//! (the mesh reduced at each area tolerance, Sec. V-B.1; degrees selected at
//! each linear tolerance, Sec. VI-A), each measured with `eps_os` (Eq. 7)
//! and `eps_is` (Eq. 8) against the exact irradiance and against the
//! interpolant of Table III; the timings of Table VIII.
//!
//! The paper does not say what its Tables IV-VII measure against; its
//! values only make sense against the unreduced interpolant (Table VI's
//! `eps_os` of 0.002 for Simple Desk is a tenth of Table III's 0.019, which
//! dropping quadratic nodes cannot do against the exact solution), so both
//! are reported.

use serde::Serialize;

use super::table::{Column, Format, Row, Table};
use super::{difference_image, image_space_views, object_space, object_space_against, ViewRenders};
use crate::interpolation::{
    self, structured, DegreeSelection, DegreeStats, Interpolant, Options, Timings,
};
use crate::mesh::SceneMesh;
use crate::reduction;
use crate::render::{CameraError, Method, RenderedImage};
use crate::scene::Scene;

/// What a run measures: the tolerances of Tables IV-VII and the sampling.
#[derive(Clone, Debug)]
pub struct Settings {
    /// Area tolerances of the mesh reduction (Tables IV, V: 0.01, 0.09).
    pub area_tols: Vec<f64>,
    /// Linear tolerances of the degree selection, as shares of the run's
    /// irradiance scale ([`structured::irradiance_scale`]; Tables VI, VII: 0.001, 0.008).
    pub linear_tols: Vec<f64>,
    /// Sample points per face of `eps_os` (Eq. 7).
    pub points: usize,
    /// Image size of `eps_is` (Eq. 8).
    pub size: (u32, u32),
    /// Keep the renders, for the difference images (Figs. 18, 19).
    pub keep_images: bool,
}

impl Default for Settings {
    /// The paper's tolerances, 16 points per face, 640 x 480 images.
    fn default() -> Settings {
        Settings {
            area_tols: PAPER_AREA_TOLS.to_vec(),
            linear_tols: PAPER_LINEAR_TOLS.to_vec(),
            points: 16,
            size: (640, 480),
            keep_images: false,
        }
    }
}

/// Which representation a variant is.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum VariantKind {
    /// The interpolant of Table III on the exact mesh.
    Full,
    /// On the mesh reduced at `area_tol` (Tables IV, V).
    Reduced {
        /// The area tolerance (share of the receiver's largest face).
        area_tol: f64,
        /// Faces before (`n_f`).
        n_f: usize,
        /// Faces after (`n'_f`).
        n_f_reduced: usize,
        /// Seconds of the reduction (`t_r`, Table VIII).
        t_r: f64,
    },
    /// With degrees selected at `linear_tol` (Tables VI, VII).
    Degrees {
        /// The linear tolerance, as a share of the irradiance scale.
        linear_tol: f64,
        /// The same in W/m^2.
        linear_tol_absolute: f64,
        /// Sides per class.
        stats: DegreeStats,
    },
}

/// One representation of a run and its errors.
#[derive(Clone, Debug, Serialize)]
pub struct Variant {
    /// A name for files: `interpolant`, `reduced-0.09`, `degrees-0.008`.
    pub slug: String,
    /// What it is, with its statistics.
    pub kind: VariantKind,
    /// Elements of the interpolant.
    pub elements: usize,
    /// Node values the elements use.
    pub nodes: usize,
    /// `eps_os` against the exact irradiance.
    pub eps_os: f64,
    /// `eps_os` against the interpolant of Table III.
    pub eps_os_full: f64,
    /// `eps_is` per view against the exact render.
    pub eps_is: Vec<f64>,
    /// `eps_is` per view against the render of the Table III interpolant.
    pub eps_is_full: Vec<f64>,
    /// The renders per view (if [`Settings::keep_images`]).
    #[serde(skip)]
    pub images: Vec<RenderedImage>,
}

/// One run: the mesh's timings, the variants, the reference renders.
#[derive(Clone, Debug, Serialize)]
pub struct RunEvaluation {
    /// The scene's name.
    pub scene: String,
    /// The views, in the order of every per-view list.
    pub views: Vec<String>,
    /// The exposure of each view (the exact render's automatic one).
    pub exposures: Vec<f64>,
    /// `t_m` (Table VIII).
    pub t_m: f64,
    /// `t_bp`.
    pub t_bp: f64,
    /// Stages of the Table III interpolant (`t_ss` and the rest).
    pub timings: Timings,
    /// The irradiance scale the linear tolerances are shares of.
    pub irradiance_scale: f64,
    /// The variants: the Table III interpolant first.
    pub variants: Vec<Variant>,
    /// The exact renders per view (if [`Settings::keep_images`]).
    #[serde(skip)]
    pub references: Vec<RenderedImage>,
}

impl RunEvaluation {
    /// `t_tot` of Table VIII: mesh, backprojections, structured sampling,
    /// domains and elements of the Table III interpolant.
    pub fn t_tot(&self) -> f64 {
        self.t_m
            + self.t_bp
            + self.timings.structured_sampling
            + self.timings.triangulation
            + self.timings.interpolants
    }

    /// The absolute 8-bit difference of variant `v`'s render of view `k`
    /// from the exact one, times `gain` (Figs. 18, 19), if images were kept.
    pub fn difference(&self, v: usize, k: usize, gain: f64) -> Option<image::RgbImage> {
        let approximate = self.variants[v].images.get(k)?;
        difference_image(&self.references[k], approximate, self.exposures[k], gain)
    }
}

/// Evaluate one run: the interpolant of Table III on `mesh` with
/// `options`, then the reduced and degree-selected variants of `settings`,
/// each against the exact irradiance and against the first, at every view
/// of the scene.
pub fn evaluate_run(
    scene: &Scene,
    mesh: &SceneMesh,
    options: &Options,
    settings: &Settings,
) -> Result<RunEvaluation, CameraError> {
    let (full, timings) = interpolation::build(scene, mesh, options);
    let scale = structured::irradiance_scale(scene);
    let measurer = Measurer::new(scene, mesh, &full, settings)?;
    let mut variants = vec![measurer.measure("interpolant".into(), VariantKind::Full, mesh, &full)];
    variants.extend(reduced_variants(&measurer, options));
    variants.extend(degree_variants(&measurer, options, scale));
    let Measurer {
        exposures,
        references,
        ..
    } = measurer;
    Ok(RunEvaluation {
        scene: scene.name().to_string(),
        views: scene.views().iter().map(|v| v.name.clone()).collect(),
        exposures,
        t_m: mesh.t_mesh,
        t_bp: mesh.t_backprojection,
        timings,
        irradiance_scale: scale,
        variants,
        references: kept(settings, references),
    })
}

/// `images` if the settings keep renders, else nothing.
fn kept(settings: &Settings, images: Vec<RenderedImage>) -> Vec<RenderedImage> {
    if settings.keep_images {
        images
    } else {
        Vec::new()
    }
}

/// What every variant of a run is measured against: the exact renders
/// (with their exposures) and the interpolant of Table III, object-space
/// and image-space.
struct Measurer<'a> {
    scene: &'a Scene,
    mesh: &'a SceneMesh,
    full: &'a Interpolant,
    settings: &'a Settings,
    views: ViewRenders<'a>,
    /// The exact renders through the mesh, per view.
    references: Vec<RenderedImage>,
    /// Each view's exposure, the exact render's automatic one.
    exposures: Vec<f64>,
    /// The renders of the Table III interpolant, per view.
    full_images: Vec<RenderedImage>,
}

impl<'a> Measurer<'a> {
    /// Render the references and the Table III interpolant at every view.
    fn new(
        scene: &'a Scene,
        mesh: &'a SceneMesh,
        full: &'a Interpolant,
        settings: &'a Settings,
    ) -> Result<Measurer<'a>, CameraError> {
        let views = ViewRenders::new(scene, settings.size)?;
        let references = views.render(Method::Mesh(mesh));
        let exposures = references.iter().map(|r| r.auto_exposure).collect();
        let full_images = views.render(Method::Interpolant(mesh, full));
        Ok(Measurer {
            scene,
            mesh,
            full,
            settings,
            views,
            references,
            exposures,
            full_images,
        })
    }

    /// The errors of interpolant `i` on mesh `m`: `eps_os` (Eq. 7) and
    /// `eps_is` (Eq. 8), against the exact irradiance and against the
    /// Table III interpolant.
    fn measure(&self, slug: String, kind: VariantKind, m: &SceneMesh, i: &Interpolant) -> Variant {
        let images = match kind {
            VariantKind::Full => self.full_images.clone(),
            _ => self.views.render(Method::Interpolant(m, i)),
        };
        let against = |refs: &[RenderedImage]| image_space_views(refs, &images, &self.exposures);
        let points = self.settings.points;
        Variant {
            slug,
            kind,
            elements: i.receivers.iter().map(|r| r.elements.len()).sum(),
            nodes: i.degree_stats().node_values,
            eps_os: object_space(self.scene, m, i, points).eps_os,
            eps_os_full: object_space_against(self.scene, m, i, points, self.mesh, self.full)
                .eps_os,
            eps_is: against(&self.references),
            eps_is_full: against(&self.full_images),
            images: kept(self.settings, images),
        }
    }
}

/// The variants of Tables IV and V: the mesh reduced at each area
/// tolerance (Sec. V-B.1), the interpolant rebuilt on it.
fn reduced_variants(measurer: &Measurer, options: &Options) -> Vec<Variant> {
    let settings = measurer.settings;
    settings
        .area_tols
        .iter()
        .map(|&area_tol| {
            let (reduced, r) = reduction::reduce_scene(measurer.mesh, area_tol);
            let (i, _) = interpolation::build(measurer.scene, &reduced, options);
            let kind = VariantKind::Reduced {
                area_tol,
                n_f: r.n_f,
                n_f_reduced: r.n_f_reduced,
                t_r: r.t_r,
            };
            measurer.measure(format!("reduced-{area_tol}"), kind, &reduced, &i)
        })
        .collect()
}

/// The variants of Tables VI and VII: degrees selected (Sec. VI-A) at each
/// linear tolerance, a share of the irradiance `scale`.
fn degree_variants(measurer: &Measurer, options: &Options, scale: f64) -> Vec<Variant> {
    let settings = measurer.settings;
    settings
        .linear_tols
        .iter()
        .map(|&linear_tol| {
            let selection = DegreeSelection {
                linear_tol: linear_tol * scale,
            };
            let with = Options {
                degree_selection: Some(selection),
                ..*options
            };
            let (i, _) = interpolation::build(measurer.scene, measurer.mesh, &with);
            let kind = VariantKind::Degrees {
                linear_tol,
                linear_tol_absolute: selection.linear_tol,
                stats: i.degree_stats(),
            };
            measurer.measure(format!("degrees-{linear_tol}"), kind, measurer.mesh, &i)
        })
        .collect()
}

/// The runs one row of the tables averages, with the paper's row if it has one.
pub struct RowRuns<'a> {
    /// The row's label.
    pub label: String,
    /// Its runs (evaluated with the same [`Settings`]).
    pub runs: &'a [RunEvaluation],
    /// The paper's row.
    pub paper: Option<&'a crate::study::paper::Group>,
}

/// The mean of `f` over `runs`.
fn mean(runs: &[RunEvaluation], f: impl Fn(&RunEvaluation) -> f64) -> f64 {
    runs.iter().map(f).sum::<f64>() / runs.len().max(1) as f64
}

/// The mean over runs and views of a per-view list.
fn mean_views(lists: impl Iterator<Item = Vec<f64>>) -> f64 {
    let all: Vec<f64> = lists.flatten().collect();
    all.iter().sum::<f64>() / all.len().max(1) as f64
}

/// The paper's area tolerances (Tables IV, V).
pub const PAPER_AREA_TOLS: [f64; 2] = [0.01, 0.09];
/// The paper's linear tolerances (Tables VI, VII).
pub const PAPER_LINEAR_TOLS: [f64; 2] = [0.001, 0.008];

fn roman(k: usize) -> &'static str {
    ["III", "IV", "V", "VI", "VII", "VIII"]
        .get(k.wrapping_sub(3))
        .copied()
        .unwrap_or("?")
}

/// Tables IV-VIII of `rows` (Sec. VII), as `(file stem, table)`: one
/// reduction table per area tolerance (`table4`, `table5`), one degree
/// table per linear tolerance (`table6`, `table7`), then the timings
/// (`table8`, whose `t_r` columns need the paper's area tolerances among
/// the settings'). The paper's values stand beside ours where a tolerance
/// is the paper's.
pub fn tables(rows: &[RowRuns], settings: &Settings) -> Vec<(String, Table)> {
    let mut out = Vec::new();
    for (k, &tol) in settings.area_tols.iter().enumerate() {
        out.push((format!("table{}", 4 + k), reduction_table(rows, 4 + k, tol)));
    }
    for (k, &tol) in settings.linear_tols.iter().enumerate() {
        out.push((format!("table{}", 6 + k), degree_table(rows, 6 + k, tol)));
    }
    out.push(("table8".to_string(), timing_table(rows)));
    out
}

/// The variant `slug` of a run.
fn variant(r: &RunEvaluation, slug: &str) -> Variant {
    r.variants
        .iter()
        .find(|v| v.slug == slug)
        .cloned()
        .expect("every run has every variant of the settings")
}

/// Mean `eps_os`, `eps_is` against the interpolant of Table III, then
/// against the exact irradiance, of variant `slug` over `runs`.
fn errors(runs: &[RunEvaluation], slug: &str) -> [f64; 4] {
    let vs: Vec<Variant> = runs.iter().map(|r| variant(r, slug)).collect();
    let n = vs.len().max(1) as f64;
    [
        vs.iter().map(|v| v.eps_os_full).sum::<f64>() / n,
        mean_views(vs.iter().map(|v| v.eps_is_full.clone())),
        vs.iter().map(|v| v.eps_os).sum::<f64>() / n,
        mean_views(vs.iter().map(|v| v.eps_is.clone())),
    ]
}

/// A row of Tables IV-VII: the table's own three `counts`, then the
/// errors of variant `slug` ([`errors`]) and its nodes.
fn error_row(row: &RowRuns, slug: &str, counts: [f64; 3], paper: Option<Vec<f64>>) -> Row {
    let e = errors(row.runs, slug);
    let nodes = mean(row.runs, |r| variant(r, slug).nodes as f64);
    let mut values = counts.to_vec();
    values.extend(e);
    values.push(nodes);
    Row {
        label: row.label.clone(),
        values,
        paper,
    }
}

/// The columns of Tables IV-VII, as [`error_row`] fills them: the table's
/// own three (`own`), the errors, the nodes.
fn error_table_columns(own: [&'static str; 3]) -> Vec<Column> {
    let mut columns: Vec<Column> = own
        .iter()
        .map(|&name| Column::paper(name, Format::Fixed(1), Format::Fixed(1)))
        .collect();
    columns.extend([
        Column::paper("eps_os", Format::Scientific, Format::Fixed(3)),
        Column::paper("eps_is", Format::Fixed(3), Format::Fixed(3)),
        Column::ours("eps_os exact", Format::Scientific),
        Column::ours("eps_is exact", Format::Fixed(3)),
        Column::ours("nodes", Format::Fixed(1)),
    ]);
    columns
}

/// What Tables IV-VII's captions begin with.
const ERROR_CAPTION: &str = "Ours, with the paper's value in parentheses, averaged over the runs \
    (`eps_is` over their views). `eps_os` (Eq. 7, W/m^2) and `eps_is` (Eq. 8, 8-bit levels) \
    against the interpolant of Table III, as the paper's values read; `exact`: against the \
    exact irradiance.";

/// Table IV or V (`number`): mesh reduction at area tolerance `tol` (Sec. V-B.1).
fn reduction_table(rows: &[RowRuns], number: usize, tol: f64) -> Table {
    let slug = format!("reduced-{tol}");
    let paper_row = PAPER_AREA_TOLS.iter().position(|&t| t == tol);
    let table_rows = rows
        .iter()
        .map(|row| {
            let faces = |f: fn(&VariantKind) -> f64| mean(row.runs, |r| f(&variant(r, &slug).kind));
            let n_f = faces(|k| match k {
                VariantKind::Reduced { n_f, .. } => *n_f as f64,
                _ => 0.0,
            });
            let n_f_reduced = faces(|k| match k {
                VariantKind::Reduced { n_f_reduced, .. } => *n_f_reduced as f64,
                _ => 0.0,
            });
            let red = 100.0 * (1.0 - n_f_reduced / n_f.max(1.0));
            let paper = row.paper.zip(paper_row);
            error_row(
                row,
                &slug,
                [n_f, n_f_reduced, red],
                paper.map(|(g, j)| g.paper_reduction[j].to_vec()),
            )
        })
        .collect();
    Table {
        title: format!(
            "Table {}: mesh reduction, area tolerance {tol}",
            roman(number)
        ),
        caption: format!(
            "{ERROR_CAPTION} `n_f`, `n'_f`: faces before and after reduction (Sec. V-B.1)."
        ),
        columns: error_table_columns(["n_f", "n'_f", "%Red."]),
        rows: table_rows,
    }
}

/// Table VI or VII (`number`): degree selection at linear tolerance `tol` (Sec. VI-A).
fn degree_table(rows: &[RowRuns], number: usize, tol: f64) -> Table {
    let slug = format!("degrees-{tol}");
    let paper_row = PAPER_LINEAR_TOLS.iter().position(|&t| t == tol);
    let table_rows = rows
        .iter()
        .map(|row| {
            let stats = |f: fn(&DegreeStats) -> f64| {
                mean(row.runs, |r| match &variant(r, &slug).kind {
                    VariantKind::Degrees { stats, .. } => f(stats),
                    _ => 0.0,
                })
            };
            let n_eq = stats(|s| s.n_eq as f64);
            let n_el = stats(|s| s.n_el as f64);
            let lin = 100.0 * n_el / (n_eq + n_el).max(1.0);
            let paper = row.paper.zip(paper_row);
            error_row(
                row,
                &slug,
                [n_eq, n_el, lin],
                paper.map(|(g, j)| g.paper_degrees[j].to_vec()),
            )
        })
        .collect();
    Table {
        title: format!(
            "Table {}: degree selection, linear tolerance {tol}",
            roman(number)
        ),
        caption: format!(
            "{ERROR_CAPTION} `n_eq`, `n_el`: triangle sides with quadratic and with linear \
             interpolation (constant ones counted linear; Sec. VI-A); the tolerance is a \
             share of the scene's largest unoccluded irradiance."
        ),
        columns: error_table_columns(["n_eq", "n_el", "%Lin."]),
        rows: table_rows,
    }
}

/// Table VIII: the stages' timings, and mesh reduction's at the paper's two
/// area tolerances (NaN where the settings lack one).
fn timing_table(rows: &[RowRuns]) -> Table {
    let t_r = |runs: &[RunEvaluation], tol: f64| {
        let slug = format!("reduced-{tol}");
        mean(runs, |r| {
            let v = r.variants.iter().find(|v| v.slug == slug);
            match v.map(|v| &v.kind) {
                Some(VariantKind::Reduced { t_r, .. }) => *t_r,
                _ => f64::NAN,
            }
        })
    };
    let timing_rows = rows
        .iter()
        .map(|row| {
            let mut values = vec![
                mean(row.runs, RunEvaluation::t_tot),
                mean(row.runs, |r| r.t_m),
                mean(row.runs, |r| r.t_bp),
                mean(row.runs, |r| r.timings.structured_sampling),
            ];
            values.extend(PAPER_AREA_TOLS.map(|t| t_r(row.runs, t)));
            Row {
                label: row.label.clone(),
                values,
                paper: row.paper.map(|g| g.paper_timings.to_vec()),
            }
        })
        .collect();
    let columns = vec![
        Column::paper("t_tot", Format::Fixed(3), Format::Fixed(2)),
        Column::paper("t_m", Format::Fixed(3), Format::Fixed(2)),
        Column::paper("t_bp", Format::Fixed(3), Format::Fixed(2)),
        Column::paper("t_ss", Format::Fixed(3), Format::Fixed(2)),
        Column::paper("t_r^0.01", Format::Fixed(4), Format::Fixed(2)),
        Column::paper("t_r^0.09", Format::Fixed(4), Format::Fixed(2)),
    ];
    Table {
        title: "Table VIII: timings".into(),
        caption: "Seconds on this machine (wall clock of each stage summed over receivers, which \
                  run in parallel); the paper's in CPU seconds on a 150 MHz R5000. `t_tot`: mesh, \
                  backprojections, structured sampling, domains and elements; `t_r`: mesh \
                  reduction at area tolerance 0.01 and 0.09."
            .into(),
        columns,
        rows: timing_rows,
    }
}
