//! Numerical evaluation of an interpolant against the exact irradiance
//! (paper Sec. VII).
//!
//! * [`object_space`]: the area-weighted object-space error `eps_os` of
//!   Eq. 7, from sample points in every face in light or penumbra;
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
use crate::scene::Scene;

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

fn receiver_sums(scene: &Scene, m: &ReceiverMesh, i: &ReceiverInterpolant, n: usize) -> Sums {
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
            let d = i.element_value(e, p) - m.face_irradiance::<f64>(scene, f, p);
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
