//! Adversarial review of the from-point backprojection in degenerate
//! configurations (`docs/ARCHITECTURE.md`: *Scene and topology*, *Backprojections and
//! labels*, *Robustness*): parallel and collinear edges,
//! receiver points on EV critical planes, welded and touching occluders,
//! non-convex occluders, occluders crossing the shaft, the light's plane or the
//! receiver, horizon clipping through vertices, points almost in the light's
//! plane, many-sided and triangular lights, extreme scales, and grid-snapped
//! random scenes.
//!
//! Oracles: the Monte Carlo estimator (2^16 samples, within 5 standard errors
//! with a floor of one sample's worth of light), and, wherever the visible part
//! of the light can be written down, an exact value: the source clipped by the
//! receiver's horizon, minus the projections of disjoint occluders (clipped by
//! the light's plane and the pyramid in 3D, Sutherland-Hodgman in the test),
//! integrated by an independent implementation of Lambert's formula. Every
//! instance is also checked for the invariants of a backprojection.

#[path = "../common/mod.rs"]
mod common;
mod support;

mod contact;
mod edges;
mod gradients;
mod horizon;
mod lights;
mod pyramid;
mod random;
mod scale;
mod setup;
mod shared;
