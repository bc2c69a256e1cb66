//! Degree selection (paper Sec. VI-A; `docs/ARCHITECTURE.md`,
//! *Interpolants*): every side of the interpolant's triangles, along mesh
//! edges and inside faces, is classified constant, linear or quadratic, and
//! each triangle gets the linear, quadratic or mixed basis its sides call for
//! (Sec. VI-B, Fig. 16).
//!
//! A side is classified from the exact irradiance of a triangle's own face
//! at its two ends (value and derivative along the side; one-sided limits on
//! the face's boundary, so a D0 edge is judged from each side separately):
//!
//! * irradiance along it is not monotonic by the endpoint test of Sec. III-B
//!   (derivatives of opposite signs): **quadratic**;
//! * else end values equal (to [`RELATIVE_EQUAL`]): **constant**;
//! * else end values closer than `linear_tol`: **linear**;
//! * else **quadratic**.
//!
//! The monotonicity test comes first, as in the paper: a bump with equal ends
//! (a side symmetric about a maximum) is no constant.
//!
//! A side shared by two triangles gets one class, the higher of the two
//! faces' (quadratic if either says quadratic), so both elements see the same
//! degree there and the interpolant stays C0: along a linear side both are
//! the line through the shared end values, along a quadratic one the
//! quadratic through the shared midpoint value. Constant and linear sides
//! both use the linear side of the mixed basis (a constant side is a linear
//! one with equal ends); they are told apart only in the statistics.
//!
//! Some sides are quadratic whatever their irradiance, because elements
//! that are quadratic by construction use their midpoints: every side of the
//! two triangles of a bi-quadratic cell of the structured sampling (Sec.
//! IV), and every side of the triangles having a singular vertex as a corner
//! (Sec. VI-C: the degenerate tensor products of the fan, and the umbra and
//! light triangles there, whose value at the vertex is replaced by their own
//! face's).

use glam::DVec2;
use rayon::prelude::*;
use rustc_hash::{FxHashMap, FxHashSet};
use serde::Serialize;

use super::grid::GridCell;
use super::triangulation::Triangle;
use super::Degree;
use crate::geometry::real::Dual3;
use crate::geometry::tolerance::RELATIVE_EQUAL;
use crate::mesh::ReceiverMesh;
use crate::scene::Scene;
use crate::study;

/// The parameters of degree selection (Sec. VI-A).
///
/// `linear_tol` is absolute irradiance (W/m^2), like the end difference it
/// is compared with; the paper's tolerances (0.001 and 0.008 in Tables VI
/// and VII) are on normalised irradiance, so callers scale them, e.g. by the
/// scene's maximum unoccluded irradiance
/// ([`super::structured::StructuredSampling::max_value`]).
///
/// ```
/// use penumbra::interpolation::{DegreeSelection, Options};
/// let max_irradiance = 2.5; // W/m^2, the scene's
/// let o = Options {
///     degree_selection: Some(DegreeSelection { linear_tol: 0.008 * max_irradiance }),
///     ..Options::default()
/// };
/// assert!(o.degree_selection.is_some());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DegreeSelection {
    /// Largest difference of irradiance between the ends of a monotonic
    /// side for it to be linear (W/m^2; strictly less than).
    pub linear_tol: f64,
}

/// The class of a side of the interpolant's triangles (Sec. VI-A), ordered
/// constant < linear < quadratic: a shared side takes the higher of its two
/// triangles' classes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SideClass {
    /// End values equal, irradiance monotonic along it: the linear side of
    /// the basis, with equal ends.
    Constant,
    /// Monotonic, end values closer than `linear_tol`: the line through its
    /// end values.
    Linear,
    /// The quadratic through its end and midpoint values.
    Quadratic,
}

impl SideClass {
    /// Whether the side uses its midpoint (the quadratic side of the basis).
    pub fn is_quadratic(self) -> bool {
        self == SideClass::Quadratic
    }

    /// The degree of the side: linear for constant and linear sides.
    ///
    /// ```
    /// use penumbra::interpolation::{degree::SideClass, Degree};
    /// assert_eq!(SideClass::Constant.degree(), Degree::Linear);
    /// ```
    pub fn degree(self) -> Degree {
        if self.is_quadratic() {
            Degree::Quadratic
        } else {
            Degree::Linear
        }
    }
}

/// The class of a side from irradiance at its ends: `values` and the
/// `derivatives` along it (any one direction for both ends), the rules of
/// the module doc. A non-finite input (a limit that does not exist) makes
/// it quadratic, the class that assumes least.
///
/// ```
/// use penumbra::interpolation::degree::{classify, SideClass};
/// // A ramp: monotonic, small difference.
/// assert_eq!(classify([1.0, 1.001], [0.5, 0.5], 0.01), SideClass::Linear);
/// // The same ramp steeper than the tolerance.
/// assert_eq!(classify([1.0, 1.1], [0.5, 0.5], 0.01), SideClass::Quadratic);
/// // A bump through a maximum, however small.
/// assert_eq!(classify([1.0, 1.0], [0.5, -0.5], 0.01), SideClass::Quadratic);
/// // Inside umbra.
/// assert_eq!(classify([0.0, 0.0], [0.0, 0.0], 0.01), SideClass::Constant);
/// ```
pub fn classify(values: [f64; 2], derivatives: [f64; 2], linear_tol: f64) -> SideClass {
    if !values.iter().chain(&derivatives).all(|x| x.is_finite()) {
        return SideClass::Quadratic;
    }
    if !study::endpoints_monotonic(derivatives[0], derivatives[1]) {
        return SideClass::Quadratic;
    }
    let difference = (values[0] - values[1]).abs();
    if difference <= RELATIVE_EQUAL * values[0].abs().max(values[1].abs()) {
        SideClass::Constant
    } else if difference < linear_tol {
        SideClass::Linear
    } else {
        SideClass::Quadratic
    }
}

/// The class of the segment `a -> b` (receiver frame) of face `f`, from the
/// face's exact irradiance (its backprojection) at the two ends.
///
/// ```
/// use penumbra::interpolation::degree::{classify_segment, SideClass};
/// use penumbra::{backprojection::FaceClass, mesh, scene::builtin};
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let m = mesh::mesh_receiver(&scene, 0);
/// // Any side of an umbra face is constant (0 at both ends).
/// let f = m.faces.iter().position(|f| f.class == FaceClass::Umbra).unwrap();
/// let ring = m.ring(&m.faces[f].outer);
/// assert_eq!(classify_segment(&scene, &m, f, ring[0], ring[1], 1e-3), SideClass::Constant);
/// ```
pub fn classify_segment(
    scene: &Scene,
    mesh: &ReceiverMesh,
    f: usize,
    a: DVec2,
    b: DVec2,
    linear_tol: f64,
) -> SideClass {
    let ea: Dual3 = mesh.face_irradiance(scene, f, a);
    let eb: Dual3 = mesh.face_irradiance(scene, f, b);
    classify_ends(mesh, ea, eb, b - a, linear_tol)
}

fn classify_ends(mesh: &ReceiverMesh, ea: Dual3, eb: Dual3, d: DVec2, tol: f64) -> SideClass {
    let derivatives = [
        study::derivative_along(mesh, ea, d),
        study::derivative_along(mesh, eb, d),
    ];
    classify([ea.v, eb.v], derivatives, tol)
}

/// A side of an interpolant's triangles and its class.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct ClassifiedSide {
    /// Its end nodes (domain node ids), sorted.
    pub nodes: [u32; 2],
    /// Its class.
    pub class: SideClass,
}

/// The counts of Tables VI and VII over distinct sides (a side shared by
/// two triangles counts once), and the exact values the elements use.
///
/// ```
/// use penumbra::interpolation::degree::DegreeStats;
/// let s = DegreeStats { n_eq: 30, n_el: 70, n_constant: 20, node_values: 150 };
/// assert_eq!(s.percent_linear(), 70.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct DegreeStats {
    /// Quadratic sides (`n_eq`).
    pub n_eq: usize,
    /// Linear sides (`n_el`), constant ones included.
    pub n_el: usize,
    /// Of the linear sides, the constant ones.
    pub n_constant: usize,
    /// Exact irradiance values stored for the elements: one per node (per
    /// side of a D0 edge through it), per quadratic side's midpoint (per
    /// side of a D0 edge), per cell centre and per singular element's
    /// centre. Linear sides need no midpoint value, so selection lowers it.
    pub node_values: usize,
}

impl DegreeStats {
    /// `%Lin.`: linear sides (constant ones included) among all.
    pub fn percent_linear(&self) -> f64 {
        let total = self.n_eq + self.n_el;
        if total == 0 {
            0.0
        } else {
            100.0 * self.n_el as f64 / total as f64
        }
    }

    /// The counts of `sides` (and `node_values`, given).
    pub fn of(sides: &[ClassifiedSide], node_values: usize) -> DegreeStats {
        let count = |c: SideClass| sides.iter().filter(|s| s.class == c).count();
        DegreeStats {
            n_eq: count(SideClass::Quadratic),
            n_el: count(SideClass::Linear) + count(SideClass::Constant),
            n_constant: count(SideClass::Constant),
            node_values,
        }
    }
}

/// The counts of two sets of receivers together.
impl std::ops::Add for DegreeStats {
    type Output = DegreeStats;
    fn add(self, o: DegreeStats) -> DegreeStats {
        DegreeStats {
            n_eq: self.n_eq + o.n_eq,
            n_el: self.n_el + o.n_el,
            n_constant: self.n_constant + o.n_constant,
            node_values: self.node_values + o.node_values,
        }
    }
}

/// The counts of several sets of receivers together (a scene's).
impl std::iter::Sum for DegreeStats {
    fn sum<I: Iterator<Item = DegreeStats>>(iter: I) -> DegreeStats {
        iter.fold(DegreeStats::default(), |a, b| a + b)
    }
}

/// The sorted key of the side `a`-`b`.
pub(super) fn key(a: u32, b: u32) -> [u32; 2] {
    [a.min(b), a.max(b)]
}

/// The sides (01, 12, 20) of triangle `t`, as sorted keys.
pub(super) fn sides_of(t: &Triangle) -> [[u32; 2]; 3] {
    let [a, b, c] = t.nodes;
    [key(a, b), key(b, c), key(c, a)]
}

/// The sides that must be quadratic whatever irradiance does along them:
/// every side of a cell's two triangles, and every side of a triangle with
/// a corner at one of `singular_vertices` (where singular elements will be
/// built).
pub(super) fn forced_quadratic(
    mesh: &ReceiverMesh,
    triangles: &[Vec<Triangle>],
    cells: &[GridCell],
    singular_vertices: &[u32],
) -> FxHashSet<[u32; 2]> {
    let mut forced = FxHashSet::default();
    for c in cells {
        for &t in &c.triangles {
            forced.extend(sides_of(&triangles[c.face as usize][t]));
        }
    }
    if !singular_vertices.is_empty() && mesh.receiver.source.is_some() {
        let vertices: FxHashSet<u32> = singular_vertices.iter().copied().collect();
        for t in triangles.iter().flatten() {
            if t.nodes.iter().any(|n| vertices.contains(n)) {
                forced.extend(sides_of(t));
            }
        }
    }
    forced
}

/// The class of every side of `triangles` (face by face, over `nodes`):
/// `forced` ones quadratic, the others from each of their triangles' faces,
/// the higher class where two triangles share a side. Faces in parallel;
/// each face's exact irradiance (value and gradient) is evaluated once per
/// node, and serves every side through it.
pub(super) fn select(
    scene: &Scene,
    mesh: &ReceiverMesh,
    nodes: &[DVec2],
    triangles: &[Vec<Triangle>],
    forced: &FxHashSet<[u32; 2]>,
    selection: DegreeSelection,
) -> FxHashMap<[u32; 2], SideClass> {
    let per_face: Vec<Vec<([u32; 2], SideClass)>> = triangles
        .par_iter()
        .enumerate()
        .map(|(f, ts)| {
            let mut at: FxHashMap<u32, Dual3> = FxHashMap::default();
            let mut at_node = |n: u32| {
                *at.entry(n)
                    .or_insert_with(|| mesh.face_irradiance(scene, f, nodes[n as usize]))
            };
            let mut out = Vec::with_capacity(3 * ts.len());
            for t in ts {
                for k in 0..3 {
                    let (a, b) = (t.nodes[k], t.nodes[(k + 1) % 3]);
                    let side = key(a, b);
                    if forced.contains(&side) {
                        continue;
                    }
                    let (ea, eb) = (at_node(a), at_node(b));
                    let d = nodes[b as usize] - nodes[a as usize];
                    out.push((side, classify_ends(mesh, ea, eb, d, selection.linear_tol)));
                }
            }
            out
        })
        .collect();
    let mut classes: FxHashMap<[u32; 2], SideClass> =
        forced.iter().map(|&s| (s, SideClass::Quadratic)).collect();
    for (side, class) in per_face.into_iter().flatten() {
        let c = classes.entry(side).or_insert(class);
        *c = (*c).max(class);
    }
    classes
}

/// The class of every side of `triangles` from a degree per side: linear or
/// quadratic, never constant.
pub(super) fn given(
    triangles: &[Vec<Triangle>],
    degree: &dyn Fn([u32; 2]) -> Degree,
) -> FxHashMap<[u32; 2], SideClass> {
    let class = |d: Degree| match d {
        Degree::Linear => SideClass::Linear,
        Degree::Quadratic => SideClass::Quadratic,
    };
    triangles
        .iter()
        .flatten()
        .flat_map(sides_of)
        .map(|s| (s, class(degree(s))))
        .collect()
}

/// The sides of `classes`, sorted by their nodes.
pub(super) fn sorted(classes: FxHashMap<[u32; 2], SideClass>) -> Vec<ClassifiedSide> {
    let mut sides: Vec<ClassifiedSide> = classes
        .into_iter()
        .map(|(nodes, class)| ClassifiedSide { nodes, class })
        .collect();
    sides.sort_unstable_by_key(|s| s.nodes);
    sides
}
