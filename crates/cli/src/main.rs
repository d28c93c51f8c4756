//! The `mrbp` command: every user-facing job of the project, one subcommand each.
//!
//! Arguments are parsed into plain structs here; each subcommand's module resolves them into
//! checked configuration and runs. An error (bad input, or an I/O failure) is reported with
//! its whole chain of causes and exit code 2; a run that completed but failed its criterion
//! (`sim` whose chain never stood, `plan` whose allocations never formed one) exits 1.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod base64;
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

/// Multi-Robot Belief Propagation.
#[derive(Debug, Parser)]
#[command(name = "mrbp", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Loopy belief propagation on a UAI MARKOV model; writes its marginals in MAR format.
    Infer(infer::InferArgs),
    /// MRBP on a scenario's initial positions, without motion; writes plan.json and pictures.
    Plan(plan::PlanArgs),
    /// A scenario played out in the simulated world; writes a run folder.
    Sim(sim::SimArgs),
    /// The main job: the shipped scenario `scenarios/paper-3.toml` on the shipped floor.
    Demo(sim::DemoArgs),
    /// The world server robot processes connect to over UDP (bodies, sensing, radio relay).
    World(world::WorldArgs),
    /// One robot as its own process: its MRBP node and navigation over UDP.
    Robot(robot::RobotArgs),
    /// The world and one process per robot on loopback; writes a run folder like `sim`'s
    /// (run.json, poses.csv, events.jsonl, run.png; no GIF or belief picture).
    Launch(launch::LaunchArgs),
    /// Every trial of a suite (scenarios x seeds x grids x methods, fault trials) in
    /// parallel; writes results.csv, summary.json and report.md with plots.
    Experiment(experiment::ExperimentArgs),
    /// Rebuilds an experiment's summary.json, report.md and plots from its results.csv.
    Report(report::ReportArgs),
    /// Serves a web page that replays a run folder: robots, chain, beliefs, a timeline.
    View(view::ViewArgs),
    /// Maps: `mrbp map generate` writes a realistic floor drawn from a seed.
    Map(map::MapArgs),
    /// Scenarios: `mrbp scenario draw` places start, goal and team on a map.
    Scenario(scenario::ScenarioArgs),
}

/// The crates' `tracing` logs (dropped datagrams, failed sends, a node that cannot be built)
/// go to standard error, filtered by `RUST_LOG` (`RUST_LOG=mrbp_net=debug`, say); warnings
/// and errors when it is unset or does not parse.
fn init_logging() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn"));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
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
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}
