//! The report of an experiment: `summary.json`, `report.md` and its plots (each as SVG,
//! written by hand, and as PNG through the render module's canvas), all from the rows of
//! `results.csv`, so that `mrbp report DIR` rebuilds exactly what `mrbp experiment` wrote,
//! and `mrbp report SHARD... --out DIR` merges the folders of a suite run in shards into
//! what one run of the whole suite writes.

mod chart;
mod markdown;
mod plots;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use mrbp_sim::experiment::{csv, expand, merge_rows, ResultRow, Suite, Summary};

use crate::run_dir::RunDir;

/// Arguments of `mrbp report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// An experiment's output folder (holding `results.csv`), or several: the shards of one
    /// suite (`mrbp experiment --shard K/N`), merged into `--out`.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Where the merged report goes (needed with several folders; default: the one folder).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `mrbp report`.
pub fn run(args: ReportArgs) -> anyhow::Result<ExitCode> {
    let dir = match (&args.out, args.dirs.as_slice()) {
        (Some(out), _) => out.clone(),
        (None, [one]) => one.clone(),
        (None, _) => anyhow::bail!("several folders to merge: say where with --out DIR"),
    };
    let rows = if args.dirs.len() == 1 && args.dirs[0] == dir {
        read_results(&dir)?
    } else {
        merge_shards(&args.dirs, &dir)?
    };
    let summary = write_report(&dir, &suite_name(&dir), &rows)?;
    eprintln!(
        "{} trials; MRBP {} successes, {} fault recoveries; wrote {}",
        summary.trials,
        summary.ours.successes,
        summary.ours.recoveries,
        dir.join("report.md").display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Merges the results of `shards` (folders of one suite: their `suite.toml` copies must be
/// the same) into `out`: its `suite.toml`, and `results.csv` in the suite's order.
fn merge_shards(shards: &[PathBuf], out: &Path) -> anyhow::Result<Vec<ResultRow>> {
    let copy = |dir: &Path| {
        let path = dir.join(SUITE_COPY);
        std::fs::read(&path).with_context(|| format!("cannot read {}", path.display()))
    };
    let suite_text = copy(&shards[0])?;
    let mut sources = Vec::new();
    for dir in shards {
        if copy(dir)? != suite_text {
            anyhow::bail!(
                "{} and {} hold different suites: only shards of one suite merge",
                shards[0].join(SUITE_COPY).display(),
                dir.join(SUITE_COPY).display()
            );
        }
        sources.push((dir.join(RESULTS).display().to_string(), read_results(dir)?));
    }
    let target = RunDir::create(out)?;
    target.write(SUITE_COPY, &suite_text)?;
    let suite = Suite::load(&target.path(SUITE_COPY))?;
    let rows = merge_rows(&expand(&suite), sources)?;
    write_results(out, &rows)?;
    Ok(rows)
}

/// Writes `DIR/results.csv` afresh from `rows`, in their order.
pub fn write_results(dir: &Path, rows: &[ResultRow]) -> anyhow::Result<()> {
    let mut text = csv::header();
    for r in rows {
        text.push_str(&csv::line(r));
    }
    RunDir::create(dir)?.write(RESULTS, text.as_bytes())?;
    Ok(())
}

/// The rows of `DIR/results.csv`; a malformed file is an error naming its line.
pub fn read_results(dir: &Path) -> anyhow::Result<Vec<ResultRow>> {
    let path = dir.join(RESULTS);
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    Ok(csv::parse(&path.display().to_string(), &text)?)
}

/// The file name of the results.
pub const RESULTS: &str = "results.csv";

/// The file of the trials' wall times.
pub const TIMINGS: &str = "timings.csv";

/// The copy of the suite kept in the output folder.
pub const SUITE_COPY: &str = "suite.toml";

/// The suite's name from its copy in `dir`, else the folder's name.
pub fn suite_name(dir: &Path) -> String {
    let copy = dir.join(SUITE_COPY);
    Suite::load(&copy).map(|s| s.file.name).unwrap_or_else(|_| {
        dir.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "experiment".into())
    })
}

/// Writes `summary.json`, `report.md` and `plots/` into `dir`; returns the summary.
pub fn write_report(dir: &Path, suite: &str, rows: &[ResultRow]) -> anyhow::Result<Summary> {
    let out = RunDir::create(dir)?;
    let summary = Summary::of(suite, rows);
    out.write_json("summary.json", &summary)?;
    let plots = plots::plots(rows);
    let plot_dir = RunDir::create(&dir.join("plots"))?;
    for p in &plots {
        plot_dir.write(&format!("{}.svg", p.name), p.chart.to_svg()?.as_bytes())?;
        p.chart
            .save_png(&plot_dir.path(&format!("{}.png", p.name)))?;
    }
    out.write(
        "report.md",
        markdown::markdown(&summary, rows, &plots).as_bytes(),
    )?;
    Ok(summary)
}
