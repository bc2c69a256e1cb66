//! Bounding volume hierarchy over the scene's polygons.
//!
//! Two queries sit on the hot paths: "which polygons may meet this convex
//! volume" (the shaft between a receiver point and the light, for every exact
//! irradiance evaluation) and "first or any hit along a ray" (rendering and the
//! Monte Carlo oracle). We keep our own small BVH because the `bvh` crate works
//! in nalgebra types, traverses rays only and allocates a result vector per
//! query; here both queries are closures over a flat node array, allocation-free.

use glam::DVec3;

/// Axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Minimum corner.
    pub min: DVec3,
    /// Maximum corner.
    pub max: DVec3,
}

impl Aabb {
    /// The empty box (union identity).
    pub const EMPTY: Aabb = Aabb {
        min: DVec3::splat(f64::INFINITY),
        max: DVec3::splat(f64::NEG_INFINITY),
    };

    /// Bounding box of points.
    pub fn from_points(points: &[DVec3]) -> Aabb {
        points.iter().fold(Aabb::EMPTY, |b, &p| Aabb {
            min: b.min.min(p),
            max: b.max.max(p),
        })
    }
    /// Smallest box containing both.
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }
    /// Centre point.
    pub fn centre(&self) -> DVec3 {
        0.5 * (self.min + self.max)
    }
    /// `max - min`.
    pub fn diagonal(&self) -> DVec3 {
        self.max - self.min
    }
    /// Half the surface area (for the SAH cost).
    fn half_area(&self) -> f64 {
        let d = self.diagonal().max(DVec3::ZERO);
        d.x * d.y + d.y * d.z + d.z * d.x
    }
    /// Whether the box is entirely on the negative side of the plane `n . x = c`
    /// (`n . x < c - slack` everywhere in the box).
    #[inline]
    pub fn below_plane(&self, n: DVec3, c: f64, slack: f64) -> bool {
        // The box corner furthest along n.
        let far = DVec3::new(
            if n.x >= 0.0 { self.max.x } else { self.min.x },
            if n.y >= 0.0 { self.max.y } else { self.min.y },
            if n.z >= 0.0 { self.max.z } else { self.min.z },
        );
        n.dot(far) < c - slack
    }
    /// Parametric entry of the ray `o + t d`, `t` in `[t0, t1]`, into the box.
    #[inline]
    pub fn ray_entry(&self, o: DVec3, inv_d: DVec3, t0: f64, t1: f64) -> Option<f64> {
        let a = (self.min - o) * inv_d;
        let b = (self.max - o) * inv_d;
        let lo = a.min(b);
        let hi = a.max(b);
        let enter = lo.max_element().max(t0);
        let exit = hi.min_element().min(t1);
        (enter <= exit).then_some(enter)
    }
}

#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    /// Leaf: first primitive index into `order`; inner: index of the right child
    /// (the left child is the next node).
    start_or_right: u32,
    /// Number of primitives (0 for inner nodes).
    count: u32,
}

/// A BVH over primitive bounding boxes (built with binned SAH).
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

const LEAF_SIZE: usize = 4;
const BINS: usize = 12;

impl Bvh {
    /// Build over the given primitive boxes; primitive ids are their indices.
    pub fn build(boxes: &[Aabb]) -> Bvh {
        let mut bvh = Bvh {
            nodes: Vec::with_capacity(2 * boxes.len()),
            order: (0..boxes.len() as u32).collect(),
        };
        if !boxes.is_empty() {
            bvh.build_node(boxes, 0, boxes.len());
        }
        bvh
    }

    fn build_node(&mut self, boxes: &[Aabb], start: usize, end: usize) -> usize {
        let bounds = self.order[start..end]
            .iter()
            .fold(Aabb::EMPTY, |b, &i| b.union(&boxes[i as usize]));
        let me = self.nodes.len();
        self.nodes.push(Node {
            bounds,
            start_or_right: start as u32,
            count: (end - start) as u32,
        });
        if end - start <= LEAF_SIZE {
            return me;
        }
        let Some(mid) = self.sah_split(boxes, start, end, &bounds) else {
            return me;
        };
        self.nodes[me].count = 0;
        self.build_node(boxes, start, mid);
        let right = self.build_node(boxes, mid, end);
        self.nodes[me].start_or_right = right as u32;
        me
    }

    /// Partition `order[start..end]` by the best binned-SAH plane; `None` if no
    /// split beats a leaf.
    fn sah_split(
        &mut self,
        boxes: &[Aabb],
        start: usize,
        end: usize,
        bounds: &Aabb,
    ) -> Option<usize> {
        let cb = self.order[start..end].iter().fold(Aabb::EMPTY, |b, &i| {
            let c = boxes[i as usize].centre();
            Aabb {
                min: b.min.min(c),
                max: b.max.max(c),
            }
        });
        let ext = cb.diagonal();
        let axis = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        if !(ext[axis] > 0.0) {
            let mid = (start + end) / 2;
            return (end - start > LEAF_SIZE * 4).then_some(mid);
        }
        let bin_of = |i: u32| {
            let c = boxes[i as usize].centre()[axis];
            (((c - cb.min[axis]) / ext[axis] * BINS as f64) as usize).min(BINS - 1)
        };
        let mut bin_box = [Aabb::EMPTY; BINS];
        let mut bin_n = [0usize; BINS];
        for &i in &self.order[start..end] {
            let b = bin_of(i);
            bin_box[b] = bin_box[b].union(&boxes[i as usize]);
            bin_n[b] += 1;
        }
        let mut best = (f64::INFINITY, 0);
        for split in 1..BINS {
            let (mut lb, mut ln, mut rb, mut rn) = (Aabb::EMPTY, 0, Aabb::EMPTY, 0);
            for b in 0..split {
                lb = lb.union(&bin_box[b]);
                ln += bin_n[b];
            }
            for b in split..BINS {
                rb = rb.union(&bin_box[b]);
                rn += bin_n[b];
            }
            if ln == 0 || rn == 0 {
                continue;
            }
            let cost = lb.half_area() * ln as f64 + rb.half_area() * rn as f64;
            if cost < best.0 {
                best = (cost, split);
            }
        }
        let leaf_cost = bounds.half_area() * (end - start) as f64;
        if best.0 >= leaf_cost && end - start <= LEAF_SIZE * 4 {
            return None;
        }
        let split = if best.0.is_finite() { best.1 } else { BINS / 2 };
        let slice = &mut self.order[start..end];
        slice.sort_by_key(|&i| bin_of(i) >= split);
        let mid = start + slice.iter().filter(|&&i| bin_of(i) < split).count();
        if mid == start || mid == end {
            return Some((start + end) / 2);
        }
        Some(mid)
    }

    /// The primitives of leaf `node`.
    #[inline]
    fn leaf(&self, node: &Node) -> &[u32] {
        let start = node.start_or_right as usize;
        &self.order[start..start + node.count as usize]
    }

    /// Visit every primitive in a leaf whose box passes `overlaps`; inner boxes
    /// failing `overlaps` prune their subtree.
    #[inline]
    pub fn for_each_candidate(
        &self,
        mut overlaps: impl FnMut(&Aabb) -> bool,
        mut visit: impl FnMut(u32),
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let idx = stack[top] as usize;
            let node = &self.nodes[idx];
            if !overlaps(&node.bounds) {
                continue;
            }
            if node.count > 0 {
                self.leaf(node).iter().for_each(|&prim| visit(prim));
            } else {
                stack[top] = node.start_or_right;
                stack[top + 1] = idx as u32 + 1;
                top += 2;
            }
        }
    }

    /// Closest hit along `o + t d` for `t` in `(t_min, t_max)`. `hit(prim, t_max)`
    /// returns the hit parameter of a primitive if it is below `t_max`.
    pub fn closest_hit(
        &self,
        o: DVec3,
        d: DVec3,
        t_min: f64,
        mut t_max: f64,
        mut hit: impl FnMut(u32, f64) -> Option<f64>,
    ) -> Option<(u32, f64)> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv_d = d.recip();
        let mut best = None;
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let idx = stack[top] as usize;
            let node = &self.nodes[idx];
            if node.bounds.ray_entry(o, inv_d, t_min, t_max).is_none() {
                continue;
            }
            if node.count > 0 {
                for &prim in self.leaf(node) {
                    if let Some(t) = hit(prim, t_max) {
                        if t > t_min && t < t_max {
                            t_max = t;
                            best = Some((prim, t));
                        }
                    }
                }
            } else {
                // Visit the nearer child first.
                let (l, r) = (idx + 1, node.start_or_right as usize);
                let tl = self.nodes[l].bounds.ray_entry(o, inv_d, t_min, t_max);
                let tr = self.nodes[r].bounds.ray_entry(o, inv_d, t_min, t_max);
                let (first, second) = match (tl, tr) {
                    (Some(a), Some(b)) if b < a => (r, Some(l)),
                    (Some(_), Some(_)) => (l, Some(r)),
                    (Some(_), None) => (l, None),
                    (None, Some(_)) => (r, None),
                    (None, None) => continue,
                };
                if let Some(s) = second {
                    stack[top] = s as u32;
                    top += 1;
                }
                stack[top] = first as u32;
                top += 1;
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box(x: f64) -> Aabb {
        Aabb {
            min: DVec3::new(x, 0.0, 0.0),
            max: DVec3::new(x + 0.5, 1.0, 1.0),
        }
    }

    #[test]
    fn candidates_and_closest_hit_match_brute_force() {
        let boxes: Vec<Aabb> = (0..100).map(|i| unit_box(i as f64)).collect();
        let bvh = Bvh::build(&boxes);
        let mut seen = Vec::new();
        let overlaps = |b: &Aabb| b.max.x >= 10.0 && b.min.x <= 20.0;
        let mut visited = 0;
        bvh.for_each_candidate(overlaps, |p| {
            visited += 1;
            if overlaps(&boxes[p as usize]) {
                seen.push(p)
            }
        });
        assert!(
            visited < 40,
            "the hierarchy prunes: {visited} primitives visited"
        );
        seen.sort_unstable();
        assert_eq!(seen, (10..=20).collect::<Vec<u32>>());
        // Ray along +x at the box centres: first hit is the first box after x = 30.2.
        let o = DVec3::new(30.2, 0.5, 0.5);
        let hit = bvh.closest_hit(o, DVec3::X, 0.0, f64::INFINITY, |p, _| {
            let b = boxes[p as usize];
            b.ray_entry(o, DVec3::X.recip(), 0.0, f64::INFINITY)
                .filter(|&t| t > 0.0)
        });
        assert_eq!(hit.map(|h| h.0), Some(31));
    }
}
