//! Scene topology: welded vertices and edges, edge-polygon adjacency, objects
//! (`docs/ARCHITECTURE.md`, *Scene and topology*).
//!
//! Generators of visual events and labels of backprojections refer to the ids
//! defined here, so a silhouette edge shared by two polygons has one name.

use std::collections::HashMap;

use glam::DVec3;

use crate::geometry::Tolerance;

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
    /// Edges incident to each vertex.
    vertex_edges: Vec<Vec<EdgeId>>,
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
        let cell = (tol.weld * 4.0).max(f64::MIN_POSITIVE);
        let key = |p: DVec3| {
            let q = (p / cell).floor();
            (q.x as i64, q.y as i64, q.z as i64)
        };
        let mut grid: HashMap<(i64, i64, i64), Vec<VertexId>> = HashMap::new();
        let mut topo = Topology::default();
        let mut edge_index: HashMap<[VertexId; 2], EdgeId> = HashMap::new();
        let mut explicit_objects = Vec::new();
        for (pid, (vertices, object)) in polygons.into_iter().enumerate() {
            explicit_objects.push(object);
            let mut ids = Vec::with_capacity(vertices.len());
            for v in vertices.iter_mut() {
                let (kx, ky, kz) = key(*v);
                let mut found = None;
                'search: for dx in -1..=1 {
                    for dy in -1..=1 {
                        for dz in -1..=1 {
                            if let Some(list) = grid.get(&(kx + dx, ky + dy, kz + dz)) {
                                if let Some(&id) = list.iter().find(|&&id| {
                                    topo.vertices[id as usize].distance(*v) <= tol.weld
                                }) {
                                    found = Some(id);
                                    break 'search;
                                }
                            }
                        }
                    }
                }
                let id = found.unwrap_or_else(|| {
                    let id = topo.vertices.len() as VertexId;
                    topo.vertices.push(*v);
                    grid.entry((kx, ky, kz)).or_default().push(id);
                    id
                });
                *v = topo.vertices[id as usize];
                ids.push(id);
            }
            let n = ids.len();
            let mut edges = Vec::with_capacity(n);
            for k in 0..n {
                let (a, b) = (ids[k], ids[(k + 1) % n]);
                let ek = [a.min(b), a.max(b)];
                let id = *edge_index.entry(ek).or_insert_with(|| {
                    topo.edges.push(ek);
                    topo.edge_polygons.push(Vec::new());
                    (topo.edges.len() - 1) as EdgeId
                });
                topo.edge_polygons[id as usize].push(pid as PolygonId);
                edges.push(id);
            }
            topo.polygon_vertices.push(ids);
            topo.polygon_edges.push(edges);
        }
        topo.polygon_object = topo.objects(&explicit_objects);
        topo.vertex_edges = vec![Vec::new(); topo.vertices.len()];
        for (e, [a, b]) in topo.edges.iter().enumerate() {
            topo.vertex_edges[*a as usize].push(e as EdgeId);
            topo.vertex_edges[*b as usize].push(e as EdgeId);
        }
        topo
    }

    /// Object ids: explicit ones kept, the others numbered by connected component
    /// after the largest explicit id.
    fn objects(&self, explicit: &[Option<u32>]) -> Vec<u32> {
        let n = explicit.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for adj in &self.edge_polygons {
            for w in adj.windows(2) {
                let (a, b) = (
                    find(&mut parent, w[0] as usize),
                    find(&mut parent, w[1] as usize),
                );
                parent[a] = b;
            }
        }
        let mut next = explicit.iter().flatten().max().map_or(0, |m| m + 1);
        let mut component_id: HashMap<usize, u32> = HashMap::new();
        (0..n)
            .map(|i| match explicit[i] {
                Some(id) => id,
                None => {
                    let root = find(&mut parent, i);
                    *component_id.entry(root).or_insert_with(|| {
                        next += 1;
                        next - 1
                    })
                }
            })
            .collect()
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
}
