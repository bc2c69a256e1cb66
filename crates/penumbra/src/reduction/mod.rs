//! Mesh reduction: area-based edge elimination on a receiver's planar map
//! (paper Sec. V-B.1; `docs/ARCHITECTURE.md`, *Mesh reduction*).
//!
//! Faces of the exact mesh can be arbitrarily small, thin and concave, and
//! each costs interpolants. Reduction removes every face whose area is below
//! `area_tol` of the receiver's largest face by merging it with a neighbour,
//! in two passes repeated until no face is below the tolerance or none can
//! be merged:
//!
//! * **eliminating concavities**: at every reflex corner of a face, the small
//!   faces around the corner (the tips biting into it) are merged into it;
//! * **eliminating small faces** (`remove_small_face`): a small face is
//!   merged with its neighbours in decreasing order of their area, the first
//!   allowed one; the trace of the removed edge is then removed where it
//!   continues, through the removed edges' end nodes, into the neighbouring
//!   faces.
//!
//! A merge is allowed (`can_remove`) when no edge between the two faces is
//! on the receiver's boundary or a D0 edge (a value discontinuity), none
//! bounds the umbra (rules 1 and 2), and the absorbing face (the larger) is
//! not convex or stays convex (rule 3). All edges between the two faces go
//! together, so none is left dangling.
//!
//! How light faces take part is an option ([`LightFaces`]): in the paper's
//! meshes the lit region is cut into convex cells by structured sampling,
//! here it is one face, which would otherwise absorb most penumbrae.
//!
//! Merged faces keep their exact faces as parts ([`crate::mesh::FacePart`]),
//! and [`crate::mesh::ReceiverMesh::face_irradiance`] evaluates a point by the
//! part containing it: irradiance on a reduced mesh is still exact.
//!
//! ```
//! use penumbra::{mesh, reduction, scene::builtin};
//! let scene = builtin::load("simple-desk", 0).unwrap();
//! let exact = mesh::mesh_scene(&scene);
//! let (reduced, stats) = reduction::reduce_scene(&exact, 0.09);
//! assert!(stats.n_f_reduced < stats.n_f);
//! let floor = (&exact.receivers[0], &reduced.receivers[0]);
//! let p = floor.0.faces[0].sample;
//! assert_eq!(floor.0.irradiance_value(&scene, p), floor.1.irradiance_value(&scene, p));
//! ```

mod groups;
mod rebuild;

use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use self::groups::Groups;
use crate::backprojection::FaceClass;
use crate::mesh::{MeshFace, ReceiverMesh, SceneMesh};
use crate::topology::PolygonId;

/// Which pass of the reduction made a merge.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Step {
    /// A small face at a reflex corner of a concave face, merged into it.
    Concavity,
    /// A small face merged with a neighbour (`remove_small_face`).
    SmallFace,
    /// The continuation of a removed edge's trace through one of its end
    /// nodes, removed after it.
    Continuation,
}

/// One merge of two faces, in the order made: the record by which a
/// reduction can be replayed and its rules checked on the exact mesh.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Merge {
    /// The surviving (larger) face, named by an input face it contains.
    pub survivor: u32,
    /// The absorbed face, named likewise.
    pub absorbed: u32,
    /// The input edges removed: every edge between the two, increasing.
    pub edges: Vec<u32>,
    /// The pass that made it.
    pub step: Step,
}

/// What reducing one receiver did.
#[derive(Clone, Debug, Serialize)]
pub struct ReceiverReduction {
    /// The receiver polygon.
    pub polygon: PolygonId,
    /// The area below which a face is small: `area_tol` times the largest
    /// face's area (the largest penumbral face's with [`LightFaces::Keep`]).
    pub tol_area: f64,
    /// Faces before reduction.
    pub n_f: usize,
    /// Faces after reduction.
    pub n_f_reduced: usize,
    /// Input edges removed.
    pub edges_removed: usize,
    /// The merges, in order. Faces and edges are named by their indices in
    /// the input mesh.
    pub merges: Vec<Merge>,
    /// Seconds spent.
    pub t_r: f64,
}

/// What reducing a scene's meshes did.
#[derive(Clone, Debug, Serialize)]
pub struct Reduction {
    /// The parameters.
    pub options: Options,
    /// Faces before reduction, over all receivers.
    pub n_f: usize,
    /// Faces after reduction.
    pub n_f_reduced: usize,
    /// Edges removed.
    pub edges_removed: usize,
    /// Seconds spent, summed over receivers (like the meshing times of
    /// [`SceneMesh`]).
    pub t_r: f64,
    /// Per receiver, in polygon order.
    pub receivers: Vec<ReceiverReduction>,
}

/// The share of faces removed, in percent (`%Red.`; 0 for no faces).
fn percent(before: usize, after: usize) -> f64 {
    if before == 0 {
        0.0
    } else {
        100.0 * (before - after) as f64 / before as f64
    }
}

impl ReceiverReduction {
    /// The share of faces removed, in percent.
    pub fn percent(&self) -> f64 {
        percent(self.n_f, self.n_f_reduced)
    }
}

impl Reduction {
    /// The share of faces removed over all receivers, in percent (the
    /// paper's `%Red.`).
    ///
    /// ```
    /// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
    /// let mesh = penumbra::mesh::mesh_scene(&scene);
    /// let (_, stats) = penumbra::reduction::reduce_scene(&mesh, 0.0);
    /// assert_eq!(stats.percent(), 0.0); // nothing is below a zero tolerance
    /// ```
    pub fn percent(&self) -> f64 {
        percent(self.n_f, self.n_f_reduced)
    }
}

/// How light faces take part in a reduction.
///
/// The paper reduces its combined mesh (Sec. IV, Fig. 10(b)), in which the
/// lines of structured sampling cut the lit region into convex cells; here
/// the lit region of a receiver is one face, concave and with holes, and
/// usually the receiver's largest. Taken as a face like any other
/// ([`LightFaces::Merge`]), it sets the tolerance and, being concave (so
/// rule 3 does not protect it), absorbs the small penumbral faces around it
/// until most penumbrae are merged into it. [`LightFaces::Keep`] treats it
/// as the paper's cells behave, and is the default: a penumbra merged into
/// the lit face would also take that face out of structured sampling
/// (whose lines and cells go into light faces only), and the interpolant
/// of the whole lit region would lose its cells.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LightFaces {
    /// Rules 1-3 only: light faces merge like any other, and the
    /// tolerance is a share of the largest face.
    Merge,
    /// As if the lit region were cells of structured sampling: edges
    /// between light and penumbra are kept, and the tolerance is a share of
    /// the largest penumbral face.
    #[default]
    Keep,
}

/// The parameters of a reduction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Options {
    /// Faces below this share of the largest face's area are small (0.01 =
    /// 1%, as in the paper's Table IV; 0.09 in Table V).
    pub area_tol: f64,
    /// How light faces take part.
    pub light: LightFaces,
}

impl Options {
    /// Tolerance `area_tol`, light faces kept ([`LightFaces::Keep`]).
    pub fn new(area_tol: f64) -> Options {
        Options {
            area_tol,
            light: LightFaces::default(),
        }
    }

    /// The area below which a face of `mesh` is small.
    fn tol_area(&self, mesh: &ReceiverMesh) -> f64 {
        let counts =
            |f: &&MeshFace| self.light == LightFaces::Merge || f.class == FaceClass::Penumbra;
        let largest = mesh
            .faces
            .iter()
            .filter(counts)
            .map(|f| f.area)
            .fold(0.0, f64::max);
        self.area_tol * largest
    }
}

/// The rules of `can_remove` (Sec. V-B.1) on a mesh as it is (exact or
/// reduced): whether an edge could be removed by merging its two faces.
///
/// ```
/// use penumbra::{mesh, reduction::{EdgeRules, LightFaces}, scene::builtin};
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let floor = mesh::mesh_receiver(&scene, 0);
/// let mut rules = EdgeRules::new(&floor, LightFaces::Merge);
/// for (e, edge) in floor.edges.iter().enumerate() {
///     if edge.order == Some(0) || edge.faces.contains(&None) {
///         assert!(!rules.can_remove(e)); // contacts and the boundary stay
///     }
/// }
/// ```
pub struct EdgeRules<'a>(Groups<'a>);

impl<'a> EdgeRules<'a> {
    /// The rules on `mesh`, every face on its own, light faces taking part
    /// as `light` says.
    pub fn new(mesh: &'a ReceiverMesh, light: LightFaces) -> EdgeRules<'a> {
        EdgeRules(Groups::new(mesh, light == LightFaces::Keep))
    }

    /// Whether edge `e` may be removed: its two faces may merge (no edge
    /// between them on the receiver's boundary, D0 or bounding the umbra,
    /// and the larger face not convex or staying convex; with
    /// [`LightFaces::Keep`], neither face light).
    pub fn can_remove(&mut self, e: usize) -> bool {
        match self.0.mesh.edges[e].faces {
            [Some(a), Some(b)] => {
                let (a, b) = (self.0.group(a), self.0.group(b));
                self.0.can_merge(a, b)
            }
            _ => false,
        }
    }
}

/// Reduce one receiver's mesh (Sec. V-B.1): faces below `area_tol` (a share,
/// 0.01 = 1%) of the largest face's area are merged into neighbours as the
/// rules allow ([`reduce_receiver_with`] and [`Options::new`]). Returns the
/// reduced mesh and what was done.
///
/// ```
/// use penumbra::{mesh, reduction, scene::builtin};
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let floor = mesh::mesh_receiver(&scene, 0);
/// let (reduced, stats) = reduction::reduce_receiver(&floor, 0.09);
/// assert_eq!((stats.n_f, stats.n_f_reduced), (floor.faces.len(), reduced.faces.len()));
/// assert!(reduced.faces.len() < floor.faces.len());
/// let area = |m: &mesh::ReceiverMesh| m.faces.iter().map(|f| f.area).sum::<f64>();
/// assert!((area(&reduced) - area(&floor)).abs() <= 1e-9 * area(&floor));
/// ```
pub fn reduce_receiver(mesh: &ReceiverMesh, area_tol: f64) -> (ReceiverMesh, ReceiverReduction) {
    reduce_receiver_with(mesh, &Options::new(area_tol))
}

/// Reduce one receiver's mesh with `options`.
///
/// ```
/// use penumbra::{mesh, reduction::{self, LightFaces, Options}, scene::builtin};
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let floor = mesh::mesh_receiver(&scene, 0);
/// let keep = Options { area_tol: 0.09, light: LightFaces::Keep };
/// let (cells, _) = reduction::reduce_receiver_with(&floor, &keep);
/// let merge = Options { area_tol: 0.09, light: LightFaces::Merge };
/// let (merged, _) = reduction::reduce_receiver_with(&floor, &merge);
/// // Keeping the light's boundary keeps more of the penumbra's structure.
/// assert_eq!(reduction::reduce_receiver(&floor, 0.09).0.faces.len(), cells.faces.len());
/// assert!(cells.faces.len() > merged.faces.len());
/// ```
pub fn reduce_receiver_with(
    mesh: &ReceiverMesh,
    options: &Options,
) -> (ReceiverMesh, ReceiverReduction) {
    let start = Instant::now();
    let mut r = Reducer {
        groups: Groups::new(mesh, options.light == LightFaces::Keep),
        tol: options.tol_area(mesh),
        merges: Vec::new(),
    };
    r.run();
    let reduced = rebuild::rebuild(&r.groups);
    let stats = ReceiverReduction {
        polygon: mesh.receiver.polygon,
        tol_area: r.tol,
        n_f: mesh.faces.len(),
        n_f_reduced: reduced.faces.len(),
        edges_removed: r.merges.iter().map(|m| m.edges.len()).sum(),
        merges: r.merges,
        t_r: start.elapsed().as_secs_f64(),
    };
    (reduced, stats)
}

/// Reduce every receiver of a scene's mesh ([`reduce_receiver`], in
/// parallel). Failures and meshing times are carried over.
pub fn reduce_scene(mesh: &SceneMesh, area_tol: f64) -> (SceneMesh, Reduction) {
    reduce_scene_with(mesh, &Options::new(area_tol))
}

/// Reduce every receiver of a scene's mesh with `options`, in parallel.
pub fn reduce_scene_with(mesh: &SceneMesh, options: &Options) -> (SceneMesh, Reduction) {
    let (receivers, stats): (Vec<ReceiverMesh>, Vec<ReceiverReduction>) = mesh
        .receivers
        .par_iter()
        .map(|rm| reduce_receiver_with(rm, options))
        .unzip();
    let reduction = Reduction {
        options: *options,
        n_f: stats.iter().map(|s| s.n_f).sum(),
        n_f_reduced: stats.iter().map(|s| s.n_f_reduced).sum(),
        edges_removed: stats.iter().map(|s| s.edges_removed).sum(),
        t_r: stats.iter().map(|s| s.t_r).sum(),
        receivers: stats,
    };
    let reduced = SceneMesh {
        receivers,
        failures: mesh.failures.clone(),
        t_mesh: mesh.t_mesh,
        t_backprojection: mesh.t_backprojection,
    };
    (reduced, reduction)
}

/// The passes of Sec. V-B.1 over the groups of one receiver.
struct Reducer<'a> {
    groups: Groups<'a>,
    /// Faces below this area are small.
    tol: f64,
    merges: Vec<Merge>,
}

impl Reducer<'_> {
    /// Both passes until no face is small or a round merges nothing.
    fn run(&mut self) {
        while self.any_small() {
            let before = self.merges.len();
            self.eliminate_concavities();
            self.eliminate_small_faces();
            if self.merges.len() == before {
                break;
            }
        }
    }

    fn small(&self, g: u32) -> bool {
        self.groups.area[g as usize] < self.tol
    }

    fn any_small(&self) -> bool {
        self.groups.roots().into_iter().any(|g| self.small(g))
    }

    /// Merge groups `a` and `b` (allowed by the rules), recording it.
    fn merge(&mut self, a: u32, b: u32, step: Step) -> Vec<u32> {
        let (survivor, absorbed, edges) = self.groups.merge(a, b);
        self.merges.push(Merge {
            survivor,
            absorbed,
            edges: edges.clone(),
            step,
        });
        edges
    }

    /// At every reflex corner of every concave face, merge in the small
    /// faces around the corner as the rules allow (the edges between them
    /// go with each merge, so the edge left unconnected when all go, goes).
    fn eliminate_concavities(&mut self) {
        for face in self.groups.roots() {
            // Umbra merges with nothing (rules 1 and 2).
            let umbra = self.groups.class(face) == FaceClass::Umbra;
            if umbra || !self.groups.alive(face) || self.groups.is_convex(face) {
                continue;
            }
            for v in self.groups.reflex_nodes(face) {
                self.absorb_around(face, v);
            }
        }
    }

    /// Merge the small faces around node `v` into the group of face `face`,
    /// until none more can be.
    fn absorb_around(&mut self, face: u32, v: u32) {
        loop {
            let g = self
                .groups
                .group_of(Some(face))
                .expect("a face has a group");
            let around = self.groups.around_node(v, g);
            let Some(h) = around
                .into_iter()
                .find(|&h| self.small(h) && self.groups.can_merge(g, h))
            else {
                return;
            };
            self.merge(g, h, Step::Concavity);
        }
    }

    /// `remove_small_face` for every small face, smallest first.
    fn eliminate_small_faces(&mut self) {
        let mut small: Vec<u32> = self
            .groups
            .roots()
            .into_iter()
            .filter(|&g| self.small(g))
            .collect();
        let area = &self.groups.area;
        small.sort_by(|&a, &b| {
            area[a as usize]
                .total_cmp(&area[b as usize])
                .then(a.cmp(&b))
        });
        for f in small {
            if self.groups.alive(f) && self.small(f) {
                self.remove_small_face(f);
            }
        }
    }

    /// `remove_small_face(f)` of Sec. V-B.1: f's edges sorted by the area of
    /// the neighbouring face, the first removable one removed (here, its
    /// face merged: every edge to the same neighbour is removable alike),
    /// then the removed edges' traces where they continue.
    fn remove_small_face(&mut self, f: u32) {
        let mut neighbours = self.groups.neighbours(f);
        let area = &self.groups.area;
        // Largest first: the small face goes into a face well above the
        // tolerance rather than into another small one.
        neighbours.sort_by(|&a, &b| {
            area[b as usize]
                .total_cmp(&area[a as usize])
                .then(a.cmp(&b))
        });
        for n in neighbours {
            if self.groups.can_merge(f, n) {
                let removed = self.merge(f, n, Step::SmallFace);
                self.continue_traces(&removed);
                return;
            }
        }
    }

    /// After edges are removed, the edges at their end nodes that carry one
    /// of their events (the same trace going on into the neighbouring
    /// faces) are removed too, where the rules allow.
    fn continue_traces(&mut self, removed: &[u32]) {
        let mesh = self.groups.mesh;
        for &e in removed {
            let edge = &mesh.edges[e as usize];
            for &v in &edge.nodes {
                for c in self.groups.edges_at(v) {
                    let next = &mesh.edges[c as usize];
                    if c == e
                        || self.groups.removed(c)
                        || !next.events.iter().any(|ev| edge.events.contains(ev))
                    {
                        continue;
                    }
                    let [a, b] = next.faces.map(|f| self.groups.group_of(f));
                    if let (Some(a), Some(b)) = (a, b) {
                        if self.groups.can_merge(a, b) {
                            self.merge(a, b, Step::Continuation);
                        }
                    }
                }
            }
        }
    }
}
