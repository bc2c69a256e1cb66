//! The planar map assembled from a receiver's arrangement once faces of
//! equal structure were merged (Sec. II-B): the faces kept, collinear edges
//! meeting at a node of degree two joined, unused nodes dropped, and every
//! face's cycles rewritten as half-edges of the joined edges.

use glam::DVec2;

use super::{HalfEdge, MeshEdge, MeshFace};
use crate::arrangement::Arrangement;
use crate::backprojection::{BackprojectionType, FaceClass, Structure};
use crate::events::Event;
use crate::geometry::predicates::straight_through;

/// What a face of the merged arrangement becomes in the mesh.
pub(in crate::mesh) struct FaceData {
    pub(in crate::mesh) structure: Structure,
    pub(in crate::mesh) class: FaceClass,
    pub(in crate::mesh) backprojection_type: Option<BackprojectionType>,
    pub(in crate::mesh) sample: DVec2,
}

/// The planar map of a receiver from its arrangement after equal
/// structures were merged: `data[f]` for every arrangement face in the
/// receiver (`None` outside it), `order` the discontinuity order of an
/// event. Collinear edges meeting at a node of degree two are joined, nodes
/// no edge uses dropped, and every face's cycles rewritten as half-edges of
/// the joined edges.
pub(in crate::mesh) fn planar_map(
    arr: &Arrangement<Event>,
    data: Vec<Option<FaceData>>,
    order: impl Fn(&Event) -> Option<u8>,
) -> (Vec<DVec2>, Vec<MeshEdge>, Vec<MeshFace>) {
    let mut face_index = vec![None; arr.faces.len()];
    let mut faces: Vec<(usize, FaceData)> = Vec::new();
    for (f, d) in data.into_iter().enumerate() {
        if let Some(d) = d {
            face_index[f] = Some(faces.len() as u32);
            faces.push((f, d));
        }
    }
    let edges: Vec<MeshEdge> = arr
        .edges
        .iter()
        .map(|e| MeshEdge {
            nodes: e.nodes,
            order: e.tags.iter().filter_map(&order).min(),
            events: e.tags.to_vec(),
            faces: e.faces.map(|f| f.and_then(|f| face_index[f as usize])),
        })
        .collect();
    let (edges, became) = merge_collinear_edges(&arr.nodes, edges);
    let old_nodes: Vec<[u32; 2]> = edges.iter().map(|e| e.nodes).collect();
    let (nodes, edges) = compact_nodes(&arr.nodes, edges);
    let edge_of: rustc_hash::FxHashMap<[u32; 2], u32> = arr
        .edges
        .iter()
        .enumerate()
        .map(|(k, e)| (e.nodes, k as u32))
        .collect();
    // A piece a -> b of the arrangement walks its (straight) joined edge
    // forwards when it points the same way.
    let half_edge = |a: u32, b: u32| -> HalfEdge {
        let edge = became[edge_of[&[a.min(b), a.max(b)]] as usize];
        let [s, t] = old_nodes[edge as usize];
        let along = arr.nodes[t as usize] - arr.nodes[s as usize];
        let piece = arr.nodes[b as usize] - arr.nodes[a as usize];
        HalfEdge {
            edge,
            forward: along.dot(piece) > 0.0,
        }
    };
    let cycle = |ring: &[u32]| -> Vec<HalfEdge> {
        let n = ring.len();
        closed_cycle(
            (0..n)
                .map(|k| half_edge(ring[k], ring[(k + 1) % n]))
                .collect(),
        )
    };
    let faces = faces
        .into_iter()
        .map(|(f, d)| {
            let face = &arr.faces[f];
            MeshFace {
                outer: cycle(&face.outer),
                holes: face.holes.iter().map(|h| cycle(h)).collect(),
                area: face.area,
                structure: d.structure,
                class: d.class,
                backprojection_type: d.backprojection_type,
                sample: d.sample,
                parts: Vec::new(),
            }
        })
        .collect();
    (nodes, edges, faces)
}

/// A cycle of half-edges with the repeats of joined edges taken out: pieces
/// of one edge in a row become that edge once, also across the cycle's start.
fn closed_cycle(mut cycle: Vec<HalfEdge>) -> Vec<HalfEdge> {
    cycle.dedup();
    while cycle.len() > 1 && cycle.first() == cycle.last() {
        cycle.pop();
    }
    cycle
}

/// Join edges meeting at a node of degree two when they are collinear and
/// separate the same faces: split points of traces that were merged away.
/// Returns the edges left and, for every input edge, the one it became part
/// of.
fn merge_collinear_edges(nodes: &[DVec2], mut edges: Vec<MeshEdge>) -> (Vec<MeshEdge>, Vec<u32>) {
    let mut merged_into: Vec<u32> = (0..edges.len() as u32).collect();
    let mut incident: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
    for (k, e) in edges.iter().enumerate() {
        incident[e.nodes[0] as usize].push(k);
        incident[e.nodes[1] as usize].push(k);
    }
    let mut alive = vec![true; edges.len()];
    for n in 0..nodes.len() {
        let live: Vec<usize> = incident[n].iter().copied().filter(|&k| alive[k]).collect();
        let [e1, e2] = live[..] else { continue };
        // Orient e1 into n and e2 out of n.
        let into = |e: &MeshEdge| {
            if e.nodes[1] as usize == n {
                (e.nodes[0], e.faces)
            } else {
                (e.nodes[1], [e.faces[1], e.faces[0]])
            }
        };
        let (a, faces_a) = into(&edges[e1]);
        let (b, faces_b_rev) = into(&edges[e2]);
        let faces_b = [faces_b_rev[1], faces_b_rev[0]];
        let (pa, pn, pb) = (nodes[a as usize], nodes[n], nodes[b as usize]);
        let collinear = straight_through(pa, pn, pb);
        let kinds = |e: &MeshEdge| e.events.iter().any(|ev| ev.kind() == "D0");
        // Keep nodes where the kind of discontinuity changes (a D0 contact
        // ending where an EV trace continues along the same line).
        if a == b || faces_a != faces_b || !collinear || kinds(&edges[e1]) != kinds(&edges[e2]) {
            continue;
        }
        let mut events = edges[e1].events.clone();
        for ev in &edges[e2].events {
            if !events.contains(ev) {
                events.push(*ev);
            }
        }
        let order = edges[e1].order.into_iter().chain(edges[e2].order).min();
        edges[e1] = MeshEdge {
            nodes: [a, b],
            events,
            faces: faces_a,
            order,
        };
        alive[e2] = false;
        merged_into[e2] = e1 as u32;
        incident[b as usize].retain(|&k| k != e2);
        incident[b as usize].push(e1);
    }
    // Follow the merges to the surviving edge, then number the survivors.
    let mut new_id = vec![u32::MAX; edges.len()];
    let mut kept = Vec::new();
    for (k, (e, keep)) in edges.into_iter().zip(&alive).enumerate() {
        if *keep {
            new_id[k] = kept.len() as u32;
            kept.push(e);
        }
    }
    let became = (0..merged_into.len())
        .map(|mut k| {
            while merged_into[k] as usize != k {
                k = merged_into[k] as usize;
            }
            new_id[k]
        })
        .collect();
    (kept, became)
}

/// Keep only the nodes some edge uses, renumbered in order.
pub(crate) fn compact_nodes(
    nodes: &[DVec2],
    mut edges: Vec<MeshEdge>,
) -> (Vec<DVec2>, Vec<MeshEdge>) {
    let mut new_id = vec![u32::MAX; nodes.len()];
    let mut kept = Vec::new();
    for e in &mut edges {
        for n in &mut e.nodes {
            if new_id[*n as usize] == u32::MAX {
                new_id[*n as usize] = kept.len() as u32;
                kept.push(nodes[*n as usize]);
            }
            *n = new_id[*n as usize];
        }
    }
    (kept, edges)
}
