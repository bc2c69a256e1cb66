//! Adjacency (`docs/ARCHITECTURE.md`, *Scene and topology*): the edges at
//! each vertex, objects as connected components of polygons sharing edges,
//! and the local surface structure the events need: folds (edges of two
//! consistently oriented polygons) and discs (vertices surrounded by one
//! closed fan of polygons).

use std::collections::HashMap;

use glam::{DVec3, I64Vec3};

use super::{EdgeId, PolygonId, Topology, VertexId};
use crate::geometry::vertex_centroid;

/// The root of `i` in a union-find forest `parent`, halving the path on
/// the way.
pub(crate) fn root(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

impl Topology {
    /// The edges incident to each vertex, in edge order.
    pub(super) fn incident_edges(&self) -> Vec<Vec<EdgeId>> {
        let mut incident = vec![Vec::new(); self.vertices.len()];
        for (e, [a, b]) in self.edges.iter().enumerate() {
            incident[*a as usize].push(e as EdgeId);
            incident[*b as usize].push(e as EdgeId);
        }
        incident
    }

    /// For each polygon, one polygon of its group of near duplicates
    /// ([`Topology::coincident`]): polygons with as many vertices, each of
    /// them within `within` of a vertex of the other (and closer than a
    /// hundredth of either polygon's shortest edge, so that the small
    /// neighbours of a fine tessellation stay apart). A duplicate given with
    /// a vertex moved a rounding error beyond the weld distance, within the
    /// planarity tolerance, is still the same polygon.
    pub(super) fn twins(&self, within: f64) -> Vec<PolygonId> {
        let points: Vec<Vec<DVec3>> = self
            .polygon_vertices
            .iter()
            .map(|ids| ids.iter().map(|&v| self.vertex(v)).collect())
            .collect();
        let reach: Vec<f64> = points
            .iter()
            .map(|pts| {
                let shortest = (0..pts.len())
                    .map(|k| pts[k].distance(pts[(k + 1) % pts.len()]))
                    .fold(f64::INFINITY, f64::min);
                within.min(0.01 * shortest)
            })
            .collect();
        let cell_size = 2.0 * within;
        let cells: Vec<I64Vec3> = points
            .iter()
            .map(|pts| (vertex_centroid(pts) / cell_size).floor().as_i64vec3())
            .collect();
        let mut grid: HashMap<I64Vec3, Vec<usize>> = HashMap::new();
        for (p, &c) in cells.iter().enumerate() {
            grid.entry(c).or_default().push(p);
        }
        let near = |a: &[DVec3], b: &[DVec3], r: f64| {
            a.iter().all(|x| b.iter().any(|y| x.distance(*y) <= r))
        };
        let mut parent: Vec<usize> = (0..points.len()).collect();
        for (p, &c) in cells.iter().enumerate() {
            for d in (0..27).map(|k| I64Vec3::new(k % 3 - 1, k / 3 % 3 - 1, k / 9 - 1)) {
                for &o in grid.get(&(c + d)).into_iter().flatten() {
                    let (a, b, r) = (&points[p], &points[o], reach[p].min(reach[o]));
                    if o < p && a.len() == b.len() && near(a, b, r) && near(b, a, r) {
                        let (a, b) = (root(&mut parent, p), root(&mut parent, o));
                        parent[a.max(b)] = a.min(b);
                    }
                }
            }
        }
        (0..points.len())
            .map(|p| root(&mut parent, p) as PolygonId)
            .collect()
    }

    /// Object ids: explicit ones kept, the others numbered by connected component
    /// after the largest explicit id.
    pub(super) fn objects(&self, explicit: &[Option<u32>]) -> Vec<u32> {
        let n = explicit.len();
        let mut parent: Vec<usize> = (0..n).collect();
        for adj in &self.edge_polygons {
            for w in adj.windows(2) {
                let (a, b) = (
                    root(&mut parent, w[0] as usize),
                    root(&mut parent, w[1] as usize),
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
                    let root = root(&mut parent, i);
                    *component_id.entry(root).or_insert_with(|| {
                        next += 1;
                        next - 1
                    })
                }
            })
            .collect()
    }

    /// The two polygons of edge `e` if it is a *fold*: an edge of exactly two
    /// polygons that run along it in opposite directions (consistently
    /// oriented), so their right-hand normals point to the same side of the
    /// surface they form. `None` for a boundary, non-manifold or
    /// inconsistently oriented edge.
    ///
    /// ```
    /// use glam::DVec3;
    /// use penumbra::{geometry::Tolerance, topology::Topology};
    /// let (o, x, y, z) = (DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z);
    /// let mut tris = [vec![o, y, x], vec![o, x, z]]; // share o-x, opposite ways
    /// let tol = Tolerance::for_diameter(2.0).unwrap();
    /// let topo = Topology::weld(tris.iter_mut().map(|p| (p.as_mut_slice(), None)), &tol);
    /// let shared = topo.polygon_edges(0)[2]; // x back to o
    /// assert_eq!(topo.fold(shared), Some([0, 1]));
    /// assert_eq!(topo.fold(topo.polygon_edges(0)[0]), None); // a boundary edge
    /// ```
    pub fn fold(&self, e: EdgeId) -> Option<[PolygonId; 2]> {
        self.folds[e as usize]
    }

    pub(super) fn find_fold(&self, e: EdgeId) -> Option<[PolygonId; 2]> {
        let &[p, q] = self.edge_polygons[e as usize].as_slice() else {
            return None;
        };
        let [a, b] = self.edges[e as usize];
        (self.runs_forward(p, a, b)? != self.runs_forward(q, a, b)?).then_some([p, q])
    }

    /// Whether polygon `p` runs along its edge from `a` to `b` (`None` if
    /// `a`-`b` is not one of its edges).
    fn runs_forward(&self, p: PolygonId, a: VertexId, b: VertexId) -> Option<bool> {
        let vs = &self.polygon_vertices[p as usize];
        let n = vs.len();
        (0..n).find_map(|k| match (vs[k], vs[(k + 1) % n]) {
            (x, y) if x == a && y == b => Some(true),
            (x, y) if x == b && y == a => Some(false),
            _ => None,
        })
    }

    /// The polygons around vertex `v` if they form a *disc*: every edge at
    /// `v` is a [`fold`](Self::fold), and going from polygon to polygon
    /// across them visits each once and comes back (one closed fan, not two
    /// cones touching at `v`). `None` otherwise.
    pub fn disc(&self, v: VertexId) -> Option<Vec<PolygonId>> {
        let edges = &self.vertex_edges[v as usize];
        let folds: Vec<[PolygonId; 2]> =
            edges.iter().map(|&e| self.fold(e)).collect::<Option<_>>()?;
        if folds.len() < 3 {
            return None;
        }
        let mut fan = vec![folds[0][0]];
        let (mut at, mut via) = (folds[0][1], 0);
        while at != fan[0] {
            if fan.len() > folds.len() {
                return None;
            }
            fan.push(at);
            // The other fold of polygon `at` at `v`.
            via = (0..folds.len()).find(|&k| k != via && folds[k].contains(&at))?;
            at = if folds[via][0] == at {
                folds[via][1]
            } else {
                folds[via][0]
            };
        }
        (fan.len() == folds.len()).then_some(fan)
    }
}
