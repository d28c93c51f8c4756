//! `mrbp scenario new`: a scenario on the user's own map from the start and goal they chose,
//! checked as `mrbp sim` will check it before it is written; `mrbp scenario draw`: a scenario
//! on a map whose minimal chain needs a given number of robots, drawn from a seed.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context as _};
use mrbp_cos::load_map;
use mrbp_sim::{
    draw_scenario, place_scenario, DrawnScenario, MrbpParams, ScenarioDraw, ScenarioFile,
    ScenarioPlace, ScenarioSource,
};

/// Arguments of `mrbp scenario`.
#[derive(Debug, clap::Args)]
pub struct ScenarioArgs {
    #[command(subcommand)]
    command: ScenarioCommand,
}

#[derive(Debug, clap::Subcommand)]
enum ScenarioCommand {
    /// A scenario on your map: your start and goal, robot 0 where the minimal chain meets
    /// the goal, a team of `--robots` (the minimal chain and one spare by default).
    New(NewArgs),
    /// A start and a goal whose minimal chain needs `--chain` robots, robot 0 where the chain
    /// meets the goal, a team of `--team` robots (at least the chain's).
    Draw(DrawArgs),
}

#[derive(Debug, clap::Args)]
struct NewArgs {
    /// The map (ROS YAML, or any format `mrbp` reads).
    #[arg(long)]
    map: PathBuf,
    /// The start `X,Y`, metres in the map frame (x right, y up).
    #[arg(long, value_parser = point, allow_hyphen_values = true)]
    start: [f64; 2],
    /// The goal `X,Y`, metres in the map frame.
    #[arg(long, value_parser = point, allow_hyphen_values = true)]
    goal: [f64; 2],
    /// Robots in the team (at least the minimal chain's); the chain and one spare if unset.
    #[arg(long)]
    robots: Option<usize>,
    /// The scenario's seed (where the robots after robot 0 start).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The scenario file to write.
    #[arg(long, default_value = "scenario.toml")]
    out: PathBuf,
}

/// `X,Y` as two numbers.
fn point(text: &str) -> Result<[f64; 2], String> {
    let bad = || format!("{text:?}: expected X,Y in metres, such as 2.5,3");
    let (x, y) = text.split_once(',').ok_or_else(bad)?;
    let number = |s: &str| s.trim().parse::<f64>().map_err(|_| bad());
    Ok([number(x)?, number(y)?])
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
    match args.command {
        ScenarioCommand::New(n) => new(n),
        ScenarioCommand::Draw(d) => draw(d),
    }
}

/// `mrbp scenario new`: places, checks as `mrbp sim` reads it, writes.
fn new(n: NewArgs) -> anyhow::Result<ExitCode> {
    let map = load_map(&n.map)?;
    let place = ScenarioPlace {
        map_file: relative_to(&n.map, out_dir(&n.out)),
        start: n.start,
        goal: n.goal,
        robots: n.robots,
        seed: n.seed,
        params: MrbpParams::default(),
    };
    let placed = place_scenario(&map, &place)?;
    let comment = format!(
        "Made by `mrbp scenario new --map {} --start {},{} --goal {},{}{} --seed {}`:\nthe minimal chain needs {} robots; robot 0 stands where it meets the goal.",
        n.map.display(),
        n.start[0],
        n.start[1],
        n.goal[0],
        n.goal[1],
        n.robots.map(|r| format!(" --robots {r}")).unwrap_or_default(),
        n.seed,
        placed.chain_robots
    );
    let text = placed.to_toml(&comment);
    // The file's own checks, as `mrbp sim` makes them: the team's random poses drawn, the
    // goal reachable by a chain from the start.
    let file: ScenarioFile =
        toml::from_str(&text).context("the scenario written does not read back")?;
    let source = ScenarioSource {
        path: n.out.clone(),
        file: file.clone(),
        map,
    };
    source.resolve(file)?.model(None)?;
    write(&n.out, &text, &placed)
}

/// `mrbp scenario draw`: draws from the seed and writes.
fn draw(d: DrawArgs) -> anyhow::Result<ExitCode> {
    let map = load_map(&d.map)?;
    let map_file = relative_to(&d.map, out_dir(&d.out));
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
    write(&d.out, &drawn.to_toml(&comment), &drawn)
}

/// The folder a scenario file is written to (its map is named relative to it).
fn out_dir(out: &Path) -> &Path {
    out.parent().unwrap_or(Path::new(""))
}

/// Writes the scenario's text to `out`, creating its folder, and says what it wrote.
fn write(out: &Path, text: &str, scenario: &DrawnScenario) -> anyhow::Result<ExitCode> {
    let dir = out_dir(out);
    if !dir.as_os_str().is_empty() {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    std::fs::write(out, text).with_context(|| format!("cannot write {}", out.display()))?;
    println!(
        "wrote {}: minimal chain of {} robots, team of {}",
        out.display(),
        scenario.chain_robots,
        scenario.robots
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
