//! The project's fuzz harness: seed scenes, mutators, a checker and a driver.
//!
//! A *case* is a scene text derived deterministically from a `u64` seed
//! ([`case`]): a seed scene ([`seeds`]) changed by a few structural mutators
//! (on the polygon list, re-serialised) and sometimes by text mutators (on the
//! JSON bytes) ([`mutate`]). The checker ([`check::check`]) says whether it is
//! refused cleanly, passes, or is a finding; the driver ([`run`]) runs cases
//! for a budget, each on a worker thread with a time limit, and collects the
//! findings with their input text. [`minimise`] reduces a finding's scene
//! while it fails the same way.
//!
//! ```
//! use penumbra::fuzz::{self, check::Outcome};
//! let c = fuzz::case(0);
//! assert_eq!(c, fuzz::case(0)); // deterministic
//! let plate = fuzz::mutate::to_json(&fuzz::seeds::seed_scene(0));
//! assert_eq!(fuzz::check::check(&plate, &Default::default()), Outcome::Passed);
//! ```

pub mod check;
pub mod mutate;
pub mod seeds;

use std::collections::BTreeMap;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use serde::Serialize;

use check::{CheckOptions, FindingKind, Outcome};

/// One generated input.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The seed it was generated from.
    pub seed: u64,
    /// The scene text (JSON).
    pub text: String,
    /// The seed scene and the mutations applied, in order.
    pub history: Vec<String>,
}

/// The case of `seed`: a seed scene (a fixed one, or a random one) and 0 to 3
/// structural mutations, sometimes extreme coordinates, sometimes 1 or 2 text
/// mutations.
pub fn case(seed: u64) -> Case {
    let mut r = Pcg64::seed_from_u64(seed);
    let mut history = Vec::new();
    let mut desc = if r.random_bool(0.6) {
        let k = r.random_range(0..seeds::SEED_NAMES.len());
        history.push(format!("seed scene {}", seeds::SEED_NAMES[k]));
        seeds::seed_scene(k)
    } else {
        let s = r.random_range(0..10_000u64);
        history.push(format!("random scene {s}"));
        seeds::random_description(s)
    };
    let n = [0, 1, 1, 1, 2, 2, 3][r.random_range(0..7)];
    for _ in 0..n {
        let which = r.random_range(0..mutate::STRUCTURAL.len());
        history.push(mutate::mutate_scene(&mut desc, which, &mut r));
    }
    if r.random_bool(0.05) {
        let k = mutate::extreme_coordinates(&mut desc, 0.05, &mut r);
        history.push(format!("{k} coordinates made extreme"));
    }
    let mut text = mutate::to_json(&desc);
    if r.random_bool(0.15) {
        for _ in 0..r.random_range(1..3) {
            let which = r.random_range(0..mutate::TEXTUAL.len());
            let (t, what) = mutate::mutate_text(&text, which, &mut r);
            text = t;
            history.push(what);
        }
    }
    Case {
        seed,
        text,
        history,
    }
}

/// The seed of case `k` of a run with seed `seed`: `seed * 2^32 + k`, so that
/// runs with different seeds do not overlap.
pub fn case_seed(seed: u64, k: u64) -> u64 {
    (seed << 32).wrapping_add(k)
}

/// A finding with its input.
#[derive(Clone, Debug, Serialize)]
pub struct Finding {
    /// The kind.
    pub kind: FindingKind,
    /// The case's seed.
    pub seed: u64,
    /// How it failed ([`Outcome::signature`]).
    pub signature: String,
    /// What failed.
    pub detail: String,
    /// How the input was made.
    pub history: Vec<String>,
    /// The input scene text.
    #[serde(skip)]
    pub text: String,
    /// Seconds the case took (the limit, for `slow`).
    pub seconds: f64,
}

/// What to run.
#[derive(Clone, Debug)]
pub struct Config {
    /// Stop after this many cases.
    pub cases: Option<u64>,
    /// Stop after this many seconds (a case started before is finished).
    pub seconds: Option<f64>,
    /// Seed of the run (see [`case_seed`]).
    pub seed: u64,
    /// A case running longer is a `slow` finding and is left behind.
    pub time_limit: Duration,
    /// Stop the run after this many `slow` cases: each one left behind keeps
    /// a core busy and may keep growing its memory.
    pub max_slow: u64,
    /// Parameters of the checks.
    pub check: CheckOptions,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            cases: Some(100),
            seconds: None,
            seed: 0,
            time_limit: Duration::from_secs(60),
            max_slow: 4,
            check: CheckOptions::default(),
        }
    }
}

/// Counts and findings of a run.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Report {
    /// Cases run.
    pub cases: u64,
    /// Cases refused with a clean error.
    pub clean_errors: u64,
    /// Cases that passed every check.
    pub passed: u64,
    /// Findings by kind name.
    pub by_kind: BTreeMap<String, u64>,
    /// Findings by [`Outcome::signature`].
    pub by_signature: BTreeMap<String, u64>,
    /// Every finding.
    pub findings: Vec<Finding>,
    /// Seconds the run took.
    pub seconds: f64,
    /// Whether the run stopped early, after `max_slow` slow cases.
    pub stopped_by_slow_cases: bool,
}

impl Report {
    /// Number of findings.
    pub fn finding_count(&self) -> u64 {
        self.findings.len() as u64
    }
}

/// The result of one case as the driver reports it to its observer.
#[derive(Clone, Debug)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// Its outcome (a `slow` case is `Finding(Slow, ..)`).
    pub outcome: Outcome,
    /// Seconds it took.
    pub seconds: f64,
}

/// Check `text` on a worker thread; `None` if it is still running after
/// `limit` (the thread is then left behind, detached).
///
/// The case runs in a thread pool of its own, so that the parallel work of
/// a case left behind does not hold up the cases after it.
pub fn check_with_limit(text: &str, options: &CheckOptions, limit: Duration) -> Option<Outcome> {
    let (tx, rx) = mpsc::channel();
    let text = text.to_string();
    let options = *options;
    let spawned = std::thread::Builder::new()
        .name("fuzz-case".into())
        .stack_size(64 << 20)
        .spawn(move || {
            let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
            let outcome = match rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .stack_size(64 << 20)
                .build()
            {
                Ok(pool) => pool.install(|| check::check(&text, &options)),
                Err(e) => Outcome::Finding(
                    FindingKind::Panic,
                    format!("cannot start the case's thread pool: {e}"),
                ),
            };
            let _ = tx.send(outcome);
        });
    if let Err(e) = spawned {
        return Some(Outcome::Finding(
            FindingKind::Panic,
            format!("cannot start a worker thread: {e}"),
        ));
    }
    match rx.recv_timeout(limit) {
        Ok(o) => Some(o),
        Err(mpsc::RecvTimeoutError::Timeout) => None,
        Err(mpsc::RecvTimeoutError::Disconnected) => Some(Outcome::Finding(
            FindingKind::Panic,
            "the worker thread ended without a result".into(),
        )),
    }
}

/// Run cases `case_seed(config.seed, 0), case_seed(config.seed, 1), ...`
/// until the budget (cases or seconds, whichever ends first; at least one
/// must be set) is used or `max_slow` cases were slow, calling `observe`
/// after each case.
pub fn run(config: &Config, mut observe: impl FnMut(&CaseResult)) -> Report {
    let start = Instant::now();
    let mut report = Report::default();
    for k in 0.. {
        if config.cases.is_some_and(|n| k >= n)
            || config
                .seconds
                .is_some_and(|s| start.elapsed().as_secs_f64() >= s)
            || (config.cases.is_none() && config.seconds.is_none())
        {
            break;
        }
        let c = case(case_seed(config.seed, k));
        let t0 = Instant::now();
        let outcome =
            check_with_limit(&c.text, &config.check, config.time_limit).unwrap_or_else(|| {
                Outcome::Finding(
                    FindingKind::Slow,
                    format!(
                        "still running after {:.0} s",
                        config.time_limit.as_secs_f64()
                    ),
                )
            });
        let seconds = t0.elapsed().as_secs_f64();
        report.cases += 1;
        match &outcome {
            Outcome::CleanError(_) => report.clean_errors += 1,
            Outcome::Passed => report.passed += 1,
            Outcome::Finding(kind, detail) => {
                *report.by_kind.entry(kind.name().into()).or_default() += 1;
                *report.by_signature.entry(outcome.signature()).or_default() += 1;
                report.findings.push(Finding {
                    kind: *kind,
                    seed: c.seed,
                    signature: outcome.signature(),
                    detail: detail.clone(),
                    history: c.history.clone(),
                    text: c.text.clone(),
                    seconds,
                });
            }
        }
        let slow = outcome.finding() == Some(FindingKind::Slow);
        observe(&CaseResult {
            case: c,
            outcome,
            seconds,
        });
        if slow && report.by_kind.get("slow").copied().unwrap_or(0) >= config.max_slow {
            report.stopped_by_slow_cases = true;
            break;
        }
    }
    report.seconds = start.elapsed().as_secs_f64();
    report
}

/// The outcome of a text under a time limit, a `slow` finding if over it.
pub fn outcome_with_limit(text: &str, options: &CheckOptions, limit: Duration) -> Outcome {
    check_with_limit(text, options, limit).unwrap_or_else(|| {
        Outcome::Finding(
            FindingKind::Slow,
            format!("still running after {:.0} s", limit.as_secs_f64()),
        )
    })
}

/// Reduce a failing scene text by removing polygons, then vertices, while it
/// still fails the same way (same [`Outcome::signature`]; `slow` means over
/// `limit`). Returns the smallest scene found, re-serialised, with its
/// outcome (the text itself if it does not parse as a scene or does not fail).
pub fn minimise(text: &str, options: &CheckOptions, limit: Duration) -> (String, Outcome) {
    let first = outcome_with_limit(text, options, limit);
    let Ok(mut desc) = crate::scene::json::parse(text, "fuzz.json") else {
        return (text.to_string(), first);
    };
    if first.finding().is_none() {
        return (text.to_string(), first);
    }
    let signature = first.signature();
    let mut last = first;
    let mut fails = |d: &crate::scene::SceneDescription| {
        let o = outcome_with_limit(&mutate::to_json(d), options, limit);
        let same = o.signature() == signature;
        if same {
            last = o;
        }
        same
    };
    loop {
        let mut progressed = false;
        let mut p = 0;
        while p < desc.polygons.len() && desc.polygons.len() > 1 {
            let mut smaller = desc.clone();
            smaller.polygons.remove(p);
            if fails(&smaller) {
                desc = smaller;
                progressed = true;
            } else {
                p += 1;
            }
        }
        for p in 0..desc.polygons.len() {
            let mut v = 0;
            while v < desc.polygons[p].vertices.len() && desc.polygons[p].vertices.len() > 3 {
                let mut smaller = desc.clone();
                smaller.polygons[p].vertices.remove(v);
                if fails(&smaller) {
                    desc = smaller;
                    progressed = true;
                } else {
                    v += 1;
                }
            }
        }
        if !progressed {
            break;
        }
    }
    let text = mutate::to_json(&desc);
    // The outcome of the last reduction kept (the scene's own outcome).
    (text, last)
}
