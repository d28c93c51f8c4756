//! `mrbp launch`: the world server and one process per robot on loopback, as in the paper
//! ("each robot was controlled by its own process and communicated ... through UDP/IP").
//!
//! It starts `mrbp world` and `mrbp robot` (this executable) as children, reads the world's
//! progress lines, kills a robot's process (SIGKILL) when the world says a fault (`--kill`
//! or the scenario's) killed it, and, when the world has written the run folder, adds each robot
//! process's id to `run.json`. Every child is killed and reaped on the way out, whatever the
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
use mrbp_net::Children;
use mrbp_sim::{Fault, Scenario};
use serde_json::Value;

use crate::run_dir::RunDir;
use crate::world::RadioArg;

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
    /// The team key file, handed to every robot.
    #[arg(long)]
    pub key_file: Option<PathBuf>,
    /// Skip the picture (run.png).
    #[arg(long)]
    pub no_render: bool,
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
    if !args.kill.is_empty() {
        // Checked here, before any process starts; the world checks them again.
        scenario.replace_faults(&args.kill)?;
    }
    let dir = RunDir::create(&args.out)?;
    let cache = dir.cache_dir();
    // Build (or check) the psi cache once, so the processes only read it.
    scenario.model(Some(&cache))?;
    let n = scenario.poses.len();
    let exe = std::env::current_exe().context("cannot find this executable")?;
    let mut children = Children::new();

    let (w, lines, world_addr) = start_world(&exe, &args, &cache, &dir, &mut children)?;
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
        cache: &cache,
        dir: &dir,
        world: world_addr,
        peers: &peers,
    };
    let robots = (0..n)
        .map(|id| spawner.spawn(id as u32, "robot", &mut children))
        .collect::<anyhow::Result<Vec<usize>>>()?;
    let pids: Vec<u32> = robots.iter().map(|&k| children.pid(k)).collect();

    let duration = args.duration.unwrap_or(scenario.duration_s);
    let deadline =
        Instant::now() + WORLD_START + Duration::from_secs_f64(duration / args.time_scale);
    let mut impostors = args.impostor.clone();
    let mut on_tick = |t: f64, children: &mut Children| -> anyhow::Result<()> {
        for i in impostors.iter().filter(|i| i.at_s <= t) {
            spawner.spawn(i.id, "impostor", children)?;
            eprintln!("started an impostor of robot {} at {t:.1} s", i.id);
        }
        impostors.retain(|i| i.at_s > t);
        Ok(())
    };
    let success = watch(
        &lines,
        deadline,
        &mut children,
        &robots,
        &pids,
        &mut on_tick,
    )?;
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

/// The world process's command line (its output and log are the caller's).
fn world_command(exe: &Path, args: &LaunchArgs, cache: &Path) -> Command {
    let mut world = Command::new(exe);
    world
        .arg("world")
        .arg(&args.scenario)
        .args(["--listen", "127.0.0.1:0", "--radio", radio_name(args.radio)])
        .arg("--time-scale")
        .arg(args.time_scale.to_string())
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
    for kill in &args.kill {
        world.arg("--kill").arg(kill.to_string());
    }
    world
}

/// Starts the world process; returns its index in `children`, its progress lines and the
/// address it listens on.
fn start_world(
    exe: &Path,
    args: &LaunchArgs,
    cache: &Path,
    dir: &RunDir,
    children: &mut Children,
) -> anyhow::Result<(usize, mpsc::Receiver<WorldLine>, SocketAddr)> {
    let mut world = world_command(exe, args, cache);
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
    cache: &'a Path,
    dir: &'a RunDir,
    world: SocketAddr,
    peers: &'a [SocketAddr],
}

impl Spawner<'_> {
    /// Starts a process as robot `id` (`what`: `robot`, or `impostor` for a second one with
    /// a live id), logging to `WHAT-ID.log`; returns its index in `children`.
    fn spawn(&self, id: u32, what: &str, children: &mut Children) -> anyhow::Result<usize> {
        let a = self.args;
        let mut robot = robot_command(self.exe, a, self.cache, id as usize, self.world, self.peers);
        robot
            .stdout(Stdio::null())
            .stderr(log_file(self.dir, &format!("{what}-{id}.log"))?);
        let child = robot
            .spawn()
            .with_context(|| format!("cannot start {what} {id}"))?;
        Ok(children.adopt(format!("{what} {id}"), child))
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

/// Follows the world's lines until it says the run finished (or the deadline passes, or it
/// goes silent for good), killing the process of every robot the world says a fault
/// killed, and handing every progress tick to `on_tick`. Returns whether the world reported
/// a success.
fn watch(
    lines: &mpsc::Receiver<WorldLine>,
    deadline: Instant,
    children: &mut Children,
    robots: &[usize],
    pids: &[u32],
    on_tick: &mut dyn FnMut(f64, &mut Children) -> anyhow::Result<()>,
) -> anyhow::Result<bool> {
    while Instant::now() < deadline {
        match lines.recv_timeout(Duration::from_millis(500)) {
            Ok(WorldLine::Tick(tick)) => on_tick(tick.t, children)?,
            Ok(WorldLine::Killed { robot, t }) => {
                if let Some(&k) = robots.get(robot as usize) {
                    children.kill(k)?;
                    eprintln!(
                        "killed robot {robot} (pid {}) at {t:.1} s",
                        pids[robot as usize]
                    );
                }
            }
            Ok(WorldLine::Finished { success }) => return Ok(success),
            Ok(_) | Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    Ok(false)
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
