//! Evaluation of a face of the planar map (Sec. II-B): irradiance, its
//! gradient and the backprojection instance anywhere in a face from the
//! face's backprojection structure alone, without any visibility query.

use glam::DVec2;

use super::ReceiverMesh;
use crate::irradiance::{
    self,
    real::{Dual3, Real},
};
use crate::scene::Scene;

impl ReceiverMesh {
    /// Irradiance at local point `p` of face `f` from the face's
    /// backprojection structure alone, without any visibility query (paper
    /// Sec. II-B): with `T = f64` the value, with [`Dual3`] the value and its
    /// gradient with respect to the point (Sec. II-A). The one evaluation of a
    /// face that every stage uses; `p` need not lie in the face (the labels
    /// are placed for it all the same), which is how limits at the boundary
    /// are taken from one side. A merged face of a reduced mesh is
    /// evaluated by its part at `p` ([`ReceiverMesh::part_at`]).
    ///
    /// ```
    /// use penumbra::{irradiance::real::Dual3, mesh, scene::builtin};
    /// let scene = builtin::load("cornell-box", 0).unwrap();
    /// let floor = mesh::mesh_receiver(&scene, 0);
    /// let f = 0;
    /// let p = floor.faces[f].sample;
    /// let e: f64 = floor.face_irradiance(&scene, f, p);
    /// let g: Dual3 = floor.face_irradiance(&scene, f, p);
    /// assert!((e - g.v).abs() <= 1e-12 * e.abs().max(1e-300));
    /// ```
    pub fn face_irradiance<T: Real>(&self, scene: &Scene, f: usize, p: DVec2) -> T {
        self.structure_irradiance(scene, self.structure_at(f, p), p)
    }

    /// Irradiance at local point `p` from backprojection structure `s`
    /// (0 where no light reaches the receiver's side).
    fn structure_irradiance<T: Real>(
        &self,
        scene: &Scene,
        s: &crate::backprojection::Structure,
        p: DVec2,
    ) -> T {
        let Some(source) = &self.receiver.source else {
            return T::constant(0.0);
        };
        let q = self.receiver.query(p);
        irradiance::from_structure(scene, source, s, &T::point(q.point), q.normal)
    }

    /// The values at node `p` of face `f`: its backprojection's, or for a
    /// merged face those of each part whose boundary passes through `p`
    /// (which differ where irradiance is multi-valued there, as where parts
    /// met at a contact's corner).
    pub fn node_values(&self, scene: &Scene, f: usize, p: DVec2) -> Vec<f64> {
        match self.parts_through(f, p) {
            parts if parts.is_empty() => vec![self.face_irradiance(scene, f, p)],
            parts => parts
                .iter()
                .map(|part| self.structure_irradiance(scene, &part.structure, p))
                .collect(),
        }
    }

    /// Irradiance and gradient at local point `p` from the backprojection of its
    /// face alone (no visibility query); `None` off the receiver.
    pub fn irradiance(&self, scene: &Scene, p: DVec2) -> Option<(f64, glam::DVec3)> {
        let e: Dual3 = self.face_irradiance(scene, self.locate(p)?, p);
        Some((e.v, e.d))
    }

    /// The backprojection instance of face `f` at local point `p`: the face's
    /// labels placed for that point (no visibility query).
    pub fn face_instance(
        &self,
        scene: &Scene,
        f: usize,
        p: DVec2,
    ) -> crate::backprojection::Instance {
        use crate::backprojection::{evaluate, Instance, Loop};
        let (structure, class) = match self.part_at(f, p) {
            Some(part) => (&part.structure, part.class),
            None => (&self.faces[f].structure, self.faces[f].class),
        };
        let point = self.receiver.frame.to_world(p);
        let loops = match &self.receiver.source {
            Some(source) => structure
                .iter()
                .map(|labels| Loop {
                    labels: labels.clone(),
                    positions: labels
                        .iter()
                        .map(|l| evaluate::position(scene, source, point, l))
                        .collect(),
                })
                .collect(),
            None => Vec::new(),
        };
        Instance {
            loops,
            class,
            degenerate: false,
            carriers: Vec::new(),
        }
    }

    /// Irradiance, gradient and instance at local point `p` from its face
    /// (no visibility query); `None` off the receiver.
    pub fn point_irradiance(&self, scene: &Scene, p: DVec2) -> Option<irradiance::PointIrradiance> {
        let f = self.locate(p)?;
        let e: Dual3 = self.face_irradiance(scene, f, p);
        Some(irradiance::PointIrradiance {
            irradiance: e.v,
            gradient: e.d,
            instance: self.face_instance(scene, f, p),
        })
    }

    /// The query's point in this mesh's frame, if the query looks at the
    /// side this mesh is of.
    pub fn facing(&self, q: &crate::backprojection::Query) -> Option<DVec2> {
        (q.receiver == Some(self.receiver.polygon)
            && self.receiver.plane.normal.dot(q.normal) > 0.0)
            .then(|| self.receiver.frame.to_local(q.point))
    }

    /// Irradiance only (the fast path for images).
    pub fn irradiance_value(&self, scene: &Scene, p: DVec2) -> Option<f64> {
        Some(self.face_irradiance(scene, self.locate(p)?, p))
    }
}
