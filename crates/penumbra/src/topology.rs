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
        topo.folds = (0..topo.edges.len() as EdgeId)
            .map(|e| topo.find_fold(e))
            .collect();
        topo.find_solids();
        topo.find_inside(tol.point_on_polygon);
        topo
    }

    /// What lies strictly inside a convex closed solid other than its own,
    /// farther than `margin` inside each of the solid's planes: every polygon
    /// wholly so ([`Topology::buried_in`]), and the parts of every edge
    /// ([`Topology::edge_inside`]) and the vertices ([`Topology::vertex_inside`])
    /// so. A union of interpenetrating closed parts (a character's limbs in
    /// its body) buries many polygons and edges, and many more in part.
    fn find_inside(&mut self, margin: f64) {
        let n = self.polygon_vertices.len();
        self.buried_in = vec![None; n];
        self.edge_inside = vec![Vec::new(); self.edges.len()];
        self.vertex_inside = vec![None; self.vertices.len()];
        if self.solid_bounds.is_empty() {
            return;
        }
        let mut solid_polygons = vec![Vec::new(); self.solid_bounds.len()];
        for (p, s) in self.polygon_solid.iter().enumerate() {
            if let Some(s) = s {
                solid_polygons[*s as usize].push(p);
            }
        }
        let bounds = |p: usize| {
            self.polygon_vertices[p].iter().fold(
                [DVec3::INFINITY, DVec3::NEG_INFINITY],
                |[lo, hi], &v| {
                    let x = self.vertices[v as usize];
                    [lo.min(x), hi.max(x)]
                },
            )
        };
        let boxes: Vec<[DVec3; 2]> = (0..n).map(bounds).collect();
        // Polygons by their smallest x: those narrower than the widest solid
        // that meet a solid's box start in the slab of that box widened by
        // that width, found by binary search (a grid of boxes stays fast);
        // the few wider ones (a floor, a wall) are tried against every solid.
        let widest = self
            .solid_bounds
            .iter()
            .map(|[lo, hi]| hi.x - lo.x)
            .fold(0.0, f64::max);
        let (mut narrow, wide): (Vec<usize>, Vec<usize>) =
            (0..n).partition(|&p| boxes[p][1].x - boxes[p][0].x <= widest);
        narrow.sort_by(|&a, &b| boxes[a][0].x.total_cmp(&boxes[b][0].x));
        let mut seen = vec![u32::MAX; self.edges.len()];
        for s in 0..self.solid_bounds.len() as u32 {
            let [lo, hi] = self.solid_bounds[s as usize];
            let meets_box = |p: usize| {
                let [a, b] = boxes[p];
                self.polygon_solid[p] != Some(s) && a.cmplt(hi).all() && b.cmpgt(lo).all()
            };
            let first = narrow.partition_point(|&p| boxes[p][0].x <= lo.x - widest);
            let candidates: Vec<usize> = narrow[first..]
                .iter()
                .take_while(|&&p| boxes[p][0].x < hi.x)
                .chain(&wide)
                .copied()
                .filter(|&p| meets_box(p))
                .collect();
            if candidates.is_empty() {
                continue;
            }
            let Some(planes) = self.convex_planes(&solid_polygons[s as usize], margin) else {
                continue;
            };
            let strictly_inside = |x: DVec3| planes.iter().all(|(n, c)| n.dot(x) - c < -margin);
            for p in candidates {
                if self.buried_in[p].is_none()
                    && self.polygon_vertices[p]
                        .iter()
                        .all(|&v| strictly_inside(self.vertices[v as usize]))
                {
                    self.buried_in[p] = Some(s);
                }
                for &e in &self.polygon_edges[p] {
                    if std::mem::replace(&mut seen[e as usize], s) == s {
                        continue;
                    }
                    let [a, b] = self.edges[e as usize];
                    let ends = [a, b].map(|v| self.vertices[v as usize]);
                    let Some((t0, t1)) = segment_inside(&planes, ends, margin) else {
                        continue;
                    };
                    self.edge_inside[e as usize].push((t0, t1, s));
                    for (t, v) in [(t0, a), (1.0 - t1, b)] {
                        if t == 0.0 && strictly_inside(self.vertices[v as usize]) {
                            self.vertex_inside[v as usize].get_or_insert(s);
                        }
                    }
                }
            }
        }
    }

    /// The outward planes (unit normal, offset) of the closed solid made of
    /// `polygons` if it is convex: every vertex of it within `margin` inside
    /// every plane.
    fn convex_planes(&self, polygons: &[usize], margin: f64) -> Option<Vec<(DVec3, f64)>> {
        let s = self.polygon_solid[*polygons.first()?]?;
        let sign = if self.solid_faces_out(s) { 1.0 } else { -1.0 };
        let mut planes = Vec::with_capacity(polygons.len());
        for &p in polygons {
            let vs: Vec<DVec3> = self.polygon_vertices[p]
                .iter()
                .map(|&v| self.vertices[v as usize])
                .collect();
            // Newell's normal: right-handed, robust for any planar polygon.
            let newell = (0..vs.len()).fold(DVec3::ZERO, |acc, k| {
                acc + vs[k].cross(vs[(k + 1) % vs.len()])
            });
            let normal = (newell * sign).try_normalize()?;
            let centroid = vs.iter().sum::<DVec3>() / vs.len() as f64;
            planes.push((normal, normal.dot(centroid)));
        }
        let mut vertices: Vec<u32> = polygons
            .iter()
            .flat_map(|&p| self.polygon_vertices[p].iter().copied())
            .collect();
        vertices.sort_unstable();
        vertices.dedup();
        let convex = planes.iter().all(|(n, c)| {
            vertices
                .iter()
                .all(|&v| n.dot(self.vertices[v as usize]) - c <= margin)
        });
        convex.then_some(planes)
    }

    /// Groups polygons joined by folds; a group whose every edge is a fold
    /// is a closed solid.
    fn find_solids(&mut self) {
        let n = self.polygon_vertices.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for [a, b] in self.folds.iter().flatten() {
            let (a, b) = (
                find(&mut parent, *a as usize),
                find(&mut parent, *b as usize),
            );
            parent[a] = b;
        }
        let mut closed = vec![true; n];
        for p in 0..n {
            if self.polygon_edges[p]
                .iter()
                .any(|&e| self.folds[e as usize].is_none())
            {
                let root = find(&mut parent, p);
                closed[root] = false;
            }
        }
        let mut ids: HashMap<usize, u32> = HashMap::new();
        self.polygon_solid = (0..n)
            .map(|p| {
                let root = find(&mut parent, p);
                closed[root].then(|| {
                    let next = ids.len() as u32;
                    *ids.entry(root).or_insert(next)
                })
            })
            .collect();
        self.solid_bounds = vec![[DVec3::INFINITY, DVec3::NEG_INFINITY]; ids.len()];
        self.solid_volume = vec![0.0; ids.len()];
        for (p, solid) in self.polygon_solid.iter().enumerate() {
            if let Some(s) = solid {
                let b = &mut self.solid_bounds[*s as usize];
                for &v in &self.polygon_vertices[p] {
                    let x = self.vertices[v as usize];
                    *b = [b[0].min(x), b[1].max(x)];
                }
            }
        }
        // Divergence theorem over a fan of each polygon, about a corner of
        // the solid's box so that far from the origin the terms stay small.
        for (p, solid) in self.polygon_solid.iter().enumerate() {
            if let Some(s) = solid {
                let o = self.solid_bounds[*s as usize][0];
                let at = |k: usize| self.vertices[self.polygon_vertices[p][k] as usize] - o;
                self.solid_volume[*s as usize] += (1..self.polygon_vertices[p].len() - 1)
                    .map(|k| at(0).dot(at(k).cross(at(k + 1))) / 6.0)
                    .sum::<f64>();
            }
        }
    }

    /// The closed solid polygon `p` belongs to: the polygons joined to it by
    /// folds ([`Topology::fold`]), if every edge among them is a fold (a
    /// closed, consistently oriented surface with no boundary). `None` for a
    /// polygon of an open or inconsistently oriented surface.
    ///
    /// ```
    /// use glam::DVec3;
    /// use penumbra::{geometry::Tolerance, topology::Topology};
    /// let (o, x, y, z) = (DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z);
    /// // A tetrahedron, every face counter-clockwise seen from outside.
    /// let mut faces = [vec![o, y, x], vec![o, x, z], vec![o, z, y], vec![x, y, z]];
    /// let tol = Tolerance::for_diameter(2.0).unwrap();
    /// let topo = Topology::weld(faces.iter_mut().map(|p| (p.as_mut_slice(), None)), &tol);
    /// assert!((0..4).all(|p| topo.solid(p) == Some(0)));
    /// let mut open = [vec![o, y, x], vec![o, x, z]];
    /// let topo = Topology::weld(open.iter_mut().map(|p| (p.as_mut_slice(), None)), &tol);
    /// assert_eq!(topo.solid(0), None);
    /// ```
    pub fn solid(&self, p: PolygonId) -> Option<u32> {
        self.polygon_solid[p as usize]
    }

    /// Bounding box (min, max) of closed solid `s`'s vertices.
    pub fn solid_bounds(&self, s: u32) -> [DVec3; 2] {
        self.solid_bounds[s as usize]
    }

    /// Whether the polygons of closed solid `s` have their right-hand
    /// normals pointing out of it (its signed volume is positive).
    ///
    /// ```
    /// use glam::DVec3;
    /// use penumbra::{geometry::Tolerance, topology::Topology};
    /// let (o, x, y, z) = (DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z);
    /// let mut out = [vec![o, y, x], vec![o, x, z], vec![o, z, y], vec![x, y, z]];
    /// let tol = Tolerance::for_diameter(2.0).unwrap();
    /// let topo = Topology::weld(out.iter_mut().map(|p| (p.as_mut_slice(), None)), &tol);
    /// assert!(topo.solid_faces_out(0));
    /// for f in &mut out {
    ///     f.reverse();
    /// }
    /// let topo = Topology::weld(out.iter_mut().map(|p| (p.as_mut_slice(), None)), &tol);
    /// assert!(!topo.solid_faces_out(0));
    /// ```
    pub fn solid_faces_out(&self, s: u32) -> bool {
        self.solid_volume[s as usize] > 0.0
    }

    /// The convex closed solid polygon `p` lies strictly inside, if any: a
    /// solid other than its own with every vertex of `p` inside each of its
    /// planes beyond the point-on-polygon tolerance. Every line through a
    /// point of `p` crosses that solid's interior.
    ///
    /// ```
    /// use glam::DVec3;
    /// use penumbra::{geometry::Tolerance, topology::Topology};
    /// let (o, x, y, z) = (DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z);
    /// let tet = |s: f64, c: DVec3| {
    ///     [vec![o, y, x], vec![o, x, z], vec![o, z, y], vec![x, y, z]]
    ///         .map(|f| f.into_iter().map(|v| v * s + c).collect::<Vec<_>>())
    /// };
    /// let mut faces: Vec<Vec<DVec3>> = tet(3.0, DVec3::ZERO).into_iter().collect();
    /// faces.extend(tet(0.5, DVec3::splat(0.2))); // a small one inside the big one
    /// let tol = Tolerance::for_diameter(6.0).unwrap();
    /// let topo = Topology::weld(faces.iter_mut().map(|p| (p.as_mut_slice(), None)), &tol);
    /// assert_eq!(topo.buried_in(0), None);
    /// assert!((4..8).all(|p| topo.buried_in(p) == topo.solid(0)));
    /// ```
    pub fn buried_in(&self, p: PolygonId) -> Option<u32> {
        self.buried_in[p as usize]
    }

    /// The parts of edge `e` strictly inside a convex closed solid other than
    /// its own (beyond the point-on-polygon tolerance inside each of its
    /// planes), as parameter intervals `(t0, t1)` from the edge's first end
    /// ([`Topology::edge`]) to its second, with the solid. A line crossing
    /// the edge there crosses that solid's interior.
    ///
    /// ```
    /// use glam::DVec3;
    /// use penumbra::{geometry::Tolerance, topology::Topology};
    /// let (o, x, y, z) = (DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z);
    /// let mut faces: Vec<Vec<DVec3>> = [vec![o, y, x], vec![o, x, z], vec![o, z, y], vec![x, y, z]]
    ///     .map(|f| f.into_iter().map(|v| v * 3.0).collect())
    ///     .into();
    /// // A triangle poking out of the tetrahedron: one vertex inside it.
    /// let (a, b) = (DVec3::splat(0.5), DVec3::new(0.5, 0.5, -2.0));
    /// faces.push(vec![a, b, b + DVec3::X]);
    /// let tol = Tolerance::for_diameter(8.0).unwrap();
    /// let topo = Topology::weld(faces.iter_mut().map(|p| (p.as_mut_slice(), None)), &tol);
    /// let e = topo.polygon_edges(4)[0]; // from a to b
    /// let [(t0, t1, s)] = topo.edge_inside(e)[..] else { panic!() };
    /// assert_eq!(Some(s), topo.solid(0));
    /// let from_a = if topo.vertex(topo.edge(e)[0]) == a { (t0, t1) } else { (1.0 - t1, 1.0 - t0) };
    /// assert_eq!(from_a.0, 0.0);
    /// assert!((from_a.1 - 0.5 / 2.5).abs() < 1e-6); // leaves at z = 0
    /// assert!(topo.buried_in(4).is_none());
    /// assert_eq!(topo.vertex_inside(topo.polygon_vertices(4)[0]), topo.solid(0));
    /// ```
    pub fn edge_inside(&self, e: EdgeId) -> &[(f64, f64, u32)] {
        &self.edge_inside[e as usize]
    }

    /// The convex closed solid vertex `v` lies strictly inside (beyond the
    /// point-on-polygon tolerance inside each of its planes), if any
    /// ([`Topology::edge_inside`]).
    pub fn vertex_inside(&self, v: VertexId) -> Option<u32> {
        self.vertex_inside[v as usize]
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

    fn find_fold(&self, e: EdgeId) -> Option<[PolygonId; 2]> {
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

/// The parameter interval of the segment `ends` lying beyond `margin` inside
/// every plane (outward unit normal, offset) of a convex solid, if any
/// (Cyrus-Beck clipping: each plane bounds the interval on one side).
fn segment_inside(planes: &[(DVec3, f64)], ends: [DVec3; 2], margin: f64) -> Option<(f64, f64)> {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (n, c) in planes {
        // f(t) = fa + t (fb - fa) < 0 inside.
        let (fa, fb) = (n.dot(ends[0]) - c + margin, n.dot(ends[1]) - c + margin);
        if fa >= 0.0 && fb >= 0.0 {
            return None;
        }
        if fa < 0.0 && fb < 0.0 {
            continue;
        }
        let t = fa / (fa - fb);
        if fa < 0.0 {
            t1 = t1.min(t);
        } else {
            t0 = t0.max(t);
        }
        if t0 >= t1 {
            return None;
        }
    }
    Some((t0, t1))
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
