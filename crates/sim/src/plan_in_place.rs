//! `mrbp plan`: MRBP on the robots' initial positions, without motion.
//!
//! The robots' own [`Node`]s run on a simulated clock: every message period each sends its
//! advice and belief to one random neighbour within radio range, and datagrams arrive at once
//! and intact. This is the idealised half of the paper's experiment: it measures how many
//! advice messages the allocations (each robot's argmax) need to first form a chain of sight
//! (docs/model.md, section 9), and whether they keep forming one.

use std::sync::Arc;

use mrbp_bp::AllocationModel;
use mrbp_cos::{chain, minimal_chain, ChainOfSight, GoalsInView, LocationId, Point};
use mrbp_node::{ConfigError, Destination, Event, Instant, Node, RobotId};
use serde::Serialize;

use crate::seed::derive_seed;
use crate::Scenario;

/// How long a plan runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlanOptions {
    /// Message periods to run: in each, every robot sends one advice message.
    pub rounds: u32,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self { rounds: 60 }
    }
}

/// The result of a plan, as `plan.json` has it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanReport {
    /// Number of locations `|L|`.
    pub locations: usize,
    /// Message periods run.
    pub rounds: u32,
    /// Advice messages delivered.
    pub messages: u64,
    /// Each robot's position and final allocation, in id order.
    pub allocations: Vec<PlannedRobot>,
    /// Whether the final allocations form a chain of sight.
    pub chain_valid: bool,
    /// The robots of the final allocations' chain, from start to goal (empty without one).
    pub chain: Vec<u32>,
    /// When the allocations first formed a chain, if they did.
    pub first_chain: Option<FirstChain>,
    /// Share of the messages after the first chain during which the allocations formed one.
    pub held_fraction: f64,
    /// Fewest robots on lattice locations that make a chain (`None`: no chain can reach).
    pub minimal_chain_robots: Option<usize>,
    /// Beliefs or messages that came out zero everywhere and fell back to uniform.
    pub degenerate_updates: u64,
}

/// One robot of a plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlannedRobot {
    /// The robot's id.
    pub robot: u32,
    /// Where it stands, `[x, y]` metres.
    pub position: [f64; 2],
    /// The location it allocated itself to, `[x, y]` metres.
    pub allocated: [f64; 2],
}

/// The moment the allocations first formed a chain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FirstChain {
    /// Advice messages delivered until then.
    pub messages: u64,
    /// Every robot's allocation then, in id order, `[x, y]` metres.
    pub allocated: Vec<[f64; 2]>,
}

/// What one robot believed at the end: the parts of the paper's Fig. 4.
#[derive(Debug, Clone, PartialEq)]
pub struct BeliefSnapshot {
    /// The robot.
    pub robot: u32,
    /// Its local evidence `phi` over the locations (unnormalised).
    pub local_evidence: Vec<f32>,
    /// The last advice message from each neighbour, by neighbour id.
    pub incoming: Vec<(u32, Vec<f32>)>,
    /// Its belief.
    pub belief: Vec<f32>,
}

/// A finished plan: the report and every robot's final belief.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The summary.
    pub report: PlanReport,
    /// The robots' beliefs, in id order.
    pub beliefs: Vec<BeliefSnapshot>,
}

/// Runs MRBP on the scenario's initial poses with its seed.
pub fn plan(
    scenario: &Scenario,
    model: &Arc<ChainOfSight>,
    options: PlanOptions,
) -> Result<Plan, ConfigError> {
    let mut planner = Planner::new(scenario, model)?;
    let t0 = Instant::ZERO;
    let end = t0 + scenario.mrbp.node_config(0).message_period * options.rounds;
    let mut now = t0;
    while now <= end {
        for i in 0..planner.nodes.len() {
            planner.nodes[i].handle_timeout(now);
            planner.transmit(i, now);
        }
        for node in &mut planner.nodes {
            while let Some(event) = node.poll_event() {
                planner.degenerate_updates += matches!(event, Event::DegenerateUpdate) as u64;
            }
        }
        match planner.nodes.iter().filter_map(|n| n.poll_timeout()).min() {
            Some(next) if next > now => now = next,
            _ => break,
        }
    }
    Ok(planner.finish(options))
}

/// A plan in progress: the nodes at the robots' positions, and what their allocations did.
struct Planner<'a> {
    scenario: &'a Scenario,
    model: &'a Arc<ChainOfSight>,
    positions: Vec<Point>,
    nodes: Vec<Node<ChainOfSight, u32>>,
    /// Advice messages delivered.
    messages: u64,
    first_chain: Option<FirstChain>,
    /// Advice messages after the first chain, and of those, the ones after which the
    /// allocations formed a chain.
    later: u64,
    later_held: u64,
    degenerate_updates: u64,
}

impl<'a> Planner<'a> {
    /// Every robot's node, having observed its position once.
    fn new(scenario: &'a Scenario, model: &'a Arc<ChainOfSight>) -> Result<Self, ConfigError> {
        let params = &scenario.mrbp;
        let positions: Vec<Point> = scenario.poses.iter().map(|p| p.position()).collect();
        let t0 = Instant::ZERO;
        let nodes = positions
            .iter()
            .enumerate()
            .map(|(i, &p)| {
                let seed = derive_seed(scenario.seed, "node", i as u64);
                let id = RobotId(i as u32);
                let mut node = Node::new(id, params.node_config(seed), model.clone(), t0)?;
                let goals: GoalsInView = (0..scenario.goals.len() as u32)
                    .filter(|&k| model.sees(p, scenario.goals[k as usize]))
                    .collect();
                node.observe(t0, model.observe(p, goals, Vec::new()));
                Ok(node)
            })
            .collect::<Result<Vec<_>, ConfigError>>()?;
        Ok(Self {
            scenario,
            model,
            positions,
            nodes,
            messages: 0,
            first_chain: None,
            later: 0,
            later_held: 0,
            degenerate_updates: 0,
        })
    }

    fn in_range(&self, a: usize, b: usize) -> bool {
        self.scenario
            .radio
            .range_m
            .is_none_or(|r| self.positions[a].distance(self.positions[b]) <= r)
    }

    /// Robot `i`'s datagrams, delivered at once and intact to the robots in range; after
    /// each advice message, whether the allocations form a chain.
    fn transmit(&mut self, i: usize, now: Instant) {
        while let Some(t) = self.nodes[i].poll_transmit(now) {
            match t.destination {
                Destination::Broadcast => {
                    for j in 0..self.nodes.len() {
                        if j != i && self.in_range(i, j) {
                            self.nodes[j].handle_datagram(now, i as u32, &t.payload);
                        }
                    }
                }
                Destination::Unicast(j) => {
                    let j = j as usize;
                    if j >= self.nodes.len() || !self.in_range(i, j) {
                        continue;
                    }
                    self.nodes[j].handle_datagram(now, i as u32, &t.payload);
                    self.messages += 1;
                    self.after_advice();
                }
            }
        }
    }

    fn after_advice(&mut self) {
        let points = self.allocated_points();
        let standing = self.chain_of(&points).is_some();
        match &self.first_chain {
            None if standing => {
                self.first_chain = Some(FirstChain {
                    messages: self.messages,
                    allocated: points.iter().map(|p| [p.x, p.y]).collect(),
                })
            }
            None => {}
            Some(_) => {
                self.later += 1;
                self.later_held += standing as u64;
            }
        }
    }

    /// Every robot's allocation as a point. Every node observed at the start, so every node
    /// has an allocation; one without would stand where it is.
    fn allocated_points(&self) -> Vec<Point> {
        self.nodes
            .iter()
            .zip(&self.positions)
            .map(|(n, &p)| {
                n.allocation()
                    .map_or(p, |a| self.model.lattice().point(LocationId(a as u32)))
            })
            .collect()
    }

    fn chain_of(&self, points: &[Point]) -> Option<Vec<usize>> {
        let s = self.scenario;
        chain(
            self.model.map(),
            s.start,
            &s.goals,
            points,
            s.mrbp.sight_range,
        )
    }

    fn finish(self, options: PlanOptions) -> Plan {
        let points = self.allocated_points();
        let final_chain = self.chain_of(&points);
        let report = PlanReport {
            locations: self.model.states(),
            rounds: options.rounds,
            messages: self.messages,
            allocations: self
                .positions
                .iter()
                .zip(&points)
                .enumerate()
                .map(|(i, (p, a))| PlannedRobot {
                    robot: i as u32,
                    position: [p.x, p.y],
                    allocated: [a.x, a.y],
                })
                .collect(),
            chain_valid: final_chain.is_some(),
            chain: final_chain
                .unwrap_or_default()
                .into_iter()
                .map(|r| r as u32)
                .collect(),
            held_fraction: if self.later == 0 {
                self.first_chain.is_some() as u8 as f64
            } else {
                self.later_held as f64 / self.later as f64
            },
            first_chain: self.first_chain,
            minimal_chain_robots: minimal_chain(self.model, &self.scenario.goals).map(|c| c.len()),
            degenerate_updates: self.degenerate_updates,
        };
        let beliefs = self.nodes.iter().map(snapshot).collect();
        Plan { report, beliefs }
    }
}

/// What a node believes now, for the paper's Fig. 4.
pub(crate) fn snapshot<P: Copy + Eq + Ord>(node: &Node<ChainOfSight, P>) -> BeliefSnapshot {
    BeliefSnapshot {
        robot: node.id().0,
        local_evidence: node
            .local_evidence()
            .map(<[f32]>::to_vec)
            .unwrap_or_default(),
        incoming: node
            .neighbours()
            .into_iter()
            .filter_map(|j| Some((j.0, node.incoming_advice(j)?.as_slice().to_vec())))
            .collect(),
        belief: node.belief().as_slice().to_vec(),
    }
}
