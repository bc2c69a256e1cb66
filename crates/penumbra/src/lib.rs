//! # penumbra
//!
//! Exact soft shadows from polygonal area lights, after Drettakis & Fiume,
//! *Structured Penumbra Irradiance Computation* (IEEE TVCG 1996).
//!
//! The modules follow the pipeline of `CONCEPTS.md` section 1, in the order the
//! data flows:
//!
//! * [`scene`]: polygons and one convex light; JSON, OBJ and built-in scenes.
//! * [`topology`]: welded vertices and edges, adjacency, objects.
//! * [`accel`]: the BVH used by every visibility query.
//! * [`backprojection`]: the labelled visible part of the light from a point (Sec. II-B).
//! * [`irradiance`]: Lambert's formula over a backprojection, and its gradient (Sec. II-C).
//! * [`events`]: visual events (EV, EEE) and their traces on receivers (Sec. II-B).
//! * [`arrangement`]: planar arrangements of traces, robust to near-coincidences.
//! * [`mesh`]: the complete discontinuity mesh with a backprojection per face; `verify`.
//! * [`export`]: SVG, glTF, JSON and statistics of a mesh.
//! * [`fuzz`]: the fuzz harness (seed scenes, mutators, checker, driver).
//! * [`montecarlo`]: an independent stratified estimate, the oracle of the tests.
//! * [`render`]: ray-cast images.
//! * [`study`], [`plot`]: the monotonicity study of Sec. III and line plots.
//! * [`geometry`]: primitives shared by every stage, the one tolerance policy
//!   ([`geometry::tolerance`]) and the named predicates ([`geometry::predicates`]).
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
pub mod events;
pub mod export;
pub mod fuzz;
pub mod geometry;
pub mod irradiance;
pub mod mesh;
pub mod montecarlo;
pub mod plot;
pub mod render;
pub mod scene;
pub mod study;
pub mod topology;
