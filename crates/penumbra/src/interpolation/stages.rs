//! The stages of a build (Sec. VII, Table VIII's `t_ss`, `t_tri`, `t_int`):
//! the structured sampling of a receiver (Sec. IV), its domain with the
//! sampling's lines, adaptively subdivided and triangulated (Secs. IV-A,
//! V-A), then the elements on it; over all receivers in parallel, timed.

use rayon::prelude::*;
use serde::Serialize;

use super::domain::Domain;
use super::{grid, singular, structured, subdivision, triangulation, Degree, Options, Triangle};
use crate::geometry::tolerance::SUBDIVISION_MIN_SIDE;
use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::scene::Scene;

/// The structured sampling of `mesh`'s receiver if `options` ask for it
/// and light reaches the receiver.
pub(super) fn structured_sampling(
    scene: &Scene,
    mesh: &ReceiverMesh,
    options: &Options,
) -> Option<structured::StructuredSampling> {
    if !options.structured {
        return None;
    }
    structured::refined_structured_sampling(scene, &mesh.receiver, options.structured_tol)
}

/// The domain of `mesh`, every face's triangles and the grid's cells
/// entirely in light: the map with the lines of `sampling` in its light
/// faces (Sec. IV), then (if asked) adaptively subdivided, the faces that got
/// nodes triangulated again after each pass (Sec. IV-A).
pub(super) fn build_domain(
    scene: &Scene,
    mesh: &ReceiverMesh,
    sampling: Option<&structured::StructuredSampling>,
    options: &Options,
) -> (Domain, Vec<Vec<Triangle>>, Vec<grid::GridCell>) {
    let (domain, triangles, grid) = subdivided_domain(scene, mesh, sampling, options);
    let cells = grid.map_or_else(Vec::new, |g| grid::cells(mesh, &domain, &g, &triangles));
    (domain, triangles, cells)
}

/// [`build_domain`] before its cells: the domain, every face's triangles and
/// the grid of structured sampling (if any).
pub(super) fn subdivided_domain(
    scene: &Scene,
    mesh: &ReceiverMesh,
    sampling: Option<&structured::StructuredSampling>,
    options: &Options,
) -> (Domain, Vec<Vec<Triangle>>, Option<grid::Grid>) {
    let mut domain = Domain::of(mesh);
    let snap = SUBDIVISION_MIN_SIDE * scene.tolerance().diameter;
    let grid = sampling.map(|s| grid::insert(mesh, &mut domain, s, snap));
    let mut triangles: Vec<Vec<Triangle>> = (0..mesh.faces.len())
        .map(|f| triangulation::triangulate_face(mesh, &domain, f).0)
        .collect();
    if options.singular && options.degree == Degree::Quadratic {
        separate_multi_valued(scene, mesh, &mut domain, &mut triangles);
    }
    if let Some(s) = options.subdivision {
        for _ in 0..s.max_passes {
            let dirty = subdivision::split_pass(scene, mesh, &mut domain, &triangles, s.eps);
            if dirty.is_empty() {
                break;
            }
            for f in dirty {
                triangles[f] = triangulation::triangulate_face(mesh, &domain, f).0;
            }
        }
    }
    (domain, triangles, grid)
}

/// Split the sides joining two multi-valued vertices
/// ([`singular::multi_valued_vertices`]), such as a contact edge between two
/// corners of a box, until no triangle has two such corners (a singular
/// element handles one; a few passes), and triangulate the faces again.
/// Only where singular elements are built (quadratic elements).
fn separate_multi_valued(
    scene: &Scene,
    mesh: &ReceiverMesh,
    domain: &mut Domain,
    triangles: &mut [Vec<Triangle>],
) {
    let mut multi_valued = vec![false; mesh.nodes.len()];
    for v in singular::multi_valued_vertices(scene, mesh) {
        multi_valued[v as usize] = true;
    }
    let is = |n: u32| multi_valued.get(n as usize).copied().unwrap_or(false);
    for _ in 0..4 {
        let dirty =
            subdivision::split_sides(mesh, domain, triangles, |_, [a, b], _| is(a) && is(b));
        if dirty.is_empty() {
            break;
        }
        for f in dirty {
            triangles[f] = triangulation::triangulate_face(mesh, domain, f).0;
        }
    }
}

/// Wall-clock seconds of the stages of [`build`](super::build) (Table VIII's columns).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Timings {
    /// Structured sampling of every receiver (`t_ss`).
    pub structured_sampling: f64,
    /// Domains: the lines of structured sampling, adaptive subdivision and
    /// constrained Delaunay triangulation (`t_tri`).
    pub triangulation: f64,
    /// Elements: exact node values and the point-location index (`t_int`).
    pub interpolants: f64,
}

/// The three stages of building every receiver's interpolant, each over
/// all receivers in parallel and timed (`t_ss`, `t_tri`, `t_int` of
/// [`Timings`]): structured sampling, the domain (`domain_of`), the
/// elements on it (`elements_of`).
pub(super) fn staged<D: Send, R: Send>(
    scene: &Scene,
    mesh: &SceneMesh,
    options: &Options,
    domain_of: impl Fn(&ReceiverMesh, Option<&structured::StructuredSampling>) -> D + Sync,
    elements_of: impl Fn(&ReceiverMesh, D, Option<structured::StructuredSampling>) -> R + Sync,
) -> (Vec<R>, Timings) {
    let start = std::time::Instant::now();
    let samplings: Vec<Option<structured::StructuredSampling>> = mesh
        .receivers
        .par_iter()
        .map(|m| structured_sampling(scene, m, options))
        .collect();
    let structured_sampling = start.elapsed().as_secs_f64();
    let start = std::time::Instant::now();
    let domains: Vec<D> = mesh
        .receivers
        .par_iter()
        .zip(&samplings)
        .map(|(m, s)| domain_of(m, s.as_ref()))
        .collect();
    let triangulation = start.elapsed().as_secs_f64();
    let start = std::time::Instant::now();
    let out = mesh
        .receivers
        .par_iter()
        .zip(domains)
        .zip(samplings)
        .map(|((m, domain), sampling)| elements_of(m, domain, sampling))
        .collect();
    let timings = Timings {
        structured_sampling,
        triangulation,
        interpolants: start.elapsed().as_secs_f64(),
    };
    (out, timings)
}
