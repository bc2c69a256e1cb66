//! The size-error trade-off sweep (`evaluation::tradeoff`, Secs. V-B.1,
//! VI-A, VII).

use penumbra::evaluation::tradeoff::{self, Series, Settings, CSV_HEADER};
use penumbra::interpolation::Options;
use penumbra::{mesh, scene::builtin};

#[test]
fn nodes_fall_as_tolerances_grow_and_every_error_is_finite() {
    let scene = builtin::load("simple-desk", 0).unwrap();
    let m = mesh::mesh_scene(&scene);
    let settings = Settings {
        size: (80, 60),
        points: 4,
        ..Settings::default()
    };
    let seen = std::sync::atomic::AtomicUsize::new(0);
    let t = tradeoff::sweep(&scene, &m, &Options::default(), &settings, &|_| {
        seen.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(t.rows.len(), settings.variants());
    assert_eq!(seen.into_inner(), settings.variants());
    assert_eq!(t.rows[0].series, Series::Baseline);
    assert_eq!(t.views.len(), scene.views().len());
    for r in &t.rows {
        assert!(r.eps_os.is_finite() && r.eps_os > 0.0, "{r:?}");
        assert!(r.eps_is.is_finite() && r.eps_is >= 0.0, "{r:?}");
        assert!(r.max_error >= r.eps_os && r.nodes > r.elements, "{r:?}");
        assert_eq!(r.eps_is_views.len(), t.views.len());
    }
    for series in [Series::AreaTol, Series::LinearTol] {
        let nodes: Vec<usize> = t.series(series).iter().map(|r| r.nodes).collect();
        assert!(
            nodes.windows(2).all(|w| w[1] < w[0]),
            "{series:?}: {nodes:?}"
        );
    }
    // Reduction removes faces and elements; degree selection keeps both.
    let area = t.series(Series::AreaTol);
    assert!(area
        .windows(2)
        .all(|w| w[1].faces <= w[0].faces && w[1].faces < area[0].faces));
    let linear = t.series(Series::LinearTol);
    assert!(linear.iter().all(|r| r.elements == linear[0].elements));
    // Both together store fewer values than either alone.
    let combined = t
        .rows
        .iter()
        .find(|r| r.series == Series::Combined && r.area_tol == Some(0.09))
        .unwrap();
    let alone = |s: Series, f: &dyn Fn(&tradeoff::Row) -> bool| {
        t.rows.iter().find(|r| r.series == s && f(r)).unwrap().nodes
    };
    assert!(combined.nodes < alone(Series::AreaTol, &|r| r.area_tol == Some(0.09)));
    assert!(combined.nodes < alone(Series::LinearTol, &|r| r.linear_tol == Some(0.008)));
    // The paper's settings are marked: 0.01, 0.09, 0.001, 0.008 and both pairs.
    assert_eq!(t.rows.iter().filter(|r| r.paper).count(), 6);
    let csv = t.csv();
    assert_eq!(csv.lines().next(), Some(CSV_HEADER));
    assert_eq!(csv.lines().count(), 1 + t.rows.len());
    let svg = penumbra::plot::tradeoff_svg(&t, 900, 400).unwrap();
    assert!(svg.contains("area-tol") && svg.contains("linear-tol"));
}
