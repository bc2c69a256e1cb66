//! The backprojection: the visible part of the light from a receiver point, as
//! labelled loops (paper Sec. II-B; `docs/ARCHITECTURE.md`, *Backprojections and
//! labels*).
//!
//! * [`Query`]: a receiver point with its normal (and the polygon it lies on).
//! * [`EffectiveSource`]: the light clipped by the receiver's plane.
//! * [`from_point`]: the backprojection *instance* at a point, computed by
//!   clipping every candidate occluder to the pyramid of the point and the
//!   source, projecting it through the point onto the source plane, and
//!   extracting the boundary of the uncovered part of the source.
//! * [`Label`]: what generates each vertex of an instance; [`evaluate`] places a
//!   labelled vertex for any receiver point, generically over
//!   [`Real`](crate::geometry::real::Real) so that gradients come for free.
//!
//! ```
//! use penumbra::backprojection::{from_point, FaceClass, Query};
//! use penumbra::scene::builtin;
//! let scene = builtin::load("cornell-box", 0).unwrap();
//! // A point on the floor in the open, far from both blocks.
//! let q = Query::on_scene(&scene, glam::DVec3::new(150.0, 0.0, 450.0)).unwrap();
//! let instance = from_point(&scene, &q);
//! assert_eq!(instance.class, FaceClass::Light);
//! ```

mod boundary;
mod clip;
mod effective_source;
pub mod evaluate;
mod label;
mod query;

pub use effective_source::{EffectiveSource, SourceVertex};
pub use label::Label;
pub use query::{containing_polygon, Query, QueryError};

use glam::DVec3;
use serde::Serialize;

use crate::scene::Scene;

/// Class of a receiver point (or mesh face) by its backprojection (Sec. III).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FaceClass {
    /// Nothing of the light is visible (the instance is empty).
    Umbra,
    /// Part of the light is visible.
    Penumbra,
    /// The whole effective source is visible.
    Light,
}

/// Shape of a penumbral backprojection (Sec. III, "Backprojection Type").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BackprojectionType {
    /// One convex polygon.
    SimpleConvex,
    /// One polygon, not convex (or with holes).
    SimpleConcave,
    /// More than one polygon.
    Disconnected,
}

/// One loop of an instance: the cyclic sequence of its vertices, the visible
/// region on its left (counter-clockwise seen from the receiver point for an
/// outer boundary, clockwise for a hole).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Loop {
    /// Generator of each vertex.
    pub labels: Vec<Label>,
    /// Position of each vertex on the source plane.
    pub positions: Vec<DVec3>,
}

/// The structure of a backprojection: its loops of labels in canonical form
/// (each loop rotated to start at its least label, loops sorted). Two points
/// have the same backprojection iff their structures are equal.
pub type Structure = Vec<Vec<Label>>;

/// A backprojection instance: the visible part of the effective source from a point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Instance {
    /// Loops in canonical order.
    pub loops: Vec<Loop>,
    /// Umbra, penumbra or light.
    pub class: FaceClass,
    /// Whether boundary extraction met a configuration it could not close into
    /// loops (a feature below the geometric tolerance); the loops found are kept.
    pub degenerate: bool,
    /// Every scene edge whose projection reaches the source, on the boundary
    /// or hidden: the features a nearby change of structure can involve.
    #[serde(skip)]
    pub carriers: Vec<crate::topology::EdgeId>,
}

impl Instance {
    /// The canonical structure (labels only).
    pub fn structure(&self) -> Structure {
        self.loops.iter().map(|l| l.labels.clone()).collect()
    }

    /// Whether `self` and `other` have the same structure: the comparison
    /// of [`Instance::structure`]s without building them (the mesh compares
    /// the faces on both sides of every arrangement edge).
    ///
    /// ```
    /// use penumbra::backprojection::{from_point, Query};
    /// let scene = penumbra::scene::builtin::load("simple-desk", 0).unwrap();
    /// // Points on the floor (y up): under the desk, and in the light.
    /// let at = |x: f64, z: f64| {
    ///     let q = Query::new(glam::DVec3::new(x, 0.0, z), glam::DVec3::Y, None).unwrap();
    ///     from_point(&scene, &q)
    /// };
    /// let (a, b, c) = (at(0.1, 0.2), at(0.1, 0.2), at(1.5, 0.9));
    /// assert!(a.same_structure(&b));
    /// assert!(!a.same_structure(&c));
    /// assert_ne!(a.structure(), c.structure());
    /// ```
    pub fn same_structure(&self, other: &Instance) -> bool {
        self.loops.len() == other.loops.len()
            && self
                .loops
                .iter()
                .zip(&other.loops)
                .all(|(a, b)| a.labels == b.labels)
    }

    /// Simple convex / simple concave / disconnected, for penumbral instances.
    pub fn backprojection_type(&self, scene: &Scene) -> Option<BackprojectionType> {
        if self.class != FaceClass::Penumbra {
            return None;
        }
        let frame = &scene.light().frame;
        let areas: Vec<f64> = self
            .loops
            .iter()
            .map(|l| {
                let pts: Vec<_> = l.positions.iter().map(|&p| frame.to_local(p)).collect();
                crate::geometry::polygon2d::signed_area(&pts)
            })
            .collect();
        let outer = areas.iter().filter(|&&a| a > 0.0).count();
        if outer > 1 {
            return Some(BackprojectionType::Disconnected);
        }
        let convex = self.loops.len() == 1 && {
            let pts: Vec<_> = self.loops[0]
                .positions
                .iter()
                .map(|&p| frame.to_local(p))
                .collect();
            crate::geometry::polygon2d::is_convex(&pts)
        };
        Some(if convex {
            BackprojectionType::SimpleConvex
        } else {
            BackprojectionType::SimpleConcave
        })
    }
}

/// The backprojection instance at a receiver point (`docs/ARCHITECTURE.md`,
/// *Backprojections and labels*).
///
/// Occluder candidates come from the scene's BVH, culled to the shaft between
/// the point and the effective source; polygons lying in the receiver's plane
/// are skipped (they cannot hide anything above it).
pub fn from_point(scene: &Scene, query: &Query) -> Instance {
    // A side facing into a closed solid in front of the light sees it only
    // through the solid (`Scene::sealed_side`), as its receiver does.
    let sealed = query
        .receiver
        .is_some_and(|id| scene.sealed_side(id, query.normal));
    let source = EffectiveSource::for_query(scene, query).filter(|_| !sealed);
    let Some(source) = source else {
        return Instance {
            loops: Vec::new(),
            class: FaceClass::Umbra,
            degenerate: false,
            carriers: Vec::new(),
        };
    };
    let occluders = clip::occluders_in_pyramid(scene, query, &source);
    let extracted = boundary::visible_loops(scene, &source, &occluders);
    let loops = extracted
        .loops
        .into_iter()
        .map(|labels| {
            let positions = labels
                .iter()
                .map(|l| evaluate::position(scene, &source, query.point, l))
                .collect();
            Loop { labels, positions }
        })
        .collect::<Vec<_>>();
    let class = if loops.is_empty() {
        FaceClass::Umbra
    } else if loops.len() == 1
        && loops[0].labels.len() == source.vertices.len()
        && loops[0].labels.iter().all(|l| matches!(l, Label::S(_)))
    {
        FaceClass::Light
    } else {
        FaceClass::Penumbra
    };
    Instance {
        loops,
        class,
        degenerate: extracted.degenerate,
        carriers: extracted.carriers,
    }
}
