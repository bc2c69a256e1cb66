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
pub mod grid;
pub mod locate;
pub mod singular;
pub mod structured;
pub mod subdivision;
pub mod triangulation;

use glam::DVec2;
use rayon::prelude::*;
use rustc_hash::FxHashMap;
use serde::Serialize;

use crate::geometry::tolerance::SUBDIVISION_MIN_SIDE;
use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::scene::Scene;
use crate::topology::PolygonId;
pub use bounded::{build_bounded, BoundReport};
pub use degree::{ClassifiedSide, DegreeSelection, DegreeStats, SideClass};
use domain::{Domain, Place};
use locate::TriangleLocator;
pub use subdivision::Subdivision;
pub use triangulation::Triangle;

/// Polynomial degree of an element (Sec. VI-B).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Degree {
    /// Three nodes, the vertices.
    Linear,
    /// Six nodes, the vertices and the side midpoints.
    Quadratic,
}

/// How an interpolant is built.
///
/// ```
/// use penumbra::interpolation::{Degree, Options, Subdivision};
/// let o = Options { subdivision: Some(Subdivision { eps: 0.05, max_passes: 4 }), ..Options::default() };
/// assert_eq!(o.degree, Degree::Quadratic);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Degree of every element (Sec. VI-B).
    pub degree: Degree,
    /// Adaptive subdivision of the domains (Sec. IV-A), none if `None`.
    pub subdivision: Option<Subdivision>,
    /// Structured sampling of the light faces (Sec. IV): the lines through
    /// the unoccluded maximum and inflection points inserted in them, the
    /// cells entirely in light bi-quadratic.
    pub structured: bool,
    /// Refinement of the structured sampling's lines (Sec. IV, after
    /// \[11\]): until the bi-quadratic interpolant of the unoccluded
    /// irradiance is within this share of its maximum on every cell of the
    /// grid ([`structured::refined_structured_sampling`]); `None`: the
    /// lines of the maximum and inflection points only.
    pub structured_tol: Option<f64>,
    /// Degenerate tensor-product elements on the penumbra triangles at
    /// singular vertices (Sec. VI-C, [`singular`]); quadratic elements only.
    pub singular: bool,
    /// Degree selection (Sec. VI-A, [`degree`]), quadratic elements only:
    /// each side of every triangle is constant, linear or quadratic by the
    /// irradiance along it, and each triangle gets the mixed basis its sides
    /// call for (Fig. 16); the sides of cells and of triangles at singular
    /// vertices stay quadratic. None: every side of `degree`.
    pub degree_selection: Option<DegreeSelection>,
    /// A bound on the interpolant's error (W/m^2, absolute irradiance) at
    /// every point of every receiver: [`build`] and
    /// [`ReceiverInterpolant::with_options`] then build through
    /// [`bounded`], refining the elements whose sampled error against the
    /// exact irradiance exceeds it (Secs. IV-A, VI-C, VI-D). None: the
    /// interpolant the other options describe, unchecked.
    pub max_error: Option<f64>,
}

/// The default [`Options::structured_tol`]: 0.2% of the receiver's
/// unoccluded maximum, about half an 8-bit level of a render exposed for it.
pub const STRUCTURED_TOL: f64 = 0.002;

impl Default for Options {
    /// Quadratic elements on the mesh with its structured sampling, the
    /// paper's combined algorithm of Table III.
    fn default() -> Options {
        Options {
            degree: Degree::Quadratic,
            subdivision: None,
            structured: true,
            structured_tol: Some(STRUCTURED_TOL),
            singular: true,
            degree_selection: None,
            max_error: None,
        }
    }
}

/// One element: a triangle of a face, its degree and its node values.
#[derive(Clone, Copy, Debug)]
pub struct Element {
    /// The triangle (node ids of the receiver's map) and its face.
    pub triangle: Triangle,
    /// Linear or quadratic.
    pub degree: Degree,
    /// Exact irradiance at the nodes: vertices 0, 1, 2, then (quadratic) the
    /// midpoints of sides 01, 12, 20.
    pub values: [f64; 6],
    /// Which sides (01, 12, 20) are quadratic (Sec. VI-B, Fig. 16): all for a
    /// quadratic element, none for a linear one, some for a mixed one, whose
    /// midpoint value on a linear side is the mean of its ends.
    pub quadratic_sides: [bool; 3],
    /// The bi-quadratic cell the triangle is half of, if any (an index into
    /// [`ReceiverInterpolant::cells`]): its value is then the cell's.
    pub cell: Option<u32>,
    /// The singular element of the triangle, if it is at a singular vertex
    /// in penumbra (an index into [`ReceiverInterpolant::singular`]): its
    /// value is then that element's.
    pub singular: Option<u32>,
}

/// A bi-quadratic tensor-product element on a cell of the structured
/// sampling entirely in light (Sec. IV), covering two triangles.
#[derive(Clone, Copy, Debug)]
pub struct CellElement {
    /// The cell's corners and triangles.
    pub grid_cell: grid::GridCell,
    /// Its geometry.
    pub cell: basis::Cell,
    /// Exact irradiance at its nine nodes, in [`basis::CELL_NODES`] order.
    pub values: [f64; 9],
}

impl Element {
    /// The element's error estimate (Sec. VI-D): for a linear element the
    /// bound `B` of Eq. 6, the spread of its vertex values (a bound where
    /// irradiance is monotone along its sides and extreme at its vertices);
    /// for a quadratic one the larger of `B` and the differences between each
    /// side's midpoint value and its end values.
    ///
    /// ```
    /// use penumbra::interpolation::{Degree, Element, Triangle};
    /// let e = Element {
    ///     triangle: Triangle { nodes: [0, 1, 2], face: 0 },
    ///     degree: Degree::Linear,
    ///     values: [1.0, 0.5, 0.75, 0.0, 0.0, 0.0],
    ///     quadratic_sides: [false; 3],
    ///     cell: None,
    ///     singular: None,
    /// };
    /// assert_eq!(e.error_bound(), 0.5);
    /// ```
    pub fn error_bound(&self) -> f64 {
        let v = self.values;
        match self.degree {
            Degree::Linear => basis::vertex_bound([v[0], v[1], v[2]]),
            Degree::Quadratic => basis::midpoint_estimate(&v, self.quadratic_sides),
        }
    }
}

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
enum SideDegrees<'a> {
    /// The options: `degree` on every side, or degree selection.
    Options,
    /// The caller's, per side (no cells, no singular elements).
    Given(&'a (dyn Fn([u32; 2]) -> Degree + Sync)),
}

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
    fn from_domain(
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
            singular::vertices(mesh, apex)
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
        let node_values =
            values.at_node.len() + values.at_midpoint.len() + cells.len() + singular.len() + limits;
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

/// The structured sampling of `mesh`'s receiver if `options` ask for it
/// and light reaches the receiver.
fn structured_sampling(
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
fn build_domain(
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
fn subdivided_domain(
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

/// The values of the singular elements at their vertex (Sec. VI-C).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Apex<'a> {
    /// The paper's approximation, Eq. 5, at the map's singular vertices.
    Eq5,
    /// The limits of the exact irradiance along the element's sides and
    /// its middle direction ([`bounded`]), at the map's singular vertices
    /// and these further vertices (where objects touch).
    Limits(&'a [u32]),
}

/// The exact irradiance at the nodes of a receiver, computed once per node
/// and side of a discontinuity: elements meeting at a node share its value
/// (so the interpolant is continuous) unless a D0 edge, where irradiance
/// jumps, separates them there.
struct NodeValues<'a> {
    scene: &'a Scene,
    mesh: &'a ReceiverMesh,
    domain: &'a Domain,
    /// Map edges by the sorted end nodes of their sides in the domain.
    edge_of: FxHashMap<[u32; 2], u32>,
    /// Map edges at each node of the map.
    node_edges: Vec<Vec<u32>>,
    /// Values at (node, representative face of its side).
    at_node: FxHashMap<(u32, u32), f64>,
    /// Values at side midpoints: (sorted ends, face for a D0 side, else `u32::MAX`).
    at_midpoint: FxHashMap<([u32; 2], u32), f64>,
}

impl<'a> NodeValues<'a> {
    fn new(scene: &'a Scene, mesh: &'a ReceiverMesh, domain: &'a Domain) -> NodeValues<'a> {
        let mut node_edges = vec![Vec::new(); mesh.nodes.len()];
        for (k, e) in mesh.edges.iter().enumerate() {
            let [a, b] = e.nodes;
            node_edges[a as usize].push(k as u32);
            node_edges[b as usize].push(k as u32);
        }
        NodeValues {
            scene,
            mesh,
            domain,
            edge_of: domain.edge_sides(mesh),
            node_edges,
            at_node: FxHashMap::default(),
            at_midpoint: FxHashMap::default(),
        }
    }

    fn is_d0(&self, k: u32) -> bool {
        self.mesh.edges[k as usize].order == Some(0)
    }

    /// The face whose backprojection gives node `n`'s value for face `f`.
    /// A map node: the least face reachable from `f` around `n` across edges
    /// at `n` that are not D0. A node added on an edge: the edge's least
    /// face, or `f` if the edge is D0; inside a face: `f`.
    fn side_of(&self, n: u32, f: u32) -> u32 {
        match self.domain.places[n as usize] {
            Place::Map => self.side_of_map_node(n, f),
            Place::Edge(k) if !self.is_d0(k) => {
                let faces = self.mesh.edges[k as usize].faces;
                faces.into_iter().flatten().min().unwrap_or(f)
            }
            Place::Edge(_) | Place::Face(_) => f,
        }
    }

    fn side_of_map_node(&self, n: u32, f: u32) -> u32 {
        let mut reached = vec![f];
        let mut k = 0;
        while k < reached.len() {
            let g = reached[k];
            for &e in &self.node_edges[n as usize] {
                if self.is_d0(e) {
                    continue;
                }
                if let [Some(a), Some(b)] = self.mesh.edges[e as usize].faces {
                    let other = if a == g {
                        b
                    } else if b == g {
                        a
                    } else {
                        continue;
                    };
                    if !reached.contains(&other) {
                        reached.push(other);
                    }
                }
            }
            k += 1;
        }
        reached.into_iter().min().unwrap_or(f)
    }

    fn evaluate(&self, f: u32, p: DVec2) -> f64 {
        self.mesh.face_irradiance::<f64>(self.scene, f as usize, p)
    }

    fn node(&mut self, n: u32, f: u32) -> f64 {
        let side = self.side_of(n, f);
        if let Some(&v) = self.at_node.get(&(n, side)) {
            return v;
        }
        let v = self.evaluate(side, self.domain.nodes[n as usize]);
        self.at_node.insert((n, side), v);
        v
    }

    fn midpoint(&mut self, a: u32, b: u32, f: u32) -> f64 {
        let ends = [a.min(b), a.max(b)];
        let d0 = self.edge_of.get(&ends).is_some_and(|&e| self.is_d0(e));
        let key = (ends, if d0 { f } else { u32::MAX });
        if let Some(&v) = self.at_midpoint.get(&key) {
            return v;
        }
        let p = 0.5 * (self.domain.nodes[a as usize] + self.domain.nodes[b as usize]);
        let v = self.evaluate(f, p);
        self.at_midpoint.insert(key, v);
        v
    }

    /// The bi-quadratic element of a cell: corner and side-midpoint values
    /// shared with the neighbours (as a quadratic triangle's), the centre's
    /// its own.
    fn cell(&mut self, g: grid::GridCell) -> CellElement {
        let f = g.face;
        let [c0, c1, c2, c3] = g.corners;
        let p = |n: u32| self.domain.nodes[n as usize];
        let cell = basis::Cell {
            corner: p(c0),
            side_u: p(c1) - p(c0),
            side_v: p(c3) - p(c0),
        };
        let centre = self.evaluate(f, cell.point([0.5, 0.5]));
        let values = [
            self.node(c0, f),
            self.node(c1, f),
            self.node(c2, f),
            self.node(c3, f),
            self.midpoint(c0, c1, f),
            self.midpoint(c1, c2, f),
            self.midpoint(c2, c3, f),
            self.midpoint(c3, c0, f),
            centre,
        ];
        CellElement {
            grid_cell: g,
            cell,
            values,
        }
    }

    /// The element of `triangle` with its node values.
    /// (For a linear side the midpoint slot holds the mean of its ends, the
    /// value the mixed basis takes there; a linear element leaves them 0.)
    fn element(&mut self, triangle: Triangle, quadratic_sides: [bool; 3]) -> Element {
        let [a, b, c] = triangle.nodes;
        let f = triangle.face;
        let mut values = [
            self.node(a, f),
            self.node(b, f),
            self.node(c, f),
            0.0,
            0.0,
            0.0,
        ];
        let degree = if quadratic_sides.contains(&true) {
            Degree::Quadratic
        } else {
            Degree::Linear
        };
        if degree == Degree::Quadratic {
            for (k, [x, y]) in [[a, b], [b, c], [c, a]].into_iter().enumerate() {
                values[3 + k] = if quadratic_sides[k] {
                    self.midpoint(x, y, f)
                } else {
                    0.5 * (values[k] + values[(k + 1) % 3])
                };
            }
        }
        Element {
            triangle,
            degree,
            values,
            quadratic_sides,
            cell: None,
            singular: None,
        }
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

/// Wall-clock seconds of the stages of [`build`] (Table VIII's columns).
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

/// The three stages of building every receiver's interpolant, each over
/// all receivers in parallel and timed (`t_ss`, `t_tri`, `t_int` of
/// [`Timings`]): structured sampling, the domain (`domain_of`), the
/// elements on it (`elements_of`).
pub(crate) fn staged<D: Send, R: Send>(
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
