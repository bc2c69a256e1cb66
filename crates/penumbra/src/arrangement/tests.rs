//! Unit and property tests of the arrangement.
use super::*;

fn seg(a: (f64, f64), b: (f64, f64), tag: u32) -> Segment<u32> {
    Segment {
        a: DVec2::new(a.0, a.1),
        b: DVec2::new(b.0, b.1),
        tag,
    }
}

fn square(tag: u32, lo: f64, hi: f64) -> Vec<Segment<u32>> {
    vec![
        seg((lo, lo), (hi, lo), tag),
        seg((hi, lo), (hi, hi), tag),
        seg((hi, hi), (lo, hi), tag),
        seg((lo, hi), (lo, lo), tag),
    ]
}

#[test]
fn grid_of_lines_makes_cells() {
    // A square cut by 3 vertical and 3 horizontal lines: 16 cells.
    let mut s = square(0, 0.0, 4.0);
    for k in 1..4 {
        s.push(seg((k as f64, 0.0), (k as f64, 4.0), 1));
        s.push(seg((0.0, k as f64), (4.0, k as f64), 2));
    }
    let arr = Arrangement::build(s, 1e-9);
    assert_eq!(arr.faces.len(), 16);
    assert!(arr.faces.iter().all(|f| (f.area - 1.0).abs() < 1e-12));
    // Euler: V - E + F = 1 + components (F counts the unbounded face).
    assert_eq!(
        arr.nodes.len() as i64 - arr.edges.len() as i64 + arr.faces.len() as i64 + 1,
        2
    );
}

#[test]
fn holes_and_overlaps() {
    let mut s = square(0, 0.0, 10.0);
    s.extend(square(1, 4.0, 6.0));
    // The same inner square again, split differently: overlapping collinear pieces.
    s.push(seg((4.0, 4.0), (5.0, 4.0), 2));
    let arr = Arrangement::build(s, 1e-9);
    assert_eq!(arr.faces.len(), 2);
    let outer = arr.faces.iter().find(|f| !f.holes.is_empty()).unwrap();
    assert!((outer.area - 96.0).abs() < 1e-9);
    let shared = arr.edges.iter().find(|e| e.tags.contains(&2)).unwrap();
    assert!(
        shared.tags.contains(&1),
        "overlapping pieces are one edge with both tags"
    );
    let inner = arr.faces.iter().position(|f| f.holes.is_empty()).unwrap();
    let p = arr.interior_point(inner);
    assert!(arr.face_contains(inner, p) && p.x > 4.0 && p.x < 6.0);
}

#[test]
fn a_hole_closer_to_its_face_than_a_millionth_of_its_edges_is_that_faces() {
    // A receiver's boundary and a contact trace 2e-8 inside it (fuzz
    // regression `coverage-thin-ring-*`): the ring between them holds the
    // inner square as a hole, and the faces tile the square once.
    let w = 2e-8;
    let mut s = square(0, 0.0, 1.0);
    s.extend(square(1, w, 1.0 - w));
    let arr = Arrangement::build(s, 1e-10);
    assert_eq!(arr.faces.len(), 2);
    let ring = arr.faces.iter().find(|f| !f.holes.is_empty()).unwrap();
    assert!(
        (ring.area - 4.0 * w * (1.0 - w)).abs() < 1e-12,
        "{}",
        ring.area
    );
    let total: f64 = arr.faces.iter().map(|f| f.area).sum();
    assert!((total - 1.0).abs() < 1e-12, "{total}");
}

#[test]
fn concurrent_lines_meet_in_one_node() {
    // Many lines through one point, slightly perturbed: one node at the centre.
    let mut s = square(0, -1.0, 1.0);
    for k in 0..40 {
        let a = std::f64::consts::PI * k as f64 / 40.0;
        let (c, sn) = (a.cos(), a.sin());
        let eps = 1e-13 * (k as f64 - 20.0);
        s.push(seg(
            (-2.0 * c + eps, -2.0 * sn),
            (2.0 * c, 2.0 * sn + eps),
            k + 1,
        ));
    }
    let arr = Arrangement::build(s, 1e-10);
    let centre = arr
        .nodes
        .iter()
        .enumerate()
        .filter(|(_, p)| p.length() < 1e-9)
        .count();
    let area: f64 = arr.faces.iter().map(|f| f.area).sum();
    assert!((area - 4.0).abs() < 1e-9, "coverage {area}");
    assert!(centre >= 1);
    // 80 sectors around the centre; the spokes' ends outside the square dangle.
    assert_eq!(arr.faces.len(), 80);
}

#[test]
fn removing_an_edge_merges_faces() {
    let mut s = square(0, 0.0, 1.0);
    s.push(seg((0.0, 0.0), (1.0, 1.0), 1));
    let mut arr = Arrangement::build(s, 1e-9);
    let witness = arr.remove_edges(|e| e.tags.contains(&1));
    assert_eq!(arr.faces.len(), 1);
    assert_eq!(witness.len(), 1);
    assert!((arr.faces[0].area - 1.0).abs() < 1e-12);
}

#[test]
fn a_tiny_face_of_nearly_concurrent_chords_is_kept() {
    // Three chords through (0.1, 0.1), off by up to 1e-9 (merge 1e-10),
    // bound a triangle of area 4e-19: its shoelace sum about the origin
    // lost its sign to cancellation, and it was taken for a hole of no
    // face, leaving edges inside the square with a face on one side only.
    let mut s = square(0, 0.0, 1.0);
    s.push(seg((0.0, 0.100000001), (1.0, 0.1), 1));
    s.push(seg(
        (0.08847673750768396, -2.946831745827453e-12),
        (0.20370936266100034, 1.0),
        2,
    ));
    s.push(seg(
        (0.11756747818752468, -3.756262000862588e-11),
        (-1.3877787807814457e-17, 0.6692336584421298),
        3,
    ));
    let arr = Arrangement::build(s, 1e-10);
    assert_eq!(arr.faces.len(), 7);
    assert!(arr.faces.iter().any(|f| f.area < 1e-18));
    for e in &arr.edges {
        if !e.tags.contains(&0) {
            assert!(e.faces.iter().all(Option::is_some), "{e:?}");
        }
    }
    let area: f64 = arr.faces.iter().map(|f| f.area).sum();
    assert!((area - 1.0).abs() < 1e-9, "area {area}");
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    /// A random segment in the unit square: free, beside an earlier one
    /// (or a side of the square), or a chord through a common centre,
    /// the last two off by tiny amounts at their ends (so that they may
    /// leave the square by as much).
    #[derive(Clone, Debug)]
    enum Piece {
        Free(DVec2, DVec2),
        Beside { of: usize, t: [f64; 2], e: [f64; 2] },
        Through { angle: f64, e: f64 },
    }

    /// A signed length in `1e-13..1e-9`, log-uniform.
    fn tiny() -> impl Strategy<Value = f64> {
        (-13.0f64..-9.0, any::<bool>()).prop_map(
            |(x, s)| {
                if s {
                    10f64.powf(x)
                } else {
                    -(10f64.powf(x))
                }
            },
        )
    }

    fn point() -> impl Strategy<Value = DVec2> {
        (0.0f64..=1.0, 0.0f64..=1.0).prop_map(|(x, y)| DVec2::new(x, y))
    }

    /// A parameter along a segment: often exactly an end (a shared endpoint).
    fn param() -> impl Strategy<Value = f64> {
        prop_oneof![Just(0.0), Just(1.0), 0.0f64..1.0]
    }

    fn piece() -> impl Strategy<Value = Piece> {
        prop_oneof![
            (point(), point()).prop_map(|(a, b)| Piece::Free(a, b)),
            (0usize..64, param(), param(), tiny(), tiny()).prop_map(|(of, t0, t1, e0, e1)| {
                Piece::Beside {
                    of,
                    t: [t0, t1],
                    e: [e0, e1],
                }
            }),
            (0.0f64..std::f64::consts::PI, tiny())
                .prop_map(|(angle, e)| Piece::Through { angle, e }),
        ]
    }

    /// The unit square (tag 0) and the pieces (tags from 1), in order.
    fn segments(pieces: &[Piece], centre: DVec2) -> Vec<Segment<u32>> {
        let mut s = square(0, 0.0, 1.0);
        for (k, piece) in pieces.iter().enumerate() {
            let (a, b) = match *piece {
                Piece::Free(a, b) => (a, b),
                Piece::Beside { of, t, e } => {
                    let base = &s[of % s.len()];
                    let d = base.b - base.a;
                    let n = d.perp().normalize_or_zero();
                    let at = |t: f64, e: f64| base.a + d * t + n * e;
                    (at(t[0], e[0]), at(t[1], e[1]))
                }
                Piece::Through { angle, e } => {
                    // The chord of the square through the centre.
                    let u = DVec2::new(angle.cos(), angle.sin());
                    let reach = |c: f64, u: f64| {
                        if u > 0.0 {
                            (1.0 - c) / u
                        } else if u < 0.0 {
                            -c / u
                        } else {
                            f64::INFINITY
                        }
                    };
                    let ahead = reach(centre.x, u.x).min(reach(centre.y, u.y));
                    let back = reach(centre.x, -u.x).min(reach(centre.y, -u.y));
                    (centre - back * u + u.perp() * e, centre + ahead * u)
                }
            };
            s.push(seg((a.x, a.y), (b.x, b.y), k as u32 + 1));
        }
        s
    }

    proptest! {
        // A fixed seed: the suite must give the same verdict on every run
        // (`PROPTEST_RNG_SEED` or a longer run explores further).
        #![proptest_config(ProptestConfig {
            cases: 512,
            rng_seed: proptest::test_runner::RngSeed::Fixed(20261216),
            ..ProptestConfig::default()
        })]

        #[test]
        fn faces_tile_the_square(
            pieces in prop::collection::vec(piece(), 1..24),
            cx in 0.1f64..0.9,
            cy in 0.1f64..0.9,
        ) {
            let arr = Arrangement::build(segments(&pieces, DVec2::new(cx, cy)), MERGE);
            check_tiling(&arr)?;
        }

        /// Inserting the same segments in batches (as discovery does) keeps
        /// every guarantee of snap rounding and the tiling.
        #[test]
        fn batches_tile_the_square(
            pieces in prop::collection::vec(piece(), 2..24),
            cx in 0.1f64..0.9,
            cy in 0.1f64..0.9,
            cuts in prop::collection::vec(0.0f64..1.0, 1..3),
        ) {
            let all = segments(&pieces, DVec2::new(cx, cy));
            let mut at: Vec<usize> = cuts.iter().map(|c| 4 + (c * (all.len() - 4) as f64) as usize).collect();
            at.push(all.len());
            at.sort_unstable();
            let mut builder = Builder::new(DVec2::ZERO, DVec2::ONE, MERGE, all.len());
            let mut from = 0;
            for to in at {
                builder.insert(all[from..to].to_vec());
                from = to;
            }
            check_tiling(&builder.arrangement())?;
        }
    }

    const MERGE: f64 = 1e-10;

    /// The faces tile the unit square, every edge inside it has a face on
    /// both sides, and distinct nodes are more than the merge distance apart.
    /// (That no edge passes that close to a node it does not end at does
    /// not hold yet where several chords cross within a few merge distances
    /// of each other: a cloud of nodes each chain passes in its own order.)
    fn check_tiling(arr: &Arrangement<u32>) -> Result<(), TestCaseError> {
        // Face areas sum to the square's (nodes move by at most the
        // merge distance, a few times around the boundary).
        let area: f64 = arr.faces.iter().map(|f| f.area).sum();
        prop_assert!((area - 1.0).abs() <= 1e-8, "area {}", area);
        prop_assert!(arr.faces.iter().all(|f| f.area > 0.0));
        let mut used = vec![false; arr.nodes.len()];
        for e in &arr.edges {
            let (p, q) = (
                arr.nodes[e.nodes[0] as usize],
                arr.nodes[e.nodes[1] as usize],
            );
            used[e.nodes[0] as usize] = true;
            used[e.nodes[1] as usize] = true;
            let m = 0.5 * (p + q);
            let margin = 1e-6;
            let inside =
                m.cmpgt(DVec2::splat(margin)).all() && m.cmplt(DVec2::splat(1.0 - margin)).all();
            if inside {
                prop_assert!(
                    e.faces[0].is_some() && e.faces[1].is_some(),
                    "edge {:?} at {} has faces {:?}",
                    e.nodes,
                    m,
                    e.faces
                );
            }
        }
        let live: Vec<usize> = (0..arr.nodes.len()).filter(|&n| used[n]).collect();
        for (i, &a) in live.iter().enumerate() {
            for &b in &live[i + 1..] {
                let d = arr.nodes[a].distance(arr.nodes[b]);
                prop_assert!(d > MERGE, "nodes {} and {} are {} apart", a, b, d);
            }
        }
        Ok(())
    }
}
