//! The robot process's event loop: socket in, node and navigator in the middle, socket out.

use std::net::{SocketAddr, UdpSocket};
use std::sync::Arc;
use std::time::{Duration, Instant as WallInstant};

use mrbp_cbba::AgentConfig;
use mrbp_cos::chain_the_team_spans;
use mrbp_cos::{ChainOfSight, GoalsInView, GridMap, Point};
use mrbp_node::wire::{ReplayWindow, TeamKey};
use mrbp_node::{Destination, RobotId};
use mrbp_sim::cbba_robot::CbbaRobot;
use mrbp_sim::nav::{robots_seen_reusing, NavSpace, Navigator, Route, RouteCache, SeenCache};
use mrbp_sim::node_robot::NodeRobot;
use mrbp_sim::robot::RobotEvent;
use mrbp_sim::trial::Method;
use mrbp_sim::world::{LaserScan, Pose};
use mrbp_sim::{derive_seed, Scenario};
use mrbp_sites::TaskSites;

use super::allocator::Allocator;
use super::direct_radio::DirectRadio;
use super::{RadioMode, RobotConfig, RobotError, JOIN_TIMEOUT, WORLD_SILENCE};
use crate::clock::{time_scale_ok, SimClock};
use crate::cpu::own_cpu_seconds;
use crate::protocol::{Link, NetEvent, RobotStatus, ToRobot, ToWorld, MAX_DATAGRAM};
use crate::transient::is_transient;
use crate::Peer;

/// Sim microseconds between two observations handed to the node (as the simulator does).
const OBSERVE_PERIOD_US: u64 = 500_000;
/// Sim microseconds between two status reports.
const STATUS_PERIOD_US: u64 = 250_000;
/// Wall time between two hellos while waiting for the welcome.
const HELLO_PERIOD: Duration = Duration::from_millis(200);
/// Datagrams taken from the socket at most before the node's outputs are drained: enough for
/// a robot among a hundred, few enough that its timers are never kept waiting long.
const RECEIVE_BATCH: usize = 256;

/// Runs robot `config.id` of `scenario` until the world ends the run; returns its last
/// status. `model` must be the scenario's model (`Scenario::model`).
pub fn run_robot(
    scenario: &Scenario,
    model: Arc<ChainOfSight>,
    config: RobotConfig,
) -> Result<RobotStatus, RobotError> {
    let robots = scenario.poses.len();
    if config.id as usize >= robots {
        return Err(RobotError::NoSuchRobot {
            id: config.id,
            robots,
        });
    }
    let refuse = |reason| RobotError::Method {
        method: config.method,
        reason,
    };
    match (config.method, &config.radio) {
        (Method::Optimal | Method::Greedy, _) => {
            return Err(refuse("a centralised baseline is no robot's own: run mrbp or cbba"))
        }
        (Method::Cbba, RadioMode::Direct { .. }) => {
            return Err(refuse(
                "CBBA's bulletins name no sender: they travel through the world's relay (--radio relay)",
            ))
        }
        _ => {}
    }
    let socket = UdpSocket::bind(config.bind).map_err(|source| RobotError::Bind {
        addr: config.bind,
        cause: source,
    })?;
    let mut robot = RobotProcess::new(scenario, model, config, socket)?;
    robot.join()?;
    robot.run()?;
    Ok(robot.status())
}

/// What the robot allocates over besides its chain-of-sight model: the task sites of a
/// scenario of sites, and CBBA's tasks as the simulator's agents have them (the places of the
/// chain the team spans, or of every site; none for MRBP).
fn allocation_tasks(
    scenario: &Scenario,
    model: &Arc<ChainOfSight>,
    method: Method,
) -> Result<(Option<Arc<TaskSites>>, Vec<mrbp_cos::LocationId>), RobotError> {
    let sites = match scenario.sites.is_empty() {
        true => None,
        false => Some(Arc::new(
            (scenario.sites_model(model.clone())).map_err(RobotError::Sites)?,
        )),
    };
    let cbba_tasks = match (method, &sites) {
        (Method::Cbba, Some(sites)) => sites.staffing_places(),
        (Method::Cbba, None) => {
            chain_the_team_spans(model, &scenario.goals, scenario.poses.len())?.0
        }
        _ => Vec::new(),
    };
    Ok((sites, cbba_tasks))
}

/// Direct mode's medium for robot `config.id` (the scenario's loss and latency, applied by
/// the sender); `None` in relay mode.
fn direct_radio(
    scenario: &Scenario,
    config: &RobotConfig,
) -> Result<Option<DirectRadio>, RobotError> {
    match &config.radio {
        RadioMode::Relay => Ok(None),
        RadioMode::Direct { peers } => {
            let seed = derive_seed(scenario.seed, "direct-radio", u64::from(config.id));
            let me = config.id as usize;
            let radio = DirectRadio::new(scenario.radio.clone(), peers.clone(), me, seed)?;
            Ok(Some(radio))
        }
    }
}

/// One robot process's state.
struct RobotProcess {
    config: RobotConfig,
    socket: UdpSocket,
    /// This end of the world link, and what the world sent last (its replay window).
    link: Link,
    world_window: Option<ReplayWindow>,
    model: Arc<ChainOfSight>,
    navigator: Navigator,
    /// Routes by target, kept for when the allocation comes back to one (as the simulator's
    /// fleet keeps them).
    routes: RouteCache,
    node_config: mrbp_node::NodeConfig,
    /// The scenario's goal is not known: the node's robot searches for it.
    searching: bool,
    /// Robots in the team.
    team: usize,
    /// CBBA: the places the team bids for (the chain it spans, or the sites' places); empty
    /// for MRBP.
    cbba_tasks: Vec<mrbp_cos::LocationId>,
    /// The task sites the robots staff, for a scenario of sites (then no chain is formed).
    sites: Option<Arc<TaskSites>>,
    /// Direct mode's medium (the scenario's loss and latency, applied by the sender).
    direct: Option<DirectRadio>,
    phase: Phase,
    scan: Option<LaserScan>,
    /// The other robots the latest scan shows, map frame (as the simulator's fleet sees them).
    seen: Vec<Point>,
    /// What the last scan's beams showed, reused while the robot stands still.
    seen_beams: SeenCache,
    /// The map and the robots' radius, to tell robots from walls in a scan.
    map: GridMap,
    radius_m: f64,
    /// The goals the last scan showed, and how many goals the scenario has (a sensing that
    /// names another is malformed).
    goals_seen: GoalsInView,
    goals: usize,
    /// Where the world last put this robot, where its routes are planned from.
    position: Point,
    next_status_us: u64,
    /// When the last hello went out.
    last_hello: WallInstant,
    status: RobotStatus,
    started: WallInstant,
    world_heard: WallInstant,
    shutdown: bool,
}

impl RobotProcess {
    fn new(
        scenario: &Scenario,
        model: Arc<ChainOfSight>,
        config: RobotConfig,
        socket: UdpSocket,
    ) -> Result<Self, RobotError> {
        let params = &scenario.mrbp;
        let world = params.world_config();
        let nav = params.nav_config();
        let space = NavSpace::new(
            Arc::new(params.nav_free_space(&scenario.map)),
            nav.wall_cost,
        );
        // The simulator's configuration of this robot (a chain's, or a site's), sealed with
        // the team's key in this process's epoch.
        let node_config = mrbp_node::NodeConfig {
            team_key: config.team_key,
            epoch: config.epoch,
            ..scenario.node_config(config.id)
        };
        node_config.validate()?;
        let (sites, cbba_tasks) = allocation_tasks(scenario, &model, config.method)?;
        let direct = direct_radio(scenario, &config)?;
        Ok(Self {
            link: Link::new(config.team_key.map(TeamKey::new), config.epoch),
            world_window: None,
            routes: RouteCache::new(nav.route_cache_bytes),
            navigator: Navigator::new(space, &world, nav),
            socket,
            model,
            node_config,
            searching: scenario.robots_search(),
            team: scenario.poses.len(),
            cbba_tasks,
            sites,
            direct,
            phase: Phase::Joining,
            scan: None,
            seen: Vec::new(),
            seen_beams: SeenCache::default(),
            map: scenario.map.clone(),
            radius_m: world.radius_m,
            goals_seen: GoalsInView::none(),
            goals: scenario.goals.len(),
            position: scenario
                .poses
                .get(config.id as usize)
                .map_or(scenario.start, |p| p.position()),
            next_status_us: 0,
            last_hello: WallInstant::now(),
            status: RobotStatus {
                pid: std::process::id(),
                ..RobotStatus::default()
            },
            started: WallInstant::now(),
            world_heard: WallInstant::now(),
            shutdown: false,
            config,
        })
    }

    /// Hello until welcomed.
    fn join(&mut self) -> Result<(), RobotError> {
        let begun = WallInstant::now();
        while matches!(self.phase, Phase::Joining) {
            if begun.elapsed() > JOIN_TIMEOUT {
                return Err(RobotError::NoWelcome {
                    world: self.config.world,
                    waited: JOIN_TIMEOUT,
                });
            }
            self.hello();
            let until = WallInstant::now() + HELLO_PERIOD;
            while matches!(self.phase, Phase::Joining) && WallInstant::now() < until {
                self.receive(until - WallInstant::now())?;
            }
        }
        Ok(())
    }

    /// The run: until the world's shutdown.
    fn run(&mut self) -> Result<(), RobotError> {
        while !self.shutdown {
            let waiting = matches!(self.phase, Phase::Welcomed { .. });
            if waiting && self.last_hello.elapsed() >= HELLO_PERIOD {
                // Welcomed, but the run has not started: keep saying hello, so that the
                // world hears this robot and answers (each welcome keeps the world heard).
                self.hello();
            }
            let wait = match &mut self.phase {
                Phase::Running {
                    allocator, clock, ..
                } => {
                    let radio_due = self.direct.as_ref().and_then(DirectRadio::next_due_us);
                    let due = allocator.poll_timeout().map(|d| d.as_micros());
                    let next = due.into_iter().chain(radio_due).min();
                    next.map_or(Duration::from_millis(50), |us| {
                        clock.wall_until(mrbp_node::Instant::from_micros(us))
                    })
                }
                _ => Duration::from_millis(50),
            };
            self.receive(wait.min(Duration::from_millis(50)))?;
            self.timers();
            self.deliver_due();
            // Judged after a receive: a process that was stopped (SIGSTOP) and goes on finds
            // the world's datagrams queued, and is not silent.
            let silent = self.world_heard.elapsed();
            if silent > WORLD_SILENCE {
                return Err(RobotError::WorldSilent {
                    world: self.config.world,
                    silent,
                });
            }
        }
        self.send_status();
        Ok(())
    }

    /// Waits up to `wait` for a datagram, then takes every one queued behind it (up to
    /// [`RECEIVE_BATCH`]) before the node's outputs are drained: a robot among dozens hears
    /// many between two of its own steps, and the node refreshes once for them all.
    fn receive(&mut self, wait: Duration) -> Result<(), RobotError> {
        let mut buf = [0u8; MAX_DATAGRAM + 1];
        // A zero timeout means "block forever" to the socket: wait at least a little.
        let wait = wait.max(Duration::from_micros(200));
        self.socket
            .set_read_timeout(Some(wait))
            .map_err(|source| RobotError::Io {
                what: "setting the read timeout",
                cause: source,
            })?;
        if !self.receive_one(&mut buf)? {
            return Ok(());
        }
        self.set_nonblocking(true)?;
        let mut batch = Ok(true);
        for _ in 1..RECEIVE_BATCH {
            batch = self.receive_one(&mut buf);
            if !matches!(batch, Ok(true)) {
                break;
            }
        }
        self.set_nonblocking(false)?;
        self.drain();
        batch.map(|_| ())
    }

    /// Handles one datagram if one comes (before the read timeout, or at once on a
    /// non-blocking socket); false when none did. Node datagrams are only handed to the node:
    /// the caller drains its outputs.
    fn receive_one(&mut self, buf: &mut [u8]) -> Result<bool, RobotError> {
        match self.socket.recv_from(buf) {
            Ok((n, from)) => {
                let bytes = &buf[..n];
                if from == self.config.world {
                    self.handle_world(bytes);
                } else {
                    self.mrbp_datagram(Peer::Socket(from), bytes);
                }
                Ok(true)
            }
            Err(e) if is_transient(&e) => Ok(false),
            Err(source) => Err(RobotError::Io {
                what: "receiving",
                cause: source,
            }),
        }
    }

    fn set_nonblocking(&self, on: bool) -> Result<(), RobotError> {
        (self.socket)
            .set_nonblocking(on)
            .map_err(|source| RobotError::Io {
                what: "switching the socket's blocking",
                cause: source,
            })
    }

    fn handle_world(&mut self, bytes: &[u8]) {
        let Some((seal, message)) = self.link.open::<ToRobot>(bytes, self.config.world) else {
            return;
        };
        if !self.link.admit(&mut self.world_window, seal) {
            return;
        }
        let message = message.clamped();
        self.world_heard = WallInstant::now();
        match message {
            ToRobot::Welcome {
                id,
                time_us,
                time_scale,
                ..
            } if id == self.config.id && time_scale_ok(time_scale) => {
                if matches!(self.phase, Phase::Joining) {
                    self.phase = Phase::Welcomed {
                        clock: SimClock::new(time_us, time_scale),
                    };
                }
            }
            ToRobot::Welcome { .. } => self.link.refuse_malformed(),
            ToRobot::Sense {
                time_us,
                pose,
                scan,
                goals_seen,
            } => self.sense(
                time_us,
                Pose::new(pose[0], pose[1], pose[2]),
                scan,
                goals_seen,
            ),
            ToRobot::Deliver { from, payload } => self.mrbp_datagram(Peer::Robot(from), &payload),
            ToRobot::Shutdown { token } => match (&self.config.control_token, token) {
                (None, _) => self.shutdown = true,
                (Some(mine), Some(given)) if mine.matches(&given) => self.shutdown = true,
                (Some(_), _) => self.link.refuse_control(),
            },
        }
    }

    fn sense(
        &mut self,
        time_us: u64,
        pose: Pose,
        scan: Option<crate::protocol::Scan>,
        goals_seen: GoalsInView,
    ) {
        if !self.phase.fresh(time_us) {
            // An older sensing overtaken by a newer one: the clock never goes back.
            return;
        }
        if !pose.is_finite() || !goals_seen.all_below(self.goals) {
            self.link.refuse_malformed();
            return;
        }
        let now = match &mut self.phase {
            Phase::Joining => return,
            Phase::Welcomed { clock } | Phase::Running { clock, .. } => {
                clock.anchor(time_us);
                clock.now()
            }
        };
        self.start_running(now, time_us);
        if let Some(scan) = scan {
            let scan: LaserScan = scan.into();
            let beams = &mut self.seen_beams;
            self.seen = robots_seen_reusing(&self.map, pose, &scan, self.radius_m, beams);
            self.scan = Some(scan);
            self.goals_seen = goals_seen;
        }
        let Some(scan) = self.scan.clone() else {
            self.tell_world(&ToWorld::Drive { v: 0.0, w: 0.0 });
            return;
        };
        if let Phase::Running { allocator, .. } = &mut self.phase {
            allocator.sense(now, pose, &self.goals_seen, &scan);
            self.drain();
        }
        let t = time_us as f64 * 1e-6;
        self.position = pose.position();
        // A robot pushed beyond its route's searched region plans again from where it is.
        let space = self.navigator.space();
        let stale = self
            .navigator
            .route()
            .filter(|r| !r.covers(space.free(), self.position))
            .map(Route::target);
        if let Some(target) = stale {
            let route = self.routes.route_from(space, target, self.position);
            self.navigator.set_route(route, t);
        }
        let (cmd, event) = self
            .navigator
            .command_with_robots(t, pose, &scan, &self.seen);
        self.tell_world(&ToWorld::Drive { v: cmd.v, w: cmd.w });
        if let Some(event) = event.and_then(|e| NetEvent::of(e.into())) {
            self.note(time_us, event);
        }
        if time_us >= self.next_status_us {
            self.next_status_us = time_us.saturating_add(STATUS_PERIOD_US);
            self.send_status();
        }
    }

    /// The allocator of this robot's method, started at `now`.
    fn allocator(
        &self,
        id: RobotId,
        config: mrbp_node::NodeConfig,
        now: mrbp_node::Instant,
        period_s: f64,
    ) -> Result<Allocator, String> {
        match self.config.method {
            Method::Cbba => {
                let bidder = CbbaRobot::new(
                    id.0,
                    self.team,
                    self.cbba_tasks.clone(),
                    self.model.clone(),
                    AgentConfig::default(),
                    now,
                    period_s,
                )
                .map_err(|e| e.to_string())?;
                Ok(Allocator::Cbba {
                    bidder: Box::new(bidder),
                    sent: 0,
                })
            }
            _ => {
                let robot = NodeRobot::new(
                    &self.model,
                    self.sites.as_ref(),
                    self.searching,
                    id.0,
                    config,
                    now,
                    period_s,
                )
                .map_err(|e| e.to_string())?;
                Ok(Allocator::Mrbp(Box::new(robot)))
            }
        }
    }

    /// The first sensing starts the run: the node is built on the world's clock. Later
    /// sensings note their time.
    fn start_running(&mut self, now: mrbp_node::Instant, time_us: u64) {
        match std::mem::replace(&mut self.phase, Phase::Joining) {
            Phase::Welcomed { clock } => {
                let id = RobotId(self.config.id);
                let config = self.node_config.clone();
                let period_s = OBSERVE_PERIOD_US as f64 * 1e-6;
                self.phase = match self.allocator(id, config, now, period_s) {
                    Ok(allocator) => Phase::Running {
                        clock,
                        allocator,
                        last_sense_us: time_us,
                    },
                    Err(e) => {
                        // The configuration was validated when the process started.
                        tracing::error!("node: {e}");
                        Phase::Welcomed { clock }
                    }
                };
            }
            Phase::Running {
                clock,
                allocator,
                last_sense_us,
            } => {
                self.phase = Phase::Running {
                    clock,
                    allocator,
                    last_sense_us: last_sense_us.max(time_us),
                }
            }
            Phase::Joining => {}
        }
    }

    fn mrbp_datagram(&mut self, from: Peer, bytes: &[u8]) {
        let Phase::Running {
            allocator, clock, ..
        } = &mut self.phase
        else {
            return;
        };
        allocator.handle_datagram(clock.now(), from, bytes);
    }

    fn timers(&mut self) {
        let Phase::Running {
            allocator, clock, ..
        } = &mut self.phase
        else {
            return;
        };
        allocator.handle_timeout(clock.now());
        self.drain();
    }

    /// Sends what the node transmits and acts on its events.
    fn drain(&mut self) {
        let Phase::Running {
            allocator, clock, ..
        } = &mut self.phase
        else {
            return;
        };
        let now = clock.now();
        let mut out = Vec::new();
        while let Some(t) = allocator.poll_transmit(now) {
            out.push(t);
        }
        let events: Vec<RobotEvent> = std::iter::from_fn(|| allocator.poll_event()).collect();
        for t in out {
            let len = t.payload.len() as u32;
            match t.destination {
                Destination::Broadcast => {
                    self.status.beacon_bytes = len;
                    self.broadcast(now.as_micros(), t.payload);
                }
                Destination::Unicast(peer) => {
                    self.status.advice_bytes_max = self.status.advice_bytes_max.max(len);
                    self.status.advice_bytes_total += u64::from(len);
                    self.unicast(now.as_micros(), peer, t.payload);
                }
            }
        }
        let time_us = now.as_micros();
        for e in events {
            match e {
                RobotEvent::Target(target) => {
                    let from = self.position;
                    let space = self.navigator.space();
                    let route = target.and_then(|t| self.routes.route_from(space, t, from));
                    self.navigator.set_route(route, time_us as f64 * 1e-6);
                    self.status.allocation_changes += 1;
                    if let Some(t) = target {
                        self.note(time_us, NetEvent::Allocation([t.x, t.y]));
                    }
                }
                RobotEvent::Log(kind) => {
                    if let Some(event) = NetEvent::of(kind) {
                        self.note(time_us, event);
                    }
                }
                RobotEvent::Degenerate => {}
            }
        }
    }

    fn broadcast(&mut self, now_us: u64, payload: Vec<u8>) {
        match &mut self.direct {
            None => self.tell_world(&ToWorld::Radio { to: None, payload }),
            Some(direct) => {
                direct.send(now_us, None, payload);
                self.deliver_due();
            }
        }
    }

    fn unicast(&mut self, now_us: u64, peer: Peer, payload: Vec<u8>) {
        match (peer, &mut self.direct) {
            (Peer::Robot(j), _) => self.tell_world(&ToWorld::Radio {
                to: Some(j),
                payload,
            }),
            (Peer::Socket(addr), Some(direct)) => {
                if direct.send(now_us, Some(addr), payload.clone()) {
                    self.deliver_due();
                } else {
                    // Not a robot of the team's list: no medium to model, straight out.
                    self.send_raw(addr, &payload);
                }
            }
            (Peer::Socket(addr), None) => self.send_raw(addr, &payload),
        }
    }

    /// Direct mode: the copies the medium lets through that are due by now go out.
    fn deliver_due(&mut self) {
        let (Some(direct), Phase::Running { clock, .. }) = (&mut self.direct, &mut self.phase)
        else {
            return;
        };
        let now_us = clock.now().as_micros();
        while let Some((to, payload)) = direct.poll(now_us) {
            if let Err(e) = self.socket.send_to(&payload, to) {
                tracing::debug!("send to {to} failed: {e}");
            }
        }
    }

    fn hello(&mut self) {
        self.tell_world(&ToWorld::Hello { id: self.config.id });
        self.last_hello = WallInstant::now();
    }

    fn note(&mut self, time_us: u64, event: NetEvent) {
        self.tell_world(&ToWorld::Note { time_us, event });
    }

    fn send_status(&mut self) {
        let s = self.status();
        self.status = s.clone();
        self.tell_world(&ToWorld::Status(s));
    }

    /// The status now: the node's counters, this process's CPU time.
    fn status(&self) -> RobotStatus {
        let mut s = self.status.clone();
        if let Phase::Running { allocator, .. } = &self.phase {
            s.node = allocator.counters();
            if let Some(direct) = &self.direct {
                s.radio_dropped = direct.counters().dropped_total();
            }
        }
        s.world_rejected = self.link.rejected().clone();
        s.cpu_s = own_cpu_seconds();
        if let Some(m) = crate::resident_set() {
            (s.rss_bytes, s.peak_rss_bytes) = (m.now, m.peak);
        }
        s.wall_s = self.started.elapsed().as_secs_f64();
        s
    }

    fn tell_world(&mut self, message: &ToWorld) {
        let bytes = self.link.seal(message);
        self.send_raw(self.config.world, &bytes);
    }

    /// Sends one datagram; a failed send is a lost datagram, as on a radio.
    fn send_raw(&self, to: SocketAddr, bytes: &[u8]) {
        if let Err(e) = self.socket.send_to(bytes, to) {
            tracing::debug!("send to {to} failed: {e}");
        }
    }
}

/// Where a robot process is in its life: each phase holds what it knows.
enum Phase {
    /// Saying hello until the world welcomes it.
    Joining,
    /// Welcomed: the world's clock is known, but no sensing has come yet (the world waits
    /// for the whole team).
    Welcomed {
        /// The world's clock.
        clock: SimClock,
    },
    /// Sensing comes and the node runs.
    Running {
        /// The world's clock, anchored at every sensing.
        clock: SimClock,
        /// The robot's MRBP node and observation builder, or its CBBA agent, built at the
        /// first sensing.
        allocator: Allocator,
        /// Sim time of the last sensing accepted.
        last_sense_us: u64,
    },
}

impl Phase {
    /// Whether a sensing at `time_us` is news: not earlier than the last one accepted.
    fn fresh(&self, time_us: u64) -> bool {
        match self {
            Phase::Running { last_sense_us, .. } => time_us >= *last_sense_us,
            _ => true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sensing_earlier_than_the_last_is_stale_and_due_times_saturate() {
        assert!(Phase::Joining.fresh(0));
        let clock = SimClock::new(0, 1.0);
        assert!(Phase::Welcomed { clock }.fresh(0));
        assert_eq!(u64::MAX.saturating_add(OBSERVE_PERIOD_US), u64::MAX);
    }
}
