//! Welding (`docs/ARCHITECTURE.md`, *Scene and topology*, *Geometric ids*):
//! vertices closer than the weld tolerance become one vertex with one id and
//! one position, and the sides of polygons joining the same two vertices one
//! edge, so that events and labels (Sec. II-B) name each geometric feature
//! once.

use std::collections::HashMap;

use glam::DVec3;

use super::{EdgeId, PolygonId, Topology, VertexId};

/// The state of a weld in progress: a grid of the vertices kept so far
/// (cells of four weld distances, so that a vertex's match lies in its cell
/// or a neighbouring one) and the edges found so far by their end ids.
pub(super) struct Welder {
    weld: f64,
    cell: f64,
    grid: HashMap<(i64, i64, i64), Vec<VertexId>>,
    edge_index: HashMap<[VertexId; 2], EdgeId>,
}

impl Welder {
    /// A weld of vertices closer than `weld`.
    pub(super) fn new(weld: f64) -> Welder {
        Welder {
            weld,
            cell: (weld * 4.0).max(f64::MIN_POSITIVE),
            grid: HashMap::new(),
            edge_index: HashMap::new(),
        }
    }

    /// The grid cell of point `p`.
    fn key(&self, p: DVec3) -> (i64, i64, i64) {
        let q = (p / self.cell).floor();
        (q.x as i64, q.y as i64, q.z as i64)
    }

    /// The first kept vertex within the weld distance of `v`, searching the
    /// cell `(kx, ky, kz)` of `v` and its neighbours.
    fn find(&self, topo: &Topology, v: DVec3, (kx, ky, kz): (i64, i64, i64)) -> Option<VertexId> {
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = self.grid.get(&(kx + dx, ky + dy, kz + dz)) {
                        if let Some(&id) = list
                            .iter()
                            .find(|&&id| topo.vertices[id as usize].distance(v) <= self.weld)
                        {
                            return Some(id);
                        }
                    }
                }
            }
        }
        None
    }

    /// The ids of a polygon's `vertices`, each welded to a vertex kept
    /// before or kept as a new one; every coordinate is replaced by its
    /// vertex's representative, so welded vertices are bitwise equal.
    pub(super) fn vertex_ids(
        &mut self,
        topo: &mut Topology,
        vertices: &mut [DVec3],
    ) -> Vec<VertexId> {
        let mut ids = Vec::with_capacity(vertices.len());
        for v in vertices.iter_mut() {
            let key = self.key(*v);
            let id = self.find(topo, *v, key).unwrap_or_else(|| {
                let id = topo.vertices.len() as VertexId;
                topo.vertices.push(*v);
                self.grid.entry(key).or_default().push(id);
                id
            });
            *v = topo.vertices[id as usize];
            ids.push(id);
        }
        ids
    }

    /// The edge ids of polygon `pid` with vertex ids `ids` (edge `k` joins
    /// vertices `k` and `k + 1`): an edge already found for the same two
    /// vertices is shared, and records `pid` among its polygons.
    pub(super) fn edge_ids(
        &mut self,
        topo: &mut Topology,
        pid: PolygonId,
        ids: &[VertexId],
    ) -> Vec<EdgeId> {
        let n = ids.len();
        let mut edges = Vec::with_capacity(n);
        for k in 0..n {
            let (a, b) = (ids[k], ids[(k + 1) % n]);
            let ek = [a.min(b), a.max(b)];
            let id = *self.edge_index.entry(ek).or_insert_with(|| {
                topo.edges.push(ek);
                topo.edge_polygons.push(Vec::new());
                (topo.edges.len() - 1) as EdgeId
            });
            topo.edge_polygons[id as usize].push(pid);
            edges.push(id);
        }
        edges
    }
}
