//! The report of an experiment: `summary.json`, `report.md` and its plots (each as SVG,
//! written by hand, and as PNG through the render module's canvas), all from the rows of
//! `results.csv`, so that `mrbp report DIR` rebuilds exactly what `mrbp experiment` wrote.

mod chart;
mod markdown;
mod plots;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use mrbp_sim::experiment::{csv, ResultRow, Suite, Summary};

use crate::run_dir::RunDir;

/// Arguments of `mrbp report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// An experiment's output folder (holding `results.csv`).
    pub dir: PathBuf,
}

/// Runs `mrbp report`.
pub fn run(args: ReportArgs) -> anyhow::Result<ExitCode> {
    let rows = read_results(&args.dir)?;
    let summary = write_report(&args.dir, &suite_name(&args.dir), &rows)?;
    eprintln!(
        "{} trials; MRBP {} successes, {} fault recoveries; wrote {}",
        summary.trials,
        summary.ours.successes,
        summary.ours.recoveries,
        args.dir.join("report.md").display()
    );
    Ok(ExitCode::SUCCESS)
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
