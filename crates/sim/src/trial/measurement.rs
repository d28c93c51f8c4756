//! What a run measures (docs/model.md, section 9), one code for the simulator's trial runner
//! and the network world server: the chain of the live robots' positions sampled at the
//! laser's rate, its formation and its recovery after a kill, the kill schedule and the rule
//! that picks each victim, the first chain of the allocations, contacts and stuck spells, and
//! the records (poses, events, frames, paths) a run folder holds.
//!
//! The driver steps its world and tells the measurement what happened; nothing here moves a
//! robot or sends a message. Kills are the one thing the measurement decides: the driver asks
//! [`Measurement::kills_due`] before each step and carries them out.

use std::sync::Arc;

use mrbp_cos::{chain, ChainOfSight, Point};
use mrbp_sites::{every_site_staffed, staff, Site};

use super::{
    cut_vertex_victim, ChainAt, ChainChange, ChainWatch, Counts, EventKind, Frame, IdleTeam,
    KillSchedule, PoseLog, RunEvent, RunMeasures, RunReport, StuckSpells, Victim,
};
use crate::world::{StepReport, World};
use crate::Scenario;

/// Sim seconds between two samples of the chain and the poses (the laser's period).
pub const SAMPLE_PERIOD_S: f64 = 0.1;

/// A run's measurements so far.
#[derive(Debug, Clone)]
pub struct Measurement {
    model: Arc<ChainOfSight>,
    start: Point,
    goals: Vec<Point>,
    /// Task sites: when given, the structure that must stand is every site staffed, not a
    /// chain.
    sites: Vec<Site>,
    sight_range_m: f64,
    sample_every: u64,
    frame_every: Option<u64>,
    watch: ChainWatch,
    recovery: Option<ChainWatch>,
    killed: Option<(usize, f64)>,
    kills: KillSchedule,
    allocations: Vec<Option<Point>>,
    allocations_changed: bool,
    allocation_chain_at: Option<u64>,
    /// The positions of the last chain check and its answer: robots stand still most of the
    /// time, and the chain only changes when one moves.
    checked_positions: Vec<Point>,
    chain: Option<Vec<usize>>,
    collisions: u64,
    robot_contacts: u64,
    stuck: StuckSpells,
    idle: IdleTeam,
    poses: PoseLog,
    events: Vec<RunEvent>,
    frames: Vec<Frame>,
    chain_changes: Vec<ChainChange>,
    trajectories: Vec<Vec<Point>>,
    formed_chain: Option<ChainAt>,
    /// When each goal was first seen by a live robot, seconds.
    goals_sighted_at: Vec<Option<f64>>,
}

/// What a finished run leaves for its folder besides the summary.
#[derive(Debug, Clone)]
pub struct Records {
    /// Poses at the sample rate (`poses.csv`).
    pub poses: PoseLog,
    /// Events in time order (`events.jsonl`).
    pub events: Vec<RunEvent>,
    /// Animation frames.
    pub frames: Vec<Frame>,
    /// Every change of the chain of the positions, at the sample rate (`chain.csv`).
    pub chain_changes: Vec<ChainChange>,
    /// Every robot's path, for the picture of the run.
    pub trajectories: Vec<Vec<Point>>,
    /// The chain of the live robots' positions at the end (robot ids, start to goal).
    pub final_chain: Option<Vec<usize>>,
    /// The chain when it first stood for the hold time, with the positions then (as seen
    /// at the end of the hold).
    pub formed_chain: Option<ChainAt>,
    /// The simulated time the run ended, seconds.
    pub end_s: f64,
}

impl Measurement {
    /// Nothing measured yet of `scenario` played in `world`, whose kills are the scenario's
    /// faults; a frame every `frame_period_s` (none when `None`).
    pub fn new(
        scenario: &Scenario,
        model: Arc<ChainOfSight>,
        world: &World,
        frame_period_s: Option<f64>,
    ) -> Self {
        let dt = world.config().dt_s;
        let every = |period: f64| (period / dt).round().max(1.0) as u64;
        let n = world.len();
        let mut measurement = Self {
            model,
            start: scenario.start,
            goals: scenario.goals.clone(),
            sites: scenario.sites.clone(),
            sight_range_m: scenario.mrbp.sight_range,
            sample_every: every(SAMPLE_PERIOD_S),
            frame_every: frame_period_s.map(every),
            watch: ChainWatch::default(),
            recovery: None,
            killed: None,
            kills: KillSchedule::new(&scenario.faults),
            allocations: vec![None; n],
            allocations_changed: false,
            allocation_chain_at: None,
            checked_positions: Vec::new(),
            chain: None,
            collisions: 0,
            robot_contacts: 0,
            stuck: StuckSpells::new(&scenario.mrbp.nav_config()),
            idle: IdleTeam::default(),
            poses: PoseLog::new(),
            events: Vec::new(),
            frames: Vec::new(),
            chain_changes: Vec::new(),
            trajectories: (0..n).map(|i| vec![world.pose(i).position()]).collect(),
            formed_chain: None,
            goals_sighted_at: vec![None; scenario.goals.len()],
        };
        // A goal in sight of a robot as placed is seen at time 0.
        measurement.sight_goals(world, world.time());
        measurement
    }

    /// Records an event; a `Stuck` one also starts or extends the robot's stuck spell.
    pub fn log(&mut self, t: f64, robot: Option<usize>, what: EventKind) {
        if let (EventKind::Stuck { .. }, Some(i)) = (&what, robot) {
            self.stuck.stuck(i, t);
        }
        self.events.push(RunEvent {
            t,
            robot: robot.map(|r| r as u32),
            what,
        });
    }

    /// Robot `robot`'s allocation moved to `to` at `t`.
    pub fn allocation(&mut self, t: f64, robot: usize, to: Point) {
        if let Some(slot) = self.allocations.get_mut(robot) {
            *slot = Some(to);
            self.allocations_changed = true;
        }
        self.log(t, Some(robot), EventKind::Allocation { to: [to.x, to.y] });
    }

    /// Robot `robot` let go of its allocation at `t`: it stays where it is.
    pub fn released(&mut self, t: f64, robot: usize) {
        if let Some(slot) = self.allocations.get_mut(robot) {
            *slot = None;
            self.allocations_changed = true;
        }
        self.log(t, Some(robot), EventKind::Released);
    }

    /// The kills due now, each victim chosen by its rule, alive, once each. The driver kills
    /// them and reports each with [`killed`](Self::killed).
    pub fn kills_due(&mut self, world: &World) -> Vec<usize> {
        let mut victims = Vec::new();
        for victim in self.kills.take_due(world.time()) {
            if let Some(v) = self.choose(world, victim) {
                if !victims.contains(&v) {
                    victims.push(v);
                }
            }
        }
        victims
    }

    /// The live robot `victim` names now, by the rule every fault uses (a kill, or a process
    /// fault of a networked run); `None` when it names nobody alive.
    pub fn choose(&mut self, world: &World, victim: Victim) -> Option<usize> {
        let chosen = match victim {
            Victim::Robot(robot) => Some(robot),
            Victim::CutVertex => self.cut_vertex(world),
            Victim::ChainMember(k) => self.chain_member(world, k),
        };
        chosen.filter(|&v| v < world.len() && world.alive(v))
    }

    /// Robot `robot` died at `t` (a fault, or silence in a network run). The first death
    /// starts the watch for recovery.
    pub fn killed(&mut self, t: f64, robot: usize) {
        self.log(t, Some(robot), EventKind::Killed);
        if self.killed.is_none() {
            self.killed = Some((robot, t));
            self.recovery = Some(ChainWatch::default());
        }
    }

    /// After a world step with `messages` advice messages sent so far: contacts, the first
    /// chain of the allocations, and at the sample rate the chain of the positions, formation,
    /// recovery and the records.
    pub fn after_step(&mut self, world: &World, report: &StepReport, messages: u64) {
        self.collisions += report.collisions.len() as u64;
        self.robot_contacts += report.robot_contacts() as u64;
        if self.allocations_changed && self.allocation_chain_at.is_none() {
            self.allocations_changed = false;
            let points: Vec<Point> = (0..world.len())
                .filter(|&i| world.alive(i))
                .filter_map(|i| self.allocations[i])
                .collect();
            if self.chain_of(&points).is_some() {
                self.allocation_chain_at = Some(messages);
            }
        }
        let step = world.steps();
        if step % self.sample_every == 0 {
            self.sample(world, messages);
        }
    }

    fn sample(&mut self, world: &World, messages: u64) {
        let t = world.time();
        self.sight_goals(world, t);
        let chain = self.position_chain(world);
        let last = self.chain_changes.last().and_then(|c| c.robots.as_ref());
        if last != chain.as_ref() {
            self.chain_changes.push(ChainChange {
                t,
                robots: chain.clone(),
            });
        }
        let live: Vec<Point> = (0..world.len())
            .filter(|&i| world.alive(i))
            .map(|i| world.pose(i).position())
            .collect();
        self.idle.sample(t, &live, chain.is_some());
        for i in 0..world.len() {
            let pose = world.pose(i);
            self.poses.push(t, i, pose);
            if world.alive(i) {
                self.trajectories[i].push(pose.position());
            }
        }
        if let Some(f) = self.watch.sample(t, messages, chain.as_deref()).cloned() {
            let chain = ids(&f.robots);
            self.log(f.at_s, None, EventKind::ChainFormed { chain });
            self.formed_chain = Some(ChainAt {
                t_s: f.at_s,
                positions: (0..world.len()).map(|i| world.pose(i).position()).collect(),
                robots: f.robots,
            });
            self.kills.chain_formed(t);
        }
        if let Some(recovery) = &mut self.recovery {
            if let Some(f) = recovery.sample(t, messages, chain.as_deref()).cloned() {
                let chain = ids(&f.robots);
                self.log(f.at_s, None, EventKind::ChainRecovered { chain });
            }
        }
        if self
            .frame_every
            .is_some_and(|every| world.steps() % every == 0)
        {
            self.frames.push(Frame {
                t,
                poses: (0..world.len())
                    .map(|i| (world.pose(i).position(), world.pose(i).theta))
                    .collect(),
                alive: (0..world.len()).map(|i| world.alive(i)).collect(),
                chain,
            });
        }
    }

    /// Goals not seen yet: whether a live robot sees one now (logged once per goal).
    fn sight_goals(&mut self, world: &World, t: f64) {
        if self.goals_sighted_at.iter().all(Option::is_some) {
            return;
        }
        for i in (0..world.len()).filter(|&i| world.alive(i)) {
            for k in 0..self.goals.len() {
                if self.goals_sighted_at[k].is_none() && world.sees(i, self.goals[k]) {
                    self.goals_sighted_at[k] = Some(t);
                    let what = EventKind::GoalSighted { goal: k as u32 };
                    self.log(t, Some(i), what);
                }
            }
        }
    }

    /// The animation frames so far.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The events so far, in time order.
    pub fn events(&self) -> &[RunEvent] {
        &self.events
    }

    /// The chain at the last sample (robot ids, start to goal).
    pub fn chain(&self) -> Option<&[usize]> {
        self.chain.as_deref()
    }

    /// Whether a chain has stood for the hold time.
    pub fn formed(&self) -> bool {
        self.watch.formed().is_some()
    }

    /// Whether a chain has stood for the hold time again after the first kill.
    pub fn recovered(&self) -> bool {
        self.recovery.as_ref().is_some_and(|r| r.formed().is_some())
    }

    /// The summary of the run as `world` ends it, with `messages_total` advice messages sent
    /// and the `counts` the driver alone knows (radio, nodes), and the records.
    pub fn finish(
        mut self,
        scenario: &Scenario,
        world: &World,
        method: &str,
        messages_total: u64,
        mut counts: Counts,
    ) -> (RunReport, Records) {
        let final_chain = self.position_chain(world);
        counts.collisions = self.collisions;
        counts.robot_contacts = self.robot_contacts;
        counts.longest_stuck_s = self.stuck.longest_s();
        counts.idle_team_s = self.idle.longest_s();
        let measured = RunMeasures {
            method,
            watch: &self.watch,
            recovery: self.recovery.as_ref(),
            killed: self.killed,
            messages_until_allocation_chain: self.allocation_chain_at,
            messages_total,
            chain_at_end: final_chain.is_some(),
            stuck: &self.stuck,
            goals_sighted_at: &self.goals_sighted_at,
        };
        let report = RunReport::new(scenario, &self.model, world, measured, counts);
        // Formation is logged when it is known, a hold time after it began, and a robot's
        // clock may lag the world's: the file is in time order (a stable sort keeps the
        // order of events at the same time).
        self.events.sort_by(|a, b| a.t.total_cmp(&b.t));
        let records = Records {
            poses: self.poses,
            events: self.events,
            frames: self.frames,
            chain_changes: self.chain_changes,
            trajectories: self.trajectories,
            final_chain,
            formed_chain: self.formed_chain,
            end_s: world.time(),
        };
        (report, records)
    }

    /// The robots (indices into `points`) of the structure the task asks for, if it stands:
    /// the chain (or tree) of sight, or, for task sites, every site's staff, site by site.
    fn chain_of(&self, points: &[Point]) -> Option<Vec<usize>> {
        if !self.sites.is_empty() {
            return every_site_staffed(&self.sites, points)
                .then(|| staff(&self.sites, points).concat());
        }
        chain(
            self.model.map(),
            self.start,
            &self.goals,
            points,
            self.sight_range_m,
        )
    }

    /// The chain of the live robots' positions now, as robot ids.
    fn position_chain(&mut self, world: &World) -> Option<Vec<usize>> {
        let alive: Vec<usize> = (0..world.len()).filter(|&i| world.alive(i)).collect();
        let positions: Vec<Point> = alive.iter().map(|&i| world.pose(i).position()).collect();
        if positions != self.checked_positions {
            self.chain = self
                .chain_of(&positions)
                .map(|c| c.into_iter().map(|k| alive[k]).collect());
            self.checked_positions = positions;
        }
        self.chain.clone()
    }

    /// The robot whose loss breaks the standing chain ([`cut_vertex_victim`]), or, when no
    /// chain stands now, the first robot of the chain at formation.
    fn cut_vertex(&mut self, world: &World) -> Option<usize> {
        if !self.sites.is_empty() {
            // Every robot a site needs is a cut vertex of its staffing.
            return self.chain_member(world, 0);
        }
        let robots: Vec<(usize, Point)> = (0..world.len())
            .filter(|&i| world.alive(i))
            .map(|i| (i, world.pose(i).position()))
            .collect();
        let chain = self.position_chain(world).unwrap_or_default();
        cut_vertex_victim(
            self.model.map(),
            self.start,
            &self.goals,
            self.sight_range_m,
            &robots,
            &chain,
        )
        .or_else(|| self.watch.formed().and_then(|f| f.robots.first().copied()))
    }

    /// The robot at place `k` (from the start side) of the standing chain, or of the chain
    /// at formation when none stands now; `None` when that chain is shorter.
    fn chain_member(&mut self, world: &World, k: usize) -> Option<usize> {
        let chain = self
            .position_chain(world)
            .or_else(|| self.watch.formed().map(|f| f.robots.clone()))?;
        chain.get(k).copied()
    }
}

fn ids(robots: &[usize]) -> Vec<u32> {
    robots.iter().map(|&r| r as u32).collect()
}
