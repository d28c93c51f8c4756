//! `mrbp world`: the world server robot processes connect to (the role Gazebo plays in the
//! paper). Progress goes to stdout as JSON lines; at the end it writes the run folder. A
//! launcher may hand it a control token in `MRBP_CONTROL_TOKEN`, which it sends with the
//! shutdown.

use std::io::Write as _;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use mrbp_net::progress::WorldLine;
use mrbp_net::protocol::ControlToken;
use mrbp_net::read_team_key;
use mrbp_net::world::{Freeze, WorldConfig, WorldOutcome, WorldServer};
use mrbp_sim::trial::{Method, SAMPLE_PERIOD_S};
use mrbp_sim::{Fault, Scenario};

use crate::run_dir::RunDir;
use crate::view::LiveArgs;

/// How MRBP datagrams travel, as spelled on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RadioArg {
    /// Through the world server, which applies the scenario's `[radio]`.
    Relay,
    /// Straight between the robot processes; the world only does physics.
    Direct,
}

/// Arguments of `mrbp world`.
#[derive(Debug, clap::Args)]
pub struct WorldArgs {
    /// The scenario, a TOML file.
    pub scenario: PathBuf,
    /// The UDP address to listen on (port 0: any free port; the first stdout line says which).
    #[arg(long, default_value = "127.0.0.1:0")]
    pub listen: SocketAddr,
    /// Sim seconds per wall second.
    #[arg(long, default_value_t = 1.0)]
    pub time_scale: f64,
    /// Sim seconds to run (default: the scenario's `duration_s`).
    #[arg(long)]
    pub duration: Option<f64>,
    /// How the robots' MRBP datagrams travel.
    #[arg(long, value_enum, default_value_t = RadioArg::Relay)]
    pub radio: RadioArg,
    /// Overrides the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Kill a robot: `ID@SECONDS` (sim time), `cut-vertex@SECONDS` or
    /// `chain-member-K@SECONDS` (after the chain first stands). Repeatable; replaces the
    /// scenario's faults. Each kill is announced on stdout for the robot's process.
    #[arg(long)]
    pub kill: Vec<Fault>,
    /// Announce a freeze of a robot's process, `FAULT+SECONDS` (`2@30+5`, `cut-vertex@5+5`):
    /// the victim is chosen as a kill's would be, and the launcher stops the process for
    /// that long. Repeatable.
    #[arg(long)]
    pub freeze: Vec<Freeze>,
    /// Announce a restart of a robot's process, given as a kill is (`2@30`,
    /// `cut-vertex@5`): the launcher kills the process and starts it again. Repeatable.
    #[arg(long)]
    pub restart: Vec<Fault>,
    /// Where to write the run folder.
    #[arg(long, default_value = "runs/world")]
    pub out: PathBuf,
    /// Where `psi` is cached (default: beside the run folder).
    #[arg(long)]
    pub cache_dir: Option<PathBuf>,
    /// The team key: 32 raw bytes or 64 hex digits. With it, every world datagram is tagged
    /// and only tagged ones are taken (give the robots the same file).
    #[arg(long)]
    pub key_file: Option<PathBuf>,
    /// The world's epoch (default: seconds since 1970).
    #[arg(long)]
    pub epoch: Option<u32>,
    /// Skip the picture (run.png).
    #[arg(long)]
    pub no_render: bool,
    /// What the robot processes allocate themselves with (`mrbp` or `cbba`), for the report.
    #[arg(long, default_value = "mrbp")]
    pub method: Method,
    /// Also write `run.mcap` (as `mrbp sim --mcap`, without beliefs).
    #[arg(long)]
    pub mcap: bool,
    /// The live view; it ends with the run, and an open page keeps what it got.
    #[command(flatten)]
    pub live: LiveArgs,
}

/// Runs `mrbp world`.
pub fn run(args: WorldArgs) -> anyhow::Result<ExitCode> {
    let mut scenario = Scenario::load(&args.scenario, args.seed)?;
    if !args.kill.is_empty() {
        scenario.replace_faults(&args.kill)?;
    }
    let dir = RunDir::create(&args.out)?;
    let cache = args.cache_dir.clone().unwrap_or_else(|| dir.cache_dir());
    let model = Arc::new(scenario.model(Some(&cache))?);
    let config = WorldConfig {
        listen: args.listen,
        time_scale: args.time_scale,
        duration_s: args.duration,
        relay: args.radio == RadioArg::Relay,
        team_key: args.key_file.as_deref().map(read_team_key).transpose()?,
        epoch: args.epoch.unwrap_or_else(mrbp_net::epoch_now),
        control_token: ControlToken::from_env()?,
        freezes: args.freeze.clone(),
        restarts: args.restart.clone(),
        frame_period_s: args.live.view.then_some(SAMPLE_PERIOD_S),
        method: args.method,
    };
    let title = format!(
        "{} seed {} over UDP (live)",
        args.scenario.display(),
        scenario.seed
    );
    let mut live = args.live.start(&scenario, &model, &title)?;
    let server = WorldServer::bind(&scenario, model, config)?;
    let mut stdout = std::io::stdout();
    let mut emit = |line: &WorldLine| {
        // A launcher that stopped reading is no reason to stop the run.
        let _ = writeln!(stdout, "{}", line.to_json());
        let _ = stdout.flush();
    };
    emit(&WorldLine::Listening {
        addr: server.local_addr()?,
    });
    let outcome = server.run(&mut emit, |progress| {
        if let Some(live) = &mut live {
            live.update(progress);
        }
    })?;
    write_run_folder(&scenario, &outcome, &dir, !args.no_render)?;
    if args.mcap {
        crate::mcap_log::write_mcap(&dir.path("run.mcap"), &scenario, &outcome.records, None)?;
    }
    if let Some(live) = &live {
        live.end();
    }
    let r = &outcome.report;
    eprintln!(
        "{}: {} over UDP ({}): chain formed {}, {} messages in all; wrote {}",
        if r.success { "success" } else { "failure" },
        r.scenario,
        outcome.server.radio,
        r.chain_formed_at_s
            .map_or("never".to_owned(), |t| format!("at {t:.1} s")),
        r.messages_total,
        args.out.display()
    );
    Ok(if r.success {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The run folder: scenario.toml, run.json, poses.csv, events.jsonl (as `mrbp sim`), and
/// run.png unless rendering is off (no GIF or belief picture: the world has no beliefs).
fn write_run_folder(
    scenario: &Scenario,
    outcome: &WorldOutcome,
    dir: &RunDir,
    render: bool,
) -> anyhow::Result<()> {
    let robots = &outcome.report.robots;
    dir.write_run(
        scenario,
        &outcome.run_json(),
        robots,
        &outcome.records,
        render,
    )?;
    Ok(())
}
