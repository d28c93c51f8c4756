//! `mrbp robot`: one robot as its own process: its MRBP node and navigation over UDP,
//! connected to a world server. Its log (start, end, counters) goes to stderr. A launcher
//! may hand it a control token in `MRBP_CONTROL_TOKEN`: then it obeys only a shutdown that
//! carries it.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Context as _;
use mrbp_net::protocol::ControlToken;
use mrbp_net::read_team_key;
use mrbp_net::robot::{run_robot, RadioMode, RobotConfig};
use mrbp_sim::trial::Method;
use mrbp_sim::Scenario;

use crate::world::RadioArg;

/// Arguments of `mrbp robot`.
#[derive(Debug, clap::Args)]
pub struct RobotArgs {
    /// The scenario, a TOML file (the robot builds its model from it).
    #[arg(long)]
    pub scenario: PathBuf,
    /// The robot's id: its index in the scenario's team.
    #[arg(long)]
    pub id: u32,
    /// The world server's UDP address.
    #[arg(long)]
    pub world: SocketAddr,
    /// The UDP address to bind (port 0: any free port).
    #[arg(long, default_value = "127.0.0.1:0")]
    pub bind: SocketAddr,
    /// The team key: 32 raw bytes or 64 hex digits. Without it, datagrams are not tagged.
    #[arg(long)]
    pub key_file: Option<PathBuf>,
    /// How MRBP datagrams travel.
    #[arg(long, value_enum, default_value_t = RadioArg::Relay)]
    pub radio: RadioArg,
    /// Direct mode: every robot's address, comma-separated (beacons go to each).
    #[arg(long, value_delimiter = ',')]
    pub peers: Vec<SocketAddr>,
    /// Overrides the scenario's seed (it must match the world's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// This run's epoch (default: seconds since 1970, so a restart gets a newer one).
    #[arg(long)]
    pub epoch: Option<u32>,
    /// Where `psi` is cached (default: `MRBP_CACHE_DIR`, else `.psi-cache`).
    #[arg(long)]
    pub cache_dir: Option<PathBuf>,
    /// What allocates the robot: its MRBP node (`mrbp`) or a CBBA agent (`cbba`, relay
    /// radio only).
    #[arg(long, default_value = "mrbp")]
    pub method: Method,
}

/// Runs `mrbp robot`.
pub fn run(args: RobotArgs) -> anyhow::Result<ExitCode> {
    let scenario = Scenario::load(&args.scenario, args.seed)?;
    let cache = args.cache_dir.clone().unwrap_or_else(|| {
        std::env::var_os("MRBP_CACHE_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from(".psi-cache"))
    });
    let model = Arc::new(scenario.model(Some(&cache))?);
    let team_key = args.key_file.as_deref().map(read_team_key).transpose()?;
    let radio = match args.radio {
        RadioArg::Relay => RadioMode::Relay,
        RadioArg::Direct if args.peers.is_empty() => {
            anyhow::bail!("--radio direct needs --peers with every robot's address")
        }
        RadioArg::Direct => RadioMode::Direct {
            peers: args.peers.clone(),
        },
    };
    let epoch = args.epoch.unwrap_or_else(mrbp_net::epoch_now);
    let control_token = ControlToken::from_env()?;
    eprintln!(
        "robot {} (pid {}): world {}, radio {:?}, key {}, epoch {epoch}",
        args.id,
        std::process::id(),
        args.world,
        args.radio,
        if team_key.is_some() { "yes" } else { "no" }
    );
    let config = RobotConfig {
        id: args.id,
        world: args.world,
        bind: args.bind,
        radio,
        team_key,
        epoch,
        control_token,
        method: args.method,
    };
    let status =
        run_robot(&scenario, model, config).with_context(|| format!("robot {}", args.id))?;
    eprintln!(
        "robot {} done: {}",
        args.id,
        serde_json::to_string(&status).unwrap_or_default()
    );
    Ok(ExitCode::SUCCESS)
}
