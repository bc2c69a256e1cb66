//! Singular vertices of the planar map (Sec. III, Fig. 4): nodes on a D0
//! edge around which umbra, penumbra and light faces meet.

use glam::DVec2;

use super::{FacePart, ReceiverMesh};
use crate::backprojection::FaceClass;
use crate::geometry::predicates::straight_through;
use crate::topology::union_find_root as root;

impl ReceiverMesh {
    /// Singular vertices (Sec. III, Fig. 4): nodes on a D0 edge (where surfaces
    /// touch) around which umbra, penumbra and light faces meet, so that
    /// irradiance there is multi-valued (a limit depending on the direction).
    pub fn singular_vertices(&self) -> Vec<u32> {
        let mut classes: Vec<[bool; 3]> = vec![[false; 3]; self.nodes.len()];
        let mut contact = vec![false; self.nodes.len()];
        for e in &self.edges {
            let d0 = e.order == Some(0);
            for &n in &e.nodes {
                contact[n as usize] |= d0;
                for f in e.faces.iter().flatten() {
                    for class in self.classes_at(*f as usize, self.nodes[n as usize]) {
                        let k = match class {
                            FaceClass::Umbra => 0,
                            FaceClass::Penumbra => 1,
                            FaceClass::Light => 2,
                        };
                        classes[n as usize][k] = true;
                    }
                }
            }
        }
        (0..self.nodes.len() as u32)
            .filter(|&n| contact[n as usize] && classes[n as usize] == [true; 3])
            .collect()
    }

    /// The regions at each node: the faces at the node, joined through the
    /// edges at the node that are not D0 (a union-find over the few faces
    /// there). Irradiance is continuous inside a region near the node but
    /// may still have a limit there that depends on the direction (Sec.
    /// III) where an occluder's vertex lies on the receiver: around a box's
    /// corner on the floor, at the end of a contact inside a region (a D0
    /// edge whose two sides meet again around the node), at a corner of the
    /// receiver that another polygon touches. Nodes in increasing order
    /// (those with at least two faces), faces increasing within a region.
    pub fn node_regions(&self) -> Vec<(u32, Vec<Vec<u32>>)> {
        let mut at_node: Vec<Vec<u32>> = vec![Vec::new(); self.nodes.len()];
        for (k, e) in self.edges.iter().enumerate() {
            for &n in &e.nodes {
                at_node[n as usize].push(k as u32);
            }
        }
        (0..self.nodes.len() as u32)
            .filter(|&n| at_node[n as usize].len() > 1)
            .map(|n| (n, self.regions(&at_node[n as usize])))
            .collect()
    }

    /// The faces of `edges` (the edges at one node), grouped by the edges
    /// among them that are not D0.
    fn regions(&self, edges: &[u32]) -> Vec<Vec<u32>> {
        let mut faces: Vec<u32> = edges
            .iter()
            .flat_map(|&k| self.edges[k as usize].faces.into_iter().flatten())
            .collect();
        faces.sort_unstable();
        faces.dedup();
        let mut parent: Vec<usize> = (0..faces.len()).collect();
        let index = |f: u32| faces.binary_search(&f).expect("a face at the node");
        for &k in edges {
            let e = &self.edges[k as usize];
            if let (false, [Some(a), Some(b)]) = (e.order == Some(0), e.faces) {
                let (ra, rb) = (root(&mut parent, index(a)), root(&mut parent, index(b)));
                parent[ra.max(rb)] = ra.min(rb);
            }
        }
        let mut regions: Vec<Vec<u32>> = Vec::new();
        let mut region_of = vec![usize::MAX; faces.len()];
        for (i, &face) in faces.iter().enumerate() {
            let r = root(&mut parent, i);
            if region_of[r] == usize::MAX {
                region_of[r] = regions.len();
                regions.push(Vec::new());
            }
            regions[region_of[r]].push(face);
        }
        regions
    }

    /// The classes face `f` has at its node at `p`: its own, or for a merged
    /// face those of the parts whose boundary passes through `p` (its own if
    /// none does).
    fn classes_at(&self, f: usize, p: DVec2) -> Vec<FaceClass> {
        match self.parts_through(f, p) {
            parts if parts.is_empty() => vec![self.faces[f].class],
            parts => parts.iter().map(|part| part.class).collect(),
        }
    }

    /// The parts of merged face `f` whose boundary passes through its node
    /// at `p` (none for an unmerged face).
    pub fn parts_through(&self, f: usize, p: DVec2) -> Vec<&FacePart> {
        // A part's rings leave out its straight-through nodes: `p` may lie
        // on a side as well as at a corner.
        let touches = |ring: &Vec<DVec2>| {
            (0..ring.len()).any(|k| {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                a == p || straight_through(a, p, b)
            })
        };
        self.faces[f]
            .parts
            .iter()
            .filter(|part| part.rings.iter().any(touches))
            .collect()
    }
}
