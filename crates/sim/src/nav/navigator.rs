//! One robot's navigator: follows its route's lookahead point, avoids obstacles with the DWB
//! controller or VFH+, stops on arrival, says when it cannot get on and recovers, and, parked
//! or stalled, stands aside for a robot stuck behind it.
//!
//! The file is long (about 900 lines with its tests) because these behaviours share one state machine (the
//! navigator's mode, route, detour and aside point): each is a method on it. Splitting them
//! into files by behaviour is the next step (the recoveries' own types already live in
//! `recovery.rs`, the controllers in `dwb.rs` and `vfh.rs`).

use super::recovery::{most_open, ROTATE_S};
use super::{Dwb, DwbConfig, DwbInputs, NavSpace, Recovery, Route, Vfh, VfhConfig, WAIT_S};
use crate::world::{wrap_angle, LaserScan, Pose, VelocityCommand, WorldConfig};
use mrbp_cos::{DistanceField, FreeSpace, Point, WallCostParams};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3};
use std::sync::Arc;

/// Navigation parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct NavConfig {
    /// How many cells down the field the lookahead point lies.
    pub lookahead_cells: usize,
    /// Distance to the target that counts as arrived, metres.
    pub arrive_tolerance_m: f64,
    /// An arrived robot that drifts (pushed by another, or by its own stopping) farther than
    /// this from its target drives back, metres. Planning links carry this margin
    /// ([`MrbpParams::nav_config`](crate::MrbpParams::nav_config) makes the two one number):
    /// a robot that says it arrived is within the distance its links were planned for.
    pub hold_tolerance_m: f64,
    /// Seconds without `stuck_progress_m` of progress along the field before `Stuck`.
    pub stuck_after_s: f64,
    /// Progress that resets the stuck timer, metres of field distance.
    pub stuck_progress_m: f64,
    /// Seconds of backing off after `Stuck`.
    pub backoff_s: f64,
    /// What a stuck robot tries, in this order, one per `Stuck` of one spell without
    /// progress (and again from the first once the list is through).
    pub recoveries: Vec<Recovery>,
    /// Seconds a detour is followed: after `Stuck`, a route planned around what the laser
    /// finds standing in the way (and the robots the navigator is told of), to the same
    /// target. 0: no detours (the Player-style wavefront and VFH alone).
    pub detour_s: f64,
    /// Seconds a parked robot stands aside for a robot stuck behind it
    /// ([`Navigator::give_way`]) before it drives back to its target. 0: parked robots never
    /// give way.
    pub give_way_s: f64,
    /// How far (geodesic metres) a parked robot may go to stand aside.
    pub give_way_radius_m: f64,
    /// Seconds to wait before retrying an unreachable target.
    pub retry_after_s: f64,
    /// Turn rate per radian of steering error, 1/s.
    pub heading_gain: f64,
    /// Distance to the target within which the robot slows down, metres.
    pub slow_down_m: f64,
    /// Another robot nearer than this on the way to the lookahead point, metres, makes the
    /// robot keep right and slow down.
    pub keep_right_m: f64,
    /// The cost of planning near walls ([`mrbp_cos::WallCost`]); `None`: every free cell
    /// costs its length, as in Player's wavefront.
    pub wall_cost: Option<WallCostParams>,
    /// Bytes of distance fields the fleet keeps for targets planned before (64 MiB holds
    /// fifty routes on a 40 m x 20 m floor of 5 cm cells).
    pub route_cache_bytes: usize,
    /// Which local controller steers between the route and the laser.
    pub local: LocalController,
    /// VFH+'s parameters (its safety distance also sets how far robots pass each other).
    pub vfh: VfhConfig,
    /// The DWB-style controller's parameters.
    pub dwb: DwbConfig,
}

/// The local controller: what turns the route's lookahead and the laser scan into a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LocalController {
    /// VFH+ on the scan's polar histogram (what the paper's robots ran).
    Vfh,
    /// Rollouts of sampled commands scored by progress down the route and clearance
    /// ([`Dwb`]).
    Dwb,
}

impl Default for NavConfig {
    fn default() -> Self {
        Self {
            lookahead_cells: 12,
            arrive_tolerance_m: 0.15,
            hold_tolerance_m: 0.2,
            stuck_after_s: 8.0,
            stuck_progress_m: 0.2,
            backoff_s: 1.0,
            recoveries: Recovery::ALL.to_vec(),
            detour_s: 15.0,
            give_way_s: 10.0,
            give_way_radius_m: 3.0,
            retry_after_s: 5.0,
            heading_gain: 2.0,
            slow_down_m: 0.6,
            keep_right_m: 2.5,
            wall_cost: Some(WallCostParams::default()),
            route_cache_bytes: 64 << 20,
            local: LocalController::Dwb,
            vfh: VfhConfig::default(),
            dwb: DwbConfig::default(),
        }
    }
}

impl NavConfig {
    /// The longest a recovery keeps a robot from its route, seconds: a robot stuck again
    /// within this (and [`NavConfig::stuck_after_s`]) of its last `Stuck` never got going.
    pub fn longest_recovery_s(&self) -> f64 {
        self.backoff_s.max(WAIT_S).max(ROTATE_S)
    }
}

/// Something the navigator wants its robot's node (or the trial log) to know.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NavEvent {
    /// Within the tolerance of the target; the robot stops.
    Arrived,
    /// No path from here to the target; the robot waits and retries.
    Unreachable,
    /// No progress for a while; the robot tries a recovery and then its route again.
    Stuck(Recovery),
    /// Parked, it stands aside for a robot stuck behind it, then returns.
    GaveWay,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Driving,
    Arrived,
    /// After `Unreachable`, until it retries.
    Waiting {
        until: f64,
    },
    /// Recovering from `Stuck`.
    BackingOff {
        until: f64,
    },
    Rotating {
        until: f64,
        heading: f64,
    },
    Pausing {
        until: f64,
    },
}

/// A route around bodies the map does not have (robots, furniture the laser found in the
/// way), followed for a while after `Stuck`. A new target while it lasts gets a detour
/// around the same bodies: a robot re-allocated every few seconds would otherwise drop it
/// each time and drive back into what stopped it.
#[derive(Debug, Clone)]
struct Detour {
    route: Route,
    /// Free space with the bodies taken out.
    free: Arc<FreeSpace>,
    bodies: Vec<Point>,
    until: f64,
    margin: DetourMargin,
}

/// How wide a berth a detour gives the bodies it goes around.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum DetourMargin {
    /// Two radii and 5 cm, over the wall cost.
    Wide,
    /// Two radii, over plain geodesic distance.
    Tight,
}

/// A parked robot standing aside for one stuck behind it.
#[derive(Debug, Clone)]
struct Aside {
    route: Route,
    /// From when it returns to its target, once no robot stands there.
    return_at: f64,
    /// When it returns whatever stands there.
    return_by: f64,
}

/// Drives one robot to its target. Pure: time, pose and scan go in, a command comes out.
#[derive(Debug, Clone)]
pub struct Navigator {
    space: NavSpace,
    free: Arc<FreeSpace>,
    cfg: NavConfig,
    radius: f64,
    max_speed: f64,
    max_turn_rate: f64,
    route: Option<Route>,
    /// A route around obstacles not on the map, while it is followed.
    detour: Option<Detour>,
    /// Where the robot stands aside for another, while it does.
    aside: Option<Aside>,
    vfh: Vfh,
    dwb: Dwb,
    /// The DWB controller's last choice and when it was made.
    dwb_last: Option<(f64, Option<VelocityCommand>)>,
    mode: Mode,
    best: f64,
    best_at: f64,
    /// The route changed while under way: progress is measured afresh down the new field
    /// from the next step.
    rebase: bool,
    /// Recoveries tried since the robot last arrived or set off from where it stood: a robot
    /// that gets a little way along a detour and is stuck again is in the same trouble, and
    /// takes the next recovery.
    recoveries_tried: usize,
    last_v: f64,
}

impl Navigator {
    /// A navigator over a shared space, for a body with the world's limits.
    pub fn new(space: NavSpace, world: &WorldConfig, cfg: NavConfig) -> Self {
        Self {
            free: space.free().clone(),
            space,
            vfh: Vfh::new(cfg.vfh.clone()),
            dwb: Dwb::new(
                cfg.dwb.clone(),
                world.radius_m,
                world.max_speed,
                world.max_turn_rate,
            ),
            dwb_last: None,
            cfg,
            radius: world.radius_m,
            max_speed: world.max_speed,
            max_turn_rate: world.max_turn_rate,
            route: None,
            detour: None,
            aside: None,
            mode: Mode::Driving,
            best: f64::INFINITY,
            best_at: 0.0,
            rebase: false,
            recoveries_tried: 0,
            last_v: 0.0,
        }
    }

    /// What it plans over.
    pub fn space(&self) -> &NavSpace {
        &self.space
    }

    /// The current route, if any.
    pub fn route(&self) -> Option<&Route> {
        self.route.as_ref()
    }

    /// Follow `route` (or stop, for `None`). Replacing the route with one to the same target
    /// keeps the navigator's progress state. A robot that was on its way to another target
    /// keeps the time it last made progress: one sent to a new target every few seconds
    /// that never gets going is stuck all the same.
    pub fn set_route(&mut self, route: Option<Route>, now_s: f64) {
        let same = match (&self.route, &route) {
            (Some(a), Some(b)) => a.target() == b.target(),
            (None, None) => true,
            _ => false,
        };
        let under_way = self.route.is_some() && self.mode != Mode::Arrived;
        self.route = route;
        if !same {
            self.aside = None;
            self.mode = Mode::Driving;
            self.best = f64::INFINITY;
            self.rebase = under_way;
            if !under_way {
                self.best_at = now_s;
                self.recoveries_tried = 0;
            }
        }
    }

    /// The command for this step from the robot's pose and latest laser scan, knowing of no
    /// other robot: [`Navigator::command_with_robots`] with none.
    pub fn command(
        &mut self,
        now_s: f64,
        pose: Pose,
        scan: &LaserScan,
    ) -> (VelocityCommand, Option<NavEvent>) {
        self.command_with_robots(now_s, pose, scan, &[])
    }

    /// The command for this step from the robot's pose, its latest laser scan, and where the
    /// other robots are (map frame, as its laser shows them: [`robots_seen`](super::robots_seen)):
    /// one on the way makes the robot keep right and slow down.
    pub fn command_with_robots(
        &mut self,
        now_s: f64,
        pose: Pose,
        scan: &LaserScan,
        robots: &[Point],
    ) -> (VelocityCommand, Option<NavEvent>) {
        let (cmd, event) = match self.stand_aside(now_s, pose, scan, robots) {
            Some(cmd) => (cmd, None),
            None => self.decide(now_s, pose, scan, robots),
        };
        self.last_v = cmd.v;
        (cmd, event)
    }

    /// Whether the robot is standing aside for another ([`Navigator::give_way`]).
    pub fn is_giving_way(&self) -> bool {
        self.aside.is_some()
    }

    /// Another robot, at `blocked_at`, is stuck on `blocked_route`. If this robot is parked
    /// (arrived, or without a target) on the way that route takes from there (its next 4 m), it stands
    /// aside: it drives to the nearest point it can reach within
    /// [`NavConfig::give_way_radius_m`] that clears that way by a passing distance and, with
    /// this robot standing there, still leaves the other a way to its target; it stays there
    /// [`NavConfig::give_way_s`] and returns once its target is clear (at the latest three
    /// times as long). A robot on its way gives way too when `outranked` (the other has
    /// the right of way) and it has itself made no progress for half of
    /// [`NavConfig::stuck_after_s`]: two robots meeting head-on in a door, each waiting for
    /// the other, would otherwise back off and return in step for ever. Returns whether it
    /// gave way; a robot that is making progress, already aside, off the way or with nowhere
    /// to go does not.
    pub fn give_way(
        &mut self,
        now_s: f64,
        pose: Pose,
        blocked_at: Point,
        blocked_route: &Route,
        outranked: bool,
    ) -> bool {
        let parked = self.mode == Mode::Arrived || self.route.is_none();
        let stalled = now_s - self.best_at > 0.5 * self.cfg.stuck_after_s;
        let yields = parked || (outranked && stalled);
        if self.cfg.give_way_s <= 0.0 || !yields || self.aside.is_some() {
            return false;
        }
        let p = pose.position();
        let pass = self.passing_distance();
        let cells = (GIVE_WAY_PATH_M / self.free.resolution()).ceil() as usize;
        let path = blocked_route.path(&self.free, blocked_at, cells);
        if !path.iter().any(|q| q.distance(p) < pass) {
            return false;
        }
        let lets_pass = |c: Point| {
            // With room to spare: a way through a gap that only a centre line fits is a way
            // the other robot's VFH, keeping its safety margin, will not take.
            let free = self.free.without_discs(&[c], pass + PASSING_ROOM_M);
            let field = DistanceField::from_point(&free, blocked_route.target());
            let from = free.cell_of(blocked_at);
            field
                .zip(from)
                .is_some_and(|(f, cell)| f.distance(cell).is_finite())
        };
        let Some(route) = self
            .aside_candidates(p, &path, pass)
            .into_iter()
            .find(|&c| lets_pass(c))
            .and_then(|c| self.space.plan(c))
        else {
            return false;
        };
        self.aside = Some(Aside {
            route,
            return_at: now_s + self.cfg.give_way_s,
            return_by: now_s + 3.0 * self.cfg.give_way_s,
        });
        self.detour = None;
        true
    }

    /// Centre to centre, how far a robot passing another keeps from it.
    fn passing_distance(&self) -> f64 {
        2.0 * self.radius + self.cfg.vfh.safety_m + 0.1
    }

    /// Free points within the give-way radius of `p` (geodesically) that are at least `pass`
    /// from every point of `path`: nearest first, at most [`ASIDE_CANDIDATES`] of them, each
    /// [`ASIDE_SPREAD_M`] from the ones before (neighbouring cells would pass or fail the
    /// same test).
    fn aside_candidates(&self, p: Point, path: &[Point], pass: f64) -> Vec<Point> {
        let (Some(field), Some(here)) = (
            DistanceField::from_point(&self.free, p),
            self.free.cell_of(p),
        ) else {
            return Vec::new();
        };
        let reach = self.cfg.give_way_radius_m;
        let span = (reach / self.free.resolution()).ceil() as i64;
        let mut clear: Vec<(f32, Point)> = Vec::new();
        for cell in self.free.cells_around(here, span) {
            let d = field.distance(cell);
            if !(d.is_finite() && d as f64 <= reach) {
                continue;
            }
            let c = self.free.center_of(cell);
            if path.iter().all(|q| q.distance(c) >= pass) {
                clear.push((d, c));
            }
        }
        // A stable sort: equal distances keep row-major order, so the choice is reproducible.
        clear.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out: Vec<Point> = Vec::new();
        for (_, c) in clear {
            if out.len() == ASIDE_CANDIDATES {
                break;
            }
            if out.iter().all(|o| o.distance(c) >= ASIDE_SPREAD_M) {
                out.push(c);
            }
        }
        out
    }

    /// While standing aside: the command to get to (or stay at) the aside point, or `None`
    /// when the robot is not aside or its time is up (it then drives back to its target).
    fn stand_aside(
        &mut self,
        now: f64,
        pose: Pose,
        scan: &LaserScan,
        robots: &[Point],
    ) -> Option<VelocityCommand> {
        let aside = self.aside.as_ref()?;
        // A robot without a target stays where it stood aside.
        let target = self.route.as_ref().map(Route::target);
        let keep_out = 2.0 * self.radius + 0.05;
        let clear = target.is_none_or(|t| robots.iter().all(|q| q.distance(t) > keep_out));
        if now >= aside.return_by || (now >= aside.return_at && clear) {
            self.aside = None;
            self.mode = Mode::Driving;
            self.best = f64::INFINITY;
            self.best_at = now;
            return None;
        }
        let p = pose.position();
        let route = aside.route.clone();
        let to_aside = p.distance(route.target());
        if to_aside <= self.cfg.arrive_tolerance_m {
            return Some(VelocityCommand::STOP);
        }
        let free = self.free.clone();
        let cmd = match route.lookahead(&free, p, self.cfg.lookahead_cells) {
            Some(look) => self.steer(now, pose, (&route, &free), look, to_aside, scan, robots),
            None => VelocityCommand::STOP,
        };
        Some(cmd)
    }

    fn decide(
        &mut self,
        now: f64,
        pose: Pose,
        scan: &LaserScan,
        robots: &[Point],
    ) -> (VelocityCommand, Option<NavEvent>) {
        let Some(route) = self.route.clone() else {
            return (VelocityCommand::STOP, None);
        };
        let p = pose.position();
        let to_target = p.distance(route.target());
        if to_target <= self.cfg.arrive_tolerance_m {
            let event = (self.mode != Mode::Arrived).then_some(NavEvent::Arrived);
            self.mode = Mode::Arrived;
            self.recoveries_tried = 0;
            return (VelocityCommand::STOP, event);
        }
        if let Some(cmd) = self.keep_mode(now, pose, to_target) {
            return (cmd, None);
        }
        self.mode = Mode::Driving;
        if self.detour.as_ref().is_some_and(|d| now >= d.until) {
            self.detour = None;
            self.best = f64::INFINITY;
            self.best_at = now;
        }
        if let Some(d) = self.detour.take() {
            self.detour = if d.route.target() == route.target() {
                Some(d)
            } else {
                self.detour_around(d.bodies, route.target(), pose, d.until, d.margin)
            };
        }
        let (route, free) = match &self.detour {
            Some(d) => (d.route.clone(), d.free.clone()),
            None => (route, self.free.clone()),
        };
        let Some(look) = route.lookahead(&free, p, self.cfg.lookahead_cells) else {
            self.mode = Mode::Waiting {
                until: now + self.cfg.retry_after_s,
            };
            return (VelocityCommand::STOP, Some(NavEvent::Unreachable));
        };
        // Progress along the field (straight-line distance while off it).
        let field = route.distance_at(&free, p) as f64;
        let progress = if field.is_finite() { field } else { to_target };
        if std::mem::take(&mut self.rebase) {
            self.best = progress;
        }
        if progress < self.best - self.cfg.stuck_progress_m {
            self.best = progress;
            self.best_at = now;
        } else if now - self.best_at > self.cfg.stuck_after_s {
            let recovery = self.recover(now, pose, scan, robots, route.target());
            return (VelocityCommand::STOP, Some(NavEvent::Stuck(recovery)));
        }
        // A detour is planned around the robots already: the rule of the road would only
        // pull the robot back behind the one it is passing.
        let robots = if self.detour.is_some() {
            &[][..]
        } else {
            robots
        };
        let cmd = self.steer(now, pose, (&route, &free), look, to_target, scan, robots);
        (cmd, None)
    }

    /// The command while the mode still holds (parked within the hold tolerance, waiting to
    /// retry, or in a recovery), or `None` when the robot drives its route this step (a
    /// recovery that just ended says so first).
    fn keep_mode(&mut self, now: f64, pose: Pose, to_target: f64) -> Option<VelocityCommand> {
        match self.mode {
            Mode::Arrived if to_target <= self.cfg.hold_tolerance_m => {
                return Some(VelocityCommand::STOP)
            }
            Mode::Waiting { until } if now < until => return Some(VelocityCommand::STOP),
            Mode::BackingOff { until } if now < until => {
                return Some(VelocityCommand::new(-0.3 * self.max_speed, 0.5))
            }
            Mode::Pausing { until } if now < until => return Some(VelocityCommand::STOP),
            Mode::Rotating { until, heading } if now < until => {
                let left = wrap_angle(heading - pose.theta);
                if left.abs() > 0.1 {
                    let w = self.max_turn_rate * 0.6 * left.signum();
                    return Some(VelocityCommand::new(0.0, w));
                }
                self.recovered(now);
            }
            Mode::Waiting { .. } => {
                self.best = f64::INFINITY;
                self.best_at = now;
            }
            Mode::BackingOff { .. } | Mode::Pausing { .. } | Mode::Rotating { .. } => {
                self.recovered(now)
            }
            _ => {}
        }
        None
    }

    /// After `Stuck`: starts the next recovery of the list and says which.
    fn recover(
        &mut self,
        now: f64,
        pose: Pose,
        scan: &LaserScan,
        robots: &[Point],
        target: Point,
    ) -> Recovery {
        let list = &self.cfg.recoveries;
        let recovery = if list.is_empty() {
            Recovery::BackUp
        } else {
            list[self.recoveries_tried % list.len()]
        };
        self.recoveries_tried += 1;
        match recovery {
            Recovery::BackUp | Recovery::Replan => {
                self.mode = Mode::BackingOff {
                    until: now + self.cfg.backoff_s,
                };
                let margin = if recovery == Recovery::BackUp {
                    DetourMargin::Wide
                } else {
                    DetourMargin::Tight
                };
                self.plan_detour(now, pose, scan, robots, target, margin);
            }
            Recovery::Rotate => {
                self.mode = Mode::Rotating {
                    until: now + ROTATE_S,
                    heading: pose.theta + most_open(scan),
                };
            }
            Recovery::Wait => {
                self.mode = Mode::Pausing {
                    until: now + WAIT_S,
                }
            }
        }
        recovery
    }

    /// A recovery is over: the robot drives its route again, with a fresh window to make
    /// progress in. Progress is still measured from the best it made before it got stuck
    /// (regaining what backing up lost is none), and the recoveries it tried stay counted.
    fn recovered(&mut self, now: f64) {
        self.best_at = now;
    }

    /// After `Stuck`: a route to `target` around the bodies in the way, followed for
    /// [`NavConfig::detour_s`]. The bodies are the other robots the navigator is told of or,
    /// when it is told of none, whatever the laser hits within 3 m that is not a wall (a hit
    /// whose cell just beyond is still free space), each taken as a body one radius behind its
    /// hit; bodies on the target are left out. No detour when none reaches.
    fn plan_detour(
        &mut self,
        now: f64,
        pose: Pose,
        scan: &LaserScan,
        robots: &[Point],
        target: Point,
        margin: DetourMargin,
    ) {
        if self.cfg.detour_s <= 0.0 {
            return;
        }
        let r = self.radius;
        let mut bodies: Vec<Point> = robots.to_vec();
        let beyond = self.free.resolution();
        // Robots the navigator is told of are where they are; only without them is the body
        // guessed from laser hits (each hit smears it by up to a radius sideways).
        if robots.is_empty() {
            for (hit, _, (c, s)) in scan.hits(pose).filter(|&(_, range, _)| range <= 3.0) {
                let past = Point::new(hit.x + beyond * c, hit.y + beyond * s);
                if self.free.is_free_point(past) {
                    bodies.push(Point::new(hit.x + r * c, hit.y + r * s));
                }
            }
        }
        let until = now + self.cfg.detour_s;
        self.detour = self.detour_around(bodies, target, pose, until, margin);
        // Progress down a detour is measured on its own field.
        self.rebase |= self.detour.is_some();
    }

    /// A detour to `target` around `bodies`, followed until `until`; `None` when none
    /// reaches from `pose`. A body on the target itself would leave no route at all: the
    /// detour goes around the others, and the laser tells the robot's node that the target
    /// is taken.
    fn detour_around(
        &self,
        mut bodies: Vec<Point>,
        target: Point,
        pose: Pose,
        until: f64,
        margin: DetourMargin,
    ) -> Option<Detour> {
        let keep_out = match margin {
            DetourMargin::Wide => 2.0 * self.radius + 0.05,
            DetourMargin::Tight => 2.0 * self.radius,
        };
        bodies.retain(|b| b.distance(target) > keep_out);
        if bodies.is_empty() {
            return None;
        }
        let free = Arc::new(self.free.without_discs(&bodies, keep_out));
        let route = match margin {
            DetourMargin::Wide => self.space.plan_over(&free, target),
            DetourMargin::Tight => Route::plan(&free, target),
        }
        .filter(|d| d.lookahead(&free, pose.position(), 1).is_some())?;
        Some(Detour {
            route,
            free,
            bodies,
            until,
            margin,
        })
    }

    /// VFH+ toward `look`, or a turn on the spot when it lies outside the laser's view or
    /// every direction is blocked. With another robot on the way, the rule of the road: aim
    /// to pass it on the right, prefer right-hand valleys, and slow down as it nears.
    #[allow(clippy::too_many_arguments)]
    fn steer(
        &mut self,
        now: f64,
        pose: Pose,
        (route, free): (&Route, &FreeSpace),
        look: Point,
        to_target: f64,
        scan: &LaserScan,
        robots: &[Point],
    ) -> VelocityCommand {
        let bearing = wrap_angle((look.y - pose.y).atan2(look.x - pose.x) - pose.theta);
        let half_fov = scan.angle_increment * scan.ranges.len().saturating_sub(1) as f64 / 2.0;
        let max_turn_rate = self.max_turn_rate;
        let turn_on_spot =
            move |toward: f64| VelocityCommand::new(0.0, max_turn_rate * 0.6 * toward.signum());
        // Near the target, or with the target outside the laser's view, face it first.
        let face_first = if to_target < 1.0 {
            0.5
        } else {
            half_fov.min(FRAC_PI_2) * 0.9
        };
        if bearing.abs() > face_first {
            return turn_on_spot(bearing);
        }
        if to_target < FINAL_APPROACH_M && line_clear(pose, look, scan, self.radius + 0.01) {
            return self.final_approach(bearing, to_target);
        }
        let pass = self.passing_distance();
        let ahead = robot_ahead(pose, bearing, robots, self.cfg.keep_right_m, pass);
        let (target, keep_right, yield_speed) = match ahead {
            Some((along, lateral)) => (
                // Aim beside it: `pass` to the right of its centre, at its distance.
                bearing + (lateral - pass).min(0.0).atan2(along).max(-FRAC_PI_3),
                true,
                ((along - 2.0 * self.radius) / self.cfg.keep_right_m).clamp(0.3, 1.0),
            ),
            None => (bearing, false, 1.0),
        };
        if self.cfg.local == LocalController::Dwb {
            let choice = self.dwb_choice(
                now,
                pose,
                (route, free),
                look,
                target,
                scan,
                robots,
                keep_right,
            );
            return match choice {
                Some(cmd) => {
                    let near_target = (to_target / self.cfg.slow_down_m).clamp(0.2, 1.0);
                    VelocityCommand::new(cmd.v * near_target.min(yield_speed), cmd.w)
                }
                // A robot in the way moves on or gives way: wait for it rather than turn
                // about in front of it.
                None if ahead.is_some() => VelocityCommand::STOP,
                None => turn_on_spot(bearing),
            };
        }
        let turn_radius = self.last_v.abs() / self.max_turn_rate;
        match self
            .vfh
            .steer(scan, target, self.radius, turn_radius, keep_right)
        {
            Some(dir) => self.drive_toward(dir, scan, to_target, yield_speed),
            None => turn_on_spot(bearing),
        }
    }

    /// VFH+'s choice `dir` (relative to the heading) as a command: slower with less room in
    /// front, near the target, and behind a robot (`yield_speed`).
    fn drive_toward(
        &self,
        dir: f64,
        scan: &LaserScan,
        to_target: f64,
        yield_speed: f64,
    ) -> VelocityCommand {
        let w = (self.cfg.heading_gain * dir).clamp(-self.max_turn_rate, self.max_turn_rate);
        let front = nearest_within(scan, dir, 0.35);
        let room = ((front - self.radius - 0.05) / 0.6).clamp(0.0, 1.0);
        let near = (to_target / self.cfg.slow_down_m).clamp(0.2, 1.0);
        // Turn first when far off course: a unicycle that drives while turning hard near its
        // target orbits it instead of arriving.
        let align = if dir.abs() > 0.5 && to_target < 1.0 {
            0.0
        } else {
            dir.cos().max(0.0).powi(2)
        };
        VelocityCommand::new(self.max_speed * align * room * near * yield_speed, w)
    }
}

impl Navigator {
    /// The last stretch, when nothing the laser sees comes within a body of the straight
    /// line: drive it, turning toward `bearing`. VFH's safety margin would keep the robot out
    /// of the band along a wall where locations still lie, and it would stop short, turning
    /// to and fro.
    fn final_approach(&self, bearing: f64, to_target: f64) -> VelocityCommand {
        let w = (self.cfg.heading_gain * bearing).clamp(-self.max_turn_rate, self.max_turn_rate);
        let near = (to_target / self.cfg.slow_down_m).clamp(0.2, 1.0);
        let align = if bearing.abs() > 0.3 {
            0.0
        } else {
            bearing.cos().powi(2)
        };
        VelocityCommand::new(self.max_speed * align * near, w)
    }

    /// The DWB controller's command toward `look` (aiming `aim` radians off the heading,
    /// beside a robot ahead), made afresh once per [`DwbConfig::period_s`] and kept in
    /// between; `None` when nothing forward is safe.
    #[allow(clippy::too_many_arguments)]
    fn dwb_choice(
        &mut self,
        now: f64,
        pose: Pose,
        (route, free): (&Route, &FreeSpace),
        look: Point,
        aim: f64,
        scan: &LaserScan,
        robots: &[Point],
        keep_right: bool,
    ) -> Option<VelocityCommand> {
        if let Some((at, choice)) = self.dwb_last {
            if now - at < self.cfg.dwb.period_s - 1e-9 {
                return choice;
            }
        }
        let reach = self.dwb.reach();
        let here = pose.position();
        // Neighbouring beams hit a wall a centimetre or two apart: one point in every few
        // centimetres is as good an obstacle and much cheaper to roll out against.
        let mut obstacles: Vec<Point> = Vec::new();
        for (hit, _, _) in scan.hits(pose).filter(|&(_, range, _)| range <= reach) {
            if obstacles
                .last()
                .is_none_or(|last| last.distance(hit) >= OBSTACLE_SPACING_M)
            {
                obstacles.push(hit);
            }
        }
        let near: Vec<Point> = robots
            .iter()
            .copied()
            .filter(|q| q.within(here, reach + self.radius))
            .collect();
        let field = |q: Point| route.distance_at(free, q) as f64;
        let (s, c) = (pose.theta + aim).sin_cos();
        let ahead = here.distance(look);
        let input = DwbInputs {
            pose,
            obstacles: &obstacles,
            robots: &near,
            field: &field,
            look: Point::new(here.x + ahead * c, here.y + ahead * s),
            keep_right,
        };
        let choice = self.dwb.choose(&input);
        self.dwb_last = Some((now, choice));
        choice
    }
}

/// The DWB controller takes laser hits this far apart at least, metres.
const OBSTACLE_SPACING_M: f64 = 0.03;

/// How far down a stuck robot's route the way a parked robot clears for it goes, metres.
pub const GIVE_WAY_PATH_M: f64 = 4.0;
/// How many places to stand aside a parked robot tries before it gives up giving way.
const ASIDE_CANDIDATES: usize = 10;
/// How far apart the places tried are, metres.
const ASIDE_SPREAD_M: f64 = 0.3;

/// How much wider than the passing distance the way a robot standing aside leaves must be,
/// metres.
const PASSING_ROOM_M: f64 = 0.2;

/// Within this distance of its target a robot drives straight at it when the way is clear,
/// metres.
const FINAL_APPROACH_M: f64 = 0.6;

/// Whether no laser hit lies within `clearance` of the segment from the robot to `to`.
fn line_clear(pose: Pose, to: Point, scan: &LaserScan, clearance: f64) -> bool {
    let from = pose.position();
    scan.hits(pose)
        .all(|(hit, _, _)| segment_distance(hit, from, to) >= clearance)
}

/// The distance from `p` to the segment `a`-`b`.
fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(Point::new(a.x + t * dx, a.y + t * dy))
}

/// The nearest other robot in the band `pass` either side of the ray from `pose` at `bearing`
/// (relative to the heading), within `range` along it: its distance along the ray and its
/// offset to the left of it.
fn robot_ahead(
    pose: Pose,
    bearing: f64,
    robots: &[Point],
    range: f64,
    pass: f64,
) -> Option<(f64, f64)> {
    let (s, c) = (pose.theta + bearing).sin_cos();
    robots
        .iter()
        .map(|q| {
            let (x, y) = (q.x - pose.x, q.y - pose.y);
            (x * c + y * s, y * c - x * s)
        })
        .filter(|&(along, lateral)| along > 0.0 && along < range && lateral.abs() < pass)
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// The shortest reading within `half_width` of direction `dir`.
fn nearest_within(scan: &LaserScan, dir: f64, half_width: f64) -> f64 {
    scan.ranges
        .iter()
        .enumerate()
        .filter(|&(k, _)| (scan.angle(k) - dir).abs() <= half_width)
        .map(|(_, &r)| r as f64)
        .fold(scan.range_max, f64::min)
}
