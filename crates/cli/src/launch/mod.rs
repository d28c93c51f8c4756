//! `mrbp launch`: the world server and one process per robot on loopback, as in the paper
//! ("each robot was controlled by its own process and communicated ... through UDP/IP").
//!
//! It starts `mrbp world` and `mrbp robot` (this executable) as children, reads the world's
//! progress lines, kills a robot's process (SIGKILL) when the world says a fault (`--kill`
//! or the scenario's) killed it, stops and continues it (`--freeze`) or kills and starts it
//! again (`--restart`) when the world says such a fault is due, and, when the world has
//! written the run folder, adds each robot process's id to `run.json`. It draws a control
//! token for the run and hands it to its children in their environment: a robot obeys only
//! a shutdown that carries it. Every child is killed and reaped on the way out, whatever the
//! way (Ctrl-C reaches the children too: they share the terminal's process group).

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::net::{SocketAddr, UdpSocket};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::str::FromStr;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{bail, Context as _};
use mrbp_net::progress::WorldLine;
use mrbp_net::protocol::{ControlToken, CONTROL_TOKEN_ENV};
use mrbp_net::world::Freeze;
use mrbp_net::Children;
use mrbp_sim::trial::Method;
use mrbp_sim::{Fault, Scenario};

mod team;
use serde_json::Value;

use crate::run_dir::RunDir;
use crate::world::RadioArg;
use team::Team;

/// Arguments of `mrbp launch`.
#[derive(Debug, clap::Args)]
pub struct LaunchArgs {
    /// The scenario, a TOML file.
    pub scenario: PathBuf,
    /// Where to write the run folder (and the processes' logs).
    #[arg(long, default_value = "runs/launch")]
    pub out: PathBuf,
    /// Kill a robot process: `ID@SECONDS` (sim time), `cut-vertex@SECONDS` or
    /// `chain-member-K@SECONDS` (after the chain first stands). Repeatable; replaces the
    /// scenario's faults. The world picks the victim when the kill is due, by the rule of
    /// the simulator, and says so; the launcher then kills the process.
    #[arg(long)]
    pub kill: Vec<Fault>,
    /// How MRBP datagrams travel.
    #[arg(long, value_enum, default_value_t = RadioArg::Relay)]
    pub radio: RadioArg,
    /// Sim seconds per wall second.
    #[arg(long, default_value_t = 1.0)]
    pub time_scale: f64,
    /// Sim seconds to run (default: the scenario's `duration_s`).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Overrides the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Start a second process claiming a live robot's id, `ID@SECONDS` (sim time): the world
    /// must refuse it (counted as `refused_hellos` in run.json) while the team works on.
    /// Repeatable.
    #[arg(long)]
    pub impostor: Vec<Impostor>,
    /// Stop a robot's process for a while and let it go on: `FAULT+SECONDS`, the fault as
    /// for `--kill` (`2@30+5`, `cut-vertex@5+5`: 5 s after the chain first stands, the cut
    /// vertex, for 5 sim seconds). The world picks the victim; the launcher sends SIGSTOP,
    /// then SIGCONT. Repeatable.
    #[arg(long)]
    pub freeze: Vec<Freeze>,
    /// Kill a robot's process and start it again, the fault as for `--kill`: the new life
    /// seals in a newer epoch and takes over the robot's id once the old one is silent.
    /// Repeatable.
    #[arg(long)]
    pub restart: Vec<Fault>,
    /// The team key file, handed to the world and every robot.
    #[arg(long)]
    pub key_file: Option<PathBuf>,
    /// Skip the picture (run.png).
    #[arg(long)]
    pub no_render: bool,
    /// What the robots allocate themselves with: `mrbp` (their nodes) or `cbba` (the
    /// auction; relay radio only).
    #[arg(long, default_value = "mrbp")]
    pub method: Method,
    /// Also write `run.mcap` (the world's record: map, robots, allocations, events).
    #[arg(long)]
    pub mcap: bool,
    /// The live view, served by the world process while the run goes.
    #[command(flatten)]
    pub live: crate::view::LiveArgs,
}

/// A process that claims robot `id`'s identity at sim time `at_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impostor {
    /// The id it claims.
    pub id: u32,
    /// Sim seconds.
    pub at_s: f64,
}

impl FromStr for Impostor {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let (id, at) = s
            .split_once('@')
            .ok_or_else(|| format!("`{s}`: expected ID@SECONDS"))?;
        let id = id
            .parse()
            .map_err(|_| format!("`{id}` is not a robot id"))?;
        let at_s = at
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite() && *t >= 0.0)
            .ok_or_else(|| format!("`{at}` is not a non-negative number of seconds"))?;
        Ok(Impostor { id, at_s })
    }
}

/// Wall time to wait for the world's first line (it builds or reads the model first).
const WORLD_START: Duration = Duration::from_secs(120);
/// Wall time the processes get to exit on their own after the run.
const EXIT_GRACE: Duration = Duration::from_secs(5);

/// Runs `mrbp launch`.
pub fn run(args: LaunchArgs) -> anyhow::Result<ExitCode> {
    let mut scenario = Scenario::load(&args.scenario, args.seed)?;
    refuse_what_no_robot_runs(&args)?;
    if !args.kill.is_empty() {
        // Checked here, before any process starts; the world checks them again.
        scenario.replace_faults(&args.kill)?;
    }
    let dir = RunDir::create(&args.out)?;
    let cache = dir.cache_dir();
    // Build (or check) the psi cache once, so the processes only read it; and the task
    // sites, so that a site with no room for its robots is refused here, not in every robot.
    let model = scenario.model(Some(&cache))?;
    if !scenario.sites.is_empty() {
        scenario.sites_model(std::sync::Arc::new(model))?;
    }
    let n = scenario.poses.len();
    let exe = std::env::current_exe().context("cannot find this executable")?;
    let mut children = Children::new();

    let launch = Launch {
        token: ControlToken(rand::random()),
        epoch: mrbp_net::epoch_now(),
    };
    let (w, lines, world_addr) = start_world(&exe, &args, &launch, &cache, &dir, &mut children)?;
    if args.live.view {
        eprintln!(
            "live view: http://{}/ while the run goes (the world serves it; replay the run after with `mrbp view {}`)",
            args.live.view_address,
            args.out.display()
        );
    }
    let peers = match args.radio {
        RadioArg::Relay => Vec::new(),
        RadioArg::Direct => free_ports(n)?,
    };
    if let Some(i) = args.impostor.iter().find(|i| i.id as usize >= n) {
        bail!("--impostor {}@..: the team has robots 0 to {}", i.id, n - 1);
    }
    let spawner = Spawner {
        exe: &exe,
        args: &args,
        launch: &launch,
        cache: &cache,
        dir: &dir,
        world: world_addr,
        peers: &peers,
    };
    let mut team = Team::start(&spawner, n, children)?;

    let duration = args.duration.unwrap_or(scenario.duration_s);
    let deadline =
        Instant::now() + WORLD_START + Duration::from_secs_f64(duration / args.time_scale);
    let success = team.watch(&lines, deadline)?;
    let (mut children, robots, pids) = team.finish()?;
    let world_status = children.wait_timeout(w, EXIT_GRACE + Duration::from_secs(30))?;
    for &k in &robots {
        children.wait_timeout(k, EXIT_GRACE)?;
    }
    children.kill_all();
    if world_status.is_none() {
        bail!(
            "the world did not finish in time; see {}",
            dir.path("world.log").display()
        );
    }
    add_pids(&dir.path("run.json"), &pids)?;
    eprintln!(
        "{}: {} robot processes over UDP ({}); logs and run folder in {}",
        if success { "success" } else { "failure" },
        n,
        radio_name(args.radio),
        args.out.display()
    );
    Ok(ExitCode::from(u8::from(!success)))
}

/// What the launcher draws once per run and hands its children.
struct Launch {
    /// The control token (in the children's environment).
    token: ControlToken,
    /// The world's epoch and the robots' first; a restarted robot's life `k` seals in
    /// `epoch + k`.
    epoch: u32,
}

/// What every robot process would refuse, refused before any process starts.
fn refuse_what_no_robot_runs(args: &LaunchArgs) -> anyhow::Result<()> {
    match (args.method, args.radio) {
        (Method::Optimal | Method::Greedy, _) => {
            bail!(
                "--method {}: a centralised baseline is no robot's own: run mrbp or cbba",
                args.method
            )
        }
        (Method::Cbba, RadioArg::Direct) => {
            bail!("--method cbba: CBBA's bulletins name no sender: they travel through the world's relay (--radio relay)")
        }
        _ => {}
    }
    Ok(())
}

/// The world process's command line (its output and log are the caller's).
fn world_command(exe: &Path, args: &LaunchArgs, launch: &Launch, cache: &Path) -> Command {
    let mut world = Command::new(exe);
    world
        .env(CONTROL_TOKEN_ENV, launch.token.to_hex())
        .arg("world")
        .arg(&args.scenario)
        .args(["--listen", "127.0.0.1:0", "--radio", radio_name(args.radio)])
        .arg("--time-scale")
        .arg(args.time_scale.to_string())
        .args(["--method", args.method.name()])
        .arg("--out")
        .arg(&args.out)
        .arg("--cache-dir")
        .arg(cache);
    if let Some(d) = args.duration {
        world.arg("--duration").arg(d.to_string());
    }
    if let Some(s) = args.seed {
        world.arg("--seed").arg(s.to_string());
    }
    if args.no_render {
        world.arg("--no-render");
    }
    if args.mcap {
        world.arg("--mcap");
    }
    if args.live.view {
        let address = args.live.view_address.to_string();
        world.arg("--view").arg("--view-address").arg(address);
    }
    for kill in &args.kill {
        world.arg("--kill").arg(kill.to_string());
    }
    for freeze in &args.freeze {
        world.arg("--freeze").arg(freeze.to_string());
    }
    for restart in &args.restart {
        world.arg("--restart").arg(restart.to_string());
    }
    if let Some(k) = &args.key_file {
        world.arg("--key-file").arg(k);
    }
    world.arg("--epoch").arg(launch.epoch.to_string());
    world
}

/// Starts the world process; returns its index in `children`, its progress lines and the
/// address it listens on.
fn start_world(
    exe: &Path,
    args: &LaunchArgs,
    launch: &Launch,
    cache: &Path,
    dir: &RunDir,
    children: &mut Children,
) -> anyhow::Result<(usize, mpsc::Receiver<WorldLine>, SocketAddr)> {
    let mut world = world_command(exe, args, launch, cache);
    world
        .stdout(Stdio::piped())
        .stderr(log_file(dir, "world.log")?);
    let w = children.adopt("world", world.spawn().context("cannot start the world")?);
    let lines = read_lines(children.child_mut(w).stdout.take());
    match lines.recv_timeout(WORLD_START) {
        Ok(WorldLine::Listening { addr }) => Ok((w, lines, addr)),
        _ => bail!(
            "the world did not say where it listens; see {}",
            dir.path("world.log").display()
        ),
    }
}

/// What starting a robot process takes.
struct Spawner<'a> {
    exe: &'a Path,
    args: &'a LaunchArgs,
    launch: &'a Launch,
    cache: &'a Path,
    dir: &'a RunDir,
    world: SocketAddr,
    peers: &'a [SocketAddr],
}

/// Who a process started as robot `id` is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Life {
    /// The robot's process in its `k`-th life (0: the first; a restart adds one).
    Robot(u32),
    /// A second process claiming a live robot's id: no token, its own epoch.
    Impostor,
}

impl Spawner<'_> {
    /// Starts a process as robot `id`, logging to `robot-ID.log` (`robot-ID-life-K.log`
    /// after a restart, `impostor-ID.log`); returns its index in `children`.
    fn spawn(&self, id: u32, life: Life, children: &mut Children) -> anyhow::Result<usize> {
        let a = self.args;
        let mut robot = robot_command(self.exe, a, self.cache, id as usize, self.world, self.peers);
        let log = match life {
            Life::Robot(0) => format!("robot-{id}.log"),
            Life::Robot(k) => format!("robot-{id}-life-{k}.log"),
            Life::Impostor => format!("impostor-{id}.log"),
        };
        if let Life::Robot(k) = life {
            robot
                .env(CONTROL_TOKEN_ENV, self.launch.token.to_hex())
                .arg("--epoch")
                .arg(self.launch.epoch.saturating_add(k).to_string());
        }
        robot
            .stdout(Stdio::null())
            .stderr(log_file(self.dir, &log)?);
        let child = robot
            .spawn()
            .with_context(|| format!("cannot start {}", log.trim_end_matches(".log")))?;
        Ok(children.adopt(log.trim_end_matches(".log"), child))
    }
}

/// Robot `id`'s command line: the world at `world_addr`, and in direct mode its own port
/// and every robot's (`peers`, empty for the relay).
fn robot_command(
    exe: &Path,
    args: &LaunchArgs,
    cache: &Path,
    id: usize,
    world_addr: SocketAddr,
    peers: &[SocketAddr],
) -> Command {
    let mut robot = Command::new(exe);
    robot
        .arg("robot")
        .arg("--scenario")
        .arg(&args.scenario)
        .args(["--id", &id.to_string(), "--world", &world_addr.to_string()])
        .args(["--radio", radio_name(args.radio)])
        .args(["--method", args.method.name()])
        .arg("--cache-dir")
        .arg(cache);
    if let Some(s) = args.seed {
        robot.arg("--seed").arg(s.to_string());
    }
    if let Some(k) = &args.key_file {
        robot.arg("--key-file").arg(k);
    }
    if !peers.is_empty() {
        robot.args(["--bind", &peers[id].to_string()]);
        let list: Vec<String> = peers.iter().map(|p| p.to_string()).collect();
        robot.arg("--peers").arg(list.join(","));
    }
    robot
}

fn radio_name(r: RadioArg) -> &'static str {
    match r {
        RadioArg::Relay => "relay",
        RadioArg::Direct => "direct",
    }
}

/// The world's progress lines, from a thread reading its stdout.
fn read_lines(stdout: Option<std::process::ChildStdout>) -> mpsc::Receiver<WorldLine> {
    let (tx, rx) = mpsc::channel();
    if let Some(out) = stdout {
        std::thread::spawn(move || {
            for line in BufReader::new(out).lines() {
                let Ok(line) = line else { break };
                if let Some(l) = WorldLine::parse(&line) {
                    if tx.send(l).is_err() {
                        break;
                    }
                }
            }
        });
    }
    rx
}

/// `n` loopback addresses whose ports were free a moment ago (bound, noted, released).
fn free_ports(n: usize) -> anyhow::Result<Vec<SocketAddr>> {
    let sockets = (0..n)
        .map(|_| UdpSocket::bind("127.0.0.1:0"))
        .collect::<Result<Vec<_>, _>>()
        .context("cannot find free loopback ports")?;
    sockets
        .iter()
        .map(|s| s.local_addr().context("cannot read a port"))
        .collect()
}

fn log_file(dir: &RunDir, name: &str) -> anyhow::Result<File> {
    let path = dir.path(name);
    File::create(&path).with_context(|| format!("cannot create {}", path.display()))
}

/// Sets `pid` in every robot's entry of `run.json` to the process the launcher started.
fn add_pids(path: &Path, pids: &[u32]) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("the world wrote no {}", path.display()))?;
    let mut v: Value =
        serde_json::from_str(&text).with_context(|| format!("{} is not JSON", path.display()))?;
    if let Some(robots) = v.get_mut("robots").and_then(Value::as_array_mut) {
        for (entry, pid) in robots.iter_mut().zip(pids) {
            if let Some(obj) = entry.as_object_mut() {
                obj.insert("pid".into(), Value::from(*pid));
            }
        }
    }
    let mut out = serde_json::to_string_pretty(&v)?;
    out.push('\n');
    std::fs::write(path, out).with_context(|| format!("cannot write {}", path.display()))
}
