//! What the world measures of a run (docs/model.md, section 9), with the simulator's own tools:
//! [`ChainWatch`] for formation and recovery, [`PoseLog`] and [`RunEvent`] for the records.

use mrbp_cos::{chain, GridMap, Point};
use mrbp_sim::trial::{cut_vertex_victim, ChainWatch, PoseLog, RunEvent, What};
use mrbp_sim::world::World;
use mrbp_sim::Scenario;

use crate::progress::Tick;

/// The run's measurements so far.
#[derive(Debug, Clone)]
pub struct Metrics {
    map: GridMap,
    start: Point,
    goal: Point,
    sight_range: f64,
    /// Formation of the first chain.
    pub watch: ChainWatch,
    /// Re-formation after the first kill.
    pub recovery: Option<ChainWatch>,
    /// The first kill: robot and sim time.
    pub killed: Option<(usize, f64)>,
    /// Poses at 10 Hz sim.
    pub poses: PoseLog,
    /// Events, in the order they reached the world.
    pub events: Vec<RunEvent>,
    /// Every robot's path.
    pub trajectories: Vec<Vec<Point>>,
    /// Every robot's allocation as it last reported it.
    pub allocations: Vec<Option<Point>>,
    /// Advice messages sent until the allocations first formed a chain.
    pub allocation_chain_at: Option<u64>,
    /// The chain at the last sample.
    pub chain: Option<Vec<usize>>,
}

impl Metrics {
    /// Nothing measured yet, for `world`'s robots in `scenario`.
    pub fn new(scenario: &Scenario, world: &World) -> Self {
        Self {
            map: scenario.map.clone(),
            start: scenario.start,
            goal: scenario.goal,
            sight_range: scenario.file.mrbp.sight_range,
            watch: ChainWatch::default(),
            recovery: None,
            killed: None,
            poses: PoseLog::new(),
            events: Vec::new(),
            trajectories: (0..world.len())
                .map(|i| vec![world.pose(i).position()])
                .collect(),
            allocations: vec![None; world.len()],
            allocation_chain_at: None,
            chain: None,
        }
    }

    /// The chain of `points` (indices into it), if one stands.
    pub fn chain_of(&self, points: &[Point]) -> Option<Vec<usize>> {
        chain(&self.map, self.start, self.goal, points, self.sight_range)
    }

    /// Samples the world at sim time `t` with `messages` sent so far: poses, paths, chain,
    /// formation and recovery.
    pub fn sample(&mut self, t: f64, world: &World, messages: u64) {
        let alive: Vec<usize> = (0..world.len()).filter(|&i| world.alive(i)).collect();
        let positions: Vec<Point> = alive.iter().map(|&i| world.pose(i).position()).collect();
        self.chain = self
            .chain_of(&positions)
            .map(|c| c.into_iter().map(|k| alive[k]).collect());
        for i in 0..world.len() {
            self.poses.push(t, i, world.pose(i));
            if world.alive(i) {
                self.trajectories[i].push(world.pose(i).position());
            }
        }
        let chain = self.chain.clone();
        let chain = chain.as_deref();
        if let Some(f) = self.watch.sample(t, messages, chain).cloned() {
            self.log(
                f.at_s,
                None,
                What::ChainFormed {
                    chain: ids(&f.robots),
                },
            );
        }
        if let Some(recovery) = &mut self.recovery {
            if let Some(f) = recovery.sample(t, messages, chain).cloned() {
                self.log(
                    f.at_s,
                    None,
                    What::ChainRecovered {
                        chain: ids(&f.robots),
                    },
                );
            }
        }
    }

    /// Robot `i`'s allocation moved to `to` with `messages` sent so far.
    pub fn allocation(&mut self, t: f64, i: usize, to: Point, world: &World, messages: u64) {
        if let Some(slot) = self.allocations.get_mut(i) {
            *slot = Some(to);
        }
        self.log(t, Some(i), What::Allocation { to: [to.x, to.y] });
        if self.allocation_chain_at.is_some() {
            return;
        }
        let points: Vec<Point> = (0..world.len())
            .filter(|&k| world.alive(k))
            .filter_map(|k| self.allocations[k])
            .collect();
        if self.chain_of(&points).is_some() {
            self.allocation_chain_at = Some(messages);
        }
    }

    /// Robot `i` died at `t`.
    pub fn kill(&mut self, t: f64, i: usize) {
        self.log(t, Some(i), What::Killed);
        if self.killed.is_none() {
            self.killed = Some((i, t));
            self.recovery = Some(ChainWatch::default());
        }
    }

    /// Appends an event.
    pub fn log(&mut self, t: f64, robot: Option<usize>, what: What) {
        self.events.push(RunEvent {
            t,
            robot: robot.map(|r| r as u32),
            what,
        });
    }

    /// The state now, for the progress line.
    pub fn tick(&self, t: f64, world: &World, messages: u64) -> Tick {
        let robots: Vec<(usize, Point)> = (0..world.len())
            .filter(|&i| world.alive(i))
            .map(|i| (i, world.pose(i).position()))
            .collect();
        let cut = self.chain.as_ref().and_then(|c| {
            cut_vertex_victim(
                &self.map,
                self.start,
                self.goal,
                self.sight_range,
                &robots,
                c,
            )
        });
        Tick {
            t,
            chain: self.chain.as_deref().map(ids),
            cut: cut.map(|c| c as u32),
            formed: self.watch.formed().is_some(),
            recovered: self.recovery.as_ref().is_some_and(|r| r.formed().is_some()),
            messages,
        }
    }
}

fn ids(robots: &[usize]) -> Vec<u32> {
    robots.iter().map(|&r| r as u32).collect()
}
