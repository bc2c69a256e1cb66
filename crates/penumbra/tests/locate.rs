//! `interpolation::locate::TriangleLocator` against brute force over every
//! triangle, on the built-in scenes' receiver triangulations and on random
//! ones: whatever triangle it returns contains the point (barycentric
//! coordinates at least `-SIDE_SLACK`, and they are `basis::barycentric`'s),
//! and it returns none only where no triangle contains the point.

use glam::DVec2;
use penumbra::interpolation::locate::{TriangleLocator, SIDE_SLACK};
use penumbra::interpolation::{basis, Degree, ReceiverInterpolant};
use penumbra::{mesh, scene::builtin};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use spade::{DelaunayTriangulation, Point2, Triangulation as _};

/// A triangulation: node positions and counter-clockwise triangles.
struct Mesh {
    name: String,
    nodes: Vec<DVec2>,
    triangles: Vec<[u32; 3]>,
}

impl Mesh {
    fn corners(&self, t: usize) -> [DVec2; 3] {
        self.triangles[t].map(|n| self.nodes[n as usize])
    }

    fn contains(&self, t: usize, p: DVec2) -> bool {
        basis::barycentric(self.corners(t), p)
            .iter()
            .all(|&x| x >= -SIDE_SLACK)
    }

    /// The triangles containing `p`, by testing every one (but those whose
    /// bounding box, grown far more than the slack can reach, misses it).
    fn brute_force(&self, p: DVec2) -> Vec<usize> {
        (0..self.triangles.len())
            .filter(|&t| {
                let c = self.corners(t);
                let (lo, hi) = (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
                let grow = DVec2::splat(1e-6 * (hi - lo).max_element());
                (lo - grow).cmple(p).all() && p.cmple(hi + grow).all() && self.contains(t, p)
            })
            .collect()
    }

    fn bounding_box(&self) -> (DVec2, DVec2) {
        self.triangles.iter().flatten().fold(
            (DVec2::INFINITY, DVec2::NEG_INFINITY),
            |(lo, hi), &n| {
                (
                    lo.min(self.nodes[n as usize]),
                    hi.max(self.nodes[n as usize]),
                )
            },
        )
    }
}

/// What the queries of one triangulation found.
#[derive(Default, Debug)]
struct Tally {
    found: usize,
    none: usize,
}

/// Checks the locator at `p`; `must_find` for points known to be in a
/// triangle (its vertices, or its centroid).
fn check(mesh: &Mesh, locator: &TriangleLocator, p: DVec2, must_find: bool, tally: &mut Tally) {
    let found = locator.locate_barycentric(p);
    assert_eq!(
        locator.locate(p),
        found.map(|(t, _)| t),
        "{}: locate and locate_barycentric differ at {p:?}",
        mesh.name
    );
    match found {
        Some((t, l)) => {
            let t = t as usize;
            assert!(t < mesh.triangles.len());
            let exact = basis::barycentric(mesh.corners(t), p);
            assert!(
                exact.iter().all(|&x| x >= -SIDE_SLACK),
                "{}: {p:?} is not in triangle {t} {:?} (barycentric {exact:?})",
                mesh.name,
                mesh.corners(t)
            );
            assert_eq!(l, exact, "{}: coordinates of {p:?} in {t}", mesh.name);
            tally.found += 1;
        }
        None => {
            let brute = mesh.brute_force(p);
            assert!(
                brute.is_empty() && !must_find,
                "{}: nothing found at {p:?}, which triangles {brute:?} contain (must find: {must_find})",
                mesh.name
            );
            tally.none += 1;
        }
    }
}

/// Queries every vertex, centroid and side (ends, midpoint, random points,
/// and points pushed off it to either side by a range of distances) of
/// every triangle, random points over the bounding box grown by a tenth,
/// and points far outside.
fn check_mesh(mesh: &Mesh, rng: &mut Pcg64, random_points: usize) -> Tally {
    let locator = TriangleLocator::new(&mesh.nodes, &mesh.triangles);
    let mut tally = Tally::default();
    for t in 0..mesh.triangles.len() {
        let c = mesh.corners(t);
        let degenerate = (c[1] - c[0]).perp_dot(c[2] - c[0]) == 0.0;
        for &v in &c {
            check(mesh, &locator, v, !degenerate, &mut tally);
        }
        let centroid = (c[0] + c[1] + c[2]) / 3.0;
        // A centroid is a third of the heights inside, far more than rounding
        // unless the triangle is degenerate.
        check(mesh, &locator, centroid, !degenerate, &mut tally);
        for i in 0..3 {
            let (a, b) = (c[i], c[(i + 1) % 3]);
            let normal = (b - a).perp().normalize_or_zero();
            let length = (b - a).length();
            for s in [0.5, rng.random::<f64>(), rng.random::<f64>() * 1e-6] {
                let on = a + (b - a) * s;
                check(mesh, &locator, on, false, &mut tally);
                for d in [1e-15, 1e-12, 1e-9, 1e-6, 1e-3] {
                    // The outward side of a counter-clockwise triangle is to the right.
                    check(
                        mesh,
                        &locator,
                        on - normal * (d * length),
                        false,
                        &mut tally,
                    );
                    check(
                        mesh,
                        &locator,
                        on + normal * (d * length),
                        false,
                        &mut tally,
                    );
                }
            }
        }
    }
    let (lo, hi) = mesh.bounding_box();
    if lo.is_finite() {
        let grow = (hi - lo) * 0.1;
        let (lo, hi) = (lo - grow, hi + grow);
        for _ in 0..random_points {
            let p = lo + (hi - lo) * DVec2::new(rng.random::<f64>(), rng.random::<f64>());
            check(mesh, &locator, p, false, &mut tally);
        }
        for p in [lo, hi, lo - (hi - lo), hi + (hi - lo) * 3.0] {
            check(mesh, &locator, p, false, &mut tally);
        }
    }
    for p in [
        DVec2::splat(f64::NAN),
        DVec2::splat(f64::INFINITY),
        DVec2::splat(-1e300),
    ] {
        assert_eq!(locator.locate(p), None, "{}: {p:?}", mesh.name);
    }
    tally
}

fn receiver_meshes(name: &str) -> Vec<Mesh> {
    let scene = builtin::load(name, 0).unwrap();
    let meshes = mesh::mesh_scene(&scene);
    meshes
        .receivers
        .iter()
        .enumerate()
        .map(|(r, m)| {
            let interpolant = ReceiverInterpolant::new(&scene, m, Degree::Linear);
            Mesh {
                name: format!("{name} receiver {r}"),
                triangles: interpolant
                    .elements
                    .iter()
                    .map(|e| e.triangle.nodes)
                    .collect(),
                nodes: interpolant.nodes().to_vec(),
            }
        })
        .collect()
}

#[test]
fn builtin_receivers_agree_with_brute_force() {
    let mut rng = Pcg64::seed_from_u64(1996);
    for name in [
        "simple-desk",
        "desk-drawers",
        "simple-desk-long",
        "cornell-box",
        "big-scene",
    ] {
        let meshes = receiver_meshes(name);
        let mut total = Tally::default();
        let mut triangles = 0;
        for m in &meshes {
            let tally = check_mesh(m, &mut rng, 400);
            total.found += tally.found;
            total.none += tally.none;
            triangles += m.triangles.len();
        }
        // Not a vacuous pass: most queries hit, points pushed off the
        // receivers' boundaries miss.
        assert!(triangles > 100, "{name}: {triangles} triangles");
        assert!(
            total.found > 20 * triangles && total.none > 100,
            "{name}: {total:?}"
        );
    }
}

/// The Delaunay triangulation of `points` without the triangles `drop`
/// rejects (holes, so that points inside the bounding box miss).
fn delaunay(name: &str, points: &[DVec2], drop: impl Fn(usize) -> bool) -> Mesh {
    let mut dt = DelaunayTriangulation::<Point2<f64>>::new();
    for p in points {
        dt.insert(Point2::new(p.x, p.y)).unwrap();
    }
    let nodes: Vec<DVec2> = dt
        .vertices()
        .map(|v| DVec2::new(v.position().x, v.position().y))
        .collect();
    let triangles: Vec<[u32; 3]> = dt
        .inner_faces()
        .map(|f| f.vertices().map(|v| v.fix().index() as u32))
        .enumerate()
        .filter(|&(i, _)| !drop(i))
        .map(|(_, t)| t)
        .collect();
    Mesh {
        name: name.into(),
        nodes,
        triangles,
    }
}

#[test]
fn random_triangulations_agree_with_brute_force() {
    let mut rng = Pcg64::seed_from_u64(7);
    let mut meshes = Vec::new();
    for seed in 0..3 {
        let n = 300 + 300 * seed;
        // Uniform.
        let uniform: Vec<DVec2> = (0..n)
            .map(|_| DVec2::new(rng.random::<f64>(), rng.random::<f64>()))
            .collect();
        meshes.push(delaunay(&format!("uniform {seed}"), &uniform, |_| false));
        // Clustered at a point over eight decades of scale: tiny triangles
        // next to huge ones, and slivers where they meet. Offset far from the
        // origin so that coordinates carry few significant digits of the
        // small triangles.
        let clustered: Vec<DVec2> = (0..n)
            .map(|_| {
                let r = 10f64.powf(-8.0 * rng.random::<f64>());
                let a = std::f64::consts::TAU * rng.random::<f64>();
                DVec2::new(1e3, -2e3) + r * DVec2::new(a.cos(), a.sin())
            })
            .collect();
        meshes.push(delaunay(&format!("clustered {seed}"), &clustered, |i| {
            i % 7 == 3
        }));
        // Nearly collinear: slivers all along a line.
        let flat: Vec<DVec2> = (0..n)
            .map(|_| DVec2::new(rng.random::<f64>(), 1e-7 * rng.random::<f64>()))
            .chain([DVec2::new(0.5, 1.0), DVec2::new(0.5, -1.0)])
            .collect();
        meshes.push(delaunay(&format!("flat {seed}"), &flat, |_| false));
        // An integer lattice: sides along grid lines, many through the
        // locator's cell corners; every other triangle of a few rows dropped.
        let side = 8 + 8 * seed;
        let lattice: Vec<DVec2> = (0..side * side)
            .map(|k| DVec2::new((k % side) as f64, (k / side) as f64))
            .collect();
        meshes.push(delaunay(&format!("lattice {seed}"), &lattice, |i| {
            i % 5 == 0
        }));
    }
    meshes.push(fan(2000));
    for m in &meshes {
        let tally = check_mesh(m, &mut rng, 5000);
        assert!(
            tally.found > 10 * m.triangles.len() && tally.none > 10,
            "{}: {tally:?}",
            m.name
        );
    }
}

/// `n` slivers fanning out of the origin through a quarter turn, and a few
/// big triangles around them.
fn fan(n: usize) -> Mesh {
    let mut nodes = vec![DVec2::ZERO];
    let mut triangles = Vec::new();
    for k in 0..=n {
        let a = std::f64::consts::FRAC_PI_2 * k as f64 / n as f64;
        nodes.push(DVec2::new(a.cos(), a.sin()));
        if k > 0 {
            triangles.push([0, k as u32, k as u32 + 1]);
        }
    }
    // Closing the quarter disc's round side to a square: the corner (1, 1)
    // against a few arc nodes.
    let corner = nodes.len() as u32;
    nodes.push(DVec2::ONE);
    let step = n / 8;
    for k in (0..n).step_by(step) {
        triangles.push([k as u32 + 1, corner, (k + step).min(n) as u32 + 1]);
    }
    Mesh {
        name: "fan".into(),
        nodes,
        triangles,
    }
}

#[test]
fn degenerate_and_empty_triangulations_hold_no_point() {
    let nodes = [DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0), DVec2::Y];
    let empty = TriangleLocator::new(&nodes, &[]);
    assert_eq!(empty.locate(DVec2::splat(0.1)), None);
    let flat = TriangleLocator::new(&nodes, &[[0, 1, 2], [1, 1, 3]]);
    for p in [DVec2::ZERO, DVec2::X, DVec2::new(0.5, 0.0), DVec2::Y] {
        assert_eq!(flat.locate(p), None, "{p:?}");
    }
    // A clockwise triangle holds its points too.
    let clockwise = TriangleLocator::new(&nodes, &[[0, 3, 1]]);
    let p = DVec2::new(0.2, 0.3);
    let (t, l) = clockwise.locate_barycentric(p).unwrap();
    assert_eq!(t, 0);
    assert_eq!(l, basis::barycentric([nodes[0], nodes[3], nodes[1]], p));
    assert_eq!(clockwise.locate(DVec2::new(0.6, 0.6)), None);
}
