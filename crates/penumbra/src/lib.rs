//! # penumbra
//!
//! Exact soft shadows from polygonal area lights, after Drettakis & Fiume,
//! *Structured Penumbra Irradiance Computation* (IEEE TVCG 1996).
//!
//! # The pipeline
//!
//! ```text
//! scene -> topology -> events -> arrangement -> mesh (planar map)
//!       -> backprojection per face -> irradiance and gradient
//!       -> study / export / render / plot / fuzz / the `penumbra` CLI
//! ```
//!
//! A scene's polygons get welded ids; per receiver, the traces of visual
//! events are arranged into a planar map whose faces keep one backprojection
//! structure each, from which irradiance and its gradient follow anywhere in
//! the face without a visibility query. The backprojection and irradiance
//! stages also work on their own, at any point, and are what the mesh is built
//! and checked with. `docs/ARCHITECTURE.md` describes every stage, the labels,
//! the invariants of a correct mesh, the tolerance policy and the choice of
//! crates.
//!
//! # Modules, by stage
//!
//! * Input
//!   * [`scene`]: polygons and any number of lights (non-convex emitters
//!     split into convex lights) in a local frame; JSON
//!     ([`scene::json`]), OBJ ([`scene::obj`]) and built-in scenes
//!     ([`scene::builtin`]: the paper's desks, the Cornell box, the generated
//!     families `tables-K`, `clutter-N`, `sphere-N`).
//!   * [`topology`]: welded vertex and edge ids, adjacency, objects.
//! * Support, shared by every stage
//!   * [`geometry`]: planes, frames and plane sections ([`geometry::plane`]),
//!     [`geometry::polygon2d`] (exact orientation), [`geometry::clip`], the
//!     named predicates ([`geometry::predicates`]), dual numbers for exact
//!     gradients ([`geometry::real`]) and the one tolerance policy
//!     ([`geometry::tolerance`]).
//!   * [`accel`]: the BVH behind every visibility query.
//! * Events: [`events`], visual events (EV, EEE, D0) and their traces on a
//!   receiver, traced from the start or discovered from face structures
//!   (Sec. II-B).
//! * Arrangement: [`arrangement`], the snap-rounded planar arrangement of the
//!   traces, built incrementally by an [`arrangement::Builder`].
//! * Mesh: [`mesh`], the discovery loop (`mesh::discovery`) and the merging of equal structures;
//!   [`mesh::ReceiverMesh`] is the planar map (half-edges, faces, point
//!   location), [`mesh::verify`] checks its invariants; [`mesh::mesh_lights`]
//!   meshes every light and overlays their meshes ([`mesh::Overlay`]).
//! * Reduction: [`reduction`], area-based edge elimination on a receiver's
//!   planar map (Sec. V-B.1): small faces merged into neighbours, merged
//!   faces keeping their exact faces as parts so that evaluation stays exact.
//! * Backprojection: [`backprojection`], the labelled visible part of the light
//!   from a point, and its evaluation for any point of a face (Sec. II-B).
//! * Irradiance: [`irradiance`], Lambert's formula over a backprojection and its
//!   exact gradient through dual numbers ([`geometry::real`], Sec. II-C).
//! * Interpolants: [`interpolation`], every face triangulated (constrained
//!   Delaunay, conforming across faces) with linear or quadratic elements
//!   whose node values are exact (Secs. V-A, VI-B), on domains adaptively
//!   subdivided (Sec. IV-A).
//! * Evaluation: [`evaluation`], the interpolant against the exact
//!   irradiance (Sec. VII, Eq. 7).
//! * Consumers
//!   * [`study`]: the monotonicity study of Sec. III (Tables I and II).
//!   * [`export`]: SVG, glTF, JSON and statistics of a mesh.
//!   * [`render`]: ray-cast images (exact, through the mesh, or Monte Carlo).
//!   * [`plot`]: irradiance and derivatives along lines; scaling plots.
//!   * [`fuzz`]: the fuzz harness (seed scenes, mutators, checker, driver).
//!   * [`montecarlo`]: an independent stratified estimate, the oracle of the
//!     tests.
//!
//! # Example
//!
//! ```
//! use penumbra::{scene::builtin, irradiance};
//! let scene = builtin::load("simple-desk", 0).unwrap();
//! let centre = scene.light().centroid;
//! // Straight below the light, on the floor (y = 0).
//! let p = glam::DVec3::new(centre.x, 0.0, centre.z);
//! let e = irradiance::at_point(&scene, &irradiance::Query::on_scene(&scene, p).unwrap());
//! assert!(e.irradiance >= 0.0);
//! ```

#![warn(missing_docs)]
// `!(x > 0.0)` is deliberate throughout: it is true for NaN, unlike `x <= 0.0`.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod accel;
pub mod arrangement;
pub mod backprojection;
pub mod evaluation;
pub mod events;
pub mod export;
pub mod fuzz;
pub mod geometry;
pub mod interpolation;
pub mod irradiance;
pub mod mesh;
pub mod montecarlo;
pub mod plot;
pub mod reduction;
pub mod render;
pub mod scene;
pub mod study;
pub mod topology;
