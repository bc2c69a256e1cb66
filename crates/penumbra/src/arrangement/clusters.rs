//! Clusters of arrangement nodes closer than the merge distance, found
//! without enumerating pairs (snap rounding's first step).

use glam::DVec2;
use rayon::prelude::*;
use rustc_hash::FxHashMap as HashMap;

use crate::geometry::tolerance::TINY;

/// The clusters of nodes closer than the merge distance: the connected
/// components of the graph joining every two nodes at most that far apart,
/// each node mapped to the smallest id of its cluster.
///
/// Crossings of many traces through one point make clusters of thousands of
/// nodes, so pairs are not enumerated: nodes are kept in cells of side
/// `merge / 2` (any two in one cell are close: a clique), and two cells at
/// most two apart are joined by the first close pair found between them,
/// skipped once they are one cluster already.
pub(super) struct Clusters {
    merge: f64,
    side: f64,
    cells: HashMap<(i64, i64), super::CellNodes>,
    uf: UnionFind,
}

impl Clusters {
    pub(super) fn new(merge: f64) -> Clusters {
        Clusters {
            merge,
            side: (0.5 * merge).max(TINY),
            cells: HashMap::default(),
            uf: UnionFind(Vec::new()),
        }
    }

    fn key(&self, p: DVec2) -> (i64, i64) {
        (
            (p.x / self.side).floor() as i64,
            (p.y / self.side).floor() as i64,
        )
    }

    /// Cluster nodes `first..` with all before them; the representative of every node.
    pub(super) fn add(&mut self, nodes: &[DVec2], first: usize) -> Vec<u32> {
        self.uf.0.extend(first as u32..nodes.len() as u32);
        if nodes.len() - first > first {
            // Mostly new: cluster everything anew through sorted cells.
            self.cells.clear();
            self.uf = UnionFind((0..nodes.len() as u32).collect());
            self.sweep(nodes);
        } else {
            for id in first..nodes.len() {
                self.add_one(nodes, id as u32);
            }
        }
        (0..nodes.len() as u32).map(|n| self.uf.find(n)).collect()
    }

    /// One node against the cells around it.
    fn add_one(&mut self, nodes: &[DVec2], id: u32) {
        let p = nodes[id as usize];
        let (kx, ky) = self.key(p);
        for dx in -2..=2 {
            for dy in -2..=2 {
                let Some(list) = self.cells.get(&(kx + dx, ky + dy)) else {
                    continue;
                };
                if self.uf.find(list[0]) == self.uf.find(id) {
                    continue;
                }
                let close = (dx, dy) == (0, 0)
                    || list
                        .iter()
                        .any(|&o| nodes[o as usize].distance(p) <= self.merge);
                if close {
                    let first = list[0];
                    self.uf.union(first, id);
                }
            }
        }
        self.cells.entry((kx, ky)).or_default().push(id);
    }

    /// All nodes at once: sorted into cells, cliques joined in one sweep,
    /// then neighbouring cells.
    fn sweep(&mut self, nodes: &[DVec2]) {
        let mut keyed: Vec<((i64, i64), u32)> = nodes
            .par_iter()
            .enumerate()
            .map(|(id, &p)| (self.key(p), id as u32))
            .collect();
        keyed.par_sort_unstable();
        let mut runs: Vec<((i64, i64), std::ops::Range<usize>)> = Vec::new();
        for (k, &(key, _)) in keyed.iter().enumerate() {
            match runs.last_mut() {
                Some((last, run)) if *last == key => run.end = k + 1,
                _ => runs.push((key, k..k + 1)),
            }
        }
        for (_, run) in &runs {
            for e in &keyed[run.start + 1..run.end] {
                self.uf.union(keyed[run.start].1, e.1);
            }
        }
        self.cells = runs
            .iter()
            .map(|(key, run)| (*key, keyed[run.clone()].iter().map(|e| e.1).collect()))
            .collect();
        for ((kx, ky), run) in &runs {
            for dx in -2..=2 {
                for dy in -2..=2 {
                    // Each unordered pair of cells once.
                    if (dx, dy) <= (0, 0) {
                        continue;
                    }
                    let Some(other) = self.cells.get(&(kx + dx, ky + dy)) else {
                        continue;
                    };
                    let (a, b) = (keyed[run.start].1, other[0]);
                    if self.uf.find(a) == self.uf.find(b) {
                        continue;
                    }
                    let close = keyed[run.clone()].iter().any(|p| {
                        other
                            .iter()
                            .any(|&q| nodes[p.1 as usize].distance(nodes[q as usize]) <= self.merge)
                    });
                    if close {
                        self.uf.union(a, b);
                    }
                }
            }
        }
    }
}

struct UnionFind(Vec<u32>);

impl UnionFind {
    fn find(&mut self, mut i: u32) -> u32 {
        while self.0[i as usize] != i {
            let g = self.0[self.0[i as usize] as usize];
            self.0[i as usize] = g;
            i = g;
        }
        i
    }
    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.0[ra.max(rb) as usize] = ra.min(rb);
        }
    }
}
