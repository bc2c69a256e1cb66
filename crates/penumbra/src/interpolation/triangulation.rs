//! Interpolant domains (paper Sec. V-A): a constrained Delaunay triangulation
//! of every face of a receiver's planar map.
//!
//! Each face is triangulated on its own, from its [`Domain`]: its boundary
//! cycles (outer and holes, with the nodes added on their edges) as
//! constraints, plus the nodes and segments added inside it. Two faces see
//! the same nodes along the mesh edge between them, so they share every
//! node and every side there and the triangulation of the receiver is
//! conforming (no hanging node) by construction. Curved (EEE) edges are
//! already polylines of the map.
//!
//! The constrained Delaunay triangulation is `spade`'s. Spade is known to fail
//! on dense fans of near-concurrent constraints (many traces through one
//! point); a single face's boundary is a simple cycle set, far from that case,
//! and its result is checked (every boundary side present, the triangles'
//! areas summing to the area of its cycles within rounding). A face where the
//! check fails, or where spade reports conflicting constraints, is
//! ear-clipped instead (`earcut`: not Delaunay; triangles of no area, where
//! boundary nodes are collinear to rounding, left out), so triangulation
//! never fails.

use glam::DVec2;
use rustc_hash::{FxHashMap, FxHashSet};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation as _};

use super::domain::Domain;

use crate::geometry::polygon2d::signed_area;
use crate::geometry::tolerance::RELATIVE_EQUAL;
use crate::mesh::ReceiverMesh;

/// A triangle of an interpolant domain: three node ids of the domain
/// ([`Domain::nodes`]), counter-clockwise, and the face it lies in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Triangle {
    /// Node ids (indices into [`Domain::nodes`]), counter-clockwise.
    pub nodes: [u32; 3],
    /// The mesh face.
    pub face: u32,
}

/// How a face was triangulated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Constrained Delaunay (spade).
    Delaunay,
    /// Ear clipping, where the constrained Delaunay result failed its check.
    EarClipping,
}

/// The triangles of face `f` of `domain` (the map `mesh` with its added
/// nodes and constraints) and how they were made.
///
/// ```
/// use penumbra::interpolation::{domain::Domain, triangulation};
/// use penumbra::{mesh, scene::builtin};
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let m = mesh::mesh_receiver(&scene, 0);
/// let d = Domain::of(&m);
/// let (triangles, _) = triangulation::triangulate_face(&m, &d, 0);
/// let area: f64 = triangles.iter().map(|t| triangulation::area(&d.nodes, t)).sum();
/// assert!((area - m.faces[0].area).abs() <= 1e-9 * m.faces[0].area);
/// ```
pub fn triangulate_face(mesh: &ReceiverMesh, domain: &Domain, f: usize) -> (Vec<Triangle>, Method) {
    let face = FaceDomain::new(mesh, domain, f);
    if let Some(triangles) = delaunay(&face).filter(|t| face.is_covered_by(t)) {
        return (triangles, Method::Delaunay);
    }
    // Ear clipping keeps every node of the boundary, so where three of them
    // are collinear to rounding it may cut a triangle of no area: it covers
    // nothing and no point lies in it, so it is left out.
    let triangles = clip_ears(&domain.nodes, &face.cycles, f)
        .into_iter()
        .map(|t| counter_clockwise(&domain.nodes, t))
        .filter(|t| area(&domain.nodes, t) > 0.0)
        .collect();
    (triangles, Method::EarClipping)
}

/// Every face's triangles, face by face.
pub fn triangulate(mesh: &ReceiverMesh, domain: &Domain) -> Vec<Triangle> {
    (0..mesh.faces.len())
        .flat_map(|f| triangulate_face(mesh, domain, f).0)
        .collect()
}

/// Area of a triangle with corners among `nodes` (positive: counter-clockwise).
pub fn area(nodes: &[DVec2], t: &Triangle) -> f64 {
    let [a, b, c] = t.nodes.map(|n| nodes[n as usize]);
    0.5 * (b - a).perp_dot(c - a)
}

/// What one face's triangulation starts from: its boundary cycles (domain
/// node ids), the nodes and constraint segments added inside it.
struct FaceDomain<'a> {
    face: u32,
    area: f64,
    nodes: &'a [DVec2],
    cycles: Vec<Vec<u32>>,
    inner_nodes: &'a [u32],
    inner_segments: &'a [[u32; 2]],
}

impl<'a> FaceDomain<'a> {
    fn new(mesh: &ReceiverMesh, domain: &'a Domain, f: usize) -> FaceDomain<'a> {
        let cycles = domain.face_cycles(mesh, f);
        // The area of the cycles themselves (holes clockwise, negative): on
        // slivers the face's stored area, from the arrangement, can differ
        // from it by far more than rounding.
        let area = cycles
            .iter()
            .map(|c| {
                signed_area(
                    &c.iter()
                        .map(|&n| domain.nodes[n as usize])
                        .collect::<Vec<_>>(),
                )
            })
            .sum();
        FaceDomain {
            face: f as u32,
            area,
            nodes: &domain.nodes,
            cycles,
            inner_nodes: &domain.face_nodes[f],
            inner_segments: &domain.face_segments[f],
        }
    }

    /// How far two sums of signed areas over this face's nodes may differ
    /// by rounding alone: relatively `RELATIVE_EQUAL`, and absolutely a few
    /// ulps of each term, `|p| x diameter` per node (a sliver far from the
    /// origin has terms far larger than its area).
    fn area_rounding(&self) -> f64 {
        let points = self
            .cycles
            .iter()
            .flatten()
            .map(|&n| self.nodes[n as usize]);
        let (lo, hi) = points.clone().fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(p), hi.max(p)),
        );
        let reach = points.fold(0.0f64, |r, p| r.max(p.abs().max_element()));
        let terms = self.cycles.iter().map(Vec::len).sum::<usize>() as f64;
        RELATIVE_EQUAL * self.area.abs() + 16.0 * f64::EPSILON * terms * reach * (hi - lo).length()
    }

    /// The boundary sides, each as (origin, destination): the face is on
    /// the left of each.
    fn boundary_sides(&self) -> impl Iterator<Item = [u32; 2]> + '_ {
        self.cycles
            .iter()
            .flat_map(|c| (0..c.len()).map(move |k| [c[k], c[(k + 1) % c.len()]]))
    }

    /// Every constraint: boundary sides, then inner segments.
    fn constraints(&self) -> impl Iterator<Item = [u32; 2]> + '_ {
        self.boundary_sides()
            .chain(self.inner_segments.iter().copied())
            .filter(|[a, b]| a != b)
    }

    /// The check of a triangulation: counter-clockwise triangles whose areas
    /// sum to the face's, and every constraint a triangle side.
    fn is_covered_by(&self, triangles: &[Triangle]) -> bool {
        let total: f64 = triangles.iter().map(|t| area(self.nodes, t)).sum();
        if triangles.iter().any(|t| !(area(self.nodes, t) > 0.0))
            || !((total - self.area).abs() <= self.area_rounding())
        {
            return false;
        }
        let mut sides: FxHashSet<[u32; 2]> = FxHashSet::default();
        for t in triangles {
            for k in 0..3 {
                let (a, b) = (t.nodes[k], t.nodes[(k + 1) % 3]);
                sides.insert([a.min(b), a.max(b)]);
            }
        }
        self.constraints()
            .all(|[a, b]| sides.contains(&[a.min(b), a.max(b)]))
    }
}

/// The constrained Delaunay triangles inside a face, `None` if spade
/// reports conflicting constraints or an error.
fn delaunay(face: &FaceDomain) -> Option<Vec<Triangle>> {
    let mut ids: Vec<u32> = Vec::new();
    let mut local: FxHashMap<u32, usize> = FxHashMap::default();
    for &n in face.cycles.iter().flatten().chain(face.inner_nodes) {
        local.entry(n).or_insert_with(|| {
            ids.push(n);
            ids.len() - 1
        });
    }
    let mut sides: Vec<[usize; 2]> = face
        .constraints()
        .map(|[a, b]| {
            let (a, b) = (local[&a], local[&b]);
            [a.min(b), a.max(b)]
        })
        .collect();
    sides.sort_unstable();
    sides.dedup();
    let points: Vec<Point2<f64>> = ids
        .iter()
        .map(|&n| {
            let p = face.nodes[n as usize];
            Point2::new(p.x, p.y)
        })
        .collect();
    let mut conflicts = 0usize;
    let cdt: ConstrainedDelaunayTriangulation<Point2<f64>> =
        ConstrainedDelaunayTriangulation::try_bulk_load_cdt(points, sides, |_| conflicts += 1)
            .ok()?;
    if conflicts > 0 || cdt.num_vertices() != ids.len() {
        return None; // a constraint lost, or two nodes at one position
    }
    Some(inside_triangles(face, &cdt, &ids))
}

/// The triangles of `cdt` inside the face: those on the left of its
/// boundary sides and every triangle reached from them without crossing a
/// boundary side (a flood fill, exact where a centroid test is not: next to
/// a sliver the centroid of an outside triangle may test inside). Inner
/// segments are constraints of the triangulation but not walls of the fill.
fn inside_triangles(
    face: &FaceDomain,
    cdt: &ConstrainedDelaunayTriangulation<Point2<f64>>,
    ids: &[u32],
) -> Vec<Triangle> {
    let handle: FxHashMap<u32, spade::handles::FixedVertexHandle> =
        cdt.fixed_vertices().map(|v| (ids[v.index()], v)).collect();
    let walls: FxHashSet<[u32; 2]> = face
        .boundary_sides()
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect();
    let mut inside = vec![false; cdt.num_all_faces()];
    let mut stack = Vec::new();
    for [a, b] in face.boundary_sides() {
        let (Some(&va), Some(&vb)) = (handle.get(&a), handle.get(&b)) else {
            continue;
        };
        if let Some(t) = cdt
            .get_edge_from_neighbors(va, vb)
            .and_then(|e| e.face().as_inner())
        {
            stack.push(t.fix());
        }
    }
    while let Some(t) = stack.pop() {
        if std::mem::replace(&mut inside[t.index()], true) {
            continue;
        }
        for e in cdt.face(t).adjacent_edges() {
            let [a, b] = e.vertices().map(|v| ids[v.fix().index()]);
            if !walls.contains(&[a.min(b), a.max(b)]) {
                if let Some(next) = e.rev().face().as_inner() {
                    stack.push(next.fix());
                }
            }
        }
    }
    cdt.inner_faces()
        .filter(|t| inside[t.fix().index()])
        .map(|t| Triangle {
            nodes: t.vertices().map(|v| ids[v.fix().index()]),
            face: face.face,
        })
        .collect()
}

/// Ear clipping of map face `f`'s outer cycle with its holes (bridged by
/// earcut): proper, not Delaunay, in earcut's orientation; the triangles the
/// glTF export draws.
pub fn ear_clipping(mesh: &ReceiverMesh, f: usize) -> Vec<Triangle> {
    let face = &mesh.faces[f];
    let cycles: Vec<Vec<u32>> = std::iter::once(&face.outer)
        .chain(&face.holes)
        .map(|c| c.iter().map(|h| h.origin(&mesh.edges)).collect())
        .collect();
    clip_ears(&mesh.nodes, &cycles, f)
}

/// Ear clipping of boundary `cycles` (node ids into `nodes`, outer first) of face `f`.
fn clip_ears(nodes: &[DVec2], cycles: &[Vec<u32>], f: usize) -> Vec<Triangle> {
    let mut ids: Vec<u32> = Vec::new();
    let mut holes: Vec<u32> = Vec::new();
    for (k, c) in cycles.iter().enumerate() {
        if k > 0 {
            holes.push(ids.len() as u32);
        }
        ids.extend(c);
    }
    let pts: Vec<[f64; 2]> = ids.iter().map(|&n| nodes[n as usize].to_array()).collect();
    let mut out: Vec<u32> = Vec::new();
    earcut::Earcut::new().earcut(pts.iter().copied(), &holes, &mut out);
    out.chunks_exact(3)
        .map(|t| Triangle {
            nodes: [0, 1, 2].map(|k| ids[t[k] as usize]),
            face: f as u32,
        })
        .collect()
}

/// The triangle with its corners counter-clockwise.
fn counter_clockwise(nodes: &[DVec2], mut t: Triangle) -> Triangle {
    if signed_area(&t.nodes.map(|n| nodes[n as usize])) < 0.0 {
        t.nodes.swap(1, 2);
    }
    t
}
