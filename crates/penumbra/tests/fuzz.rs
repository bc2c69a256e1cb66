//! The fuzz harness: every seed scene passes, cases are deterministic, the
//! checker tells clean errors from findings, a bounded run finds nothing, and
//! every saved regression is refused cleanly or passes.

use std::time::{Duration, Instant};

use penumbra::fuzz::{self, check, check::FindingKind, check::Outcome, mutate, seeds};

#[test]
fn every_seed_scene_passes_the_checker() {
    for (k, desc) in seeds::seed_scenes(3).iter().enumerate() {
        assert!(desc.polygons.len() < 50, "seed {k} is not small");
        let text = mutate::to_json(desc);
        // The reader is not correctly rounded for 17-digit numbers (it may
        // be one unit in the last place off): the file reads back within that.
        let read = penumbra::scene::json::parse(&text, "seed.json").unwrap();
        assert_eq!(read.polygons.len(), desc.polygons.len());
        let pairs = read
            .polygons
            .iter()
            .zip(&desc.polygons)
            .flat_map(|(a, b)| a.vertices.iter().zip(&b.vertices));
        for (a, b) in pairs.chain(read.lights[0].vertices.iter().zip(&desc.lights[0].vertices)) {
            assert!(
                (*a - *b).abs().max_element() <= 2.3e-16 * b.abs().max_element(),
                "seed {k}: {a} vs {b}"
            );
        }
        let outcome = check::check(&text, &check::CheckOptions::default());
        assert_eq!(outcome, Outcome::Passed, "seed {k} ({})", desc.name);
    }
}

#[test]
fn cases_are_deterministic_and_varied() {
    let a: Vec<_> = (0..40).map(fuzz::case).collect();
    let b: Vec<_> = (0..40).map(fuzz::case).collect();
    assert_eq!(a, b);
    let distinct: std::collections::HashSet<&str> = a.iter().map(|c| c.text.as_str()).collect();
    assert!(distinct.len() >= 35, "{} distinct of 40", distinct.len());
    // Structural mutants are files a user could hand in: they parse.
    let parsed = a
        .iter()
        .filter(|c| penumbra::scene::json::parse(&c.text, "c.json").is_ok())
        .count();
    assert!(parsed >= 25, "{parsed} of 40 parse");
}

#[test]
fn mutators_are_deterministic_and_change_the_scene() {
    use rand::SeedableRng;
    let base = seeds::seed_scene(1);
    for which in 0..mutate::STRUCTURAL.len() {
        let run = |seed| {
            let mut d = base.clone();
            let mut r = rand_pcg::Pcg64::seed_from_u64(seed);
            let what = mutate::mutate_scene(&mut d, which, &mut r);
            (d, what)
        };
        let (a, what) = run(7);
        assert_eq!(a, run(7).0, "{what}");
        assert_ne!(a, base, "{what} changed nothing");
    }
    let text = mutate::to_json(&base);
    for which in 0..mutate::TEXTUAL.len() {
        let mut r = rand_pcg::Pcg64::seed_from_u64(3);
        let (t, what) = mutate::mutate_text(&text, which, &mut r);
        assert_ne!(t, text, "{what}");
    }
}

#[test]
fn the_checker_tells_clean_errors_from_findings() {
    let o = check::CheckOptions::default();
    assert!(matches!(check::check("{", &o), Outcome::CleanError(m) if !m.contains('\n')));
    let no_light = r#"{"polygons": [{"vertices": [[0,0,0],[1,0,0],[0,1,0]]}]}"#;
    assert!(matches!(check::check(no_light, &o), Outcome::CleanError(_)));
    assert!(check::is_clean_message(
        "fuzz.json: polygon 0: has 2 distinct vertices"
    ));
    assert!(!check::is_clean_message(""));
    assert!(!check::is_clean_message("two\nlines"));
}

#[test]
fn a_case_over_the_time_limit_is_left_behind() {
    // Meshing the table scene takes well over a millisecond.
    let text = mutate::to_json(&seeds::seed_scene(4));
    let t = Instant::now();
    let o = fuzz::check_with_limit(
        &text,
        &check::CheckOptions::default(),
        Duration::from_millis(1),
    );
    assert_eq!(o, None);
    assert!(t.elapsed() < Duration::from_secs(1));
}

#[test]
fn a_run_stops_after_max_slow_slow_cases() {
    let config = fuzz::Config {
        cases: Some(40),
        seed: 2,
        time_limit: Duration::from_micros(1),
        max_slow: 2,
        ..Default::default()
    };
    let report = fuzz::run(&config, |_| {});
    assert!(report.stopped_by_slow_cases, "{report:?}");
    assert_eq!(report.by_kind.get("slow"), Some(&2));
    assert!(report.cases < 40);
    assert!(report.findings.iter().all(|f| !f.text.is_empty()));
}

/// Cases of the bounded run (seed 1), measured in release on the two shared
/// cores of the CI machine: 800 took 34 s alone, 1000 took 136 s next to the
/// regressions' slow case under a load of 8; 450 took 26 s alone under a load of 9.
const BOUNDED_CASES: u64 = 450;

/// Largest share of the bounded run's cases that may still break a mesh
/// invariant (percent), while the open regressions (`tests/regressions/open/`)
/// are not all fixed; measured: 0 of 450 (it was 1 before occluder vertices
/// at the receiver's plane were moved into it, 3 before the polygon area far
/// from the origin, the section of a polygon standing on the receiver and the
/// backprojection's node merge were fixed, and 7 before the fixes of the
/// light's plane, open surfaces and horizon slivers). Panics, hangs and
/// unclear errors are never allowed.
const OPEN_INVARIANT_PERCENT: u64 = 1;

#[test]
fn a_bounded_run_finds_no_panic_no_hang_and_few_broken_invariants() {
    let config = fuzz::Config {
        cases: Some(BOUNDED_CASES),
        seed: 1,
        ..Default::default()
    };
    let report = fuzz::run(&config, |_| {});
    eprintln!(
        "{} cases in {:.1} s: {} clean errors, {} passed, findings {:?}",
        report.cases, report.seconds, report.clean_errors, report.passed, report.by_kind
    );
    assert_eq!(report.cases, BOUNDED_CASES);
    assert!(report.passed >= BOUNDED_CASES / 3, "{report:?}");
    let describe = |f: &fuzz::Finding| {
        format!(
            "{}-{}: {} ({})",
            f.kind,
            f.seed,
            f.detail,
            f.history.join("; ")
        )
    };
    let hard: Vec<String> = report
        .findings
        .iter()
        .filter(|f| {
            matches!(
                f.kind,
                FindingKind::Panic | FindingKind::Slow | FindingKind::BadError
            )
        })
        .map(describe)
        .collect();
    assert!(hard.is_empty(), "{hard:#?}");
    let broken: Vec<String> = report.findings.iter().map(describe).collect();
    eprintln!("{broken:#?}");
    assert!(
        broken.len() as u64 * 100 <= BOUNDED_CASES * OPEN_INVARIANT_PERCENT,
        "{} of {BOUNDED_CASES} cases break an invariant: {broken:#?}",
        broken.len()
    );
}

/// The regression files of a directory under `tests/regressions`, sorted.
fn regression_files(sub: &str) -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/regressions")
        .join(sub);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    files
}

/// The checker's verdict on a regression file, a case over 60 s as `slow`.
fn verdict(f: &std::path::Path) -> Outcome {
    let text = std::fs::read_to_string(f).unwrap();
    fuzz::check_with_limit(
        &text,
        &check::CheckOptions::default(),
        Duration::from_secs(60),
    )
    .unwrap_or(Outcome::Finding(FindingKind::Slow, "over 60 s".into()))
}

#[test]
fn open_regressions_end_in_a_finding_without_panic_or_hang() {
    // Inputs that still break an invariant (the robustness issue's open
    // cases): each must end, within the time limit, without a panic. One that
    // passes has been fixed: move it up to `tests/regressions/`.
    let mut wrong = Vec::new();
    for f in regression_files("open") {
        let name = f
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        match verdict(&f) {
            Outcome::Finding(FindingKind::Panic | FindingKind::Slow | FindingKind::BadError, d) => {
                wrong.push(format!("{name}: {d}"))
            }
            Outcome::Finding(..) => {}
            other => wrong.push(format!(
                "{name}: {other:?}: fixed, move it to tests/regressions/"
            )),
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}

#[test]
fn every_regression_is_a_clean_error_or_passes() {
    let files = regression_files("");
    let mut failed = Vec::new();
    for f in &files {
        if let Outcome::Finding(kind, detail) = verdict(f) {
            let name = f.file_name().unwrap_or_default().to_string_lossy();
            failed.push(format!("{name}: {kind}: {detail}"));
        }
    }
    eprintln!("{} regressions, {} failing", files.len(), failed.len());
    assert!(!files.is_empty());
    assert!(failed.is_empty(), "{failed:#?}");
}
