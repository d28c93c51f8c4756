//! `mrbp experiment`: every trial of a suite, in parallel, into one folder with a report.
//!
//! The folder holds `suite.toml` (a copy), `results.csv` (a row appended and flushed as each
//! trial finishes, put in the suite's order at the end), `timings.csv` (each trial's wall
//! time, which `results.csv` leaves out so that it depends on the seeds alone),
//! `trials/<id>/` (each trial's run folder), `summary.json`, `report.md` and `plots/`.
//! Trial ids already in `results.csv` are skipped, so an interrupted suite resumes where it
//! stopped. A trial that panics or overruns its wall-clock budget is a row saying so; the
//! others go on. `--shard K/N` runs every N-th trial (a machine of a cluster); `mrbp report
//! DIR... --out DIR` merges the shards' folders into the report of the whole suite.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::{File, OpenOptions};
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use mrbp_cos::ChainOfSight;
use mrbp_sim::experiment::{
    csv, expand, merge_rows, ResultRow, Shard, Status, Suite, Summary, TrialSpec,
};
use mrbp_sim::trial::{run_trial, TrialError, TrialOptions, TrialOutcome};
use mrbp_sim::{Scenario, ScenarioSource};
use rayon::prelude::*;

use crate::report::{read_results, write_report, write_results, RESULTS, SUITE_COPY, TIMINGS};
use crate::run_dir::RunDir;

/// Arguments of `mrbp experiment`.
#[derive(Debug, clap::Args)]
pub struct ExperimentArgs {
    /// The suite, a TOML file.
    pub suite: PathBuf,
    /// Trials run at once; default: the machine's cores.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// The output folder; default `runs/<suite file stem>`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw each trial's picture (`run.png`); off by default for speed.
    #[arg(long)]
    pub pictures: bool,
    /// Wall-clock seconds a trial may take before it is recorded as timed out.
    #[arg(long, default_value_t = 600.0)]
    pub trial_timeout_s: f64,
    /// Run only shard K of N (`K/N`): the trials at positions K, K + N, ... of the suite's
    /// order, for one machine of N. Merge the shards' folders with `mrbp report`.
    #[arg(long, default_value_t = Shard::ALL)]
    pub shard: Shard,
}

/// Runs `mrbp experiment`.
pub fn run(args: ExperimentArgs) -> anyhow::Result<ExitCode> {
    let started = Instant::now();
    let suite = Suite::load(&args.suite)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args.suite.file_stem().unwrap_or_default();
        Path::new("runs").join(stem)
    });
    let dir = RunDir::create(&out)?;
    let text = std::fs::read(&args.suite)
        .with_context(|| format!("cannot read {}", args.suite.display()))?;
    dir.write(SUITE_COPY, &text)?;

    let specs: Vec<TrialSpec> = expand(&suite)
        .into_iter()
        .enumerate()
        .filter(|(position, _)| args.shard.takes(*position))
        .map(|(_, spec)| spec)
        .collect();
    let done: BTreeSet<String> = if dir.path(RESULTS).exists() {
        read_results(&out)?.into_iter().map(|r| r.id).collect()
    } else {
        BTreeSet::new()
    };
    let pending: Vec<&TrialSpec> = specs.iter().filter(|s| !done.contains(&s.id)).collect();
    let shard = if args.shard == Shard::ALL {
        String::new()
    } else {
        format!(" (shard {})", args.shard)
    };
    eprintln!(
        "{}{shard}: {} trials, {} already in {}, {} to run",
        suite.file.name,
        specs.len(),
        specs.len() - pending.len(),
        dir.path(RESULTS).display(),
        pending.len()
    );
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .context("cannot start the worker threads")?;
    let results = Mutex::new(Appended {
        results: open_appending(&dir.path(RESULTS), &csv::header())?,
        timings: open_appending(&dir.path(TIMINGS), "id,wall_s\n")?,
    });
    let cache = dir.cache_dir();
    let prepared = pool.install(|| prepare(&pending, &cache));
    let bar = progress(pending.len());
    let budget = Duration::from_secs_f64(args.trial_timeout_s.max(0.001));
    let failures = pool.install(|| run_all(&prepared, &dir, &results, &bar, &args, budget));
    bar.finish_and_clear();
    if let Some(first) = failures.first() {
        anyhow::bail!("cannot append to {}: {first}", dir.path(RESULTS).display());
    }
    // In the suite's order, whatever order the trials finished in.
    let source = dir.path(RESULTS).display().to_string();
    let rows = merge_rows(&expand(&suite), vec![(source, read_results(&out)?)])?;
    write_results(&out, &rows)?;
    let summary = write_report(&out, &suite.file.name, &rows)?;
    let against_paper = against_paper(&summary);
    eprintln!(
        "{} trials in {:.0} s wall time ({jobs} jobs){against_paper}; wrote {}",
        rows.len(),
        started.elapsed().as_secs_f64(),
        out.join("report.md").display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Runs the prepared trials on the current thread pool, appending each row to `results` as
/// it finishes. Returns the rows that could not be written.
fn run_all(
    prepared: &[(&TrialSpec, Prepared)],
    dir: &RunDir,
    results: &Mutex<Appended>,
    bar: &ProgressBar,
    args: &ExperimentArgs,
    budget: Duration,
) -> Vec<String> {
    prepared
        .par_iter()
        .filter_map(|(spec, ready)| {
            let row = run_one(spec, ready, dir, args.pictures, budget);
            let line = csv::line(&row);
            let timing = format!("{},{:.3}\n", row.id, row.wall_s);
            let written = results
                .lock()
                .map_err(|_| anyhow::anyhow!("a writer of results.csv panicked"))
                .and_then(|mut f| {
                    f.results.write_all(line.as_bytes())?;
                    f.results.flush()?;
                    f.timings.write_all(timing.as_bytes())?;
                    f.timings.flush()?;
                    Ok(())
                });
            bar.inc(1);
            report_line(bar, &row);
            written.err().map(|e| format!("{}: {e:#}", row.id))
        })
        .collect()
}

/// The last line's comparison with the paper's figures (empty for a suite without trials
/// at the paper's own settings).
fn against_paper(summary: &Summary) -> String {
    if summary.ours.successes == "0/0" {
        return String::new();
    }
    format!(
        "; MRBP {} successes (paper {}), {} fault recoveries (paper {})",
        summary.ours.successes,
        summary.paper.successes,
        summary.ours.recoveries,
        summary.paper.recoveries
    )
}

/// A trial's scenario and model, or why it has none.
type Prepared = Result<(Scenario, Arc<ChainOfSight>), String>;

/// Resolves every pending trial's scenario and builds each distinct model once (in parallel).
fn prepare<'a>(pending: &[&'a TrialSpec], cache: &Path) -> Vec<(&'a TrialSpec, Prepared)> {
    let mut bases: BTreeMap<&Path, Result<ScenarioSource, String>> = BTreeMap::new();
    for spec in pending {
        bases
            .entry(spec.scenario.as_path())
            .or_insert_with(|| ScenarioSource::read(&spec.scenario).map_err(|e| e.to_string()));
    }
    let resolved: Vec<(&TrialSpec, Result<Scenario, String>)> = pending
        .iter()
        .map(|&spec| {
            let scenario = match &bases[spec.scenario.as_path()] {
                Ok(base) => spec.resolve(base).map_err(|e| e.to_string()),
                Err(e) => Err(e.clone()),
            };
            (spec, scenario)
        })
        .collect();
    let mut keys: Vec<(String, &Scenario)> = resolved
        .iter()
        .filter_map(|(_, s)| s.as_ref().ok())
        .map(|s| (model_key(s), s))
        .collect();
    keys.sort_by(|a, b| a.0.cmp(&b.0));
    keys.dedup_by(|a, b| a.0 == b.0);
    let models: BTreeMap<String, Result<Arc<ChainOfSight>, String>> = keys
        .par_iter()
        .map(|(key, s)| {
            let model = s
                .model(Some(cache))
                .map(Arc::new)
                .map_err(|e| e.to_string());
            (key.clone(), model)
        })
        .collect();
    resolved
        .into_iter()
        .map(|(spec, scenario)| {
            let ready = scenario.and_then(|s| {
                let model = models
                    .get(&model_key(&s))
                    .cloned()
                    .unwrap_or_else(|| Err("no model was built for this scenario".into()))?;
                Ok((s, model))
            });
            (spec, ready)
        })
        .collect()
}

/// What a model depends on: the map (one per scenario file), the start, MRBP's parameters,
/// and the goals and the team's size (the root-place rule).
fn model_key(s: &Scenario) -> String {
    format!(
        "{}|{}|{}|{}|{:?}|{}",
        s.path.display(),
        s.start.x,
        s.start.y,
        serde_json::to_string(&s.mrbp).unwrap_or_default(),
        s.goals,
        s.poses.len()
    )
}

/// Runs one trial and writes its run folder; never fails: a failure is the row's status.
fn run_one(
    spec: &TrialSpec,
    ready: &Prepared,
    dir: &RunDir,
    pictures: bool,
    budget: Duration,
) -> ResultRow {
    let started = Instant::now();
    let (scenario, model) = match ready {
        Ok(r) => r,
        Err(e) => return ResultRow::failed(spec, Status::Error, e, 0.0),
    };
    let options = TrialOptions {
        frame_period_s: None,
        method: spec.method,
        ..TrialOptions::default()
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        run_trial(scenario, model, &options, |_| {
            if started.elapsed() > budget {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
    }));
    let wall_s = started.elapsed().as_secs_f64();
    let outcome = match result {
        Ok(Ok(outcome)) => outcome,
        Ok(Err(TrialError::Stopped { at_s })) => {
            let why = format!(
                "over the budget of {:.0} s wall time, at {at_s:.0} s of sim time",
                budget.as_secs_f64()
            );
            return ResultRow::failed(spec, Status::TimedOut, &why, wall_s);
        }
        Ok(Err(e)) => return ResultRow::failed(spec, Status::Error, &e.to_string(), wall_s),
        Err(payload) => {
            let why = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".into());
            return ResultRow::failed(spec, Status::Crashed, &why, wall_s);
        }
    };
    let row = ResultRow::from_report(spec, scenario, &outcome.report, wall_s);
    if let Err(e) = write_trial(dir, spec, scenario, &outcome, pictures) {
        return ResultRow {
            error: format!("the run folder is incomplete: {e:#}"),
            ..row
        };
    }
    row
}

/// `trials/<id>/`: the resolved scenario, run.json, events and poses, and the picture.
fn write_trial(
    dir: &RunDir,
    spec: &TrialSpec,
    scenario: &Scenario,
    outcome: &TrialOutcome,
    pictures: bool,
) -> anyhow::Result<()> {
    let trial = RunDir::create(&dir.path("trials").join(&spec.id))?;
    let report = &outcome.report;
    trial.write_run(scenario, report, &report.robots, &outcome.records, pictures)?;
    Ok(())
}

/// The files a finished trial appends to.
struct Appended {
    results: File,
    timings: File,
}

/// A file opened for appending, with `header` written if the file is new.
fn open_appending(path: &Path, header: &str) -> anyhow::Result<File> {
    let mut file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .with_context(|| format!("cannot open {}", path.display()))?;
    let empty = file.metadata().map(|m| m.len() == 0).unwrap_or(true);
    if empty {
        file.write_all(header.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(file)
}

/// A bar over trials on a terminal; plain lines (see [`report_line`]) elsewhere.
fn progress(trials: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(trials as u64);
    // The template is a constant known to be valid.
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} trials ({elapsed}, {eta} left)")
    {
        bar.set_style(style);
    }
    bar
}

/// One line per finished trial: above the bar on a terminal, on stderr elsewhere.
fn report_line(bar: &ProgressBar, r: &ResultRow) {
    let what = match r.status {
        Status::Ok => format!(
            "{}: chain at {}, {} messages",
            if r.success { "success" } else { "failure" },
            r.chain_formed_at_s
                .map_or("-".into(), |t| format!("{t:.1} s")),
            r.messages_until_allocation_chain
                .map_or("-".into(), |m| m.to_string()),
        ),
        other => format!("{}: {}", other.name(), r.error),
    };
    let line = format!("{} {what} ({:.1} s)", r.id, r.wall_s);
    if bar.is_hidden() {
        eprintln!("{line}");
    } else {
        bar.println(line);
    }
}
