//! The interpolant of one receiver (Secs. V-A, VI-B): its elements on the
//! triangles of its domain, built from the mesh and the options, and
//! evaluated anywhere on the receiver through point location.

use glam::DVec2;
use rustc_hash::FxHashMap;

use super::domain::Domain;
use super::locate::TriangleLocator;
use super::node_values::NodeValues;
use super::singular::{self, Apex};
use super::stages::{build_domain, structured_sampling};
use super::{basis, degree, grid, structured};
use super::{
    CellElement, ClassifiedSide, Degree, DegreeStats, Element, Options, SideClass, Triangle,
};
use crate::mesh::ReceiverMesh;
use crate::scene::Scene;
use crate::topology::PolygonId;

/// The interpolant of one receiver: its elements over the receiver's plane.
#[derive(Clone, Debug)]
pub struct ReceiverInterpolant {
    /// The receiver polygon.
    pub polygon: PolygonId,
    /// The domain: the mesh's planar map with the nodes and constraints
    /// the interpolant added; its nodes are the elements' corners.
    pub domain: Domain,
    /// The elements, face by face.
    pub elements: Vec<Element>,
    /// The bi-quadratic cells, each over two of the elements.
    pub cells: Vec<CellElement>,
    /// The degenerate tensor-product elements at singular vertices (Sec.
    /// VI-C), each over one of the elements.
    pub singular: Vec<singular::SingularElement>,
    /// The receiver's structured sampling, if it was asked for and light
    /// reaches the receiver (Sec. IV).
    pub sampling: Option<structured::StructuredSampling>,
    /// Every side of the elements' triangles once, sorted by its nodes, with
    /// its class: from degree selection (Sec. VI-A) if it was asked for,
    /// else the degree of every side (linear or quadratic, never constant).
    /// An element's side is quadratic iff its class is (Fig. 15 draws the
    /// linear ones red, the quadratic ones green).
    pub sides: Vec<ClassifiedSide>,
    /// Exact values stored for the elements ([`DegreeStats::node_values`]).
    node_values: usize,
    locator: TriangleLocator,
}

/// Where the degree of each side of an interpolant comes from.
#[derive(Clone, Copy)]
pub(super) enum SideDegrees<'a> {
    /// The options: `degree` on every side, or degree selection.
    Options,
    /// The caller's, per side (no cells, no singular elements).
    Given(&'a (dyn Fn([u32; 2]) -> Degree + Sync)),
}

impl ReceiverInterpolant {
    /// As [`ReceiverInterpolant::with_options`], with the degree of every
    /// side given by `side_degree` (of the side's sorted domain node ids)
    /// instead of `options.degree` (Sec. VI-A: the degree selection decides
    /// it per edge): each triangle gets the linear, quadratic or mixed basis
    /// its sides call for (Fig. 16), C0 because both triangles at a side see
    /// its one degree. Bi-quadratic cells and singular-vertex elements,
    /// whose sides are quadratic, are not made; `options.degree_selection`
    /// is not used (the degrees are the caller's), nor is
    /// `options.max_error`. For the degrees of Sec. VI-A, with cells and
    /// singular elements, set [`Options::degree_selection`] instead.
    ///
    /// ```
    /// use penumbra::interpolation::{Degree, Options, ReceiverInterpolant};
    /// use penumbra::{mesh, scene::builtin};
    /// let scene = builtin::load("simple-desk", 0).unwrap();
    /// let m = mesh::mesh_receiver(&scene, 0);
    /// let odd = |s: [u32; 2]| if (s[0] + s[1]) % 2 == 1 { Degree::Linear } else { Degree::Quadratic };
    /// let i = ReceiverInterpolant::with_side_degrees(&scene, &m, &Options::default(), &odd);
    /// assert!(i.elements.iter().any(|e| e.quadratic_sides.contains(&false)));
    /// ```
    pub fn with_side_degrees(
        scene: &Scene,
        mesh: &ReceiverMesh,
        options: &Options,
        side_degree: &(dyn Fn([u32; 2]) -> Degree + Sync),
    ) -> ReceiverInterpolant {
        let sampling = structured_sampling(scene, mesh, options);
        let (domain, triangles, _) = build_domain(scene, mesh, sampling.as_ref(), options);
        let parts = (domain, triangles, Vec::new());
        let given = SideDegrees::Given(side_degree);
        ReceiverInterpolant::from_domain(scene, mesh, parts, sampling, options, given, Apex::Eq5)
    }

    /// The elements on a domain's triangles, face by face, each side's
    /// degree from `side_degrees`: a triangle's element has the basis its
    /// sides' classes call for (Sec. VI-B); the singular elements' values at
    /// their vertex as `apex` says (Sec. VI-C).
    pub(super) fn from_domain(
        scene: &Scene,
        mesh: &ReceiverMesh,
        (domain, triangles, grid_cells): (Domain, Vec<Vec<Triangle>>, Vec<grid::GridCell>),
        sampling: Option<structured::StructuredSampling>,
        options: &Options,
        side_degrees: SideDegrees,
        apex: Apex,
    ) -> ReceiverInterpolant {
        // `options.degree` when no side is selected or given.
        let uniform = options.degree;
        let build_singular = options.singular
            && uniform == Degree::Quadratic
            && matches!(side_degrees, SideDegrees::Options);
        let vertices = if build_singular {
            singular::vertices(scene, mesh, apex)
        } else {
            Vec::new()
        };
        let classes = match (side_degrees, options.degree_selection) {
            (SideDegrees::Given(d), _) => degree::given(&triangles, d),
            (SideDegrees::Options, Some(selection)) if uniform == Degree::Quadratic => {
                // Cells and singular elements read their sides' midpoints,
                // so their neighbours must too (C0).
                let forced = degree::forced_quadratic(mesh, &triangles, &grid_cells, &vertices);
                degree::select(scene, mesh, &domain.nodes, &triangles, &forced, selection)
            }
            (SideDegrees::Options, _) => degree::given(&triangles, &|_| uniform),
        };
        let sides_of =
            |t: &Triangle| degree::sides_of(t).map(|s| classes[&s] == SideClass::Quadratic);
        let mut values = NodeValues::new(scene, mesh, &domain);
        let mut cell_of: FxHashMap<(u32, usize), u32> = FxHashMap::default();
        let mut cells: Vec<CellElement> = grid_cells
            .into_iter()
            .enumerate()
            .map(|(c, g)| {
                for t in g.triangles {
                    cell_of.insert((g.face, t), c as u32);
                }
                values.cell(g)
            })
            .collect();
        let mut elements: Vec<Element> = triangles
            .into_iter()
            .enumerate()
            .flat_map(|(f, ts)| ts.into_iter().enumerate().map(move |(k, t)| (f, k, t)))
            .map(|(f, k, triangle)| Element {
                cell: cell_of.get(&(f as u32, k)).copied(),
                ..values.element(triangle, sides_of(&triangle))
            })
            .collect();
        let (singular, limits) = if build_singular {
            singular::build(&mut values, &mut elements, &mut cells, apex, &vertices)
        } else {
            (Vec::new(), 0)
        };
        // The cells' and singular elements' centres (and limits at singular
        // vertices) are evaluated on their own, every other value once in
        // `values`.
        let node_values = values.count() + cells.len() + singular.len() + limits;
        let corners: Vec<[u32; 3]> = elements.iter().map(|e| e.triangle.nodes).collect();
        ReceiverInterpolant {
            polygon: mesh.receiver.polygon,
            locator: TriangleLocator::new(&domain.nodes, &corners),
            domain,
            elements,
            cells,
            singular,
            sampling,
            sides: degree::sorted(classes),
            node_values,
        }
    }

    /// The class of the side `a`-`b` (domain node ids, either order), if it
    /// is a side of the elements' triangles.
    ///
    /// ```
    /// use penumbra::interpolation::{DegreeSelection, Options, ReceiverInterpolant, SideClass};
    /// use penumbra::{mesh, scene::builtin};
    /// let scene = builtin::load("simple-desk", 0).unwrap();
    /// let m = mesh::mesh_receiver(&scene, 0);
    /// let options = Options { degree_selection: Some(DegreeSelection { linear_tol: 1e-3 }), ..Options::default() };
    /// let i = ReceiverInterpolant::with_options(&scene, &m, &options);
    /// let e = &i.elements[0];
    /// let [a, b, _] = e.triangle.nodes;
    /// let class = i.side_class(a, b).unwrap();
    /// assert_eq!(e.quadratic_sides[0], class == SideClass::Quadratic);
    /// ```
    pub fn side_class(&self, a: u32, b: u32) -> Option<SideClass> {
        let key = degree::key(a, b);
        self.sides
            .binary_search_by_key(&key, |s| s.nodes)
            .ok()
            .map(|k| self.sides[k].class)
    }

    /// The counts of Tables VI and VII over the receiver's sides: `n_eq`,
    /// `n_el` (constant sides included), constant sides, and the exact
    /// values the elements use.
    ///
    /// ```
    /// use penumbra::interpolation::{DegreeSelection, Options, ReceiverInterpolant};
    /// use penumbra::{mesh, scene::builtin};
    /// let scene = builtin::load("simple-desk", 0).unwrap();
    /// let m = mesh::mesh_receiver(&scene, 0);
    /// let all = ReceiverInterpolant::with_options(&scene, &m, &Options::default());
    /// let options = Options { degree_selection: Some(DegreeSelection { linear_tol: 1e-2 }), ..Options::default() };
    /// let selected = ReceiverInterpolant::with_options(&scene, &m, &options);
    /// let (a, s) = (all.degree_stats(), selected.degree_stats());
    /// assert_eq!(a.n_el, 0);
    /// assert!(s.n_el > 0 && s.node_values < a.node_values);
    /// ```
    pub fn degree_stats(&self) -> DegreeStats {
        DegreeStats::of(&self.sides, self.node_values)
    }

    /// Node positions (receiver frame), the domain's.
    pub fn nodes(&self) -> &[DVec2] {
        &self.domain.nodes
    }

    /// The corners of element `e`.
    pub fn corners(&self, e: usize) -> [DVec2; 3] {
        self.elements[e]
            .triangle
            .nodes
            .map(|n| self.domain.nodes[n as usize])
    }

    /// The element containing local point `p` (on a shared side, either).
    pub fn element_at(&self, p: DVec2) -> Option<usize> {
        self.locator.locate(p).map(|e| e as usize)
    }

    /// Element `e`'s value at local point `p` (extended beyond it if outside).
    pub fn element_value(&self, e: usize, p: DVec2) -> f64 {
        self.element_value_at(e, basis::barycentric(self.corners(e), p))
    }

    /// Element `e`'s value at barycentric coordinates `l` of its corners.
    pub fn element_value_at(&self, e: usize, l: [f64; 3]) -> f64 {
        let el = &self.elements[e];
        if let Some(c) = el.cell {
            let [a, b, c3] = self.corners(e);
            let cell = &self.cells[c as usize];
            return cell
                .cell
                .value(&cell.values, a * l[0] + b * l[1] + c3 * l[2]);
        }
        if let Some(s) = el.singular {
            return self.singular[s as usize].value_at(l);
        }
        match el.quadratic_sides {
            [false, false, false] => dot(&basis::linear(l), &el.values[..3]),
            [true, true, true] => dot(&basis::quadratic(l), &el.values),
            sides => basis::mixed_value(l, sides, &el.values),
        }
    }

    /// The interpolated irradiance at local point `p`, `None` off the receiver.
    pub fn value(&self, p: DVec2) -> Option<f64> {
        self.locator
            .locate_barycentric(p)
            .map(|(e, l)| self.element_value_at(e as usize, l))
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
