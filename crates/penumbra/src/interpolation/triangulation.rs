//! Interpolant domains (paper Sec. V-A): a constrained Delaunay triangulation
//! of every face of a receiver's planar map.
//!
//! Each face is triangulated on its own, with its boundary cycles (outer and
//! holes) as constraints and no vertex but the map's nodes: two faces then
//! share every node and every side along the mesh edge between them, so the
//! triangulation of the receiver is conforming (no hanging node) by
//! construction. Curved (EEE) edges are already polylines of the map.
//!
//! The constrained Delaunay triangulation is `spade`'s. Spade is known to fail
//! on dense fans of near-concurrent constraints (many traces through one
//! point); a single face's boundary is a simple cycle set, far from that case,
//! and its result is checked (every boundary side present, the triangles'
//! areas summing to the face's). A face where the check fails, or where spade
//! reports conflicting constraints, is ear-clipped instead (`earcut`: proper,
//! not Delaunay), so triangulation never fails.

use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation as _};

use crate::geometry::polygon2d::signed_area;
use crate::geometry::tolerance::RELATIVE_EQUAL;
use crate::mesh::ReceiverMesh;

/// A triangle of an interpolant domain: three node ids of the receiver's
/// planar map, counter-clockwise, and the face it lies in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Triangle {
    /// Node ids (indices into [`ReceiverMesh::nodes`]), counter-clockwise.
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

/// The triangles of face `f` of `mesh` and how they were made.
///
/// ```
/// use penumbra::{interpolation::triangulation, mesh, scene::builtin};
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let m = mesh::mesh_receiver(&scene, 0);
/// let (triangles, _) = triangulation::triangulate_face(&m, 0);
/// let area: f64 = triangles.iter().map(|t| triangulation::area(&m, t)).sum();
/// assert!((area - m.faces[0].area).abs() <= 1e-9 * m.faces[0].area);
/// ```
pub fn triangulate_face(mesh: &ReceiverMesh, f: usize) -> (Vec<Triangle>, Method) {
    if let Some(triangles) = delaunay(mesh, f).filter(|t| covers_face(mesh, f, t)) {
        return (triangles, Method::Delaunay);
    }
    let triangles = ear_clipping(mesh, f)
        .into_iter()
        .map(|t| counter_clockwise(mesh, t))
        .collect();
    (triangles, Method::EarClipping)
}

/// Every face's triangles, face by face.
pub fn triangulate(mesh: &ReceiverMesh) -> Vec<Triangle> {
    (0..mesh.faces.len())
        .flat_map(|f| triangulate_face(mesh, f).0)
        .collect()
}

/// Area of a triangle (positive: counter-clockwise).
pub fn area(mesh: &ReceiverMesh, t: &Triangle) -> f64 {
    let [a, b, c] = t.nodes.map(|n| mesh.nodes[n as usize]);
    0.5 * (b - a).perp_dot(c - a)
}

/// The distinct nodes of a face's cycles and its boundary sides, as indices
/// into that node list.
fn face_nodes_and_sides(mesh: &ReceiverMesh, f: usize) -> (Vec<u32>, Vec<[usize; 2]>) {
    let face = &mesh.faces[f];
    let mut nodes: Vec<u32> = Vec::new();
    let mut local = rustc_hash::FxHashMap::default();
    let mut id = |n: u32, nodes: &mut Vec<u32>| {
        *local.entry(n).or_insert_with(|| {
            nodes.push(n);
            nodes.len() - 1
        })
    };
    let mut sides = Vec::new();
    for h in face.outer.iter().chain(face.holes.iter().flatten()) {
        let a = id(h.origin(&mesh.edges), &mut nodes);
        let b = id(h.destination(&mesh.edges), &mut nodes);
        if a != b {
            sides.push([a.min(b), a.max(b)]);
        }
    }
    sides.sort_unstable();
    sides.dedup();
    (nodes, sides)
}

/// The constrained Delaunay triangles inside face `f`, `None` if spade
/// reports conflicting constraints or an error.
fn delaunay(mesh: &ReceiverMesh, f: usize) -> Option<Vec<Triangle>> {
    let (nodes, sides) = face_nodes_and_sides(mesh, f);
    let points: Vec<Point2<f64>> = nodes
        .iter()
        .map(|&n| {
            let p = mesh.nodes[n as usize];
            Point2::new(p.x, p.y)
        })
        .collect();
    let mut conflicts = 0usize;
    let cdt: ConstrainedDelaunayTriangulation<Point2<f64>> =
        ConstrainedDelaunayTriangulation::try_bulk_load_cdt(points, sides, |_| conflicts += 1)
            .ok()?;
    if conflicts > 0 || cdt.num_vertices() != nodes.len() {
        return None; // a constraint lost, or two nodes at one position
    }
    Some(inside_triangles(mesh, f, &cdt, &nodes))
}

/// The triangles of `cdt` inside face `f`: those on the left of the face's
/// boundary half-edges and every triangle reached from them without crossing
/// a constraint (a flood fill, exact where a centroid test is not: next to a
/// sliver the centroid of an outside triangle may test inside).
fn inside_triangles(
    mesh: &ReceiverMesh,
    f: usize,
    cdt: &ConstrainedDelaunayTriangulation<Point2<f64>>,
    nodes: &[u32],
) -> Vec<Triangle> {
    let handle: rustc_hash::FxHashMap<u32, spade::handles::FixedVertexHandle> = cdt
        .fixed_vertices()
        .map(|v| (nodes[v.index()], v))
        .collect();
    let face = &mesh.faces[f];
    let mut inside = vec![false; cdt.num_all_faces()];
    let mut stack = Vec::new();
    for h in face.outer.iter().chain(face.holes.iter().flatten()) {
        let (a, b) = (h.origin(&mesh.edges), h.destination(&mesh.edges));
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
            if !e.is_constraint_edge() {
                if let Some(next) = e.rev().face().as_inner() {
                    stack.push(next.fix());
                }
            }
        }
    }
    cdt.inner_faces()
        .filter(|t| inside[t.fix().index()])
        .map(|t| Triangle {
            nodes: t.vertices().map(|v| nodes[v.fix().index()]),
            face: f as u32,
        })
        .collect()
}

/// The check of a face's triangulation: counter-clockwise triangles whose
/// areas sum to the face's, and every boundary side a triangle side.
fn covers_face(mesh: &ReceiverMesh, f: usize, triangles: &[Triangle]) -> bool {
    let face_area = mesh.faces[f].area;
    let total: f64 = triangles.iter().map(|t| area(mesh, t)).sum();
    if triangles.iter().any(|t| !(area(mesh, t) > 0.0))
        || !((total - face_area).abs() <= RELATIVE_EQUAL * face_area.max(f64::MIN_POSITIVE))
    {
        return false;
    }
    let mut sides: rustc_hash::FxHashSet<[u32; 2]> = rustc_hash::FxHashSet::default();
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t.nodes[k], t.nodes[(k + 1) % 3]);
            sides.insert([a.min(b), a.max(b)]);
        }
    }
    let face = &mesh.faces[f];
    face.outer
        .iter()
        .chain(face.holes.iter().flatten())
        .all(|h| {
            let (a, b) = (h.origin(&mesh.edges), h.destination(&mesh.edges));
            sides.contains(&[a.min(b), a.max(b)])
        })
}

/// Ear clipping of face `f`'s outer cycle with its holes (bridged by earcut):
/// proper, not Delaunay, in earcut's orientation; the triangles the glTF
/// export draws.
pub fn ear_clipping(mesh: &ReceiverMesh, f: usize) -> Vec<Triangle> {
    let face = &mesh.faces[f];
    let mut ids: Vec<u32> = face.outer.iter().map(|h| h.origin(&mesh.edges)).collect();
    let mut holes: Vec<u32> = Vec::new();
    for h in &face.holes {
        holes.push(ids.len() as u32);
        ids.extend(h.iter().map(|h| h.origin(&mesh.edges)));
    }
    let pts: Vec<[f64; 2]> = ids
        .iter()
        .map(|&n| mesh.nodes[n as usize].to_array())
        .collect();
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
fn counter_clockwise(mesh: &ReceiverMesh, mut t: Triangle) -> Triangle {
    if signed_area(&t.nodes.map(|n| mesh.nodes[n as usize])) < 0.0 {
        t.nodes.swap(1, 2);
    }
    t
}
