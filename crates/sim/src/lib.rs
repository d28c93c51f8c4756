//! # mrbp-sim: the simulated world of MRBP
//!
//! Scenarios ([`Scenario`], TOML files), the planner that runs MRBP on fixed positions
//! ([`plan()`]), bodies that drive and collide ([`world`]), navigation ([`nav`]), the radio
//! medium ([`radio`]), the trial runner, and the CBBA auction MRBP is compared with
//! ([`cbba_robot`]).
//!
//! ```no_run
//! use std::{path::Path, sync::Arc};
//! use mrbp_sim::{plan, PlanOptions, Scenario};
//!
//! let scenario = Scenario::load(Path::new("scenarios/paper-1.toml"), Some(3))?;
//! let model = Arc::new(scenario.model(None)?);
//! let result = plan(&scenario, &model, PlanOptions::default())?;
//! println!("first chain after {:?} messages", result.report.first_chain.map(|c| c.messages));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod cbba_robot;
pub mod experiment;
mod fault;
pub mod nav;
pub mod node_robot;
mod params;
mod plan_in_place;
pub mod radio;
pub mod robot;
mod scenario;
mod scenario_draw;
mod scenario_place;
mod seed;
pub mod sensing;
pub mod site_robot;
pub mod trial;
pub mod world;

pub use fault::Fault;
pub use params::{
    InferenceName, MrbpParams, OccupancyName, ParamError, PsiRuleName, PsiTargetName, Variant,
    NAV_MARGIN_M,
};
pub use plan_in_place::{
    plan, BeliefSnapshot, FirstChain, Plan, PlanOptions, PlanReport, PlannedRobot,
};
pub use scenario::{
    CutVertex, FaultFile, KillTarget, Scenario, ScenarioError, ScenarioFile, ScenarioSource,
    TeamFile,
};
pub use scenario_draw::{draw_scenario, DrawError, DrawnScenario, ScenarioDraw};
pub use scenario_place::{place_scenario, PlaceError, ScenarioPlace};
pub use seed::derive_seed;
