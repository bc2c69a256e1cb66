//! Faces of an arrangement from its edges: the rotation of half-edges around
//! every node (exact angular order), the boundary cycles it defines, and the
//! assignment of hole cycles to the faces around them.

use glam::DVec2;
use rayon::prelude::*;

use super::{Edge, Face};
use crate::geometry::box_index::{bounding_box, BoxIndex};
use crate::geometry::polygon2d::{orient, signed_area, winding_number};
use crate::geometry::predicates::angular_cmp;

/// Half-edge `h` of edge `h / 2` runs from `nodes[h % 2]` to `nodes[1 - h % 2]`.
/// Half-edges and positions are `u32` (an arrangement has fewer than 2^31
/// edges): a large receiver's arrangement has millions of half-edges, and
/// these arrays are its largest temporaries.
fn origin<T>(h: u32, edges: &[Edge<T>]) -> u32 {
    edges[h as usize / 2].nodes[h as usize % 2]
}

fn destination<T>(h: u32, edges: &[Edge<T>]) -> u32 {
    edges[h as usize / 2].nodes[1 - h as usize % 2]
}

/// The outgoing half-edges around every node, counter-clockwise by angle, in
/// one array (node `v`'s from `start[v]` to `start[v + 1]`).
pub(super) struct Rotation {
    start: Vec<u32>,
    around: Vec<u32>,
    /// Where each half-edge is in `around`.
    position: Vec<u32>,
    /// Each half-edge's origin.
    origins: Vec<u32>,
}

impl Rotation {
    pub(super) fn new<T: Sync>(nodes: &[DVec2], edges: &[Edge<T>]) -> Rotation {
        let n_half = edges.len() * 2;
        let mut start = vec![0u32; nodes.len() + 1];
        for e in edges {
            start[e.nodes[0] as usize + 1] += 1;
            start[e.nodes[1] as usize + 1] += 1;
        }
        for v in 0..nodes.len() {
            start[v + 1] += start[v];
        }
        let origins: Vec<u32> = (0..n_half as u32).map(|h| origin(h, edges)).collect();
        let mut around = vec![0u32; n_half];
        let mut fill = start.clone();
        for (h, &v) in origins.iter().enumerate() {
            around[fill[v as usize] as usize] = h as u32;
            fill[v as usize] += 1;
        }
        drop(fill);
        // Only nodes with edges: most nodes of a large arrangement are
        // merged into others and have none.
        let mut lists: Vec<(usize, &mut [u32])> = Vec::new();
        let mut rest: &mut [u32] = &mut around;
        for v in 0..nodes.len() {
            let (list, tail) = rest.split_at_mut((start[v + 1] - start[v]) as usize);
            if list.len() > 1 {
                lists.push((v, list));
            }
            rest = tail;
        }
        lists.par_iter_mut().for_each(|(v, list)| {
            let head = |h: u32| nodes[destination(h, edges) as usize];
            list.sort_by(|&a, &b| angular_cmp(nodes[*v], head(a), head(b)));
        });
        drop(lists);
        let mut position = vec![0u32; n_half];
        for (k, &h) in around.iter().enumerate() {
            position[h as usize] = k as u32;
        }
        Rotation {
            start,
            around,
            position,
            origins,
        }
    }

    /// At `h`'s destination, the outgoing half-edge just clockwise of twin(h).
    fn next(&self, h: u32) -> u32 {
        let twin = (h ^ 1) as usize;
        let v = self.origins[twin] as usize;
        let k = self.position[twin];
        if k == self.start[v] {
            self.around[self.start[v + 1] as usize - 1]
        } else {
            self.around[k as usize - 1]
        }
    }

    /// The boundary cycles of half-edges, and the cycle of each half-edge.
    pub(super) fn cycles(&self) -> (Vec<Vec<u32>>, Vec<u32>) {
        let n_half = self.origins.len();
        let mut cycle_of = vec![u32::MAX; n_half];
        let mut cycles: Vec<Vec<u32>> = Vec::new();
        for first in 0..n_half as u32 {
            if cycle_of[first as usize] != u32::MAX {
                continue;
            }
            let id = cycles.len() as u32;
            let mut cycle = Vec::new();
            let mut h = first;
            while cycle_of[h as usize] == u32::MAX {
                cycle_of[h as usize] = id;
                cycle.push(h);
                h = self.next(h);
            }
            cycle.shrink_to_fit();
            cycles.push(cycle);
        }
        (cycles, cycle_of)
    }
}

/// Faces from boundary cycles: positive cycles bound faces; each
/// non-positive one is a hole of the smallest positive cycle containing it
/// (or of the unbounded face). Returns the faces and the face of each cycle.
pub(super) fn faces_of_cycles<T: Sync>(
    nodes: &[DVec2],
    edges: &[Edge<T>],
    cycles: &[Vec<u32>],
) -> (Vec<Face>, Vec<Option<u32>>) {
    let ids = |c: &[u32]| -> Vec<u32> { c.iter().map(|&h| origin(h, edges)).collect() };
    let poly = |c: &[u32]| -> Vec<DVec2> {
        c.iter()
            .map(|&h| nodes[origin(h, edges) as usize])
            .collect()
    };
    let areas: Vec<f64> = cycles.par_iter().map(|c| cycle_area(&poly(c))).collect();
    let mut face_of_cycle = vec![None; cycles.len()];
    let mut faces = Vec::new();
    for (c, cycle) in cycles.iter().enumerate() {
        if areas[c] > 0.0 {
            face_of_cycle[c] = Some(faces.len() as u32);
            faces.push(Face {
                outer: ids(cycle),
                holes: Vec::new(),
                area: areas[c],
            });
        }
    }
    let holes: Vec<usize> = (0..cycles.len()).filter(|&c| areas[c] <= 0.0).collect();
    let containers = hole_containers(nodes, edges, cycles, &areas, &holes, &poly);
    for (&c, container) in holes.iter().zip(containers) {
        if let Some(oc) = container {
            let f = face_of_cycle[oc].expect("positive cycle");
            face_of_cycle[c] = Some(f);
            faces[f as usize].holes.push(ids(&cycles[c]));
            faces[f as usize].area += areas[c];
        }
    }
    (faces, face_of_cycle)
}

/// For every hole cycle, the smallest positive cycle containing its first
/// node (`None`: the unbounded face).
///
/// The probe is the hole's own node, not a point beside it: a hole can lie
/// closer to the face around it than any fixed offset (a receiver's
/// boundary and a contact trace 1e-8 inside it bound a ring thinner than
/// a millionth of the trace's length), and a probe beyond the ring found
/// the unbounded face. Snap rounding splits every edge passing within
/// reach of a node, so the node is well away from the edges of any other
/// component and its winding number there is certain; the cycles through
/// the node (the faces of the hole's own component) are left out, since
/// it lies on them.
fn hole_containers<T: Sync>(
    nodes: &[DVec2],
    edges: &[Edge<T>],
    cycles: &[Vec<u32>],
    areas: &[f64],
    holes: &[usize],
    poly: &(impl Fn(&[u32]) -> Vec<DVec2> + Sync),
) -> Vec<Option<usize>> {
    if holes.is_empty() {
        return Vec::new();
    }
    // Boxes only: the few candidates of a hole get their polygons on demand
    // (a copy of every face's polygon would double the arrangement's size).
    let outers: Vec<(usize, DVec2, DVec2)> = (0..cycles.len())
        .into_par_iter()
        .filter(|&c| areas[c] > 0.0)
        .map(|c| {
            let (lo, hi) = bounding_box(poly(&cycles[c]));
            (c, lo, hi)
        })
        .collect();
    let index = BoxIndex::new(&outers.iter().map(|o| (o.1, o.2)).collect::<Vec<_>>());
    let origin_of = |h: u32| origin(h, edges);
    holes
        .par_iter()
        .map(|&c| {
            let node = origin_of(cycles[c][0]);
            let probe = nodes[node as usize];
            index
                .candidates(probe)
                .iter()
                .map(|&o| &outers[o as usize])
                .filter(|(oc, lo, hi)| {
                    *oc != c
                        && probe.cmpge(*lo).all()
                        && probe.cmple(*hi).all()
                        && cycles[*oc].iter().all(|&h| origin_of(h) != node)
                        && winding_number(&poly(&cycles[*oc]), probe) != 0
                })
                .min_by(|a, b| areas[a.0].total_cmp(&areas[b.0]).then(a.0.cmp(&b.0)))
                .map(|(oc, ..)| *oc)
        })
        .collect()
}

/// Signed area of a face cycle. The magnitude is the shoelace sum about the
/// cycle's first point (not the origin: a face far smaller than its distance
/// from the origin keeps its digits); the sign, where the cycle passes its
/// lowest-leftmost point once without a straight angle, is the exact
/// orientation of the turn there (the turn at an extreme point of a polygon
/// has the polygon's orientation), so that no sliver face is taken for a hole.
fn cycle_area(pts: &[DVec2]) -> f64 {
    let n = pts.len();
    let o = pts[0];
    let area = signed_area(&pts.iter().map(|&p| p - o).collect::<Vec<_>>());
    let lowest = (0..n)
        .min_by(|&i, &j| {
            (pts[i].x, pts[i].y)
                .partial_cmp(&(pts[j].x, pts[j].y))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .unwrap_or(0);
    if pts.iter().filter(|&&p| p == pts[lowest]).count() != 1 {
        return area;
    }
    let turn = orient(
        pts[(lowest + n - 1) % n],
        pts[lowest],
        pts[(lowest + 1) % n],
    );
    if turn == 0.0 {
        area
    } else {
        area.abs().copysign(turn)
    }
}
