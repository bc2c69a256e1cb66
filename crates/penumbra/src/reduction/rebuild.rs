//! The reduced planar map from the groups of a reduction: one face per
//! group with the exact faces it absorbed as parts, the edges left, and
//! the nodes no edge uses dropped.

use super::groups::Groups;
use crate::geometry::box_index::bounding_box;
use crate::geometry::polygon2d::signed_area;
use crate::mesh::{
    compact_nodes, containment_rings, FacePart, HalfEdge, MeshEdge, MeshFace, ReceiverMesh,
};

/// The mesh whose faces are the groups of `g`.
pub(super) fn rebuild(g: &Groups) -> ReceiverMesh {
    let mesh = g.mesh;
    let roots = g.roots();
    let mut new_face = vec![u32::MAX; mesh.faces.len()];
    for (i, &r) in roots.iter().enumerate() {
        new_face[r as usize] = i as u32;
    }
    let mut new_edge = vec![u32::MAX; mesh.edges.len()];
    let mut edges = Vec::new();
    for (k, e) in mesh.edges.iter().enumerate() {
        if g.removed(k as u32) {
            continue;
        }
        new_edge[k] = edges.len() as u32;
        edges.push(MeshEdge {
            faces: e.faces.map(|f| g.group_of(f).map(|r| new_face[r as usize])),
            ..e.clone()
        });
    }
    let faces: Vec<MeshFace> = roots.iter().map(|&r| face_of(g, r, &new_edge)).collect();
    // Collinear edges are not joined where a removed edge met them: along
    // the kept edge irradiance has a kink at that node (the removed event
    // crossed it there), and the merged face's interpolant needs the node's
    // exact value (joining them doubled Table IV's `eps_is` on Simple
    // Desk, and moved the nodes of the light faces beside the merges).
    let (nodes, edges) = compact_nodes(&mesh.nodes, edges);
    mesh.with_map(nodes, edges, faces)
}

/// The face of group `r`, its cycles on the kept edges (`new_edge`).
fn face_of(g: &Groups, r: u32, new_edge: &[u32]) -> MeshFace {
    let mesh = g.mesh;
    let (outer, holes) = split_cycles(mesh, g.cycles(&g.boundary(r), None));
    let renumber = |c: Vec<HalfEdge>| -> Vec<HalfEdge> {
        c.into_iter()
            .map(|h| HalfEdge {
                edge: new_edge[h.edge as usize],
                forward: h.forward,
            })
            .collect()
    };
    let (outer, holes) = (renumber(outer), holes.into_iter().map(renumber).collect());
    let members = g.members(r);
    if let [f] = members {
        return MeshFace {
            outer,
            holes,
            ..mesh.faces[*f as usize].clone()
        };
    }
    let mut parts: Vec<FacePart> = members.iter().flat_map(|&f| parts_of(mesh, f)).collect();
    // Largest first: it names the merged face and contains the most points.
    parts.sort_by(|a, b| b.area.total_cmp(&a.area));
    let largest = &parts[0];
    MeshFace {
        outer,
        holes,
        area: g.area[r as usize],
        structure: largest.structure.clone(),
        class: g.class(r),
        backprojection_type: largest.backprojection_type,
        sample: largest.sample,
        parts,
    }
}

/// The outer cycle (counter-clockwise: positive area, the largest if a
/// corrupt map had several) and the holes among a face's boundary cycles.
fn split_cycles(
    mesh: &ReceiverMesh,
    mut cycles: Vec<Vec<HalfEdge>>,
) -> (Vec<HalfEdge>, Vec<Vec<HalfEdge>>) {
    let areas: Vec<f64> = cycles.iter().map(|c| signed_area(&mesh.ring(c))).collect();
    let outer = (0..cycles.len())
        .max_by(|&a, &b| areas[a].total_cmp(&areas[b]).then(b.cmp(&a)))
        .expect("a face has a boundary");
    let o = cycles.remove(outer);
    (o, cycles)
}

/// The exact faces face `f` is made of: its parts, or itself.
fn parts_of(mesh: &ReceiverMesh, f: u32) -> Vec<FacePart> {
    let face = &mesh.faces[f as usize];
    if !face.parts.is_empty() {
        return face.parts.clone();
    }
    let rings = containment_rings(&mesh.nodes, &mesh.edges, face);
    vec![FacePart {
        bounds: bounding_box(rings[0].iter().copied()),
        rings,
        structure: face.structure.clone(),
        class: face.class,
        backprojection_type: face.backprojection_type,
        area: face.area,
        sample: face.sample,
    }]
}
