//! One robot's CBBA side, as the trial runner drives it: its auction [`Agent`], bidding for
//! the locations of the chain its team is asked to form with scores from its geodesic travel
//! distance, recomputed from where it stands at most every observe period.
//!
//! The tasks are the chain the team spans ([`mrbp_cos::chain_the_team_spans`]): every robot
//! knows the map, the start and the goal, as MRBP's robots do, so each computes the same
//! list; the runner computes it once and hands it to all. A robot's score for a location is
//! `1 / (1 + d)` with `d` its lattice geodesic distance in metres: positive, and higher for
//! nearer locations, as CBBA's bids must be.
//!
//! ```
//! use std::path::Path;
//! use std::sync::Arc;
//! use mrbp_cbba::AgentConfig;
//! use mrbp_cos::chain_the_team_spans;
//! use mrbp_node::Instant;
//! use mrbp_sim::cbba_robot::CbbaRobot;
//! use mrbp_sim::Scenario;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper-1.toml");
//! let scenario = Scenario::load(Path::new(path), None)?;
//! let model = Arc::new(scenario.model(None)?);
//! let (tasks, _margin) = chain_the_team_spans(&model, &scenario.goals, 5)?;
//! let mut robot = CbbaRobot::new(0, 5, tasks, model, AgentConfig::default(), Instant::ZERO, 0.5)?;
//! robot.sense(Instant::ZERO, scenario.poses[0].position());
//! // Alone, it bids for the location it is nearest to and is told to drive there.
//! assert!(robot.poll_target().is_some());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::sync::Arc;

use mrbp_cbba::{Agent, AgentConfig, AgentConfigError, Event};
use mrbp_cos::{ChainOfSight, LocationId, Point};
use mrbp_node::Instant;

/// One robot's auction agent and the chain locations it bids for.
pub struct CbbaRobot {
    agent: Agent,
    tasks: Vec<LocationId>,
    model: Arc<ChainOfSight>,
    observe_period_us: u64,
    next_observe_us: u64,
    /// Where the scores were last computed from: a robot that has not moved has the same.
    scored_at: Option<Point>,
}

impl CbbaRobot {
    /// Robot `id` of a team of `robots`, bidding for `tasks`, started at `now`; it rescores
    /// them at most every `observe_period_s`.
    pub fn new(
        id: u32,
        robots: usize,
        tasks: Vec<LocationId>,
        model: Arc<ChainOfSight>,
        config: AgentConfig,
        now: Instant,
        observe_period_s: f64,
    ) -> Result<Self, AgentConfigError> {
        Ok(Self {
            agent: Agent::new(id, robots, tasks.len(), config, now.as_micros())?,
            tasks,
            model,
            observe_period_us: (observe_period_s * 1e6).round() as u64,
            next_observe_us: now.as_micros(),
            scored_at: None,
        })
    }

    /// The robot stands at `position` at `now`: its scores, when they are due.
    pub fn sense(&mut self, now: Instant, position: Point) {
        let now_us = now.as_micros();
        if now_us < self.next_observe_us {
            return;
        }
        self.next_observe_us = now_us.saturating_add(self.observe_period_us);
        // The agent bids again whenever its claims change, with the scores it holds: the
        // same scores handed again change nothing.
        if self.scored_at == Some(position) {
            return;
        }
        self.scored_at = Some(position);
        let m = &self.model;
        let d = m
            .lattice_graph()
            .from_point(m.lattice(), m.free_space(), position);
        let scores: Vec<Option<f64>> = self
            .tasks
            .iter()
            .map(|id| {
                let metres = f64::from(d[id.index()]);
                metres.is_finite().then(|| 1.0 / (1.0 + metres))
            })
            .collect();
        self.agent.set_scores(&scores);
    }

    /// Where the robot should drive now, when that changed: `Some(None)` when it holds no
    /// location any more (it stays where it is).
    pub fn poll_target(&mut self) -> Option<Option<Point>> {
        let Event::Assigned(task) = self.agent.poll_event()?;
        Some(task.map(|j| self.model.lattice().point(self.tasks[j])))
    }

    /// The agent, for its timers, datagrams and counters.
    pub fn agent(&self) -> &Agent {
        &self.agent
    }

    /// The agent, to drive it.
    pub fn agent_mut(&mut self) -> &mut Agent {
        &mut self.agent
    }
}
