//! A team's navigators driving a [`World`]: scans at the laser's rate (staggered across
//! robots), one command per robot per step, and routes shared between robots with the same
//! target and kept for the next robot sent there ([`RouteCache`]).

use super::{NavConfig, NavEvent, Navigator, RouteCache};
use crate::world::{LaserScan, StepReport, VelocityCommand, World};
use mrbp_cos::{FreeSpace, Point};
use std::sync::Arc;

/// What one fleet step did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FleetStep {
    /// The world's report.
    pub world: StepReport,
    /// Navigation events, in robot order.
    pub events: Vec<(usize, NavEvent)>,
}

/// Every robot's navigator, its latest scan and the shared routes.
#[derive(Debug, Clone)]
pub struct Fleet {
    free: Arc<FreeSpace>,
    navigators: Vec<Navigator>,
    scans: Vec<Option<LaserScan>>,
    /// Routes by target, shared by every robot going there and kept after they arrive.
    routes: RouteCache,
    scan_period: u64,
}

impl Fleet {
    /// Navigators for every robot of `world`, over `free` (inflated for the robots' radius
    /// plus a margin), none with a target yet.
    pub fn new(world: &World, free: Arc<FreeSpace>, cfg: NavConfig) -> Self {
        let wc = world.config();
        let scan_period = (1.0 / (wc.laser.rate_hz * wc.dt_s)).round().max(1.0) as u64;
        Self {
            routes: RouteCache::new(cfg.route_cache_bytes),
            navigators: (0..world.len())
                .map(|_| Navigator::new(free.clone(), wc, cfg.clone()))
                .collect(),
            scans: vec![None; world.len()],
            free,
            scan_period,
        }
    }

    /// Robot `i`'s navigator. Panics if `i` is not a robot.
    pub fn navigator(&self, i: usize) -> &Navigator {
        &self.navigators[i]
    }

    /// Robot `i`'s latest laser scan (taken at the laser's rate), if it has one yet.
    /// Panics if `i` is not a robot.
    pub fn scan(&self, i: usize) -> Option<&LaserScan> {
        self.scans[i].as_ref()
    }

    /// The routes planned and kept so far.
    pub fn routes(&self) -> &RouteCache {
        &self.routes
    }

    /// Send robot `i` to `target` (or stop it). Plans only for a target not in the route
    /// cache; a target off the map stops the robot. Panics if `i` is not a robot.
    pub fn set_target(&mut self, i: usize, target: Option<Point>, now_s: f64) {
        let route = target.and_then(|t| self.routes.route(&self.free, t));
        self.navigators[i].set_route(route, now_s);
    }

    /// Scan where due, command every live robot, and step the world once.
    pub fn step(&mut self, world: &mut World) -> FleetStep {
        let now = world.time();
        let step = world.steps();
        let mut commands = vec![VelocityCommand::STOP; world.len()];
        let mut events = Vec::new();
        let positions = world.positions();
        let mut others = Vec::with_capacity(positions.len());
        for (i, nav) in self.navigators.iter_mut().enumerate() {
            if !world.alive(i) {
                continue;
            }
            let due = (step + i as u64) % self.scan_period == 0;
            if due || self.scans[i].is_none() {
                self.scans[i] = Some(world.scan(i));
            }
            // Safe: the scan was filled just above when it was missing.
            let scan = self.scans[i].as_ref().expect("scan present");
            others.clear();
            others.extend(
                positions
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, &p)| p),
            );
            let (cmd, event) = nav.command_with_robots(now, world.pose(i), scan, &others);
            commands[i] = cmd;
            if let Some(e) = event {
                events.push((i, e));
            }
        }
        FleetStep {
            world: world.step(&commands),
            events,
        }
    }
}
