//! The refinement of one receiver's bounded interpolant (the module
//! documentation's steps 1, 3 and 4; Secs. IV-A, VI-C): build, check the
//! elements not yet passed, split a side of each failing one (or make the
//! contact vertex it fails at singular), triangulate the changed faces
//! again, until every element passes or none can be refined.

use rayon::prelude::*;
use rustc_hash::{FxHashMap, FxHashSet};

use super::check::{check, degenerate, key, Check, Key};
use super::{BoundReport, CHECK_SHARE, MAX_REFINEMENTS, MIN_SIDE};
use crate::backprojection::FaceClass;
use crate::interpolation::domain::Domain;
use crate::interpolation::receiver::SideDegrees;
use crate::interpolation::singular::Apex;
use crate::interpolation::structured::StructuredSampling;
use crate::interpolation::triangulation::{self, Triangle};
use crate::interpolation::{grid, Degree, Element, Options, ReceiverInterpolant};
use crate::mesh::ReceiverMesh;
use crate::scene::Scene;

/// Build, check and refine one receiver's interpolant until its elements
/// pass (module documentation).
pub(super) fn refine(
    scene: &Scene,
    mesh: &ReceiverMesh,
    sampling: Option<StructuredSampling>,
    (domain, triangles, grid): (Domain, Vec<Vec<Triangle>>, Option<grid::Grid>),
    options: &Options,
    max_error: f64,
) -> (ReceiverInterpolant, BoundReport) {
    let mut r = Refinement {
        scene,
        mesh,
        options,
        sampling,
        domain,
        triangles,
        grid,
        tol: CHECK_SHARE * max_error,
        min_side: MIN_SIDE * scene.tolerance().diameter,
        contacts: mesh
            .edges
            .iter()
            .filter(|e| e.order == Some(0))
            .flat_map(|e| e.nodes)
            .collect(),
        singular_vertices: mesh.singular_vertices().into_iter().collect(),
        singular_elements: options.singular && options.degree == Degree::Quadratic,
        touching: Vec::new(),
        passed: FxHashMap::default(),
        report: BoundReport::default(),
    };
    let mut pass = 0;
    loop {
        let i = r.interpolant();
        let keys: Vec<Key> = (0..i.elements.len()).map(|e| key(&i, e)).collect();
        let failed = r.failing(&i, &keys);
        let changes = if !failed.is_empty() && pass < MAX_REFINEMENTS {
            r.split(&i, &failed)
        } else {
            Changes::default()
        };
        if changes.dirty.is_empty() && !changes.touching {
            return r.finish(i, &keys, &failed, pass);
        }
        r.triangulate_again(changes.dirty);
        pass += 1;
    }
}

/// One receiver's bounded build in progress: its domain and triangles, the
/// vertices made singular, the elements that passed, the report so far.
struct Refinement<'a> {
    scene: &'a Scene,
    mesh: &'a ReceiverMesh,
    options: &'a Options,
    sampling: Option<StructuredSampling>,
    domain: Domain,
    triangles: Vec<Vec<Triangle>>,
    grid: Option<grid::Grid>,
    /// Elements pass when their largest sampled error is at most this
    /// ([`CHECK_SHARE`] times the bound).
    tol: f64,
    /// No side shorter than this is split ([`MIN_SIDE`] times the scene's
    /// diameter).
    min_side: f64,
    /// The nodes of D0 edges (where objects touch).
    contacts: FxHashSet<u32>,
    /// The map's singular vertices.
    singular_vertices: FxHashSet<u32>,
    /// Whether the options build singular elements (quadratic ones only).
    singular_elements: bool,
    /// Vertices on D0 edges treated as singular (beyond the map's singular
    /// vertices): those where an element failed nearest to them.
    touching: Vec<u32>,
    /// The largest sampled errors of the elements that passed, by what
    /// they evaluate from: an element of the same key is not checked again.
    passed: FxHashMap<Key, f64>,
    report: BoundReport,
}

/// What a pass of refinement changed.
#[derive(Default)]
struct Changes {
    /// Faces that got nodes (to triangulate again), in any order, repeated.
    dirty: Vec<usize>,
    /// Whether a vertex was made singular.
    touching: bool,
}

impl Refinement<'_> {
    /// The interpolant on the current domain, with the limits of the exact
    /// irradiance at its singular vertices (Sec. VI-C).
    fn interpolant(&self) -> ReceiverInterpolant {
        let cells = self.grid.as_ref().map_or_else(Vec::new, |g| {
            grid::cells(self.mesh, &self.domain, g, &self.triangles)
        });
        ReceiverInterpolant::from_domain(
            self.scene,
            self.mesh,
            (self.domain.clone(), self.triangles.clone(), cells),
            self.sampling.clone(),
            self.options,
            SideDegrees::Options,
            Apex::Limits(&self.touching),
        )
    }

    /// Check the elements of `i` not in umbra, not degenerate and not
    /// passed before (in parallel), record those that pass, and return the
    /// failing ones with what their checks found.
    fn failing(&mut self, i: &ReceiverInterpolant, keys: &[Key]) -> Vec<(usize, Check)> {
        let (scene, mesh) = (self.scene, self.mesh);
        let todo: Vec<usize> = (0..i.elements.len())
            .filter(|&e| {
                mesh.faces[i.elements[e].triangle.face as usize].class != FaceClass::Umbra
                    && !self.passed.contains_key(&keys[e])
                    && !degenerate(i, e)
            })
            .collect();
        let checks: Vec<Check> = todo.par_iter().map(|&e| check(scene, mesh, i, e)).collect();
        let mut failed: Vec<(usize, Check)> = Vec::new();
        for (&e, c) in todo.iter().zip(checks) {
            self.report.checks += 1;
            self.report.points += c.points;
            self.report.nonfinite += c.nonfinite;
            if c.error <= self.tol {
                self.passed.insert(keys[e], c.error);
            } else {
                failed.push((e, c));
            }
        }
        failed
    }

    /// Refine for the failing elements: a contact vertex an element fails
    /// nearest to becomes singular; else the element's side to split is
    /// split (once per side), unless it fails at a corner.
    fn split(&mut self, i: &ReceiverInterpolant, failed: &[(usize, Check)]) -> Changes {
        let mut changes = Changes::default();
        let edge_sides = self.domain.edge_sides(self.mesh);
        let mut decided: FxHashSet<[u32; 2]> = FxHashSet::default();
        for (e, c) in failed {
            let el = &i.elements[*e];
            if let Some(v) = self.newly_touching(el, c) {
                self.touching.push(v);
                changes.touching = true;
                continue;
            }
            if fails_at_corner(el, c) {
                continue;
            }
            let Some([a, b]) = side_to_split(i, *e, c, self.min_side) else {
                continue;
            };
            let ends = [a.min(b), a.max(b)];
            if !decided.insert(ends) {
                continue;
            }
            self.report.split_sides += 1;
            match edge_sides.get(&ends) {
                Some(&k) => {
                    self.domain.split_side(self.mesh, k as usize, a, b);
                    let faces = self.mesh.edges[k as usize].faces;
                    changes
                        .dirty
                        .extend(faces.into_iter().flatten().map(|g| g as usize));
                }
                None => {
                    let f = el.triangle.face as usize;
                    self.domain.split_inner_side(f, a, b);
                    changes.dirty.push(f);
                }
            }
        }
        changes
    }

    /// The corner of `el` its worst sample is next to, if that corner is a
    /// vertex where objects touch, not yet singular: irradiance may be
    /// multi-valued there (Sec. III).
    fn newly_touching(&self, el: &Element, c: &Check) -> Option<u32> {
        let near = (0..3)
            .find(|&k| c.worst[k] > 0.5)
            .map(|k| el.triangle.nodes[k]);
        near.filter(|v| {
            self.singular_elements
                && el.singular.is_none()
                && self.contacts.contains(v)
                && !self.singular_vertices.contains(v)
                && !self.touching.contains(v)
        })
    }

    /// Triangulate the faces that got nodes again.
    fn triangulate_again(&mut self, mut dirty: Vec<usize>) {
        dirty.sort_unstable();
        dirty.dedup();
        for f in dirty {
            self.triangles[f] = triangulation::triangulate_face(self.mesh, &self.domain, f).0;
        }
    }

    /// The final interpolant `i` after `passes` passes and its report: the
    /// worst sampled error, and what is left unresolved.
    fn finish(
        self,
        i: ReceiverInterpolant,
        keys: &[Key],
        failed: &[(usize, Check)],
        passes: u32,
    ) -> (ReceiverInterpolant, BoundReport) {
        let mut report = self.report;
        report.passes = passes;
        report.worst = (0..i.elements.len())
            .filter_map(|e| self.passed.get(&keys[e]).copied())
            .chain(failed.iter().map(|(_, c)| c.error))
            .fold(0.0, f64::max);
        report.unresolved = failed.len();
        for (e, c) in failed {
            let el = &i.elements[*e];
            if fails_at_corner(el, c) {
                report.mismatched += 1;
            }
            if el.triangle.nodes.iter().any(|n| self.contacts.contains(n)) {
                report.unresolved_at_contacts += 1;
            }
            report.unresolved_area += triangulation::area(&i.domain.nodes, &el.triangle).abs();
        }
        report.degenerate = (0..i.elements.len()).filter(|&e| degenerate(&i, e)).count();
        report.nodes = i.degree_stats().node_values;
        report.elements = i.elements.len();
        (i, report)
    }
}

/// Whether non-singular element `el` fails at a corner: the node's value
/// (shared with the faces around it) is not this face's there, and no split
/// moves the node.
fn fails_at_corner(el: &Element, c: &Check) -> bool {
    el.singular.is_none() && c.worst.iter().any(|&x| x > CORNER)
}

/// The side of failing element `e` to split: the longest side; on a
/// singular element (Sec. VI-C) the side opposite the vertex (refining the
/// fan in angle, which keeps the elements next to the vertex singular)
/// unless the error along the sides from the vertex, which only refining
/// in `r` reduces, is the larger. `None` if no side is longer than
/// `min_side`.
fn side_to_split(i: &ReceiverInterpolant, e: usize, c: &Check, min_side: f64) -> Option<[u32; 2]> {
    let el = &i.elements[e];
    let n = el.triangle.nodes;
    let p = |k: u32| i.domain.nodes[k as usize];
    let length = |s: [u32; 2]| p(s[0]).distance(p(s[1]));
    let longest = |sides: &[[u32; 2]]| {
        sides
            .iter()
            .copied()
            .filter(|&s| length(s) > min_side)
            .max_by(|&x, &y| length(x).total_cmp(&length(y)))
    };
    if let Some(k) = el.singular {
        let [ks, ka, kb] = i.singular[k as usize].corners.map(usize::from);
        let opposite = [n[ka], n[kb]];
        let radial = [[n[ks], n[ka]], [n[ks], n[kb]]];
        let first = if c.radial > c.apex {
            longest(&radial)
        } else {
            longest(&[opposite])
        };
        if first.is_some() {
            return first;
        }
    }
    longest(&[[n[0], n[1]], [n[1], n[2]], [n[2], n[0]]])
}

/// A sample is at a corner when its barycentric coordinate there exceeds this.
const CORNER: f64 = 0.9999;
