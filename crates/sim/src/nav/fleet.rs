//! A team's navigators driving a [`World`]: scans at the laser's rate (staggered across
//! robots), one command per robot per step, and routes shared between robots with the same
//! target and kept for the next robot sent there ([`RouteCache`]).

use super::{
    robots_seen_reusing, NavConfig, NavEvent, NavSpace, Navigator, Route, RouteCache, SeenCache,
};
use crate::world::{LaserScan, Pose, StepReport, SweepCache, VelocityCommand, World};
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
    space: NavSpace,
    navigators: Vec<Navigator>,
    scans: Vec<Option<LaserScan>>,
    /// What each scan was taken from: the robot's pose and every robot's position, as bits.
    /// A scan is a pure function of them (and the map), so while they stand still the last
    /// scan is the next one, bit for bit, and is not cast again.
    scanned_from: Vec<Vec<u64>>,
    /// What each robot's last sweep read of the map, reused while it stands still.
    sweeps: Vec<SweepCache>,
    /// What each robot made of its last scan's beams, reused while it stands still.
    seen_beams: Vec<SeenCache>,
    /// The other robots each robot's latest scan shows ([`robots_seen`]), map frame.
    seen: Vec<Vec<Point>>,
    /// Routes by target, shared by every robot going there and kept after they arrive.
    routes: RouteCache,
    scan_period: u64,
    /// Every robot's position at the last step, where its routes are planned from.
    positions: Vec<Point>,
}

impl Fleet {
    /// Navigators for every robot of `world`, over `free` (inflated for the robots' radius
    /// plus a margin) with the wall cost `cfg` asks for, none with a target yet.
    pub fn new(world: &World, free: Arc<FreeSpace>, cfg: NavConfig) -> Self {
        let wc = world.config();
        let space = NavSpace::new(free, cfg.wall_cost);
        let scan_period = (1.0 / (wc.laser.rate_hz * wc.dt_s)).round().max(1.0) as u64;
        Self {
            routes: RouteCache::new(cfg.route_cache_bytes),
            navigators: (0..world.len())
                .map(|_| Navigator::new(space.clone(), wc, cfg.clone()))
                .collect(),
            scans: vec![None; world.len()],
            scanned_from: vec![Vec::new(); world.len()],
            sweeps: vec![SweepCache::default(); world.len()],
            seen_beams: vec![SeenCache::default(); world.len()],
            seen: vec![Vec::new(); world.len()],
            space,
            scan_period,
            positions: world.positions(),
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
        let from = self.positions[i];
        let route = target.and_then(|t| self.routes.route_from(&self.space, t, from));
        self.navigators[i].set_route(route, now_s);
    }

    /// Scan where due, command every live robot, and step the world once.
    pub fn step(&mut self, world: &mut World) -> FleetStep {
        let now = world.time();
        let step = world.steps();
        let mut commands = vec![VelocityCommand::STOP; world.len()];
        let mut events = Vec::new();
        let positions = world.positions();
        let radius = world.config().radius_m;
        for (i, nav) in self.navigators.iter_mut().enumerate() {
            if !world.alive(i) {
                continue;
            }
            // A robot pushed beyond its route's searched region plans again from where it is.
            let stale = nav
                .route()
                .filter(|r| !r.covers(self.space.free(), positions[i]))
                .map(Route::target);
            if let Some(target) = stale {
                let replanned = self.routes.route_from(&self.space, target, positions[i]);
                nav.set_route(replanned, now);
            }
            let due = (step + i as u64) % self.scan_period == 0;
            if due || self.scans[i].is_none() {
                let inputs = scan_inputs(world.pose(i), &positions);
                if self.scans[i].is_none() || self.scanned_from[i] != inputs {
                    let scan = world.scan_reusing(i, &mut self.sweeps[i]);
                    let (map, pose) = (world.map(), world.pose(i));
                    let beams = &mut self.seen_beams[i];
                    self.seen[i] = robots_seen_reusing(map, pose, &scan, radius, beams);
                    self.scans[i] = Some(scan);
                    self.scanned_from[i] = inputs;
                }
            }
            // Safe: the scan was filled just above when it was missing.
            let scan = self.scans[i].as_ref().expect("scan present");
            let seen = &self.seen[i];
            let (cmd, event) = nav.command_with_robots(now, world.pose(i), scan, seen);
            commands[i] = cmd;
            if let Some(e) = event {
                events.push((i, e));
            }
        }
        let stuck: Vec<usize> = events
            .iter()
            .filter(|(_, e)| matches!(e, NavEvent::Stuck(_)))
            .map(|&(i, _)| i)
            .collect();
        for i in stuck {
            self.ask_to_give_way(world, i, &mut events);
        }
        let world_step = world.step(&commands);
        self.positions = world.positions();
        FleetStep {
            world: world_step,
            events,
        }
    }

    /// Robot `i` is stuck: it tells the robots near it its route, as a real one would over
    /// its radio, and a parked robot standing on its way gives way
    /// ([`Navigator::give_way`]), as does a stalled one of higher index (the lower index has
    /// the right of way). `i` keeps the detour it planned, if it found one.
    fn ask_to_give_way(&mut self, world: &World, i: usize, events: &mut Vec<(usize, NavEvent)>) {
        let from = world.pose(i).position();
        let Some(route) = self.navigators[i].route().cloned() else {
            return;
        };
        for j in (0..world.len()).filter(|&j| j != i && world.alive(j)) {
            let pose = world.pose(j);
            if pose.position().distance(from) <= GIVE_WAY_ASK_M
                && self.navigators[j].give_way(world.time(), pose, from, &route, j > i)
            {
                events.push((j, NavEvent::GaveWay));
            }
        }
    }
}

/// How far a stuck robot's request to give way reaches, metres.
const GIVE_WAY_ASK_M: f64 = 4.0;

/// The bits a scan depends on besides the map: the robot's pose and every robot's position.
fn scan_inputs(pose: Pose, positions: &[Point]) -> Vec<u64> {
    let mut bits = pose.bits().to_vec();
    bits.extend(
        positions
            .iter()
            .flat_map(|p| [p.x.to_bits(), p.y.to_bits()]),
    );
    bits
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::WorldConfig;
    use mrbp_cos::GridMap;

    /// Scans are only reused while nothing moved: every scan the fleet holds is the one a
    /// fresh cast from the world at that step gives, for the robot driving past and for the
    /// one standing still that watches it.
    #[test]
    fn a_reused_scan_is_the_scan_a_fresh_cast_gives() {
        let map = GridMap::new(80, 40, 0.1, Point::new(0.0, 0.0), vec![false; 3200]).unwrap();
        let free = Arc::new(FreeSpace::inflate(&map, 0.25));
        let poses = [Pose::new(1.0, 1.0, 0.0), Pose::new(4.0, 3.0, -1.5)];
        let mut world = World::new(map, WorldConfig::default(), &poses).unwrap();
        let mut fleet = Fleet::new(&world, free, NavConfig::default());
        fleet.set_target(0, Some(Point::new(7.0, 1.0)), 0.0);
        let mut reused = 0;
        // Robot 0 arrives after about 250 steps; then nothing moves.
        for _ in 0..400 {
            let fresh: Vec<LaserScan> = (0..world.len()).map(|i| world.scan(i)).collect();
            let before: Vec<Option<LaserScan>> = fleet.scans.clone();
            let step = world.steps();
            fleet.step(&mut world);
            for i in 0..world.len() {
                if (step + i as u64) % fleet.scan_period == 0 {
                    assert_eq!(fleet.scan(i), Some(&fresh[i]), "robot {i} at step {step}");
                    reused += usize::from(before[i].as_ref() == Some(&fresh[i]));
                }
            }
        }
        assert!(reused > 0, "nothing was reused: the test proves nothing");
    }
}
