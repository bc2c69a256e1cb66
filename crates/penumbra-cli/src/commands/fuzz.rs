//! `penumbra fuzz`: the project's fuzz harness (`penumbra::fuzz`) on the
//! command line. Findings are written as scene files a user could hand in.

use std::path::Path;
use std::time::Duration;

use anyhow::{bail, Context, Result};
use penumbra::fuzz::{self, check};

use crate::args::FuzzArgs;
use crate::{output, progress};

fn check_options(args: &FuzzArgs) -> check::CheckOptions {
    check::CheckOptions {
        verify_samples: args.samples,
        ..Default::default()
    }
}

fn time_limit(args: &FuzzArgs) -> Result<Duration> {
    if !(args.time_limit.is_finite() && args.time_limit > 0.0) {
        bail!("--time-limit must be a positive number of seconds");
    }
    Ok(Duration::from_secs_f64(args.time_limit))
}

/// Run `f` with panic messages silenced (panics are findings, reported by the
/// harness itself).
fn quietly<T>(f: impl FnOnce() -> T) -> T {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let out = f();
    std::panic::set_hook(hook);
    out
}

/// `--minimise FILE`: print the smallest scene failing like FILE.
fn minimise(args: &FuzzArgs, file: &Path) -> Result<()> {
    let text = std::fs::read_to_string(file)
        .with_context(|| format!("{}: cannot read", file.display()))?;
    let options = check_options(args);
    let limit = time_limit(args)?;
    let (small, outcome) = quietly(|| fuzz::minimise(&text, &options, limit));
    let check::Outcome::Finding(_, detail) = &outcome else {
        bail!(
            "{}: not a finding (a clean error or a pass): nothing to minimise",
            file.display()
        );
    };
    eprintln!(
        "{}: {}: {}",
        file.display(),
        outcome.signature(),
        one_line(detail, 240)
    );
    output::print(small.trim_end())
}

/// `--check FILE...`: the checker's outcome on each file.
fn check_files(args: &FuzzArgs) -> Result<()> {
    let options = check_options(args);
    let limit = time_limit(args)?;
    let mut findings = 0;
    for file in &args.check {
        let text = std::fs::read_to_string(file)
            .with_context(|| format!("{}: cannot read", file.display()))?;
        let outcome = quietly(|| fuzz::outcome_with_limit(&text, &options, limit));
        let line = match &outcome {
            check::Outcome::Passed => "passed".to_string(),
            check::Outcome::CleanError(m) => format!("clean error: {m}"),
            check::Outcome::Finding(_, detail) => {
                findings += 1;
                format!("{}: {detail}", outcome.signature())
            }
        };
        output::print(&format!("{}: {line}", file.display()))?;
    }
    if findings > 0 {
        bail!("{findings} of {} file(s) fail the checks", args.check.len());
    }
    Ok(())
}

fn one_line(s: &str, max: usize) -> String {
    let s = s.replace(['\n', '\r'], " ");
    if s.chars().count() > max {
        format!("{}...", s.chars().take(max).collect::<String>())
    } else {
        s
    }
}

pub fn run(args: &FuzzArgs) -> Result<()> {
    if let Some(file) = &args.minimise {
        return minimise(args, file);
    }
    if !args.check.is_empty() {
        return check_files(args);
    }
    let config = config(args)?;
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create the directory", dir.display()))?;
    }
    let (report, write_error) = fuzz_with_progress(args, &config);
    if let Some(dir) = &args.out {
        let summary = serde_json::to_string_pretty(&report)?;
        output::write_atomic(&dir.join("findings.json"), summary.as_bytes())?;
    }
    if args.json {
        output::print(&serde_json::to_string_pretty(&report)?)?;
    } else {
        output::print(&summary(args, &config, &report))?;
    }
    if let Some(e) = write_error {
        return Err(e);
    }
    if report.finding_count() > 0 {
        bail!(
            "the fuzz run found {} failing case(s)",
            report.finding_count()
        );
    }
    Ok(())
}

/// The run's configuration, from checked arguments.
fn config(args: &FuzzArgs) -> Result<fuzz::Config> {
    if args.seconds.is_some_and(|s| !(s.is_finite() && s > 0.0)) {
        bail!("--seconds must be a positive number");
    }
    if args.cases == Some(0) {
        bail!("--cases must be positive");
    }
    if args.samples == 0 {
        bail!("--samples must be positive");
    }
    Ok(fuzz::Config {
        cases: match (args.cases, args.seconds) {
            (None, None) => Some(1000),
            (c, _) => c,
        },
        seconds: args.seconds,
        seed: args.seed,
        time_limit: time_limit(args)?,
        max_slow: args.max_slow.max(1),
        check: check_options(args),
    })
}

/// Fuzz with a progress bar, printing each finding as it comes and writing
/// its scene into `--out`; the first write error is kept for the end.
fn fuzz_with_progress(
    args: &FuzzArgs,
    config: &fuzz::Config,
) -> (fuzz::Report, Option<anyhow::Error>) {
    let bar = match (config.cases, config.seconds) {
        (Some(n), _) => progress::bar(n, "fuzz"),
        (None, Some(s)) => progress::bar(s.ceil() as u64, "fuzz (s)"),
        (None, None) => unreachable!("one budget is always set"),
    };
    let start = std::time::Instant::now();
    let mut write_error = None;
    let mut found = 0;
    let report = quietly(|| {
        fuzz::run(config, |r| {
            if config.cases.is_some() {
                bar.inc(1);
            } else {
                bar.set_position(start.elapsed().as_secs());
            }
            let (Some(kind), check::Outcome::Finding(_, detail)) =
                (r.outcome.finding(), &r.outcome)
            else {
                return;
            };
            found += 1;
            bar.set_message(format!("{found} found"));
            let name = format!("{kind}-{}", r.case.seed);
            if !args.json {
                let line = format!(
                    "{name}: {}: {} ({})",
                    r.outcome.signature(),
                    one_line(detail, 240),
                    r.case.history.join("; ")
                );
                bar.suspend(|| eprintln!("{line}"));
            }
            if let Some(dir) = &args.out {
                let path = dir.join(format!("{name}.json"));
                if let Err(e) = output::write_atomic(&path, r.case.text.as_bytes()) {
                    write_error.get_or_insert(e);
                }
            }
        })
    });
    bar.finish_and_clear();
    (report, write_error)
}

/// The report in words: counts, findings by kind and by signature.
fn summary(args: &FuzzArgs, config: &fuzz::Config, report: &fuzz::Report) -> String {
    let mut text = format!(
        "fuzz: {} cases in {:.1} s (seed {}): {} clean errors, {} passed, {} findings",
        report.cases,
        report.seconds,
        args.seed,
        report.clean_errors,
        report.passed,
        report.finding_count()
    );
    if report.stopped_by_slow_cases {
        text.push_str(&format!(
            "\nstopped early after {} slow cases (--max-slow)",
            config.max_slow
        ));
    }
    for kind in check::FindingKind::ALL {
        if let Some(n) = report.by_kind.get(kind.name()) {
            text.push_str(&format!("\n  {:<14} {n}", kind.name()));
        }
    }
    if !report.by_signature.is_empty() {
        text.push_str("\nby how they fail:");
        for (s, n) in &report.by_signature {
            text.push_str(&format!("\n  {s:<40} {n}"));
        }
    }
    if let (Some(dir), true) = (&args.out, report.finding_count() > 0) {
        text.push_str(&format!(
            "\nfindings written to {} (<kind>-<seed>.json, findings.json)",
            dir.display()
        ));
    }
    text
}
