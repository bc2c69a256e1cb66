//! Scene topology: welded vertices and edges, edge-polygon adjacency, objects
//! (`docs/ARCHITECTURE.md`, *Scene and topology*).
//!
//! Generators of visual events and labels of backprojections (Sec. II-B)
//! refer to the ids defined here, so a silhouette edge shared by two
//! polygons has one name.
//!
//! [`Topology::weld`] builds it in the order the data flows: vertex and edge
//! ids (`weld`), adjacency and objects (`adjacency`), closed solids
//! (`solids`), and what lies buried inside convex solids (`inside`).

mod adjacency;
pub(crate) use adjacency::root as union_find_root;
mod inside;
mod solids;
mod weld;

use glam::DVec3;

use crate::geometry::Tolerance;
use weld::Welder;

/// Id of a welded scene vertex.
pub type VertexId = u32;
/// Id of a welded scene edge.
pub type EdgeId = u32;
/// Index of a scene polygon.
pub type PolygonId = u32;

/// Welded vertices and edges of a scene.
#[derive(Clone, Debug, Default)]
pub struct Topology {
    vertices: Vec<DVec3>,
    /// Endpoints of each edge, smaller vertex id first.
    edges: Vec<[VertexId; 2]>,
    /// Polygons sharing each edge.
    edge_polygons: Vec<Vec<PolygonId>>,
    /// Vertex ids of each polygon, in its vertex order.
    polygon_vertices: Vec<Vec<VertexId>>,
    /// Edge ids of each polygon: edge `k` joins polygon vertices `k` and `k + 1`.
    polygon_edges: Vec<Vec<EdgeId>>,
    /// Object id of each polygon.
    polygon_object: Vec<u32>,
    /// The first polygon with the same welded vertices as each (itself if
    /// none comes before it): [`Topology::coincident`].
    polygon_twin: Vec<PolygonId>,
    /// Edges incident to each vertex.
    vertex_edges: Vec<Vec<EdgeId>>,
    /// The two polygons of each edge that is a fold ([`Topology::fold`]).
    folds: Vec<Option<[PolygonId; 2]>>,
    /// The closed solid of each polygon ([`Topology::solid`]).
    polygon_solid: Vec<Option<u32>>,
    /// Bounding box (min, max) of each closed solid's vertices.
    solid_bounds: Vec<[DVec3; 2]>,
    /// Signed volume of each closed solid (positive: its polygons' normals
    /// point out of it).
    solid_volume: Vec<f64>,
    /// The convex closed solid each polygon lies strictly inside, if any
    /// ([`Topology::buried_in`]).
    buried_in: Vec<Option<u32>>,
    /// The parts of each edge strictly inside a convex closed solid
    /// ([`Topology::edge_inside`]).
    edge_inside: Vec<Vec<(f64, f64, u32)>>,
    /// The convex closed solid each vertex lies strictly inside, if any.
    vertex_inside: Vec<Option<u32>>,
}

impl Topology {
    /// Weld coincident vertices (closer than `tol.weld`) of all polygons, given
    /// as their vertices and explicit object ids; replace the coordinates by
    /// one representative, and identify shared edges. Polygons without an
    /// explicit object id get the id of their connected component (polygons
    /// sharing an edge are one object).
    ///
    /// ```
    /// use glam::DVec3;
    /// use penumbra::{geometry::Tolerance, topology::Topology};
    /// let quad = |x: f64| vec![
    ///     DVec3::new(x, 0.0, 0.0), DVec3::new(x + 1.0, 0.0, 0.0),
    ///     DVec3::new(x + 1.0, 1.0, 0.0), DVec3::new(x, 1.0, 0.0),
    /// ];
    /// let mut polygons = [quad(0.0), quad(1.0)];
    /// let tol = Tolerance::for_diameter(3.0).unwrap();
    /// let topo = Topology::weld(polygons.iter_mut().map(|p| (p.as_mut_slice(), None)), &tol);
    /// assert_eq!(topo.edge_count(), 7); // the side at x = 1 is shared
    /// ```
    pub fn weld<'a>(
        polygons: impl IntoIterator<Item = (&'a mut [DVec3], Option<u32>)>,
        tol: &Tolerance,
    ) -> Topology {
        let mut topo = Topology::default();
        let mut welder = Welder::new(tol.weld);
        let mut explicit_objects = Vec::new();
        for (pid, (vertices, object)) in polygons.into_iter().enumerate() {
            explicit_objects.push(object);
            let ids = welder.vertex_ids(&mut topo, vertices);
            let edges = welder.edge_ids(&mut topo, pid as PolygonId, &ids);
            topo.polygon_vertices.push(ids);
            topo.polygon_edges.push(edges);
        }
        topo.polygon_object = topo.objects(&explicit_objects);
        topo.polygon_twin = topo.twins(tol.planarity);
        topo.vertex_edges = topo.incident_edges();
        topo.folds = (0..topo.edges.len() as EdgeId)
            .map(|e| topo.find_fold(e))
            .collect();
        topo.find_solids();
        topo.find_inside(tol.point_on_polygon);
        topo
    }

    /// Whether polygons `a` and `b` are one polygon given twice, as exported
    /// models often have it: as many vertices, in any order or orientation,
    /// each within the planarity tolerance of one of the other's (and within
    /// a hundredth of either's shortest edge). A polygon is coincident with
    /// itself.
    ///
    /// Seen from a point of one, the other lies in its plane and hides
    /// nothing, even where the two are not planar (within the planarity
    /// tolerance) and the point, on the first's fitted plane, is a hair
    /// below the other's vertices, or one of the other's vertices lies a
    /// hair beyond the weld distance above it: the thin wedge between them
    /// would hide the light where it is thicker than a rounding error and
    /// not where it is thinner, with no event between.
    ///
    /// ```
    /// use glam::DVec3;
    /// use penumbra::{geometry::Tolerance, topology::Topology};
    /// let tri = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
    /// let mut polygons = [tri.clone(), tri.into_iter().rev().collect(), vec![DVec3::X, DVec3::Y, DVec3::Z]];
    /// let tol = Tolerance::for_diameter(2.0).unwrap();
    /// let topo = Topology::weld(polygons.iter_mut().map(|p| (p.as_mut_slice(), None)), &tol);
    /// assert!(topo.coincident(0, 1));
    /// assert!(!topo.coincident(0, 2));
    /// ```
    pub fn coincident(&self, a: PolygonId, b: PolygonId) -> bool {
        self.polygon_twin[a as usize] == self.polygon_twin[b as usize]
    }

    /// Number of welded vertices.
    pub fn vertex_count(&self) -> usize {
        self.vertices.len()
    }
    /// Number of welded edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }
    /// Number of distinct objects.
    pub fn object_count(&self) -> usize {
        let mut ids = self.polygon_object.clone();
        ids.sort_unstable();
        ids.dedup();
        ids.len()
    }
    /// Position of vertex `v`.
    #[inline]
    pub fn vertex(&self, v: VertexId) -> DVec3 {
        self.vertices[v as usize]
    }
    /// Endpoints of edge `e` (smaller id first).
    #[inline]
    pub fn edge(&self, e: EdgeId) -> [VertexId; 2] {
        self.edges[e as usize]
    }
    /// Whether edges `a` and `b` share an end vertex.
    #[inline]
    pub fn edges_touch(&self, a: EdgeId, b: EdgeId) -> bool {
        let eb = self.edge(b);
        self.edge(a).iter().any(|v| eb.contains(v))
    }
    /// Polygons that share edge `e`.
    pub fn edge_polygons(&self, e: EdgeId) -> &[PolygonId] {
        &self.edge_polygons[e as usize]
    }
    /// Vertex ids of polygon `p`.
    pub fn polygon_vertices(&self, p: PolygonId) -> &[VertexId] {
        &self.polygon_vertices[p as usize]
    }
    /// Edge ids of polygon `p` (edge `k` joins its vertices `k` and `k + 1`).
    pub fn polygon_edges(&self, p: PolygonId) -> &[EdgeId] {
        &self.polygon_edges[p as usize]
    }
    /// Edges incident to vertex `v`.
    pub fn vertex_edges(&self, v: VertexId) -> &[EdgeId] {
        &self.vertex_edges[v as usize]
    }
    /// Object id of polygon `p`.
    pub fn object(&self, p: PolygonId) -> u32 {
        self.polygon_object[p as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(x0: f64, x1: f64) -> Vec<DVec3> {
        vec![
            DVec3::new(x0, 0.0, 0.0),
            DVec3::new(x1, 0.0, 0.0),
            DVec3::new(x1, 1.0, 0.0),
            DVec3::new(x0, 1.0, 0.0),
        ]
    }

    #[test]
    fn shared_edge_is_one_edge_and_one_object() {
        let mut polys = [quad(0.0, 1.0), quad(1.0 + 1e-12, 2.0), quad(5.0, 6.0)];
        let topo = Topology::weld(
            polys.iter_mut().map(|p| (p.as_mut_slice(), None)),
            &Tolerance::for_diameter(6.0).unwrap(),
        );
        assert_eq!(topo.vertex_count(), 10);
        assert_eq!(topo.edge_count(), 11);
        let shared = topo.polygon_edges(0)[1];
        assert_eq!(topo.edge_polygons(shared), &[0, 1]);
        assert_eq!(
            polys[1][0], polys[0][1],
            "welded vertices are bitwise equal"
        );
        assert_eq!(topo.object(0), topo.object(1));
        assert_ne!(topo.object(0), topo.object(2));
        assert_eq!(topo.object_count(), 2);
    }

    /// The six faces of the unit cube, counter-clockwise seen from outside.
    fn cube() -> Vec<Vec<DVec3>> {
        let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
        vec![
            vec![p(0., 0., 0.), p(0., 1., 0.), p(1., 1., 0.), p(1., 0., 0.)],
            vec![p(0., 0., 1.), p(1., 0., 1.), p(1., 1., 1.), p(0., 1., 1.)],
            vec![p(0., 0., 0.), p(1., 0., 0.), p(1., 0., 1.), p(0., 0., 1.)],
            vec![p(0., 1., 0.), p(0., 1., 1.), p(1., 1., 1.), p(1., 1., 0.)],
            vec![p(0., 0., 0.), p(0., 0., 1.), p(0., 1., 1.), p(0., 1., 0.)],
            vec![p(1., 0., 0.), p(1., 1., 0.), p(1., 1., 1.), p(1., 0., 1.)],
        ]
    }

    fn welded(mut polygons: Vec<Vec<DVec3>>) -> Topology {
        let tol = Tolerance::for_diameter(4.0).unwrap();
        Topology::weld(polygons.iter_mut().map(|p| (p.as_mut_slice(), None)), &tol)
    }

    fn vertex_at(t: &Topology, x: DVec3) -> VertexId {
        (0..t.vertex_count() as VertexId)
            .find(|&v| t.vertex(v) == x)
            .unwrap()
    }

    #[test]
    fn a_closed_cube_is_folds_and_discs() {
        let t = welded(cube());
        assert!((0..t.edge_count() as EdgeId).all(|e| t.fold(e).is_some()));
        for v in 0..t.vertex_count() as VertexId {
            let mut fan = t.disc(v).expect("every corner is a disc");
            fan.sort_unstable();
            fan.dedup();
            assert_eq!(fan.len(), 3);
        }
    }

    #[test]
    fn open_flipped_and_pinched_corners_are_not_discs() {
        // Without its top face the cube's top corners are open.
        let mut open = cube();
        open.remove(1);
        let t = welded(open);
        assert!(t.disc(vertex_at(&t, DVec3::ONE)).is_none());
        assert!(t.disc(vertex_at(&t, DVec3::ZERO)).is_some());
        // One face turned inside out: its four edges are no folds, and no
        // corner of it is a disc.
        let mut flipped = cube();
        flipped[0].reverse();
        let t = welded(flipped);
        let folds = (0..t.edge_count() as EdgeId)
            .filter(|&e| t.fold(e).is_some())
            .count();
        assert_eq!(folds, 12 - 4);
        assert!(t.disc(vertex_at(&t, DVec3::ZERO)).is_none());
        // Two cubes touching at one corner: six polygons around it in two
        // separate fans.
        let mut two = cube();
        two.extend(
            cube()
                .into_iter()
                .map(|f| f.into_iter().map(|x| x + DVec3::ONE).collect()),
        );
        let t = welded(two);
        assert!(t.disc(vertex_at(&t, DVec3::ONE)).is_none());
        assert!(t.disc(vertex_at(&t, DVec3::ZERO)).is_some());
    }
}
