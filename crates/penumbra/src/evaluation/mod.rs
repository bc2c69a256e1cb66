//! Numerical evaluation of an interpolant against the exact irradiance
//! (paper Sec. VII).
//!
//! * [`object_space`]: the area-weighted object-space error `eps_os` of
//!   Eq. 7, from sample points in every face in light or penumbra;
//! * [`image_space`]: the image-space error `eps_is` of Eq. 8 between a
//!   reference and an approximate render, in 8-bit pixel values, and
//!   [`difference_image`] (Fig. 18a);
//! * [`tradeoff`]: size against error over a sweep of the area and linear
//!   tolerances (Secs. V-B.1, VI-A).
//!
//! The exact value at a sample point comes from its face's backprojection
//! ([`ReceiverMesh::face_irradiance`]), the approximation from the element
//! the point was drawn in, so no point location enters either.
//!
//! ```
//! use penumbra::{evaluation, interpolation::{self, Degree}, mesh, scene::builtin};
//! let scene = builtin::load("simple-desk", 0).unwrap();
//! let m = mesh::mesh_scene(&scene);
//! let i = interpolation::interpolate(&scene, &m, Degree::Quadratic);
//! let e = evaluation::object_space(&scene, &m, &i, 8);
//! assert!(e.eps_os >= 0.0 && e.eps_os < 0.1);
//! ```

use glam::DVec2;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;
use serde::Serialize;

use crate::backprojection::FaceClass;
use crate::interpolation::{Interpolant, ReceiverInterpolant};
use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::render::{self, Camera, CameraError, Method, RenderOptions, RenderedImage};
use crate::scene::Scene;
use crate::scene::View;

pub mod runs;
pub mod table;
pub mod tradeoff;

/// The object-space error of Eq. 7 and what it was computed from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ObjectSpaceError {
    /// `eps_os`: the root of the area-weighted mean squared difference
    /// between interpolant and exact irradiance (W/m^2).
    pub eps_os: f64,
    /// Faces sampled (every face in light or penumbra).
    pub faces: usize,
    /// Sample points.
    pub points: usize,
    /// Largest difference seen at a sample point.
    pub max_error: f64,
}

/// Sums of Eq. 7 over some faces: `sum_i A_i / n sum_j d_j^2` and `sum_i A_i`.
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    weighted_squares: f64,
    area: f64,
    faces: usize,
    points: usize,
    max_error: f64,
}

impl Sums {
    fn add(self, o: Sums) -> Sums {
        Sums {
            weighted_squares: self.weighted_squares + o.weighted_squares,
            area: self.area + o.area,
            faces: self.faces + o.faces,
            points: self.points + o.points,
            max_error: self.max_error.max(o.max_error),
        }
    }

    fn error(self) -> ObjectSpaceError {
        ObjectSpaceError {
            eps_os: if self.area > 0.0 {
                (self.weighted_squares / self.area).sqrt()
            } else {
                0.0
            },
            faces: self.faces,
            points: self.points,
            max_error: self.max_error,
        }
    }
}

/// `eps_os` of Eq. 7 over every receiver: `n` points per face in light or
/// penumbra, uniform over the face's area (drawn in its elements, in
/// proportion to their areas; seeded by the receiver and face, so the
/// figure is reproducible), receivers in parallel.
pub fn object_space(
    scene: &Scene,
    mesh: &SceneMesh,
    interpolant: &Interpolant,
    n: usize,
) -> ObjectSpaceError {
    mesh.receivers
        .par_iter()
        .zip(&interpolant.receivers)
        .map(|(m, i)| receiver_sums(scene, m, i, n))
        .reduce(Sums::default, Sums::add)
        .error()
}

/// `eps_os` of Eq. 7 over one receiver.
pub fn object_space_receiver(
    scene: &Scene,
    mesh: &ReceiverMesh,
    interpolant: &ReceiverInterpolant,
    n: usize,
) -> ObjectSpaceError {
    receiver_sums(scene, mesh, interpolant, n).error()
}

/// `eps_os` of Eq. 7 of `interpolant` (on `mesh`) against another
/// interpolant, `reference` on `reference_mesh` (the same scene's receivers,
/// e.g. the unreduced interpolant of Table III against a reduced one),
/// sampled as [`object_space`]; where a point is off the reference's
/// elements (by rounding at a receiver's boundary) the exact value stands in.
pub fn object_space_against(
    scene: &Scene,
    mesh: &SceneMesh,
    interpolant: &Interpolant,
    n: usize,
    reference_mesh: &SceneMesh,
    reference: &Interpolant,
) -> ObjectSpaceError {
    (mesh.receivers.par_iter().enumerate())
        .zip(&interpolant.receivers)
        .map(|((k, m), i)| {
            let (rm, ri) = (&reference_mesh.receivers[k], &reference.receivers[k]);
            let value = |f: usize, p: DVec2| {
                ri.value(p).unwrap_or_else(|| match rm.locate(p) {
                    Some(g) => rm.face_irradiance(scene, g, p),
                    None => m.face_irradiance(scene, f, p),
                })
            };
            face_sums(m, i, n, &value)
        })
        .reduce(Sums::default, Sums::add)
        .error()
}

fn receiver_sums(scene: &Scene, m: &ReceiverMesh, i: &ReceiverInterpolant, n: usize) -> Sums {
    face_sums(m, i, n, &|f, p| m.face_irradiance::<f64>(scene, f, p))
}

/// The sums of Eq. 7 over a receiver's faces in light or penumbra, the
/// interpolant against `reference(face, point)`.
fn face_sums(
    m: &ReceiverMesh,
    i: &ReceiverInterpolant,
    n: usize,
    reference: &dyn Fn(usize, DVec2) -> f64,
) -> Sums {
    let mut by_face: Vec<Vec<usize>> = vec![Vec::new(); m.faces.len()];
    for (e, el) in i.elements.iter().enumerate() {
        by_face[el.triangle.face as usize].push(e);
    }
    let mut sums = Sums::default();
    for (f, elements) in by_face.iter().enumerate() {
        if m.faces[f].class == FaceClass::Umbra || elements.is_empty() || n == 0 {
            continue;
        }
        let seed = ((m.receiver.polygon as u64) << 32) | f as u64;
        let mut rng = Pcg64::seed_from_u64(seed);
        let areas: Vec<f64> = elements.iter().map(|&e| element_area(i, e)).collect();
        let total: f64 = areas.iter().sum();
        let mut squares = 0.0;
        for _ in 0..n {
            let (e, p) = sample_face(i, elements, &areas, total, &mut rng);
            let d = i.element_value(e, p) - reference(f, p);
            squares += d * d;
            sums.max_error = sums.max_error.max(d.abs());
        }
        let area = m.faces[f].area;
        sums = sums.add(Sums {
            weighted_squares: area / n as f64 * squares,
            area,
            faces: 1,
            points: n,
            max_error: 0.0,
        });
    }
    sums
}

fn element_area(i: &ReceiverInterpolant, e: usize) -> f64 {
    let [a, b, c] = i.corners(e);
    0.5 * (b - a).perp_dot(c - a).abs()
}

/// A uniform point of a face: an element drawn by area, then a uniform
/// point of its triangle.
fn sample_face(
    i: &ReceiverInterpolant,
    elements: &[usize],
    areas: &[f64],
    total: f64,
    rng: &mut Pcg64,
) -> (usize, DVec2) {
    let mut pick = rng.random::<f64>() * total;
    let mut k = 0;
    while k + 1 < elements.len() && pick >= areas[k] {
        pick -= areas[k];
        k += 1;
    }
    let [a, b, c] = i.corners(elements[k]);
    let (mut s, mut t) = (rng.random::<f64>(), rng.random::<f64>());
    if s + t > 1.0 {
        (s, t) = (1.0 - s, 1.0 - t);
    }
    (elements[k], a + (b - a) * s + (c - a) * t)
}

/// `eps_is` of Eq. 8: the root mean square difference of the 8-bit sRGB
/// values (every channel of every pixel) of two renders of one view, both
/// encoded with the same `exposure`. `None` if their sizes differ.
///
/// ```
/// use penumbra::{evaluation, render::RenderedImage};
/// let a = RenderedImage { width: 1, height: 1, radiance: vec![[0.5; 3]], auto_exposure: 1.0 };
/// assert_eq!(evaluation::image_space(&a, &a, 1.0), Some(0.0));
/// ```
pub fn image_space(
    reference: &RenderedImage,
    approximate: &RenderedImage,
    exposure: f64,
) -> Option<f64> {
    let (a, b) = (reference.to_srgb8(exposure), approximate.to_srgb8(exposure));
    if a.dimensions() != b.dimensions() {
        return None;
    }
    let (sum, n) = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .fold((0.0, 0usize), |(s, n), (&x, &y)| {
            let d = x as f64 - y as f64;
            (s + d * d, n + 1)
        });
    Some(if n == 0 { 0.0 } else { (sum / n as f64).sqrt() })
}

/// The absolute difference of two renders' 8-bit values, times `gain` (the
/// paper's Fig. 18a uses 20), as an 8-bit RGB image. `None` if their sizes differ.
pub fn difference_image(
    reference: &RenderedImage,
    approximate: &RenderedImage,
    exposure: f64,
    gain: f64,
) -> Option<image::RgbImage> {
    let (a, b) = (reference.to_srgb8(exposure), approximate.to_srgb8(exposure));
    if a.dimensions() != b.dimensions() {
        return None;
    }
    let mut out = image::RgbImage::new(a.width(), a.height());
    for ((o, p), q) in out.pixels_mut().zip(a.pixels()).zip(b.pixels()) {
        for c in 0..3 {
            let d = (p[c] as f64 - q[c] as f64).abs() * gain;
            o[c] = d.min(255.0) as u8;
        }
    }
    Some(out)
}

/// The image-space evaluation of one view (Eq. 8).
#[derive(Clone, Debug)]
pub struct ViewEvaluation {
    /// The view's name.
    pub view: String,
    /// `eps_is` of Eq. 8.
    pub eps_is: f64,
    /// The exposure both images are encoded with: the reference's automatic one.
    pub exposure: f64,
    /// The reference, exact through the mesh's backprojections (the same
    /// values as from-point ones, `verify` checks that).
    pub reference: RenderedImage,
    /// Through the interpolant.
    pub approximate: RenderedImage,
}

/// The scene's views as cameras of one image size, rendered one ray per
/// pixel (the paper's ray-cast images), for comparing methods view by view.
pub struct ViewRenders<'a> {
    scene: &'a Scene,
    cameras: Vec<Camera>,
}

impl<'a> ViewRenders<'a> {
    /// Cameras for every view of `scene` at `width` by `height` pixels;
    /// fails if a view is not a valid camera.
    pub fn new(scene: &'a Scene, (width, height): (u32, u32)) -> Result<Self, CameraError> {
        let cameras = (scene.views().iter())
            .map(|v| Camera::from_view(v, width, height))
            .collect::<Result<_, _>>()?;
        Ok(ViewRenders { scene, cameras })
    }

    /// Every view rendered with `method`, in view order.
    pub fn render(&self, method: Method) -> Vec<RenderedImage> {
        (self.cameras.iter())
            .map(|c| render::render(self.scene, c, &RenderOptions::new(method), &|_| {}))
            .collect()
    }
}

/// `eps_is` of Eq. 8 view by view: each image against its reference, both
/// encoded with that view's exposure.
pub fn image_space_views(
    references: &[RenderedImage],
    images: &[RenderedImage],
    exposures: &[f64],
) -> Vec<f64> {
    (references.iter().zip(images).zip(exposures))
        .map(|((r, a), &x)| image_space(r, a, x).expect("one camera, one size"))
        .collect()
}

/// Render `view` exactly and through the interpolant, `width` by `height`
/// pixels, one ray per pixel (the paper's ray-cast images), and compare
/// them with Eq. 8.
pub fn image_space_view(
    scene: &Scene,
    mesh: &SceneMesh,
    interpolant: &Interpolant,
    view: &View,
    (width, height): (u32, u32),
) -> Result<ViewEvaluation, CameraError> {
    let camera = Camera::from_view(view, width, height)?;
    let draw = |method| render::render(scene, &camera, &RenderOptions::new(method), &|_| {});
    let reference = draw(Method::Mesh(mesh));
    let approximate = draw(Method::Interpolant(mesh, interpolant));
    let exposure = reference.auto_exposure;
    let eps_is = image_space(&reference, &approximate, exposure).expect("one camera, one size");
    Ok(ViewEvaluation {
        view: view.name.clone(),
        eps_is,
        exposure,
        reference,
        approximate,
    })
}

/// One row of Table III: a scene (or the paper's group of runs) and its
/// errors, averaged over its runs (`eps_is` over every run's views).
#[derive(Clone, Debug, Serialize)]
pub struct ErrorRow {
    /// The row's label.
    pub label: String,
    /// Runs averaged.
    pub runs: usize,
    /// Mean elements of a run's interpolant.
    pub elements: f64,
    /// Mean `eps_os` (Eq. 7).
    pub eps_os: f64,
    /// Mean `eps_is` (Eq. 8).
    pub eps_is: f64,
    /// The paper's `eps_os` and `eps_is`, where it has the row.
    pub paper: Option<[f64; 2]>,
}

/// Table III of `rows` as `[table3.md, table3.csv]`, ours with the
/// paper's values beside them.
///
/// ```
/// use penumbra::evaluation::{table3, ErrorRow};
/// let row = ErrorRow { label: "Simple Desk".into(), runs: 9, elements: 2000.0, eps_os: 0.01, eps_is: 0.4, paper: Some([0.019, 0.461]) };
/// let [md, csv] = table3(&[row]);
/// assert!(md.contains("| Simple Desk | 9 |") && csv.lines().count() == 2);
/// ```
pub fn table3(rows: &[ErrorRow]) -> [String; 2] {
    use table::{Column, Format};
    let t = table::Table {
        title: "Table III: error of the interpolant on the discontinuity mesh".into(),
        caption: "Ours, with the paper's value in parentheses. `eps_os`: area-weighted \
                  object-space error (Eq. 7, W/m^2); `eps_is`: image-space error (Eq. 8, \
                  8-bit pixel values), averaged over the runs and their views."
            .into(),
        columns: vec![
            Column::ours("runs", Format::Count),
            Column::ours("elements", Format::Fixed(1)),
            Column::paper("eps_os", Format::Scientific, Format::Fixed(3)),
            Column::paper("eps_is", Format::Fixed(3), Format::Fixed(3)),
        ],
        rows: rows
            .iter()
            .map(|r| table::Row {
                label: r.label.clone(),
                values: vec![r.runs as f64, r.elements, r.eps_os, r.eps_is],
                paper: r.paper.map(|p| p.to_vec()),
            })
            .collect(),
    };
    [t.markdown(), t.csv()]
}
