//! Stepping one trial: world, radio, nodes and navigation on the simulated clock, and the
//! measurements of docs/model.md, section 9 (see the module above for the order of a step).

use std::sync::Arc;

use mrbp_cos::{chain, AssignmentError, ChainOfSight, LocationId, Point};
use mrbp_node::{ConfigError, Destination, Event, Instant, Node, RobotId};
use thiserror::Error;

use super::{
    cut_vertex_victim, ChainWatch, Counts, Frame, Measured, Method, PoseLog, RunEvent, RunReport,
    StuckSpells, What,
};

use crate::nav::{Fleet, NavEvent};
use crate::plan::{snapshot, BeliefSnapshot};
use crate::radio::{self, Radio, RadioError};
use crate::seed::derive_seed;
use crate::sensing::{observation, BlockedMemory, BLOCKED_HOLD_S};
use crate::world::{World, WorldError};
use crate::{Fault, Scenario};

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
    /// A centralised baseline could not assign the robots.
    #[error("the baseline cannot assign the robots: {0}")]
    Assignment(#[from] AssignmentError),
}

/// How a trial runs and what it records.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialOptions {
    /// Seconds between two observations a robot hands its node (its position, the goal, the
    /// laser), at most; the node's distance factor is recomputed with each.
    pub observe_period_s: f64,
    /// Seconds between two animation frames; `None` records none.
    pub frame_period_s: Option<f64>,
    /// The robot whose belief is kept at the end (the paper's Fig. 4).
    pub belief_robot: usize,
    /// Who allocates the robots: MRBP, or a centralised baseline (no nodes run then).
    pub method: Method,
}

impl Default for TrialOptions {
    fn default() -> Self {
        Self {
            observe_period_s: 0.5,
            frame_period_s: Some(1.0),
            belief_robot: 0,
            method: Method::Mrbp,
        }
    }
}

/// Everything a finished trial produced.
#[derive(Debug, Clone)]
pub struct TrialOutcome {
    /// The summary (`run.json`).
    pub report: RunReport,
    /// Poses at the sensor rate (`poses.csv`).
    pub poses: PoseLog,
    /// Events (`events.jsonl`).
    pub events: Vec<RunEvent>,
    /// Animation frames.
    pub frames: Vec<Frame>,
    /// Every robot's path, for the picture of the run.
    pub trajectories: Vec<Vec<Point>>,
    /// The chain of the live robots' positions at the end (robot ids, start to goal).
    pub final_chain: Option<Vec<usize>>,
    /// The chosen robot's belief at the end.
    pub belief: Option<BeliefSnapshot>,
}

/// Runs a scenario to its time limit. `progress` is called with the simulated time about
/// once per simulated second.
pub fn run_trial(
    scenario: &Scenario,
    model: &Arc<ChainOfSight>,
    options: &TrialOptions,
    mut progress: impl FnMut(f64),
) -> Result<TrialOutcome, TrialError> {
    let mut trial = Trial::new(scenario, model, options)?;
    let steps = (scenario.file.duration_s / trial.world.config().dt_s).round() as u64;
    let per_second = (1.0 / trial.world.config().dt_s).round().max(1.0) as u64;
    for k in 0..steps {
        trial.step();
        if k % per_second == 0 {
            progress(trial.world.time());
        }
    }
    Ok(trial.finish())
}

/// The robot a scheduled kill takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Victim {
    /// A robot by index.
    Robot(usize),
    /// Whichever robot is the cut vertex of the chain when the kill is due.
    CutVertex,
    /// The robot at this place (from the start side) of the chain when the kill is due.
    ChainMember(usize),
}

/// The scenario's faults as kills: those at a fixed time, and the one due a while after the
/// chain stands (the last such fault given).
#[allow(clippy::type_complexity)]
fn kill_schedule(faults: &[Fault]) -> (Vec<(Victim, f64)>, Option<(Victim, f64)>) {
    let mut kills = Vec::new();
    let mut after_chain = None;
    for fault in faults {
        match *fault {
            Fault::KillRobot { robot, at_s } => kills.push((Victim::Robot(robot as usize), at_s)),
            Fault::KillCutVertex { after_chain_s } => {
                after_chain = Some((Victim::CutVertex, after_chain_s))
            }
            Fault::KillChainMember {
                member,
                after_chain_s,
            } => after_chain = Some((Victim::ChainMember(member as usize), after_chain_s)),
        }
    }
    (kills, after_chain)
}

/// A trial in progress.
struct Trial<'a> {
    scenario: &'a Scenario,
    model: &'a Arc<ChainOfSight>,
    options: &'a TrialOptions,
    world: World,
    fleet: Fleet,
    radio: Radio,
    nodes: Vec<Node<ChainOfSight, u32>>,
    next_observation_s: Vec<f64>,
    /// Each robot's memory of the locations its laser ruled out.
    blocked: Vec<BlockedMemory>,
    messages: u64,
    allocation_chain_at: Option<u64>,
    watch: ChainWatch,
    recovery: Option<ChainWatch>,
    killed: Option<(usize, f64)>,
    /// A kill to schedule once the chain stands: whom, and how long after.
    pending_chain_kill: Option<(Victim, f64)>,
    kills: Vec<(Victim, f64)>,
    last_chain: Option<Vec<usize>>,
    last_positions: Vec<Point>,
    poses: PoseLog,
    events: Vec<RunEvent>,
    frames: Vec<Frame>,
    trajectories: Vec<Vec<Point>>,
    counts: Counts,
    stuck: StuckSpells,
}

impl<'a> Trial<'a> {
    fn new(
        scenario: &'a Scenario,
        model: &'a Arc<ChainOfSight>,
        options: &'a TrialOptions,
    ) -> Result<Self, TrialError> {
        let params = &scenario.file.mrbp;
        let world = World::new(scenario.map.clone(), params.world_config(), &scenario.poses)?;
        let nav_free = Arc::new(params.nav_free_space(&scenario.map));
        let mut fleet = Fleet::new(&world, nav_free, params.nav_config());
        let n = scenario.poses.len();
        let starts: Vec<Point> = scenario.poses.iter().map(|p| p.position()).collect();
        let baseline = options
            .method
            .baseline_targets(model, scenario.goal, &starts)?;
        for (i, target) in baseline.iter().flat_map(|b| &b.targets).enumerate() {
            fleet.set_target(i, *target, 0.0);
        }
        let radio = Radio::new(
            scenario.file.radio.clone(),
            n,
            derive_seed(scenario.file.seed, "radio", 0),
        )?;
        let t0 = Instant::ZERO;
        // A baseline runs no nodes: its robots drive to their assigned targets.
        let node_count = if baseline.is_some() { 0 } else { n };
        let nodes = (0..node_count)
            .map(|i| {
                let seed = derive_seed(scenario.file.seed, "node", i as u64);
                Node::new(
                    RobotId(i as u32),
                    params.node_config(seed),
                    model.clone(),
                    t0,
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        let (kills, pending_chain_kill) = kill_schedule(&scenario.faults);
        let mut trial = Self {
            scenario,
            model,
            options,
            fleet,
            radio,
            nodes,
            next_observation_s: vec![0.0; n],
            blocked: vec![BlockedMemory::new(BLOCKED_HOLD_S); n],
            messages: 0,
            allocation_chain_at: None,
            watch: ChainWatch::default(),
            recovery: None,
            killed: None,
            pending_chain_kill,
            kills,
            last_chain: None,
            last_positions: Vec::new(),
            poses: PoseLog::new(),
            events: Vec::new(),
            frames: Vec::new(),
            trajectories: (0..n).map(|i| vec![world.pose(i).position()]).collect(),
            counts: Counts::default(),
            stuck: StuckSpells::new(&params.nav_config()),
            world,
        };
        if let Some(plan) = baseline {
            // A baseline that had to plan with a smaller margin says so.
            if plan.margin_m < params.link_margin_m {
                let margin_m = plan.margin_m;
                trial.log(0.0, None, What::ReducedMargin { margin_m });
            }
            // Where it sent each robot, as MRBP's robots log their allocations.
            for (i, target) in plan.targets.iter().enumerate() {
                if let Some(p) = target {
                    trial.log(0.0, Some(i), What::Allocation { to: [p.x, p.y] });
                }
            }
        }
        Ok(trial)
    }

    fn step(&mut self) {
        let t = self.world.time();
        let now = Instant::from_micros(self.world.time_us());
        self.apply_kills(t);

        let positions = self.world.positions();
        while let Some(d) = self.radio.poll(now.as_micros()) {
            if self.world.alive(d.to) {
                self.nodes[d.to].handle_datagram(now, d.from as u32, &d.payload);
            }
        }
        for i in 0..self.nodes.len() {
            if !self.world.alive(i) {
                continue;
            }
            if t >= self.next_observation_s[i] {
                self.next_observation_s[i] = t + self.options.observe_period_s;
                let observation = self.observation(i);
                self.nodes[i].observe(now, observation);
            }
            if self.nodes[i].poll_timeout().is_some_and(|due| due <= now) {
                self.nodes[i].handle_timeout(now);
            }
            while let Some(transmit) = self.nodes[i].poll_transmit(now) {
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

        let fleet_step = self.fleet.step(&mut self.world);
        self.counts.collisions += fleet_step.world.collisions.len() as u64;
        self.counts.robot_contacts += fleet_step.world.robot_contacts() as u64;
        for (i, e) in fleet_step.events {
            let what = match e {
                NavEvent::Arrived => What::Arrived,
                NavEvent::Unreachable => What::Unreachable,
                NavEvent::Stuck(recovery) => {
                    self.stuck.stuck(i, t);
                    What::Stuck { recovery }
                }
                NavEvent::GaveWay => What::GaveWay,
            };
            self.log(t, Some(i), what);
        }
        self.sample(self.world.time());
    }

    /// Robot `i`'s observation: where it is, whether it sees the goal, and the locations its
    /// laser finds something standing on now (another robot, an obstacle not on the map).
    fn observation(&mut self, i: usize) -> mrbp_cos::CosObservation {
        let pose = self.world.pose(i);
        let t = self.world.time();
        let sees_goal = self.world.sees(i, self.scenario.goal);
        let memory = &mut self.blocked[i];
        // The navigator's latest scan (at most one laser period old); before the first one,
        // a fresh scan.
        match self.fleet.scan(i) {
            Some(scan) => observation(self.model, pose, sees_goal, scan, memory, t),
            None => observation(self.model, pose, sees_goal, &self.world.scan(i), memory, t),
        }
    }

    fn handle_node_events(&mut self, t: f64) {
        let mut changed = false;
        for i in 0..self.nodes.len() {
            while let Some(event) = self.nodes[i].poll_event() {
                match event {
                    Event::AllocationChanged { to, .. } => {
                        changed = true;
                        self.counts.allocation_changes += 1;
                        let target = self.model.lattice().point(LocationId(to as u32));
                        self.fleet.set_target(i, Some(target), t);
                        self.log(
                            t,
                            Some(i),
                            What::Allocation {
                                to: [target.x, target.y],
                            },
                        );
                    }
                    Event::NeighbourUp(j) => {
                        self.log(t, Some(i), What::NeighbourUp { neighbour: j.0 })
                    }
                    Event::NeighbourDown(j) => {
                        self.log(t, Some(i), What::NeighbourDown { neighbour: j.0 })
                    }
                    Event::DegenerateUpdate => self.counts.degenerate_updates += 1,
                    Event::RoleChanged { to, .. } => self.log(
                        t,
                        Some(i),
                        What::Role {
                            stage: to.stage(),
                            predecessor: to.predecessor().map(|p| p.0),
                        },
                    ),
                }
            }
        }
        if changed && self.allocation_chain_at.is_none() && self.allocations_form_chain() {
            self.allocation_chain_at = Some(self.messages);
        }
    }

    fn allocations_form_chain(&self) -> bool {
        let points: Vec<Point> = (0..self.nodes.len())
            .filter(|&i| self.world.alive(i))
            .filter_map(|i| self.nodes[i].allocation())
            .map(|s| self.model.lattice().point(LocationId(s as u32)))
            .collect();
        self.chain_of(&points).is_some()
    }

    fn chain_of(&self, points: &[Point]) -> Option<Vec<usize>> {
        let s = self.scenario;
        chain(
            self.model.map(),
            s.start,
            s.goal,
            points,
            s.file.mrbp.sight_range,
        )
    }

    /// The chain of the live robots' positions, as robot ids.
    fn position_chain(&mut self) -> Option<Vec<usize>> {
        let alive: Vec<usize> = (0..self.world.len())
            .filter(|&i| self.world.alive(i))
            .collect();
        let positions: Vec<Point> = alive
            .iter()
            .map(|&i| self.world.pose(i).position())
            .collect();
        // Robots stand still most of the time: the chain only changes when a robot moves.
        if positions == self.last_positions {
            return self.last_chain.clone();
        }
        let found = self
            .chain_of(&positions)
            .map(|c| c.into_iter().map(|k| alive[k]).collect());
        self.last_positions = positions;
        self.last_chain = found.clone();
        found
    }

    /// Chain checks, records and frames after a step, at the laser's rate.
    fn sample(&mut self, t: f64) {
        let dt = self.world.config().dt_s;
        let step = self.world.steps();
        let sample_every = (0.1 / dt).round().max(1.0) as u64;
        if step % sample_every != 0 {
            return;
        }
        let chain = self.position_chain();
        for i in 0..self.world.len() {
            let pose = self.world.pose(i);
            self.poses.push(t, i, pose);
            if self.world.alive(i) {
                self.trajectories[i].push(pose.position());
            }
        }
        let messages = self.messages;
        if let Some(f) = self.watch.sample(t, messages, chain.as_deref()).cloned() {
            self.log(
                f.at_s,
                None,
                What::ChainFormed {
                    chain: ids(&f.robots),
                },
            );
            if let Some((victim, after)) = self.pending_chain_kill {
                self.kills.push((victim, t + after));
            }
        }
        if let Some(recovery) = &mut self.recovery {
            if let Some(f) = recovery.sample(t, messages, chain.as_deref()).cloned() {
                self.log(
                    f.at_s,
                    None,
                    What::ChainRecovered {
                        chain: ids(&f.robots),
                    },
                );
            }
        }
        if let Some(period) = self.options.frame_period_s {
            let frame_every = (period / dt).round().max(1.0) as u64;
            if step % frame_every == 0 {
                self.frames.push(Frame {
                    t,
                    poses: (0..self.world.len())
                        .map(|i| (self.world.pose(i).position(), self.world.pose(i).theta))
                        .collect(),
                    alive: (0..self.world.len()).map(|i| self.world.alive(i)).collect(),
                    chain,
                });
            }
        }
    }

    /// Kills due at `t`.
    fn apply_kills(&mut self, t: f64) {
        let due: Vec<(Victim, f64)> = self
            .kills
            .iter()
            .copied()
            .filter(|&(_, at)| at <= t)
            .collect();
        self.kills.retain(|&(_, at)| at > t);
        for (victim, _) in due {
            let victim = match victim {
                Victim::CutVertex => self.cut_vertex(),
                Victim::ChainMember(k) => self.chain_member(k),
                Victim::Robot(robot) => Some(robot),
            };
            let Some(victim) = victim.filter(|&v| self.world.alive(v)) else {
                continue;
            };
            self.world.kill(victim);
            // The victim is a robot of this radio: the index is in range.
            let _ = self.radio.kill(victim);
            self.fleet.set_target(victim, None, t);
            self.log(t, Some(victim), What::Killed);
            if self.killed.is_none() {
                self.killed = Some((victim, t));
                self.recovery = Some(ChainWatch::default());
            }
        }
    }

    /// The robot whose loss breaks the standing chain ([`cut_vertex_victim`]), or, when no
    /// chain stands now, the first robot of the chain at formation.
    fn cut_vertex(&mut self) -> Option<usize> {
        let robots: Vec<(usize, Point)> = (0..self.world.len())
            .filter(|&i| self.world.alive(i))
            .map(|i| (i, self.world.pose(i).position()))
            .collect();
        let s = self.scenario;
        let chain = self.position_chain().unwrap_or_default();
        cut_vertex_victim(
            self.model.map(),
            s.start,
            s.goal,
            s.file.mrbp.sight_range,
            &robots,
            &chain,
        )
        .or_else(|| self.watch.formed().and_then(|f| f.robots.first().copied()))
    }

    /// The robot at place `k` (from the start side) of the standing chain, or of the chain
    /// at formation when none stands now; `None` when that chain is shorter.
    fn chain_member(&mut self, k: usize) -> Option<usize> {
        let chain = self
            .position_chain()
            .or_else(|| self.watch.formed().map(|f| f.robots.clone()))?;
        chain.get(k).copied()
    }

    fn log(&mut self, t: f64, robot: Option<usize>, what: What) {
        self.events.push(RunEvent {
            t,
            robot: robot.map(|r| r as u32),
            what,
        });
    }

    fn finish(mut self) -> TrialOutcome {
        let final_chain = self.position_chain();
        let chain_at_end = final_chain.is_some();
        let radio = self.radio.counters();
        self.counts.datagrams_delivered = radio.delivered;
        self.counts.longest_stuck_s = self.stuck.longest_s();
        self.counts.datagrams_dropped_by_radio = radio.dropped_loss
            + radio.dropped_range
            + radio.dropped_partition
            + radio.dropped_dead_sender
            + radio.dropped_dead_receiver;
        self.counts.datagrams_dropped_by_nodes = self
            .nodes
            .iter()
            .map(|n| n.counters().dropped_total())
            .sum();
        let measured = Measured {
            method: self.options.method.name(),
            watch: &self.watch,
            recovery: self.recovery.as_ref(),
            killed: self.killed,
            messages_until_allocation_chain: self.allocation_chain_at,
            messages_total: self.messages,
            chain_at_end,
            stuck: &self.stuck,
        };
        let report = RunReport::new(
            self.scenario,
            self.model,
            &self.world,
            measured,
            self.counts,
        );
        let belief = self.nodes.get(self.options.belief_robot).map(snapshot);
        TrialOutcome {
            report,
            poses: self.poses,
            events: self.events,
            frames: self.frames,
            trajectories: self.trajectories,
            final_chain,
            belief,
        }
    }
}

fn ids(robots: &[usize]) -> Vec<u32> {
    robots.iter().map(|&r| r as u32).collect()
}
