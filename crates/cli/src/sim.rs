//! `mrbp sim` and `mrbp demo`: a scenario played out in the simulated world.

use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Duration;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use mrbp_cos::Point;
use mrbp_sim::trial::{
    run_trial, BeliefPick, Method, Task, TrialOptions, TrialOutcome, SAMPLE_PERIOD_S,
};
use mrbp_sim::{Fault, Scenario};

use crate::fig4::save_beliefs;
use crate::render::GifRecorder;
use crate::run_dir::RunDir;
use crate::view::LiveArgs;

/// Simulated seconds between two frames of run.gif.
const GIF_PERIOD_S: f64 = 1.0;
/// Simulated seconds between two samples of the robots' beliefs (beliefs.jsonl).
const BELIEF_PERIOD_S: f64 = 1.0;

/// Arguments of `mrbp sim`.
#[derive(Debug, clap::Args)]
pub struct SimArgs {
    /// The scenario, a TOML file.
    pub scenario: PathBuf,
    /// Overrides the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Kill a robot: `ID@SECONDS` (sim time), `cut-vertex@SECONDS` or
    /// `chain-member-K@SECONDS` (after the chain first stands). Repeatable; replaces the
    /// scenario's faults.
    #[arg(long)]
    pub kill: Vec<Fault>,
    /// Where to write the run folder.
    #[arg(long, default_value = "runs/sim")]
    pub out: PathBuf,
    /// Sim seconds to run (default: the scenario's `duration_s`).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Skip the pictures (run.png, run.gif, beliefs.png).
    #[arg(long)]
    pub no_render: bool,
    /// Also write `run.mcap`: the map, the robots, their allocations, the events and every
    /// robot's beliefs, for Foxglove or Lichtblick.
    #[arg(long)]
    pub mcap: bool,
    /// Who allocates the robots: `mrbp`, the `cbba` auction, or a centralised baseline
    /// (`optimal`, `greedy`), to watch a trial of an experiment played out by the method it
    /// ran.
    #[arg(long, default_value = "mrbp")]
    pub method: Method,
    /// The live view; after the run it goes on serving the finished run until stopped.
    #[command(flatten)]
    pub live: LiveArgs,
    /// Simulated seconds per wall-clock second (1 is real time); as fast as it can without.
    #[arg(long)]
    pub speed: Option<f64>,
}

/// Arguments of `mrbp demo`.
#[derive(Debug, clap::Args)]
pub struct DemoArgs {
    /// Where to write the run folder.
    #[arg(long, default_value = "runs/demo")]
    pub out: PathBuf,
}

/// The scenario the demo runs: the project's, found from the working directory or from
/// where the project was built.
const DEMO_SCENARIO: &str = "scenarios/paper-3.toml";

/// Runs `mrbp demo`.
pub fn demo(args: DemoArgs) -> anyhow::Result<ExitCode> {
    let local = PathBuf::from(DEMO_SCENARIO);
    let scenario = if local.exists() {
        local
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(DEMO_SCENARIO)
    };
    let code = run(SimArgs {
        scenario,
        seed: None,
        kill: Vec::new(),
        out: args.out.clone(),
        duration: None,
        no_render: false,
        mcap: false,
        method: Method::Mrbp,
        live: LiveArgs::off()?,
        speed: None,
    })?;
    eprintln!(
        "pictures: {} (the run), {} (animated), {} (a recruit's evidence, advice and belief, as the paper's Fig. 4)",
        args.out.join("run.png").display(),
        args.out.join("run.gif").display(),
        args.out.join("beliefs.png").display()
    );
    Ok(code)
}

/// Runs `mrbp sim`.
pub fn run(args: SimArgs) -> anyhow::Result<ExitCode> {
    let mut scenario = Scenario::load(&args.scenario, args.seed)?;
    if !args.kill.is_empty() {
        scenario.replace_faults(&args.kill)?;
    }
    if let Some(d) = args.duration {
        if !(d.is_finite() && d > 0.0) {
            anyhow::bail!("--duration {d}: not a positive number of seconds");
        }
        scenario.duration_s = d;
    }
    if let Some(speed) = args.speed {
        if !(speed.is_finite() && speed > 0.0) {
            anyhow::bail!("--speed {speed}: not a positive number of simulated seconds per second");
        }
    }
    let dir = RunDir::create(&args.out)?;
    let model = Arc::new(scenario.model(Some(&dir.cache_dir()))?);
    let picture = !args.no_render;
    // The live view shows every sample; the GIF takes one frame a second of them.
    let frame_period_s = if args.live.view {
        Some(SAMPLE_PERIOD_S)
    } else {
        picture.then_some(GIF_PERIOD_S)
    };
    let options = TrialOptions {
        frame_period_s,
        belief_period_s: (picture || args.live.view || args.mcap).then_some(BELIEF_PERIOD_S),
        method: args.method,
        belief_pick: BeliefPick::Recruit,
        ..TrialOptions::default()
    };
    let title = format!("{} seed {} (live)", args.scenario.display(), scenario.seed);
    let mut live = args.live.start(&scenario, &model, &title)?;
    let outcome = play(&scenario, &model, &options, live.as_mut(), args.speed)?;

    let report = &outcome.report;
    dir.write_run(&scenario, report, &report.robots, &outcome.records, picture)?;
    if options.belief_period_s.is_some() {
        dir.write_beliefs(model.lattice(), &outcome.beliefs)?;
    }
    if args.mcap {
        let beliefs = (model.lattice(), outcome.beliefs.as_slice());
        let path = dir.path("run.mcap");
        crate::mcap_log::write_mcap(&path, &scenario, &outcome.records, Some(beliefs))?;
    }
    if picture {
        let gif_every = frame_period_s.map_or(1, |p| (GIF_PERIOD_S / p).round().max(1.0) as usize);
        render(&scenario, &model, &outcome, &dir, gif_every)?;
    }
    summarise(&outcome.report, &args.out);
    if let Some(live) = live {
        live.end();
        eprintln!("the viewer goes on serving the finished run; stop it with Ctrl-C");
        loop {
            std::thread::park();
        }
    }
    Ok(if outcome.report.success {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Runs the trial with a progress bar, streaming to `live` and held to `speed` simulated
/// seconds per second when given; says the resident set after a minute and at the end.
fn play(
    scenario: &Scenario,
    model: &Arc<mrbp_cos::ChainOfSight>,
    options: &TrialOptions,
    mut live: Option<&mut crate::view::LiveView>,
    speed: Option<f64>,
) -> anyhow::Result<TrialOutcome> {
    let bar = progress_bar(scenario.duration_s);
    // The resident set after the first simulated minute, to tell growth from start-up.
    let mut after_a_minute = None;
    let started = std::time::Instant::now();
    let outcome = run_trial(scenario, model, options, |progress| {
        let t = progress.t;
        bar.set_position(t as u64);
        if t >= 60.0 && after_a_minute.is_none() {
            after_a_minute = mrbp_net::resident_set();
        }
        if let Some(live) = live.as_deref_mut() {
            live.update(progress);
        }
        if let Some(speed) = speed {
            let due = Duration::from_secs_f64(t / speed);
            if let Some(wait) = due.checked_sub(started.elapsed()) {
                std::thread::sleep(wait);
            }
        }
        ControlFlow::Continue(())
    })?;
    bar.finish_and_clear();
    if let Some(end) = mrbp_net::resident_set() {
        let mb = |b: u64| b as f64 / 1e6;
        let minute = after_a_minute.map_or("-".into(), |m| format!("{:.1} MB", mb(m.now)));
        eprintln!(
            "resident set: {minute} after 60 s, {:.1} MB at the end, peak {:.1} MB",
            mb(end.now),
            mb(end.peak)
        );
    }
    Ok(outcome)
}

/// The run's one-line summary on standard error.
fn summarise(r: &mrbp_sim::trial::RunReport, out: &Path) {
    let formed = r
        .chain_formed_at_s
        .map_or("never".to_owned(), |t| format!("at {t:.1} s"));
    // Task sites report their staffing in the chain's fields.
    let what = match r.task {
        Task::Sites => "staffing",
        Task::Chain => "chain",
    };
    let recovery = match (r.killed, r.recovered_at_s) {
        (Some(k), Some(t)) => format!("; robot {k} killed, {what} re-formed at {t:.1} s"),
        (Some(k), None) => format!("; robot {k} killed, {what} did not re-form"),
        _ => String::new(),
    };
    eprintln!(
        "{}: {} (seed {}): {what} formed {formed}, after {} messages ({} until the allocations formed one); robots in {what} {} (minimal {}); held {:.0}%, standing at end: {}{recovery}; wrote {}",
        if r.success { "success" } else { "failure" },
        r.scenario,
        r.seed,
        r.messages_until_position_chain.map_or("-".into(), |m| m.to_string()),
        r.messages_until_allocation_chain.map_or("-".into(), |m| m.to_string()),
        r.chain.len(),
        r.minimal_chain_robots.map_or("-".into(), |k| k.to_string()),
        100.0 * r.chain_held_fraction,
        if r.chain_at_end { "yes" } else { "no" },
        out.display(),
    );
}

/// The animation (`run.gif`) and the chosen robot's belief (`beliefs.png`).
fn render(
    scenario: &Scenario,
    model: &mrbp_cos::ChainOfSight,
    outcome: &TrialOutcome,
    dir: &RunDir,
    gif_every: usize,
) -> anyhow::Result<()> {
    let sites: Vec<Point> = scenario.sites.iter().map(|s| s.point()).collect();
    let mut gif = GifRecorder::new(
        &scenario.map,
        scenario.start,
        &scenario.goals,
        &sites,
        Duration::from_millis(100),
    )?;
    for frame in outcome.records.frames.iter().step_by(gif_every) {
        gif.add_frame(frame.t, &frame.poses, &frame.alive, frame.chain.as_deref())
            .context("cannot draw the animation")?;
    }
    gif.finish(&dir.path("run.gif"))?;

    if let Some(snapshot) = &outcome.belief {
        // The others where they stood when the belief was taken (the frame nearest it), or
        // at the end when no frame was recorded.
        let t = outcome.belief_at_s;
        let frame = outcome
            .records
            .frames
            .iter()
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()));
        let others: Vec<Point> = match frame {
            Some(frame) => (frame.poses.iter().enumerate())
                .filter(|&(i, _)| i != snapshot.robot as usize && frame.alive[i])
                .map(|(_, &(p, _))| p)
                .collect(),
            None => (outcome.report.robots.iter())
                .filter(|r| r.id != snapshot.robot)
                .map(|r| Point::new(r.final_pose[0], r.final_pose[1]))
                .collect(),
        };
        let when = format!("at {t:.1} s");
        save_beliefs(model, snapshot, &when, &others, &dir.path("beliefs.png"))?;
    }
    Ok(())
}

/// A progress bar in simulated seconds on a terminal; hidden elsewhere, so logs stay clean.
fn progress_bar(duration_s: f64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(duration_s.ceil() as u64);
    // The template is a constant known to be valid.
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} s simulated ({elapsed})")
    {
        bar.set_style(style);
    }
    bar
}
