//! Stepping one trial: world, radio, nodes and navigation on the simulated clock, and the
//! measurements of docs/model.md, section 9 (see the module above for the order of a step).

use std::ops::ControlFlow;
use std::sync::Arc;

use mrbp_cbba::AgentConfig;
use mrbp_cos::{chain_the_team_spans, AssignmentError, ChainOfSight, Clearance, FreeSpace, Point};
use mrbp_node::{ConfigError, Destination, Instant};
use thiserror::Error;

use super::{
    BaselinePlan, BeliefFrame, Counts, EventKind, Frame, Measurement, Method, Records, RunEvent,
    RunReport, SAMPLE_PERIOD_S,
};
use crate::node_robot::NodeRobot;

use crate::cbba_robot::CbbaRobot;
use crate::nav::Fleet;
use crate::plan_in_place::BeliefSnapshot;
use crate::radio::{self, Radio, RadioError};
use crate::robot::RobotEvent;
use crate::seed::derive_seed;
use crate::world::{RayCaster, World, WorldError};
use crate::{Scenario, ScenarioError};
use mrbp_sites::TaskSites;

/// A trial could not be set up.
#[derive(Debug, Error)]
pub enum TrialError {
    /// A node's configuration is impossible.
    #[error("cannot configure the robots' nodes")]
    Node(#[from] ConfigError),
    /// The world refused the poses or its configuration.
    #[error("cannot set up the world")]
    World(#[from] WorldError),
    /// The radio refused its configuration.
    #[error("cannot set up the radio")]
    Radio(#[from] RadioError),
    /// A centralised baseline could not assign the robots, or CBBA's team has no chain to
    /// bid for.
    #[error("the baseline cannot assign the robots: {0}")]
    Assignment(#[from] AssignmentError),
    /// The task sites cannot be set up on this floor.
    #[error("cannot set up the task sites: {0}")]
    Sites(#[from] ScenarioError),
    /// CBBA's agents cannot be configured.
    #[error("cannot configure the robots' CBBA agents")]
    Auction(#[from] mrbp_cbba::AgentConfigError),
    /// The caller's progress callback stopped the trial.
    #[error("stopped by its caller at {at_s:.1} s of sim time")]
    Stopped {
        /// Sim seconds when it stopped.
        at_s: f64,
    },
}

/// How a trial runs and what it records.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialOptions {
    /// Seconds between two observations a robot hands its node (its position, the goal, the
    /// laser), at most; the node's distance factor is recomputed with each.
    pub observe_period_s: f64,
    /// Seconds between two animation frames; `None` records none.
    pub frame_period_s: Option<f64>,
    /// Whose belief is kept for the paper's Fig. 4, and when.
    pub belief_pick: BeliefPick,
    /// Seconds between two samples of every live robot's beliefs (`beliefs.jsonl`, for the
    /// viewer); `None` records none.
    pub belief_period_s: Option<f64>,
    /// Who allocates the robots: MRBP, or a centralised baseline (no nodes run then).
    pub method: Method,
}

impl Default for TrialOptions {
    fn default() -> Self {
        Self {
            observe_period_s: 0.5,
            frame_period_s: Some(1.0),
            belief_pick: BeliefPick::AtEnd(0),
            belief_period_s: None,
            method: Method::Mrbp,
        }
    }
}

/// Whose belief a trial keeps for the paper's Fig. 4 ([`TrialOutcome::belief`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BeliefPick {
    /// This robot's, at the end of the run.
    AtEnd(usize),
    /// Once a chain has formed, the member nearest the goal after the root that holds advice,
    /// at the first step it does (the root sees the goal and is advised by no one); robot 0's
    /// at the end when no member ever does.
    Recruit,
}

/// Everything a finished trial produced.
#[derive(Debug, Clone)]
pub struct TrialOutcome {
    /// The summary (`run.json`).
    pub report: RunReport,
    /// Poses, events, frames and paths.
    pub records: Records,
    /// The chosen robot's belief ([`TrialOptions::belief_pick`]).
    pub belief: Option<BeliefSnapshot>,
    /// Simulated seconds when [`Self::belief`] was taken.
    pub belief_at_s: f64,
    /// Every live robot's beliefs at the belief period.
    pub beliefs: Vec<BeliefFrame>,
}

/// A trial so far, as the progress callback of [`run_trial`] sees it: a live view reads the
/// records that are new since its last call.
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    /// Simulated time, seconds.
    pub t: f64,
    /// The animation frames so far.
    pub frames: &'a [Frame],
    /// The events so far.
    pub events: &'a [RunEvent],
    /// The belief samples so far.
    pub beliefs: &'a [BeliefFrame],
}

/// Runs a scenario to its time limit. `progress` is called with the trial so far at every
/// sample ([`SAMPLE_PERIOD_S`] of simulated time) and after the last step; when it breaks, the trial stops there
/// ([`TrialError::Stopped`]).
pub fn run_trial(
    scenario: &Scenario,
    model: &Arc<ChainOfSight>,
    options: &TrialOptions,
    mut progress: impl FnMut(&Progress<'_>) -> ControlFlow<()>,
) -> Result<TrialOutcome, TrialError> {
    let mut trial = Trial::new(scenario, model, options)?;
    let dt = trial.world.config().dt_s;
    let steps = (scenario.duration_s / dt).round() as u64;
    let per_sample = (SAMPLE_PERIOD_S / dt).round().max(1.0) as u64;
    for k in 0..steps {
        trial.step();
        let last = k + 1 == steps;
        if (k % per_sample == 0 || last) && progress(&trial.progress()).is_break() {
            return Err(TrialError::Stopped {
                at_s: trial.world.time(),
            });
        }
    }
    Ok(trial.finish())
}

/// A trial in progress.
struct Trial<'a> {
    scenario: &'a Scenario,
    options: &'a TrialOptions,
    world: World,
    fleet: Fleet,
    radio: Radio,
    /// Every robot's node and observation builder (none unless the method is MRBP).
    robots: Vec<NodeRobot<u32>>,
    /// Every robot's CBBA agent (none unless the method is CBBA).
    bidders: Vec<CbbaRobot>,
    messages: u64,
    /// Messages sent when CBBA's claims were first free of conflicts.
    agreed_at: Option<u64>,
    counts: Counts,
    measurement: Measurement,
    /// Steps between two belief samples, when they are recorded.
    belief_every: Option<u64>,
    beliefs: Vec<BeliefFrame>,
    /// The recruit's belief and the time it was taken, once [`BeliefPick::Recruit`] found it.
    recruit_belief: Option<(f64, BeliefSnapshot)>,
    /// The copies due in the step being run (kept between steps for its room).
    due: Vec<radio::Delivery>,
}

impl<'a> Trial<'a> {
    fn new(
        scenario: &'a Scenario,
        model: &'a Arc<ChainOfSight>,
        options: &'a TrialOptions,
    ) -> Result<Self, TrialError> {
        let params = &scenario.mrbp;
        let clearance = shared_clearance(scenario, model);
        let caster = Arc::new(ray_caster(scenario, clearance));
        let world = World::with_caster(caster, params.world_config(), &scenario.poses)?;
        let nav_free = Arc::new(nav_free_space(scenario, clearance));
        let mut fleet = Fleet::new(&world, nav_free, params.nav_config());
        let n = scenario.poses.len();
        let starts: Vec<Point> = scenario.poses.iter().map(|p| p.position()).collect();
        let sites = match scenario.sites.is_empty() {
            true => None,
            false => Some(Arc::new(scenario.sites_model(model.clone())?)),
        };
        let baseline = match &sites {
            None => options
                .method
                .baseline_targets(model, &scenario.goals, &starts)?,
            Some(sites) => options.method.site_targets(sites, &starts)?,
        };
        for (i, target) in baseline.iter().flat_map(|b| &b.targets).enumerate() {
            fleet.set_target(i, *target, 0.0);
        }
        let radio = Radio::new(
            scenario.radio.clone(),
            n,
            derive_seed(scenario.seed, "radio", 0),
        )?;
        let t0 = Instant::ZERO;
        // Only MRBP's robots run MRBP nodes: a baseline's drive to their assigned targets.
        let robots = match options.method {
            Method::Mrbp => node_robots(scenario, model, sites.as_ref(), options, t0)?,
            _ => Vec::new(),
        };
        let mut reduced_margin = baseline.as_ref().map(|plan| plan.margin_m);
        let mut bidders = Vec::new();
        if options.method == Method::Cbba {
            let margin_m;
            (bidders, margin_m) = cbba_team(scenario, model, sites.as_deref(), options, t0)?;
            reduced_margin = Some(margin_m);
        }
        let measurement = Measurement::new(scenario, model.clone(), &world, options.frame_period_s);
        let dt = world.config().dt_s;
        let belief_every = options
            .belief_period_s
            .map(|period| (period / dt).round().max(1.0) as u64);
        let mut trial = Self {
            belief_every,
            beliefs: Vec::new(),
            recruit_belief: None,
            due: Vec::new(),
            scenario,
            options,
            fleet,
            radio,
            robots,
            bidders,
            messages: 0,
            agreed_at: None,
            counts: Counts::default(),
            measurement,
            world,
        };
        trial.log_plan(reduced_margin, baseline.as_ref());
        Ok(trial)
    }

    /// What a method planned before the first step: the smaller margin it had to plan with,
    /// and where a baseline sent each robot.
    fn log_plan(&mut self, reduced_margin: Option<f64>, baseline: Option<&BaselinePlan>) {
        let margin = self.scenario.mrbp.link_margin_m;
        if let Some(margin_m) = reduced_margin.filter(|&m| m < margin) {
            self.measurement
                .log(0.0, None, EventKind::ReducedMargin { margin_m });
        }
        if let Some(plan) = baseline {
            // Where it sent each robot, as MRBP's robots log their allocations.
            for (i, target) in plan.targets.iter().enumerate() {
                if let Some(p) = target {
                    let what = EventKind::Allocation { to: [p.x, p.y] };
                    self.measurement.log(0.0, Some(i), what);
                }
            }
        }
    }

    fn step(&mut self) {
        let t = self.world.time();
        let now = Instant::from_micros(self.world.time_us());
        self.apply_kills(t);

        let positions = self.world.positions();
        // The copies due, grouped by receiver, each receiver's in the order they arrived: a
        // receiver's node is then read once for all its datagrams of the step, not once for
        // each copy among the whole team's (with hundreds of robots, every one a cache
        // miss). Nodes and agents are independent of each other, so this changes nothing
        // else.
        let mut due = std::mem::take(&mut self.due);
        due.extend(std::iter::from_fn(|| self.radio.poll(now.as_micros())));
        due.sort_by_key(|d| d.to);
        for d in due.drain(..) {
            if !self.world.alive(d.to) {
                continue;
            }
            if let Some(robot) = self.robots.get_mut(d.to) {
                robot.handle_datagram(now, d.from as u32, &d.payload);
            } else if let Some(bidder) = self.bidders.get_mut(d.to) {
                // A refused datagram is counted by the agent and changes nothing.
                let _ =
                    bidder
                        .agent_mut()
                        .handle_datagram(now.as_micros(), d.from as u32, &d.payload);
            }
        }
        self.due = due;
        self.step_auction(t, now, &positions);
        for i in 0..self.robots.len() {
            if !self.world.alive(i) {
                continue;
            }
            self.sense(i, now);
            self.robots[i].handle_timeout_if_due(now);
            while let Some(transmit) = self.robots[i].poll_transmit(now) {
                let to = match transmit.destination {
                    Destination::Broadcast => {
                        self.counts.beacons_sent += 1;
                        radio::Destination::Broadcast
                    }
                    Destination::Unicast(j) => {
                        self.messages += 1;
                        radio::Destination::Unicast(j as usize)
                    }
                };
                // Robot indices and positions come from the same world: the radio accepts them.
                let _ = self
                    .radio
                    .send(now.as_micros(), i, to, transmit.payload, &positions);
            }
        }
        self.handle_node_events(t);
        self.sample_beliefs(t);

        let fleet_step = self.fleet.step(&mut self.world);
        for (i, e) in fleet_step.events {
            self.measurement.log(t, Some(i), e.into());
        }
        self.measurement
            .after_step(&self.world, &fleet_step.world, self.messages);
        self.pick_recruit_belief();
    }

    /// Under [`BeliefPick::Recruit`], once a chain has formed and until one is found: the
    /// belief of the member nearest the goal after the root that holds advice.
    fn pick_recruit_belief(&mut self) {
        if self.options.belief_pick != BeliefPick::Recruit
            || self.recruit_belief.is_some()
            || !self.measurement.formed()
        {
            return;
        }
        let Some(chain) = self.measurement.chain() else {
            return;
        };
        let t = self.world.time();
        // The chain runs from the start to the goal: its last member is the root.
        self.recruit_belief = chain.iter().rev().skip(1).find_map(|&i| {
            let snapshot = self.robots.get(i)?.beliefs()?;
            snapshot
                .incoming
                .iter()
                .any(|(_, advice)| !advice.is_empty())
                .then_some((t, snapshot))
        });
    }

    /// CBBA's robots: each rescores from where it stands, keeps its timers, broadcasts its
    /// bulletins (each one message) and drives where the auction sends it.
    fn step_auction(&mut self, t: f64, now: Instant, positions: &[Point]) {
        let now_us = now.as_micros();
        for (i, bidder) in self.bidders.iter_mut().enumerate() {
            if !self.world.alive(i) {
                continue;
            }
            bidder.sense(now, positions[i]);
            if bidder.agent().poll_timeout() <= now_us {
                bidder.agent_mut().handle_timeout(now_us);
            }
            if let Some(bulletin) = bidder.agent_mut().poll_transmit(now_us) {
                self.messages += 1;
                let to = radio::Destination::Broadcast;
                // Robot indices and positions come from the same world: the radio accepts them.
                let _ = self.radio.send(now_us, i, to, bulletin, positions);
            }
            while let Some(target) = bidder.poll_target() {
                self.counts.allocation_changes += 1;
                self.fleet.set_target(i, target, t);
                match target {
                    Some(p) => self.measurement.allocation(t, i, p),
                    None => self.measurement.released(t, i),
                }
            }
        }
        if !self.bidders.is_empty() && self.agreed_at.is_none() {
            let live: Vec<_> = (self.bidders.iter().enumerate())
                .filter(|(i, _)| self.world.alive(*i))
                .map(|(_, b)| b.agent())
                .collect();
            if mrbp_cbba::conflict_free(&live) {
                self.agreed_at = Some(self.messages);
            }
        }
    }

    /// Robot `i` senses at `now`: its pose, whether it sees the goal, and the navigator's
    /// latest scan (at most one laser period old; before the first one, a fresh scan).
    fn sense(&mut self, i: usize, now: Instant) {
        if !self.robots[i].observation_due(now) {
            return;
        }
        let pose = self.world.pose(i);
        let goals = self.world.goals_seen(i, &self.scenario.goals);
        let fresh;
        let scan = match self.fleet.scan(i) {
            Some(scan) => scan,
            None => {
                fresh = self.world.scan(i);
                &fresh
            }
        };
        self.robots[i].sense(now, pose, &goals, scan);
    }

    fn handle_node_events(&mut self, t: f64) {
        for i in 0..self.robots.len() {
            while let Some(event) = self.robots[i].poll_event() {
                match event {
                    RobotEvent::Target(target) => {
                        self.counts.allocation_changes += 1;
                        self.fleet.set_target(i, target, t);
                        match target {
                            Some(p) => self.measurement.allocation(t, i, p),
                            None => self.measurement.released(t, i),
                        }
                    }
                    RobotEvent::Degenerate => self.counts.degenerate_updates += 1,
                    RobotEvent::Log(what) => self.measurement.log(t, Some(i), what),
                }
            }
        }
    }

    /// Every live robot's beliefs, when a sample is due.
    fn sample_beliefs(&mut self, t: f64) {
        let steps = self.world.steps();
        if self.belief_every.is_none_or(|every| steps % every != 0) {
            return;
        }
        for (i, robot) in self.robots.iter().enumerate() {
            if let Some(beliefs) = robot.beliefs().filter(|_| self.world.alive(i)) {
                self.beliefs.push(BeliefFrame::new(t, &beliefs));
            }
        }
    }

    fn progress(&self) -> Progress<'_> {
        Progress {
            t: self.world.time(),
            frames: self.measurement.frames(),
            events: self.measurement.events(),
            beliefs: &self.beliefs,
        }
    }

    /// Kills due at `t`: the body stops, the radio falls silent, the navigator lets go.
    fn apply_kills(&mut self, t: f64) {
        for victim in self.measurement.kills_due(&self.world) {
            self.world.kill(victim);
            // The victim is a robot of this radio: the index is in range.
            let _ = self.radio.kill(victim);
            self.fleet.set_target(victim, None, t);
            self.measurement.killed(t, victim);
        }
    }

    fn finish(mut self) -> TrialOutcome {
        let radio = self.radio.counters();
        self.counts.datagrams_delivered = radio.delivered;
        self.counts.datagrams_dropped_by_radio = radio.dropped_total();
        self.counts.bytes_sent = radio.bytes_sent;
        self.counts.datagrams_dropped_by_nodes = self
            .robots
            .iter()
            .map(|robot| robot.counters().dropped_total())
            .chain(self.bidders.iter().map(|b| b.agent().counters().refused))
            .sum();
        let (mut report, records) = self.measurement.finish(
            self.scenario,
            &self.world,
            self.options.method.name(),
            self.messages,
            self.counts,
        );
        report.messages_until_agreement = self.agreed_at;
        let at_end = match self.options.belief_pick {
            BeliefPick::AtEnd(robot) => robot,
            BeliefPick::Recruit => 0,
        };
        let (belief_at_s, belief) = match self.recruit_belief.take() {
            Some((t, snapshot)) => (t, Some(snapshot)),
            None => (
                self.world.time(),
                self.robots.get(at_end).and_then(NodeRobot::beliefs),
            ),
        };
        TrialOutcome {
            report,
            records,
            belief,
            belief_at_s,
            beliefs: self.beliefs,
        }
    }
}

/// Every robot's MRBP side: a chain-of-sight robot (searching for the goal when it is not
/// known), or a task-site robot when the scenario has sites.
fn node_robots(
    scenario: &Scenario,
    model: &Arc<ChainOfSight>,
    sites: Option<&Arc<TaskSites>>,
    options: &TrialOptions,
    t0: Instant,
) -> Result<Vec<NodeRobot<u32>>, ConfigError> {
    let (period, searching) = (options.observe_period_s, scenario.robots_search());
    (0..scenario.poses.len() as u32)
        .map(|i| {
            let config = scenario.node_config(i);
            NodeRobot::new(model, sites, searching, i, config, t0, period)
        })
        .collect()
}

/// The model's clearance when the model was built on `scenario`'s map: the laser's jump
/// table and navigation's free space are made from it, not from a distance transform each.
fn shared_clearance<'m>(scenario: &Scenario, model: &'m ChainOfSight) -> Option<&'m Clearance> {
    (model.map() == &scenario.map).then(|| model.clearance())
}

/// The laser's jump table for `scenario`'s map, from `clearance` when there is one.
fn ray_caster(scenario: &Scenario, clearance: Option<&Clearance>) -> RayCaster {
    let map = Arc::new(scenario.map.clone());
    match clearance {
        Some(c) => RayCaster::with_clearance(map, c),
        None => RayCaster::new(map),
    }
}

/// The free space navigation plans over on `scenario`'s map, from `clearance` when there is
/// one.
fn nav_free_space(scenario: &Scenario, clearance: Option<&Clearance>) -> FreeSpace {
    let params = &scenario.mrbp;
    match clearance {
        Some(c) => params.nav_free_space_from(&scenario.map, c),
        None => params.nav_free_space(&scenario.map),
    }
}

/// Every robot's CBBA agent, bidding for the chain the team spans (or every task site's
/// places), and the margin that chain was planned with.
fn cbba_team(
    scenario: &Scenario,
    model: &Arc<ChainOfSight>,
    sites: Option<&TaskSites>,
    options: &TrialOptions,
    t0: Instant,
) -> Result<(Vec<CbbaRobot>, f64), TrialError> {
    let n = scenario.poses.len();
    let (tasks, margin_m) = match sites {
        None => chain_the_team_spans(model, &scenario.goals, n)?,
        Some(sites) => (sites.staffing_places(), model.params().link_margin_m),
    };
    let period = options.observe_period_s;
    let bidders = (0..n)
        .map(|i| {
            let (m, config) = (model.clone(), AgentConfig::default());
            CbbaRobot::new(i as u32, n, tasks.clone(), m, config, t0, period)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((bidders, margin_m))
}
