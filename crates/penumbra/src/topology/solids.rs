//! Closed solids (`docs/ARCHITECTURE.md`, *Scene and topology*): the groups
//! of polygons joined by folds whose every edge is a fold, a closed,
//! consistently oriented surface, with their bounding boxes and signed
//! volumes (which side their normals face).

use std::collections::HashMap;

use glam::DVec3;

use super::adjacency::root;
use super::{PolygonId, Topology};

impl Topology {
    /// Groups polygons joined by folds; a group whose every edge is a fold
    /// is a closed solid. Sets each polygon's solid, then each solid's
    /// bounds and volume.
    pub(super) fn find_solids(&mut self) {
        self.polygon_solid = self.closed_fold_groups();
        let solids = self
            .polygon_solid
            .iter()
            .flatten()
            .max()
            .map_or(0, |&s| s as usize + 1);
        self.solid_bounds = self.solid_boxes(solids);
        self.solid_volume = self.solid_volumes(solids);
    }

    /// The solid of each polygon: the groups of polygons joined by folds,
    /// numbered in the order of their first polygon, `None` for a group
    /// with an edge that is no fold.
    fn closed_fold_groups(&self) -> Vec<Option<u32>> {
        let n = self.polygon_vertices.len();
        let mut parent: Vec<usize> = (0..n).collect();
        for [a, b] in self.folds.iter().flatten() {
            let (a, b) = (
                root(&mut parent, *a as usize),
                root(&mut parent, *b as usize),
            );
            parent[a] = b;
        }
        let mut closed = vec![true; n];
        for p in 0..n {
            if self.polygon_edges[p]
                .iter()
                .any(|&e| self.folds[e as usize].is_none())
            {
                let group = root(&mut parent, p);
                closed[group] = false;
            }
        }
        let mut ids: HashMap<usize, u32> = HashMap::new();
        (0..n)
            .map(|p| {
                let group = root(&mut parent, p);
                closed[group].then(|| {
                    let next = ids.len() as u32;
                    *ids.entry(group).or_insert(next)
                })
            })
            .collect()
    }

    /// Bounding box (min, max) of each of the `solids` closed solids.
    fn solid_boxes(&self, solids: usize) -> Vec<[DVec3; 2]> {
        let mut bounds = vec![[DVec3::INFINITY, DVec3::NEG_INFINITY]; solids];
        for (p, solid) in self.polygon_solid.iter().enumerate() {
            if let Some(s) = solid {
                let b = &mut bounds[*s as usize];
                for &v in &self.polygon_vertices[p] {
                    let x = self.vertices[v as usize];
                    *b = [b[0].min(x), b[1].max(x)];
                }
            }
        }
        bounds
    }

    /// Signed volume of each of the `solids` closed solids.
    fn solid_volumes(&self, solids: usize) -> Vec<f64> {
        let mut volume = vec![0.0; solids];
        // Divergence theorem over a fan of each polygon, about a corner of
        // the solid's box so that far from the origin the terms stay small.
        for (p, solid) in self.polygon_solid.iter().enumerate() {
            if let Some(s) = solid {
                let o = self.solid_bounds[*s as usize][0];
                let at = |k: usize| self.vertices[self.polygon_vertices[p][k] as usize] - o;
                volume[*s as usize] += (1..self.polygon_vertices[p].len() - 1)
                    .map(|k| at(0).dot(at(k).cross(at(k + 1))) / 6.0)
                    .sum::<f64>();
            }
        }
        volume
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
}
