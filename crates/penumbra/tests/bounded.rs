//! Bounded interpolants (`interpolation::bounded`, Secs. IV-A, VI-C, VI-D):
//! on every built-in scene, for three bounds, the largest error at 100,000
//! random receiver points (uniform by area, exact values from the
//! from-point backprojection) is at most the bound.

use penumbra::backprojection::Query;
use penumbra::interpolation::{self, structured, Options};
use penumbra::scene::{builtin, SurfaceSampler};
use penumbra::{irradiance, mesh};
use rand::SeedableRng;
use rayon::prelude::*;

/// Random receiver points per scene.
const POINTS: usize = 100_000;

/// The bounds, as shares of the scene's irradiance scale: about a tenth,
/// a fortieth and a two-hundredth of an 8-bit level of a render exposed
/// for the scene's brightest unoccluded point.
const SHARES: [f64; 3] = [2e-3, 5e-4, 1e-4];

#[test]
fn max_error_is_met_at_random_points_of_every_builtin_scene() {
    for info in builtin::list() {
        let scene = builtin::load(info.name, 0).unwrap();
        let m = mesh::mesh_scene(&scene);
        let scale = structured::irradiance_scale(&scene);
        assert!(scale > 0.0, "{}", info.name);
        let sampler = SurfaceSampler::new(&scene).unwrap();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(20);
        let queries: Vec<Query> = (0..POINTS)
            .map(|_| {
                let (id, p) = sampler.sample(&mut rng);
                Query::on_polygon(&scene, id, p)
            })
            .collect();
        let exact: Vec<f64> = queries
            .par_iter()
            .map(|q| irradiance::value_at_point(&scene, q))
            .collect();
        let largest = |i: &interpolation::Interpolant| {
            queries
                .par_iter()
                .zip(&exact)
                .map(|(q, &x)| (i.irradiance_value(&scene, &m, q) - x).abs())
                .reduce(|| 0.0, f64::max)
        };
        // The bound is not met without the refinement.
        let (plain, _) = interpolation::build(&scene, &m, &Options::default());
        let plain_error = largest(&plain);
        let smallest = SHARES[2] * scale;
        assert!(
            plain_error > smallest,
            "{}: the default interpolant already meets {smallest:e} ({plain_error:e})",
            info.name
        );
        let mut nodes = Vec::new();
        for share in SHARES {
            let e = share * scale;
            let start = std::time::Instant::now();
            let (i, _, report) = interpolation::build_bounded(&scene, &m, &Options::default(), e);
            let seconds = start.elapsed().as_secs_f64();
            let error = largest(&i);
            println!(
                "{:<20} E {share:e} x {scale:.4e} = {e:.3e}: {} nodes ({} elements), \
                 largest error at {POINTS} points {error:.3e} ({:.2} E), built in {seconds:.2} s; \
                 unresolved {} ({:.1e} m^2)",
                info.name,
                report.nodes,
                report.elements,
                error / e,
                report.unresolved,
                report.unresolved_area,
            );
            assert!(error <= e, "{}: error {error:e} above {e:e}", info.name);
            assert_eq!(report.nodes, i.degree_stats().node_values);
            assert_eq!(report.max_error, e);
            assert!(report.worst.is_finite() && report.points > 0);
            nodes.push(report.nodes);
        }
        assert!(
            nodes.windows(2).all(|w| w[0] < w[1]),
            "{}: nodes {nodes:?} do not grow as the bound shrinks",
            info.name
        );
    }
}

#[test]
fn a_bound_through_the_options_is_the_bounded_build() {
    // Options::max_error routes interpolation::build (and so every command)
    // through the bounded build; each receiver's elements pass their check.
    let scene = builtin::load("simple-desk", 2).unwrap();
    let m = mesh::mesh_scene(&scene);
    let e = 5e-4 * structured::irradiance_scale(&scene);
    let options = Options {
        max_error: Some(e),
        ..Options::default()
    };
    let (via_options, _) = interpolation::build(&scene, &m, &options);
    let (direct, _, report) = interpolation::build_bounded(&scene, &m, &Options::default(), e);
    assert_eq!(
        via_options.degree_stats().node_values,
        direct.degree_stats().node_values
    );
    assert_eq!(report.linear_tol, Some(4.0 * e));
    let singular: usize = direct.receivers.iter().map(|r| r.singular.len()).sum();
    assert!(singular > 0, "no singular element");
    let mut checked = 0;
    for (rm, ri) in m.receivers.iter().zip(&direct.receivers) {
        for k in 0..ri.elements.len() {
            let (err, points) = interpolation::bounded::check_element(&scene, rm, ri, k);
            let umbra = rm.faces[ri.elements[k].triangle.face as usize].class
                == penumbra::backprojection::FaceClass::Umbra;
            if !umbra && points > 0 && report.unresolved == 0 {
                assert!(
                    err <= interpolation::bounded::CHECK_SHARE * e + 1e-15,
                    "{err:e}"
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 1000 || report.unresolved > 0);
}
