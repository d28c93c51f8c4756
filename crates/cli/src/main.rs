//! The `mrbp` command: every user-facing job of the project, one subcommand each.
//!
//! Arguments are parsed into plain structs here; each subcommand's module resolves them into
//! checked configuration and runs. An error (bad input, or an I/O failure) is reported with
//! its whole chain of causes, each clause said once ([`error_message`]), and exit code 2; a run that completed but failed its criterion
//! (`sim` whose chain never stood, `plan` whose allocations never formed one) exits 1.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use tracing_subscriber::filter::Targets;

mod base64;
mod error_message;
mod experiment;
mod fig4;
mod infer;
mod launch;
mod map;
mod mcap_log;
mod plan;
mod render;
mod report;
mod robot;
mod run_dir;
mod scenario;
mod sim;
mod view;
mod world;

/// Multi-Robot Belief Propagation: robots that decide for themselves, by loopy belief
/// propagation over their neighbours' advice, where to stand so that they form a chain of
/// sight between a start and a goal.
#[derive(Debug, Parser)]
#[command(
    name = "mrbp",
    version,
    about = "Multi-Robot Belief Propagation: robots form a chain of sight between a start and a goal, in a simulated world or as processes over UDP",
    long_about = None,
    after_help = "Start with `mrbp demo`, then `mrbp view runs/demo`; `mrbp scenario new` puts a start and a goal on your own map."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The subcommands, in the order `--help` lists them: the README's first two, then a run,
/// many runs, the networked ones, and the files they read.
#[derive(Debug, Subcommand)]
enum Command {
    /// The main job: five robots on the shipped floor (scenarios/paper-3.toml) into runs/demo.
    Demo(sim::DemoArgs),
    /// A web page that replays a run folder: robots, chain, beliefs, a timeline.
    View(view::ViewArgs),
    /// One scenario played out in the simulated world; writes a run folder.
    Sim(sim::SimArgs),
    /// MRBP on a scenario's initial positions, without motion; writes plan.json and pictures.
    Plan(plan::PlanArgs),
    /// Every trial of a suite in parallel; writes results.csv, summary.json and report.md.
    Experiment(experiment::ExperimentArgs),
    /// Rebuilds a suite's report from its results.csv, or merges the folders of its shards.
    Report(report::ReportArgs),
    /// The world server and one process per robot over UDP on loopback; writes a run folder.
    Launch(launch::LaunchArgs),
    /// The world server alone, that robot processes connect to (bodies, sensing, radio).
    World(world::WorldArgs),
    /// One robot as its own process: its MRBP node and navigation over UDP.
    Robot(robot::RobotArgs),
    /// Loopy belief propagation on a UAI MARKOV model; writes its marginals in MAR format.
    Infer(infer::InferArgs),
    /// Maps: `map generate` draws a realistic floor from a seed.
    Map(map::MapArgs),
    /// Scenarios: `scenario new` on your map from a start and a goal, `scenario draw` from a seed.
    Scenario(scenario::ScenarioArgs),
}

/// The crates' `tracing` logs (dropped datagrams, failed sends, a node that cannot be built)
/// go to standard error, filtered by `RUST_LOG` as targets and levels (`RUST_LOG=mrbp_net=debug`,
/// `RUST_LOG=info,mrbp_node=trace`); warnings and errors when it is unset or does not parse.
/// (A `Targets` filter, not an `EnvFilter`: no span or field filters, and no regex engine in
/// the build.)
fn init_logging() {
    use tracing_subscriber::prelude::*;
    let warn = || "warn".parse::<Targets>().expect("`warn` is a filter");
    let filter = std::env::var("RUST_LOG")
        .ok()
        .and_then(|text| text.parse::<Targets>().ok())
        .unwrap_or_else(warn);
    tracing_subscriber::registry()
        .with(tracing_subscriber::fmt::layer().with_writer(std::io::stderr))
        .with(filter)
        .init();
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    init_logging();
    let result = match cli.command {
        Command::Infer(args) => infer::run(args),
        Command::Plan(args) => plan::run(args),
        Command::Sim(args) => sim::run(args),
        Command::Demo(args) => sim::demo(args),
        Command::World(args) => world::run(args),
        Command::Robot(args) => robot::run(args),
        Command::Launch(args) => launch::run(args),
        Command::Experiment(args) => experiment::run(args),
        Command::Report(args) => report::run(args),
        Command::View(args) => view::run(args),
        Command::Map(args) => map::run(args),
        Command::Scenario(args) => scenario::run(args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {}", error_message::said_once(&err));
            ExitCode::from(2)
        }
    }
}
