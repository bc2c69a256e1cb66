//! The lines of structured sampling in the mesh (paper Sec. IV, Fig. 10b).
//!
//! The lines `u = c` and `v = d` of a receiver's structured sampling
//! ([`super::structured`]) are inserted only inside its light faces, "up to
//! the border of the penumbra": where a line crosses a light face's
//! boundary it gets a node on that map edge (shared by the face beyond,
//! which stays conforming), where two lines cross inside the face a node of
//! the face, and between consecutive nodes along a line inside the face a
//! constraint segment. The rectangles of the grid whose four corners are such
//! crossings and that the face's triangulation covers with exactly two
//! triangles lie entirely in light: they become bi-quadratic cells
//! ([`cells`]); everything else is triangulated.

use glam::DVec2;
use rustc_hash::FxHashMap;

use super::domain::Domain;
use super::structured::{self, StructuredSampling};
use super::triangulation::Triangle;
use crate::backprojection::FaceClass;
use crate::geometry::tolerance::CELL_CORNER;
use crate::mesh::ReceiverMesh;

/// The grid's crossings inside light faces: the node of the crossing of
/// lines `u_lines[i]` and `v_lines[j]` in face `f`, by `(f, i, j)`; and the
/// snap distance the lines were inserted with.
#[derive(Clone, Debug, Default)]
pub struct Grid {
    /// The `u = c` lines, sorted.
    pub u_lines: Vec<f64>,
    /// The `v = d` lines, sorted.
    pub v_lines: Vec<f64>,
    crossings: FxHashMap<(u32, u32, u32), u32>,
    snap: f64,
}

/// One line of the grid: `u = value` (`along_v`) or `v = value`.
#[derive(Clone, Copy)]
struct Line {
    along_v: bool,
    value: f64,
}

impl Line {
    /// Signed distance of `p` from the line.
    fn offset(self, p: DVec2) -> f64 {
        if self.along_v {
            p.x - self.value
        } else {
            p.y - self.value
        }
    }

    /// Position of `p` along the line.
    fn param(self, p: DVec2) -> f64 {
        if self.along_v {
            p.y
        } else {
            p.x
        }
    }
}

/// Insert the lines of `sampling` into the light faces of `domain`; nodes
/// closer than `snap` to an existing one along an edge are that node.
/// Returns the grid's crossings, for [`cells`].
pub fn insert(
    mesh: &ReceiverMesh,
    domain: &mut Domain,
    sampling: &StructuredSampling,
    snap: f64,
) -> Grid {
    let mut grid = Grid {
        u_lines: sampling.u_lines.clone(),
        v_lines: sampling.v_lines.clone(),
        crossings: FxHashMap::default(),
        snap,
    };
    for f in 0..mesh.faces.len() {
        if mesh.faces[f].class != FaceClass::Light {
            continue;
        }
        for (i, &c) in grid.u_lines.iter().enumerate() {
            for (j, &d) in grid.v_lines.iter().enumerate() {
                let p = DVec2::new(c, d);
                if mesh.face_contains(f, p) && mesh.distance_to_edges(p) > snap {
                    let n = domain.add_face_node(f, p);
                    grid.crossings.insert((f as u32, i as u32, j as u32), n);
                }
            }
        }
        let lines: Vec<(Line, usize)> = (grid.u_lines.iter().enumerate())
            .map(|(i, &value)| {
                (
                    Line {
                        along_v: true,
                        value,
                    },
                    i,
                )
            })
            .chain(grid.v_lines.iter().enumerate().map(|(j, &value)| {
                (
                    Line {
                        along_v: false,
                        value,
                    },
                    j,
                )
            }))
            .collect();
        for (line, index) in lines {
            insert_line(mesh, domain, &grid, f, line, index, snap);
        }
    }
    grid
}

/// Line `line` (the `index`-th of its family) in light face `f`: its nodes
/// on the face's boundary and at the grid's crossings, joined by
/// constraint segments where they run inside the face.
fn insert_line(
    mesh: &ReceiverMesh,
    domain: &mut Domain,
    grid: &Grid,
    f: usize,
    line: Line,
    index: usize,
    snap: f64,
) {
    let face = &mesh.faces[f];
    let mut on_line: Vec<(f64, u32)> = Vec::new();
    for h in face.outer.iter().chain(face.holes.iter().flatten()) {
        let k = h.edge as usize;
        // The edge's nodes so far (other lines may have added some) on the
        // line, then its crossing with the line between them.
        let chain = domain.edge_chain(mesh, k);
        for &n in &chain {
            let p = domain.nodes[n as usize];
            if line.offset(p).abs() <= snap {
                on_line.push((line.param(p), n));
            }
        }
        let [a, b] = mesh.edges[k].nodes;
        let (pa, pb) = (mesh.nodes[a as usize], mesh.nodes[b as usize]);
        let (da, db) = (line.offset(pa), line.offset(pb));
        if da.abs() > snap && db.abs() > snap && (da < 0.0) != (db < 0.0) {
            let p = pa + (pb - pa) * (da / (da - db));
            on_line.push((line.param(p), domain.insert_on_edge(mesh, k, p, snap)));
        }
    }
    let others = if line.along_v {
        grid.v_lines.len()
    } else {
        grid.u_lines.len()
    };
    for other in 0..others {
        let key = if line.along_v {
            (f as u32, index as u32, other as u32)
        } else {
            (f as u32, other as u32, index as u32)
        };
        if let Some(&n) = grid.crossings.get(&key) {
            on_line.push((line.param(domain.nodes[n as usize]), n));
        }
    }
    on_line.sort_by(|x, y| x.0.total_cmp(&y.0));
    on_line.dedup_by_key(|x| x.1);
    for w in on_line.windows(2) {
        let (a, b) = (w[0].1, w[1].1);
        let mid = 0.5 * (domain.nodes[a as usize] + domain.nodes[b as usize]);
        // Inside the face, and not along its boundary (a line on an edge
        // adds nothing there).
        if a != b && mesh.face_contains(f, mid) && mesh.distance_to_edges(mid) > snap {
            domain.face_segments[f].push([a, b]);
        }
    }
}

/// A cell of the grid entirely in light: its face, its corners (domain
/// nodes, counter-clockwise from `(u_i, v_j)`) and the two triangles of the
/// face's triangulation that cover it (indices into the face's triangles).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridCell {
    /// The light face.
    pub face: u32,
    /// Corners at `(u_i, v_j)`, `(u_i+1, v_j)`, `(u_i+1, v_j+1)`, `(u_i, v_j+1)`.
    pub corners: [u32; 4],
    /// The two triangles covering it.
    pub triangles: [usize; 2],
}

/// The cells of `grid` entirely in light: rectangles between consecutive
/// grid lines or receiver-vertex coordinates (a cell may end at the
/// receiver's boundary, Fig. 10b), whose four corners are nodes of one light
/// face and whose only triangles in that face's triangulation are two with
/// corners among theirs.
pub fn cells(
    mesh: &ReceiverMesh,
    domain: &Domain,
    grid: &Grid,
    triangles: &[Vec<Triangle>],
) -> Vec<GridCell> {
    let coordinates = |lines: &[f64], of: fn(DVec2) -> f64| {
        let mut c: Vec<f64> = lines.to_vec();
        c.extend(mesh.receiver.local.iter().map(|&p| of(p)));
        c.sort_by(f64::total_cmp);
        c.dedup_by(|a, b| (*a - *b).abs() <= grid.snap);
        c
    };
    let (us, vs) = (
        coordinates(&grid.u_lines, |p| p.x),
        coordinates(&grid.v_lines, |p| p.y),
    );
    // A corner is a node at the crossing itself (to rounding), not one
    // merely within `snap` of it: where a line's crossing with a boundary
    // edge falls that close to another line, the rectangle would reach past
    // the receiver by up to `snap`.
    let exact = CELL_CORNER * structured::receiver_size(&mesh.receiver.local);
    let index = |c: &[f64], x: f64| {
        let k = c.partition_point(|&y| y < x - grid.snap);
        (k < c.len() && (c[k] - x).abs() <= exact).then_some(k as u32)
    };
    let mut at: FxHashMap<(u32, u32, u32), u32> = FxHashMap::default();
    for (f, face) in mesh.faces.iter().enumerate() {
        if face.class != FaceClass::Light {
            continue;
        }
        let cycles = domain.face_cycles(mesh, f);
        for &n in cycles.iter().flatten().chain(&domain.face_nodes[f]) {
            let p = domain.nodes[n as usize];
            if let (Some(i), Some(j)) = (index(&us, p.x), index(&vs, p.y)) {
                at.insert((f as u32, i, j), n);
            }
        }
    }
    let mut out = Vec::new();
    for (&(f, i, j), &c00) in &at {
        let corner = |di: u32, dj: u32| at.get(&(f, i + di, j + dj)).copied();
        let (Some(c10), Some(c11), Some(c01)) = (corner(1, 0), corner(1, 1), corner(0, 1)) else {
            continue;
        };
        let corners = [c00, c10, c11, c01];
        let inside: Vec<usize> = triangles[f as usize]
            .iter()
            .enumerate()
            .filter(|(_, t)| t.nodes.iter().all(|n| corners.contains(n)))
            .map(|(k, _)| k)
            .collect();
        if let [a, b] = inside[..] {
            out.push(GridCell {
                face: f,
                corners,
                triangles: [a, b],
            });
        }
    }
    out.sort_by_key(|c| (c.face, c.corners));
    out
}
