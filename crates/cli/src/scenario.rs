//! `mrbp scenario draw`: a scenario on a map whose minimal chain needs a given number of
//! robots, drawn from a seed.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context as _};
use mrbp_cos::load_map;
use mrbp_sim::{draw_scenario, MrbpParams, ScenarioDraw};

/// Arguments of `mrbp scenario`.
#[derive(Debug, clap::Args)]
pub struct ScenarioArgs {
    #[command(subcommand)]
    command: ScenarioCommand,
}

#[derive(Debug, clap::Subcommand)]
enum ScenarioCommand {
    /// A start and a goal whose minimal chain needs `--chain` robots, robot 0 where the chain
    /// meets the goal, a team of `--team` robots (at least the chain's).
    Draw(DrawArgs),
}

#[derive(Debug, clap::Args)]
struct DrawArgs {
    /// The map (ROS YAML, or any format `mrbp` reads).
    #[arg(long)]
    map: PathBuf,
    /// Robots the minimal chain may need, `LO-HI` or one number.
    #[arg(long, default_value = "3-5")]
    chain: String,
    /// Robots in the team, `LO-HI` or one number.
    #[arg(long, default_value = "5-8")]
    team: String,
    /// Goals: each one's minimal chain needs `--chain` robots, robot `k` stands where goal
    /// `k`'s chain meets it, and the team spans the tree to them all.
    #[arg(long, default_value_t = 1)]
    goals: usize,
    /// The seed of every choice, and the scenario's seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The scenario file to write.
    #[arg(long)]
    out: PathBuf,
}

fn range(arg: &str, text: &str) -> anyhow::Result<std::ops::RangeInclusive<usize>> {
    let parse = |s: &str| {
        s.trim()
            .parse::<usize>()
            .with_context(|| format!("--{arg} {text:?}: expected LO-HI or a number"))
    };
    let r = match text.split_once('-') {
        Some((lo, hi)) => parse(lo)?..=parse(hi)?,
        None => parse(text)?..=parse(text)?,
    };
    if r.is_empty() {
        bail!("--{arg} {text:?}: the range is empty");
    }
    Ok(r)
}

/// Runs `mrbp scenario`.
pub fn run(args: ScenarioArgs) -> anyhow::Result<ExitCode> {
    let ScenarioCommand::Draw(d) = args.command;
    let map = load_map(&d.map)?;
    let out_dir = d.out.parent().unwrap_or(Path::new(""));
    let map_file = relative_to(&d.map, out_dir);
    let draw = ScenarioDraw {
        map_file,
        chain_robots: range("chain", &d.chain)?,
        team: range("team", &d.team)?,
        goals: d.goals,
        seed: d.seed,
        params: MrbpParams::default(),
    };
    let drawn = draw_scenario(&map, &draw).with_context(|| format!("{}", d.map.display()))?;
    let comment = match d.goals {
        1 => format!(
            "Drawn by `mrbp scenario draw --map {} --chain {} --team {} --seed {}`:\nthe minimal chain needs {} robots; robot 0 stands where it meets the goal.",
            d.map.display(),
            d.chain,
            d.team,
            d.seed,
            drawn.chain_robots
        ),
        goals => format!(
            "Drawn by `mrbp scenario draw --map {} --chain {} --team {} --goals {goals} --seed {}`:\nthe tree to the {goals} goals needs {} robots; robot k stands where goal k's chain meets it.",
            d.map.display(),
            d.chain,
            d.team,
            d.seed,
            drawn.chain_robots
        ),
    };
    if !out_dir.as_os_str().is_empty() {
        std::fs::create_dir_all(out_dir)
            .with_context(|| format!("cannot create {}", out_dir.display()))?;
    }
    std::fs::write(&d.out, drawn.to_toml(&comment))
        .with_context(|| format!("cannot write {}", d.out.display()))?;
    println!(
        "wrote {}: minimal chain of {} robots, team of {}",
        d.out.display(),
        drawn.chain_robots,
        drawn.robots
    );
    Ok(ExitCode::SUCCESS)
}

/// `path` as seen from `dir` (both relative to the working directory or both absolute):
/// scenario files name their map relative to themselves.
fn relative_to(path: &Path, dir: &Path) -> PathBuf {
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let (path, dir) = (abs(path), abs(dir));
    let common = path
        .components()
        .zip(dir.components())
        .take_while(|(a, b)| a == b)
        .count();
    let mut out = PathBuf::new();
    for _ in dir.components().skip(common) {
        out.push("..");
    }
    for c in path.components().skip(common) {
        out.push(c);
    }
    out
}
