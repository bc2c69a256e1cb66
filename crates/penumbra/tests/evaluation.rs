//! The object-space error of Eq. 7 (paper Sec. VII) and the convergence of
//! adaptively subdivided interpolants (Sec. IV-A).

mod common;

use glam::DVec3;
use penumbra::interpolation::{self, Degree, Options, ReceiverInterpolant, Subdivision};
use penumbra::mesh::{self, ReceiverMesh};
use penumbra::scene::{builtin, Polygon, Scene};
use penumbra::{backprojection::FaceClass, evaluation, irradiance};
use rand::RngExt;

/// A 4 x 4 floor under a 1 x 1 occluder at height 1 and a 0.5 x 0.5 light
/// at height 2: a smooth penumbra made of a few large faces.
fn smooth_penumbra() -> Scene {
    let quad = |z: f64, s: f64| {
        Polygon::new(vec![
            DVec3::new(-s, -s, z),
            DVec3::new(s, -s, z),
            DVec3::new(s, s, z),
            DVec3::new(-s, s, z),
        ])
    };
    common::scene_of(
        vec![quad(0.0, 2.0), quad(1.0, 0.5)],
        common::square_light(0.5, 2.0),
    )
}

fn subdivided(scene: &Scene, m: &ReceiverMesh, degree: Degree, eps: f64) -> ReceiverInterpolant {
    let options = Options {
        degree,
        subdivision: Some(Subdivision {
            eps,
            max_passes: 12,
        }),
        // Subdivision alone: the convergence measured is its own.
        structured: false,
        ..Options::default()
    };
    ReceiverInterpolant::with_options(scene, m, &options)
}

/// Eq. 7 against an independent estimate: points uniform over the
/// receiver, located through the interpolant (not drawn in its elements),
/// exact values from the from-point backprojection (not the face's), faces
/// in umbra left out. Both estimate the same area-weighted mean.
#[test]
fn object_space_error_matches_an_independent_estimate() {
    let scene = builtin::load("simple-desk", 0).unwrap();
    let m = mesh::mesh_receiver(&scene, 0);
    let i = ReceiverInterpolant::new(&scene, &m, Degree::Linear);
    let eq7 = evaluation::object_space_receiver(&scene, &m, &i, 400);
    let (lo, hi) = m.nodes.iter().fold(
        (glam::DVec2::splat(f64::MAX), glam::DVec2::splat(f64::MIN)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let mut rng = common::rng(7);
    let (mut squares, mut count) = (0.0, 0usize);
    while count < 400_000 {
        let p = lo + (hi - lo) * glam::DVec2::new(rng.random(), rng.random());
        let Some(f) = m.locate(p) else { continue };
        if m.faces[f].class == FaceClass::Umbra {
            continue;
        }
        let Some(v) = i.value(p) else { continue };
        let exact = irradiance::value_at_point(&scene, &m.receiver.query(p));
        squares += (v - exact).powi(2);
        count += 1;
    }
    let independent = (squares / count as f64).sqrt();
    assert!(eq7.eps_os > 0.0, "a linear interpolant is exact?");
    assert!(
        (eq7.eps_os - independent).abs() <= 0.15 * independent,
        "Eq. 7 gives {:.4e}, the independent estimate {independent:.4e}",
        eq7.eps_os
    );
}

/// Halving `eps` never increases `eps_os`, and the error falls with the
/// element count `N` at least as fast as the basis predicts for a smooth
/// function: `h^2 ~ N^-1` for linear elements, `h^3 ~ N^-1.5` for quadratic
/// ones (fitted over the sequence, with 10% slack for the sampling).
#[test]
fn halving_eps_converges_at_the_order_of_the_basis() {
    let scene = smooth_penumbra();
    let m = mesh::mesh_receiver(&scene, 0);
    for (degree, order) in [(Degree::Linear, 1.0), (Degree::Quadratic, 1.5)] {
        let mut runs: Vec<(usize, f64)> = Vec::new();
        for k in 0..5 {
            let eps = 0.0125 / f64::powi(2.0, k);
            let i = subdivided(&scene, &m, degree, eps);
            let e = evaluation::object_space_receiver(&scene, &m, &i, 64);
            if let Some(&(_, before)) = runs.last() {
                assert!(
                    e.eps_os <= before,
                    "{degree:?}: eps {eps} gives eps_os {:.3e}, above {before:.3e}",
                    e.eps_os
                );
            }
            runs.push((i.elements.len(), e.eps_os));
        }
        let (first, last) = (runs[0], runs[runs.len() - 1]);
        let slope = (first.1 / last.1).ln() / (last.0 as f64 / first.0 as f64).ln();
        assert!(
            slope >= 0.9 * order,
            "{degree:?}: eps_os falls as N^-{slope:.2}, the basis predicts N^-{order} ({runs:?})"
        );
    }
}

/// Subdivision splits until no side fails its criteria or the passes run
/// out: with passes to spare, no side of a face in light or penumbra has
/// end values more than `eps` apart.
#[test]
fn no_side_is_left_above_eps() {
    let scene = smooth_penumbra();
    let m = mesh::mesh_receiver(&scene, 0);
    let eps = 0.004;
    let i = subdivided(&scene, &m, Degree::Linear, eps);
    let min_side = 1e-6 * scene.tolerance().diameter;
    for (e, el) in i.elements.iter().enumerate() {
        let f = el.triangle.face as usize;
        if m.faces[f].class == FaceClass::Umbra {
            continue;
        }
        let c = i.corners(e);
        for k in 0..3 {
            let (a, b) = (c[k], c[(k + 1) % 3]);
            let (va, vb) = (
                m.face_irradiance::<f64>(&scene, f, a),
                m.face_irradiance::<f64>(&scene, f, b),
            );
            assert!(
                (va - vb).abs() <= eps || a.distance(b) <= min_side,
                "element {e}: side {a} - {b} spans {:.3e} > eps",
                (va - vb).abs()
            );
        }
    }
}

/// `new` builds the default options' interpolant; with neither structured
/// sampling nor subdivision the domain is the map itself.
#[test]
fn without_sampling_or_subdivision_the_domain_is_the_map() {
    let scene = builtin::load("simple-desk", 3).unwrap();
    let m = mesh::mesh_receiver(&scene, 0);
    let by_new = ReceiverInterpolant::new(&scene, &m, Degree::Quadratic);
    let by_default =
        ReceiverInterpolant::with_options(&scene, &m, &interpolation::Options::default());
    assert_eq!(by_new.elements.len(), by_default.elements.len());
    assert!(
        !by_default.domain.is_map(),
        "no line of structured sampling"
    );
    let plain = interpolation::Options {
        structured: false,
        ..Default::default()
    };
    assert!(ReceiverInterpolant::with_options(&scene, &m, &plain)
        .domain
        .is_map());
}

#[test]
fn an_interpolant_against_itself_has_no_error_and_against_another_the_difference() {
    // eps_os of Eq. 7 against a reference interpolant: 0 against itself;
    // against the exact solution's stand-in (a subdivided interpolant far
    // closer to it) about the error against the exact solution.
    let scene = builtin::load("simple-desk", 3).unwrap();
    let m = mesh::mesh_scene(&scene);
    let (i, _) = interpolation::build(&scene, &m, &Options::default());
    let itself = evaluation::object_space_against(&scene, &m, &i, 16, &m, &i);
    assert_eq!(itself.eps_os, 0.0);
    assert!(itself.points > 1000);
    let fine_options = Options {
        subdivision: Some(Subdivision {
            eps: 1e-4,
            max_passes: 8,
        }),
        ..Options::default()
    };
    let (fine, _) = interpolation::build(&scene, &m, &fine_options);
    let exact = evaluation::object_space(&scene, &m, &i, 16).eps_os;
    let against_fine = evaluation::object_space_against(&scene, &m, &i, 16, &m, &fine).eps_os;
    let fine_error = evaluation::object_space(&scene, &m, &fine, 16).eps_os;
    assert!(fine_error < 0.5 * exact, "{fine_error} vs {exact}");
    // |e(i, fine) - e(i, exact)| <= e(fine, exact) (triangle inequality of
    // the RMS norm, on the same points), with room for the sampling.
    assert!(
        (against_fine - exact).abs() <= 1.5 * fine_error,
        "{against_fine} vs {exact} (fine: {fine_error})"
    );
}

#[test]
fn a_run_measures_every_variant_against_exact_and_full() {
    // The run of Sec. VII's tables: the Table III interpolant first (no
    // error against itself), then the reduced and degree-selected
    // variants, with their statistics consistent and their errors those of
    // object_space recomputed here.
    use penumbra::evaluation::runs::{self, Settings, VariantKind};
    let scene = builtin::load("simple-desk", 2).unwrap();
    let m = mesh::mesh_scene(&scene);
    let settings = Settings {
        size: (64, 48),
        ..Settings::default()
    };
    let run = runs::evaluate_run(&scene, &m, &Options::default(), &settings).unwrap();
    assert_eq!(run.variants.len(), 5);
    let full = &run.variants[0];
    assert!(matches!(full.kind, VariantKind::Full));
    assert_eq!(full.eps_os_full, 0.0);
    assert!(full.eps_is_full.iter().all(|&e| e == 0.0));
    assert_eq!(full.eps_is.len(), scene.views().len());
    let (i, _) = interpolation::build(&scene, &m, &Options::default());
    assert_eq!(
        full.eps_os,
        evaluation::object_space(&scene, &m, &i, 16).eps_os
    );
    let faces: usize = m.receivers.iter().map(|r| r.faces.len()).sum();
    for v in &run.variants[1..] {
        assert!(v.eps_os > 0.0 && v.eps_os_full > 0.0, "{}", v.slug);
        match &v.kind {
            VariantKind::Reduced {
                n_f, n_f_reduced, ..
            } => {
                assert_eq!(*n_f, faces);
                assert!(n_f_reduced < n_f, "{}", v.slug);
            }
            VariantKind::Degrees { stats, .. } => {
                assert!(stats.n_el > 0 && stats.n_eq > 0, "{}", v.slug);
                assert!(
                    v.nodes < full.nodes,
                    "{}: {} vs {}",
                    v.slug,
                    v.nodes,
                    full.nodes
                );
            }
            VariantKind::Full => panic!("one full variant"),
        }
    }
    let tables = runs::tables(
        &[runs::RowRuns {
            label: "Simple Desk".into(),
            runs: std::slice::from_ref(&run),
            paper: Some(&penumbra::study::paper::suite()[0]),
        }],
        &settings,
    );
    let stems: Vec<&str> = tables.iter().map(|(s, _)| s.as_str()).collect();
    assert_eq!(stems, ["table4", "table5", "table6", "table7", "table8"]);
    // The paper's Table IV row stands beside ours.
    assert!(tables[0].1.markdown().contains("(344.9)"));
}
