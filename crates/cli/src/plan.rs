//! `mrbp plan`: MRBP on a scenario's initial positions, without motion.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use mrbp_cos::{optimal_assignment, Assignment, Point};
use mrbp_sim::{plan, PlanOptions, Scenario};

use crate::fig4::save_beliefs;
use crate::render::render_plan;
use crate::run_dir::RunDir;

/// Arguments of `mrbp plan`.
#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// The scenario, a TOML file.
    pub scenario: PathBuf,
    /// Overrides the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Where to write plan.json and the pictures.
    #[arg(long, default_value = "runs/plan")]
    pub out: PathBuf,
    /// Message periods to run (each robot sends one advice message per period).
    #[arg(long, default_value_t = 60)]
    pub rounds: u32,
    /// Also compute a centralised baseline and add it to plan.json.
    #[arg(long, value_enum)]
    pub baseline: Option<Baseline>,
    /// Skip the pictures.
    #[arg(long)]
    pub no_render: bool,
}

/// A centralised allocation to compare MRBP with.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Baseline {
    /// The minimal chain's locations assigned by the Hungarian method on travel distance.
    Optimal,
}

/// Runs `mrbp plan`.
pub fn run(args: PlanArgs) -> anyhow::Result<ExitCode> {
    let scenario = Scenario::load(&args.scenario, args.seed)?;
    let dir = RunDir::create(&args.out)?;
    let model = Arc::new(scenario.model(Some(&dir.cache_dir()))?);
    let result = plan(
        &scenario,
        &model,
        PlanOptions {
            rounds: args.rounds,
        },
    )?;
    let mut json = serde_json::to_value(&result.report)?;
    if let Some(Baseline::Optimal) = args.baseline {
        let robots: Vec<Point> = scenario.poses.iter().map(|p| p.position()).collect();
        let assignment = optimal_assignment(&model, &scenario.goals, &robots)?;
        json["baseline"] = baseline_json(&model, &assignment);
    }
    dir.write("scenario.toml", scenario.to_toml().as_bytes())?;
    dir.write_json("plan.json", &json)?;

    if !args.no_render {
        let robots: Vec<Point> = scenario.poses.iter().map(|p| p.position()).collect();
        let allocations: Vec<Point> = result
            .report
            .allocations
            .iter()
            .map(|a| Point::new(a.allocated[0], a.allocated[1]))
            .collect();
        let chain: Vec<usize> = result.report.chain.iter().map(|&r| r as usize).collect();
        let picture = render_plan(
            &scenario.map,
            scenario.start,
            &scenario.goals,
            &robots,
            &allocations,
            result.report.chain_valid.then_some(&chain[..]),
        );
        picture.save_png(&dir.path("plan.png"))?;
        for snapshot in &result.beliefs {
            let others: Vec<Point> = robots
                .iter()
                .enumerate()
                .filter(|&(i, _)| i as u32 != snapshot.robot)
                .map(|(_, &p)| p)
                .collect();
            let name = format!("beliefs-{}.png", snapshot.robot);
            save_beliefs(
                &model,
                snapshot,
                "after the plan",
                &others,
                &dir.path(&name),
            )?;
        }
    }
    let report = &result.report;
    match &report.first_chain {
        Some(first) => eprintln!(
            "plan: {} locations, {} messages; first chain after {} messages; chain at end: {} (held {:.0}% of later messages); minimal chain {} robots",
            report.locations,
            report.messages,
            first.messages,
            if report.chain_valid { "yes" } else { "no" },
            100.0 * report.held_fraction,
            report.minimal_chain_robots.map_or("-".into(), |k| k.to_string()),
        ),
        None => eprintln!(
            "plan: {} locations, {} messages; the allocations never formed a chain",
            report.locations, report.messages
        ),
    }
    eprintln!("wrote {}", dir.path("plan.json").display());
    Ok(if report.first_chain.is_some() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The baseline as plan.json has it: positions in metres, not lattice ids.
fn baseline_json(model: &mrbp_cos::ChainOfSight, a: &Assignment) -> serde_json::Value {
    let xy = |id| {
        let p = model.lattice().point(id);
        [p.x, p.y]
    };
    serde_json::json!({
        "method": "optimal",
        "chain": a.chain.iter().map(|&id| xy(id)).collect::<Vec<_>>(),
        "targets": a.targets.iter().map(|t| t.map(xy)).collect::<Vec<_>>(),
        "distance_m": a.distance_m,
        "total_m": a.total_m,
    })
}
