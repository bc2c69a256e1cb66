//! Interpolants: a compact, continuous irradiance on the exact mesh (paper
//! Secs. V-A and VI-B; `docs/ARCHITECTURE.md`, *Interpolants*).
//!
//! * [`triangulation`]: every face of a receiver's planar map triangulated on
//!   its own (constrained Delaunay), conforming across faces;
//! * [`basis`]: linear and quadratic Lagrange bases on a triangle;
//! * [`degree`]: the degree selection of Sec. VI-A, a class per side;
//! * [`ReceiverInterpolant`]: an element per triangle, its node values the
//!   exact irradiance from a face's backprojection, evaluated anywhere on the
//!   receiver.
//!
//! Inside, in data-flow order: the options (`options`: [`Options`]); the
//! stages of a build (`stages`: structured sampling, the domain, then the
//! elements, timed as [`Timings`]); the node values (`node_values`) of the
//! elements (`element`: [`Element`], [`CellElement`]) of a receiver
//! (`receiver`); the singular elements ([`singular`]) and the bounded
//! builds ([`bounded`]).
//!
//! A node's value is computed once and shared by every element at the node,
//! except across D0 edges, where irradiance jumps and each side keeps its
//! own value. A side's values depend only on that side's nodes, so the
//! interpolant is continuous (C0) across every shared side but D0 ones.
//!
//! ```
//! use penumbra::{interpolation::{self, Degree}, mesh, scene::builtin};
//! let scene = builtin::load("simple-desk", 0).unwrap();
//! let m = mesh::mesh_receiver(&scene, 0);
//! let i = interpolation::ReceiverInterpolant::new(&scene, &m, Degree::Quadratic);
//! // At an element's corner the interpolant is the exact irradiance of its face.
//! let e = &i.elements[0];
//! let corner = i.nodes()[e.triangle.nodes[0] as usize];
//! let exact: f64 = m.face_irradiance(&scene, e.triangle.face as usize, corner);
//! assert!((i.element_value(0, corner) - exact).abs() <= 1e-12);
//! ```

pub mod basis;
pub mod bounded;
pub mod degree;
pub mod domain;
mod element;
pub mod grid;
pub mod locate;
mod node_values;
mod options;
mod receiver;
pub mod singular;
mod stages;
pub mod structured;
pub mod subdivision;
pub mod triangulation;

use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::scene::Scene;
pub use bounded::{build_bounded, BoundReport};
pub use degree::{ClassifiedSide, DegreeSelection, DegreeStats, SideClass};
pub use element::{CellElement, Element};
pub use options::{Degree, Options, STRUCTURED_TOL};
pub use receiver::ReceiverInterpolant;
use receiver::SideDegrees;
use singular::Apex;
pub use stages::Timings;
use stages::{build_domain, staged, structured_sampling};
pub use subdivision::Subdivision;
pub use triangulation::Triangle;

/// The constructors that choose the build: the bounded one of Sec. VI-D
/// when `options.max_error` is set, else the plain one. They live here,
/// above both builds, so that `receiver` and `bounded` import only downwards.
impl ReceiverInterpolant {
    /// Triangulate every face of `mesh` and give each triangle an element of
    /// `degree` with exact node values.
    pub fn new(scene: &Scene, mesh: &ReceiverMesh, degree: Degree) -> ReceiverInterpolant {
        let options = Options {
            degree,
            ..Options::default()
        };
        ReceiverInterpolant::with_options(scene, mesh, &options)
    }

    /// Build the domain of `mesh` as `options` ask (Sec. IV-A), triangulate
    /// every face of it (Sec. V-A) and give each triangle an element with
    /// exact node values (Sec. VI-B).
    pub fn with_options(
        scene: &Scene,
        mesh: &ReceiverMesh,
        options: &Options,
    ) -> ReceiverInterpolant {
        if let Some(max_error) = options.max_error {
            return bounded::receiver(scene, mesh, options, max_error).0;
        }
        let sampling = structured_sampling(scene, mesh, options);
        let (domain, triangles, cells) = build_domain(scene, mesh, sampling.as_ref(), options);
        ReceiverInterpolant::from_domain(
            scene,
            mesh,
            (domain, triangles, cells),
            sampling,
            options,
            SideDegrees::Options,
            Apex::Eq5,
        )
    }
}

/// The interpolant of every receiver of a scene.
#[derive(Clone, Debug)]
pub struct Interpolant {
    /// One per polygon, in polygon order.
    pub receivers: Vec<ReceiverInterpolant>,
}

impl Interpolant {
    /// The interpolated irradiance at a query: through its receiver's
    /// interpolant where the query looks at the meshed side of its receiver
    /// and lies on it, else (as [`SceneMesh::irradiance_value`] does) the
    /// exact from-point value.
    ///
    /// ```
    /// use penumbra::{backprojection::Query, interpolation::{self, Degree}, irradiance, mesh, scene::builtin};
    /// let scene = builtin::load("simple-desk", 0).unwrap();
    /// let m = mesh::mesh_scene(&scene);
    /// let i = interpolation::interpolate(&scene, &m, Degree::Quadratic);
    /// let q = Query::on_polygon(&scene, 0, scene.geometry(0).frame.origin);
    /// let exact = irradiance::value_at_point(&scene, &q);
    /// assert!((i.irradiance_value(&scene, &m, &q) - exact).abs() <= 1e-3 * exact.max(1e-9));
    /// ```
    pub fn irradiance_value(
        &self,
        scene: &Scene,
        mesh: &SceneMesh,
        q: &crate::backprojection::Query,
    ) -> f64 {
        mesh.lit_receiver(q)
            .and_then(|(rm, p)| self.receivers[rm.receiver.polygon as usize].value(p))
            .unwrap_or_else(|| crate::irradiance::value_at_point(scene, q))
    }

    /// The counts of Tables VI and VII over every receiver
    /// ([`ReceiverInterpolant::degree_stats`]).
    pub fn degree_stats(&self) -> DegreeStats {
        self.receivers
            .iter()
            .map(ReceiverInterpolant::degree_stats)
            .sum()
    }
}

/// Interpolate every receiver of `mesh` with elements of `degree`, receivers in parallel.
pub fn interpolate(scene: &Scene, mesh: &SceneMesh, degree: Degree) -> Interpolant {
    let options = Options {
        degree,
        ..Options::default()
    };
    interpolate_with(scene, mesh, &options)
}

/// Interpolate every receiver of `mesh` as `options` ask, receivers in parallel.
pub fn interpolate_with(scene: &Scene, mesh: &SceneMesh, options: &Options) -> Interpolant {
    build(scene, mesh, options).0
}

/// Interpolate every receiver of `mesh` as `options` ask, and time the two
/// stages: every receiver's domain (in parallel), then every receiver's
/// elements (in parallel).
///
/// With [`Options::max_error`] set, this is [`build_bounded`] without its report.
pub fn build(scene: &Scene, mesh: &SceneMesh, options: &Options) -> (Interpolant, Timings) {
    if let Some(max_error) = options.max_error {
        let (i, t, _) = build_bounded(scene, mesh, options, max_error);
        return (i, t);
    }
    let (receivers, timings) = staged(
        scene,
        mesh,
        options,
        |m, s| build_domain(scene, m, s, options),
        |m, domain, sampling| {
            ReceiverInterpolant::from_domain(
                scene,
                m,
                domain,
                sampling,
                options,
                SideDegrees::Options,
                Apex::Eq5,
            )
        },
    );
    (Interpolant { receivers }, timings)
}
