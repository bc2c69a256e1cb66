//! What lies buried inside convex closed solids (`docs/ARCHITECTURE.md`,
//! *Scene and topology*): polygons wholly inside one, the parts of edges and
//! the vertices inside one. A line through such a point crosses the solid's
//! interior, so no event there is seen (a union of interpenetrating closed
//! parts, a character's limbs in its body, buries many polygons and edges,
//! and many more in part).

use glam::DVec3;

use super::{EdgeId, PolygonId, Topology, VertexId};

/// Outward planes of a convex solid: unit normal and offset.
type Planes = [(DVec3, f64)];

impl Topology {
    /// What lies strictly inside a convex closed solid other than its own,
    /// farther than `margin` inside each of the solid's planes: every polygon
    /// wholly so ([`Topology::buried_in`]), and the parts of every edge
    /// ([`Topology::edge_inside`]) and the vertices ([`Topology::vertex_inside`])
    /// so. A union of interpenetrating closed parts (a character's limbs in
    /// its body) buries many polygons and edges, and many more in part.
    pub(super) fn find_inside(&mut self, margin: f64) {
        let n = self.polygon_vertices.len();
        self.buried_in = vec![None; n];
        self.edge_inside = vec![Vec::new(); self.edges.len()];
        self.vertex_inside = vec![None; self.vertices.len()];
        if self.solid_bounds.is_empty() {
            return;
        }
        let solid_polygons = self.solid_polygons();
        let sweep = BoxSweep::new(self);
        let mut seen = vec![u32::MAX; self.edges.len()];
        for s in 0..self.solid_bounds.len() as u32 {
            let candidates = sweep.meeting(self, s);
            if candidates.is_empty() {
                continue;
            }
            let Some(planes) = self.convex_planes(&solid_polygons[s as usize], margin) else {
                continue;
            };
            self.bury(s, &planes, &candidates, margin, &mut seen);
        }
    }

    /// The polygons of each closed solid, in polygon order.
    fn solid_polygons(&self) -> Vec<Vec<usize>> {
        let mut solid_polygons = vec![Vec::new(); self.solid_bounds.len()];
        for (p, s) in self.polygon_solid.iter().enumerate() {
            if let Some(s) = s {
                solid_polygons[*s as usize].push(p);
            }
        }
        solid_polygons
    }

    /// Bounding box (min, max) of polygon `p`'s vertices.
    fn polygon_box(&self, p: usize) -> [DVec3; 2] {
        self.polygon_vertices[p].iter().fold(
            [DVec3::INFINITY, DVec3::NEG_INFINITY],
            |[lo, hi], &v| {
                let x = self.vertices[v as usize];
                [lo.min(x), hi.max(x)]
            },
        )
    }

    /// Record what of the `candidates` lies strictly inside convex solid `s`
    /// (outward `planes`): each candidate polygon wholly inside it, and the
    /// parts of their edges (each edge once per solid: `seen`) and the
    /// vertices inside it.
    fn bury(
        &mut self,
        s: u32,
        planes: &Planes,
        candidates: &[usize],
        margin: f64,
        seen: &mut [u32],
    ) {
        for &p in candidates {
            if self.buried_in[p].is_none()
                && self.polygon_vertices[p]
                    .iter()
                    .all(|&v| strictly_inside(planes, self.vertices[v as usize], margin))
            {
                self.buried_in[p] = Some(s);
            }
            for k in 0..self.polygon_edges[p].len() {
                let e = self.polygon_edges[p][k];
                if std::mem::replace(&mut seen[e as usize], s) == s {
                    continue;
                }
                self.bury_edge(e, s, planes, margin);
            }
        }
    }

    /// Record the part of edge `e` strictly inside convex solid `s`, and its
    /// ends if they are.
    fn bury_edge(&mut self, e: EdgeId, s: u32, planes: &Planes, margin: f64) {
        let [a, b] = self.edges[e as usize];
        let ends = [a, b].map(|v| self.vertices[v as usize]);
        let Some((t0, t1)) = segment_inside(planes, ends, margin) else {
            return;
        };
        self.edge_inside[e as usize].push((t0, t1, s));
        for (t, v) in [(t0, a), (1.0 - t1, b)] {
            if t == 0.0 && strictly_inside(planes, self.vertices[v as usize], margin) {
                self.vertex_inside[v as usize].get_or_insert(s);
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
}

/// Whether `x` lies beyond `margin` inside every one of `planes`.
fn strictly_inside(planes: &Planes, x: DVec3, margin: f64) -> bool {
    planes.iter().all(|(n, c)| n.dot(x) - c < -margin)
}

/// The polygons' boxes sorted for a sweep along x: those narrower than the
/// widest solid that meet a solid's box start in the slab of that box
/// widened by that width, found by binary search (a grid of boxes stays
/// fast); the few wider ones (a floor, a wall) are tried against every solid.
struct BoxSweep {
    boxes: Vec<[DVec3; 2]>,
    widest: f64,
    /// The polygons no wider than `widest`, by their smallest x.
    narrow: Vec<usize>,
    /// The others.
    wide: Vec<usize>,
}

impl BoxSweep {
    /// The sweep over every polygon of `topo`.
    fn new(topo: &Topology) -> BoxSweep {
        let n = topo.polygon_vertices.len();
        let boxes: Vec<[DVec3; 2]> = (0..n).map(|p| topo.polygon_box(p)).collect();
        let widest = topo
            .solid_bounds
            .iter()
            .map(|[lo, hi]| hi.x - lo.x)
            .fold(0.0, f64::max);
        let (mut narrow, wide): (Vec<usize>, Vec<usize>) =
            (0..n).partition(|&p| boxes[p][1].x - boxes[p][0].x <= widest);
        narrow.sort_by(|&a, &b| boxes[a][0].x.total_cmp(&boxes[b][0].x));
        BoxSweep {
            boxes,
            widest,
            narrow,
            wide,
        }
    }

    /// The polygons of other solids (or none) whose boxes meet the box of
    /// solid `s` of `topo`.
    fn meeting(&self, topo: &Topology, s: u32) -> Vec<usize> {
        let [lo, hi] = topo.solid_bounds[s as usize];
        let boxes = &self.boxes;
        let meets_box = |p: usize| {
            let [a, b] = boxes[p];
            topo.polygon_solid[p] != Some(s) && a.cmplt(hi).all() && b.cmpgt(lo).all()
        };
        let first = self
            .narrow
            .partition_point(|&p| boxes[p][0].x <= lo.x - self.widest);
        self.narrow[first..]
            .iter()
            .take_while(|&&p| boxes[p][0].x < hi.x)
            .chain(&self.wide)
            .copied()
            .filter(|&p| meets_box(p))
            .collect()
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
