//! Adaptive subdivision (paper Sec. IV-A): split the sides of the interpolant
//! domains over which irradiance varies too much or is not monotonic.
//!
//! A side `p_t p_h` of a face's triangles is split at its midpoint when
//! `|I(p_t) - I(p_h)| > eps` (the user's tolerance), or when the derivatives
//! of `I` along it at its ends have opposite signs (irradiance along it is
//! not monotonic, by the endpoint test of Sec. III-B). A side on a map edge
//! is split on the edge, so that both faces of the edge get the node and
//! stay conforming; a side inside a face gets a node inside the face. Faces
//! that got nodes are triangulated again, and the test repeats on the new
//! sides, up to a number of passes. Umbra faces are constant and never
//! split; a side shared by two faces is split if either face asks for it.

use glam::DVec2;
use rustc_hash::FxHashSet;

use super::domain::Domain;
use super::triangulation::Triangle;
use crate::backprojection::FaceClass;
use crate::geometry::tolerance::SUBDIVISION_MIN_SIDE;
use crate::mesh::ReceiverMesh;
use crate::scene::Scene;

/// The parameters of adaptive subdivision.
///
/// ```
/// use penumbra::interpolation::subdivision::Subdivision;
/// let s = Subdivision { eps: 0.01, max_passes: 4 };
/// assert!(s.eps > 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Subdivision {
    /// Largest difference of irradiance between a side's ends (W/m^2).
    pub eps: f64,
    /// Passes of splitting and triangulating again, at most.
    pub max_passes: u32,
}

/// One pass of Sec. IV-A over the faces' current triangles: split every side
/// that fails a criterion, adding the nodes to `domain`. Returns the faces
/// that got nodes (to be triangulated again), sorted; empty when no side
/// fails.
pub fn split_pass(
    scene: &Scene,
    mesh: &ReceiverMesh,
    domain: &mut Domain,
    triangles: &[Vec<Triangle>],
    eps: f64,
) -> Vec<usize> {
    let min_side = SUBDIVISION_MIN_SIDE * scene.tolerance().diameter;
    split_sides(mesh, domain, triangles, |f, _, [pa, pb]| {
        mesh.faces[f].class != FaceClass::Umbra
            && pa.distance(pb) > min_side
            && needs_split(scene, mesh, f, pa, pb, eps)
    })
}

/// Split, at its midpoint, every side `a-b` of the faces' triangles that
/// `wants(face, [a, b], [p_a, p_b])` (each side once, whichever face asks first): on
/// its map edge if it lies on one, so that both faces get the node, else
/// inside the face. Returns the faces that got nodes, sorted.
pub(super) fn split_sides(
    mesh: &ReceiverMesh,
    domain: &mut Domain,
    triangles: &[Vec<Triangle>],
    mut wants: impl FnMut(usize, [u32; 2], [DVec2; 2]) -> bool,
) -> Vec<usize> {
    let edge_sides = domain.edge_sides(mesh);
    let mut decided: FxHashSet<[u32; 2]> = FxHashSet::default();
    let mut dirty: Vec<usize> = Vec::new();
    for (f, face_triangles) in triangles.iter().enumerate() {
        for t in face_triangles {
            for k in 0..3 {
                let (a, b) = (t.nodes[k], t.nodes[(k + 1) % 3]);
                let key = [a.min(b), a.max(b)];
                let (pa, pb) = (domain.nodes[a as usize], domain.nodes[b as usize]);
                if decided.contains(&key) || !wants(f, [a, b], [pa, pb]) {
                    continue;
                }
                decided.insert(key);
                match edge_sides.get(&key) {
                    Some(&e) => {
                        domain.split_side(mesh, e as usize, a, b);
                        let faces = mesh.edges[e as usize].faces;
                        dirty.extend(faces.into_iter().flatten().map(|g| g as usize));
                    }
                    None => {
                        domain.split_inner_side(f, a, b);
                        dirty.push(f);
                    }
                }
            }
        }
    }
    dirty.sort_unstable();
    dirty.dedup();
    dirty
}

/// The two criteria of Sec. IV-A on the side `a`-`b`, irradiance from face
/// `f`'s backprojection: end values more than `eps` apart, or end
/// derivatives along the side of opposite signs (a derivative within
/// rounding of zero has no sign).
pub fn needs_split(
    scene: &Scene,
    mesh: &ReceiverMesh,
    f: usize,
    a: DVec2,
    b: DVec2,
    eps: f64,
) -> bool {
    let (va, da) = crate::study::along(scene, mesh, f, a, b, 0.0);
    let (vb, db) = crate::study::along(scene, mesh, f, a, b, 1.0);
    (va - vb).abs() > eps || !crate::study::endpoints_monotonic(da, db)
}
