//! Singular vertices of the planar map (Sec. III, Fig. 4): nodes on a D0
//! edge around which umbra, penumbra and light faces meet.

use glam::DVec2;

use super::ReceiverMesh;
use crate::backprojection::FaceClass;
use crate::geometry::predicates::straight_through;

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

    /// The classes face `f` has at its node at `p`: its own, or for a merged
    /// face those of the parts whose boundary passes through `p` (its own if
    /// none does).
    fn classes_at(&self, f: usize, p: DVec2) -> Vec<FaceClass> {
        let face = &self.faces[f];
        // A part's rings leave out its straight-through nodes: `p` may lie
        // on a side as well as at a corner.
        let touches = |ring: &Vec<DVec2>| {
            (0..ring.len()).any(|k| {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                a == p || straight_through(a, p, b)
            })
        };
        let at: Vec<FaceClass> = face
            .parts
            .iter()
            .filter(|part| part.rings.iter().any(touches))
            .map(|part| part.class)
            .collect();
        if at.is_empty() {
            vec![face.class]
        } else {
            at
        }
    }
}
