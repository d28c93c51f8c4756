//! `mrbp infer`: loopy BP on a UAI MARKOV model file; the marginals go out in MAR format,
//! the run's iterations, final residual and convergence go to stderr.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context as _;
use mrbp_bp::{loopy_bp, parse_uai, write_mar, LoopyOptions, Schedule};

/// Arguments of `mrbp infer`.
#[derive(Debug, clap::Args)]
pub struct InferArgs {
    /// The model, a UAI MARKOV file with unary and pairwise factors.
    pub model: PathBuf,
    /// Message schedule: `flood` (all messages at once) or `residual` (largest change first).
    #[arg(long, value_enum, default_value_t = ScheduleArg::Residual)]
    pub schedule: ScheduleArg,
    /// Weight of the old message in each update, in [0, 1).
    #[arg(long, default_value_t = 0.0)]
    pub damping: f32,
    /// The most iterations to run.
    #[arg(long, default_value_t = 1000)]
    pub max_iters: usize,
    /// Converged when no message would change by more than this.
    #[arg(long, default_value_t = 1e-6)]
    pub tol: f32,
    /// Write the marginals here instead of to stdout.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// The message schedules, as spelled on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ScheduleArg {
    /// Synchronous updates of every message.
    Flood,
    /// Residual belief propagation.
    Residual,
}

/// Runs `mrbp infer`: exit code 0 whether or not BP converged (stderr says which); errors
/// (an unreadable or malformed model, bad options) name the file and line.
pub fn run(args: InferArgs) -> anyhow::Result<ExitCode> {
    let options = LoopyOptions {
        schedule: match args.schedule {
            ScheduleArg::Flood => Schedule::Flooding,
            ScheduleArg::Residual => Schedule::Residual,
        },
        damping: args.damping,
        tolerance: args.tol,
        max_iterations: args.max_iters,
    };
    let bytes = std::fs::read(&args.model)
        .with_context(|| format!("cannot read {}", args.model.display()))?;
    let text = std::str::from_utf8(&bytes)
        .with_context(|| format!("{}: not UTF-8 text", args.model.display()))?;
    let mrf = parse_uai(text).with_context(|| format!("{}", args.model.display()))?;
    let outcome = loopy_bp(&mrf, &options).context("bad inference options")?;
    let mar = write_mar(&outcome.marginals);
    match &args.output {
        Some(path) => std::fs::write(path, &mar)
            .with_context(|| format!("cannot write {}", path.display()))?,
        None => print!("{mar}"),
    }
    eprintln!(
        "iterations: {}, final residual: {:e}, converged: {}",
        outcome.iterations, outcome.residual, outcome.converged
    );
    if outcome.degenerate > 0 {
        eprintln!(
            "warning: {} updates had zero mass everywhere and were made uniform",
            outcome.degenerate
        );
    }
    Ok(ExitCode::SUCCESS)
}
