//! The robot process's event loop: socket in, node and navigator in the middle, socket out.

use std::net::{SocketAddr, UdpSocket};
use std::sync::Arc;
use std::time::{Duration, Instant as WallInstant};

use mrbp_cos::{ChainOfSight, LocationId};
use mrbp_node::{Destination, Event, Node, RobotId};
use mrbp_sim::nav::{NavEvent, NavSpace, Navigator, RouteCache};
use mrbp_sim::world::{LaserScan, Pose};
use mrbp_sim::{derive_seed, Scenario};

use super::{
    observation, BlockedMemory, RadioMode, RobotConfig, RobotError, BLOCKED_HOLD_S, JOIN_TIMEOUT,
    WORLD_SILENCE,
};
use crate::clock::{time_scale_ok, SimClock};
use crate::cpu::own_cpu_seconds;
use crate::protocol::{decode, encode, NetEvent, RobotStatus, ToRobot, ToWorld, MAX_DATAGRAM};
use crate::transient::is_transient;
use crate::Peer;

/// Sim microseconds between two observations handed to the node (as the simulator does).
const OBSERVE_PERIOD_US: u64 = 500_000;
/// Sim microseconds between two status reports.
const STATUS_PERIOD_US: u64 = 250_000;
/// Wall time between two hellos while waiting for the welcome.
const HELLO_PERIOD: Duration = Duration::from_millis(200);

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
    let socket = UdpSocket::bind(config.bind).map_err(|source| RobotError::Bind {
        addr: config.bind,
        source,
    })?;
    let mut robot = Robot::new(scenario, model, config, socket)?;
    robot.join()?;
    robot.run()?;
    Ok(robot.status())
}

/// One robot process's state.
struct Robot {
    config: RobotConfig,
    socket: UdpSocket,
    own: Option<SocketAddr>,
    model: Arc<ChainOfSight>,
    navigator: Navigator,
    /// Routes by target, kept for when the allocation comes back to one (as the simulator's
    /// fleet keeps them).
    routes: RouteCache,
    node_config: mrbp_node::NodeConfig,
    node: Option<Node<ChainOfSight, Peer>>,
    clock: Option<SimClock>,
    scan: Option<LaserScan>,
    sees_goal: bool,
    next_observe_us: u64,
    /// The locations its laser ruled out recently.
    blocked: BlockedMemory,
    next_status_us: u64,
    /// Sim time of the last sensing accepted; `None` before the first.
    last_sense_us: Option<u64>,
    /// When the last hello went out.
    last_hello: WallInstant,
    status: RobotStatus,
    started: WallInstant,
    world_heard: WallInstant,
    shutdown: bool,
}

impl Robot {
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
        let seed = derive_seed(scenario.seed, "node", u64::from(config.id));
        let node_config = mrbp_node::NodeConfig {
            team_key: config.team_key,
            epoch: config.epoch,
            ..params.node_config(seed)
        };
        node_config.validate()?;
        Ok(Self {
            own: socket.local_addr().ok(),
            routes: RouteCache::new(nav.route_cache_bytes),
            navigator: Navigator::new(space, &world, nav),
            socket,
            model,
            node_config,
            node: None,
            clock: None,
            scan: None,
            sees_goal: false,
            next_observe_us: 0,
            blocked: BlockedMemory::new(BLOCKED_HOLD_S),
            next_status_us: 0,
            last_sense_us: None,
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
        while self.clock.is_none() {
            if begun.elapsed() > JOIN_TIMEOUT {
                return Err(RobotError::NoWelcome {
                    world: self.config.world,
                    waited: JOIN_TIMEOUT,
                });
            }
            self.hello();
            let until = WallInstant::now() + HELLO_PERIOD;
            while self.clock.is_none() && WallInstant::now() < until {
                self.receive(until - WallInstant::now())?;
            }
        }
        Ok(())
    }

    /// The run: until the world's shutdown.
    fn run(&mut self) -> Result<(), RobotError> {
        while !self.shutdown {
            let silent = self.world_heard.elapsed();
            if silent > WORLD_SILENCE {
                return Err(RobotError::WorldSilent {
                    world: self.config.world,
                    silent,
                });
            }
            if self.last_sense_us.is_none() && self.last_hello.elapsed() >= HELLO_PERIOD {
                // Welcomed, but the run has not started: keep saying hello, so that the
                // world hears this robot and answers (each welcome keeps the world heard).
                self.hello();
            }
            let wait = match (&self.node, &mut self.clock) {
                (Some(node), Some(clock)) => node
                    .poll_timeout()
                    .map_or(Duration::from_millis(50), |due| clock.wall_until(due)),
                _ => Duration::from_millis(50),
            };
            self.receive(wait.min(Duration::from_millis(50)))?;
            self.timers();
        }
        self.send_status();
        Ok(())
    }

    /// Waits up to `wait` for one datagram and handles it.
    fn receive(&mut self, wait: Duration) -> Result<(), RobotError> {
        let mut buf = [0u8; MAX_DATAGRAM + 1];
        // A zero timeout means "block forever" to the socket: wait at least a little.
        let wait = wait.max(Duration::from_micros(200));
        self.socket
            .set_read_timeout(Some(wait))
            .map_err(|source| RobotError::Io {
                what: "setting the read timeout",
                source,
            })?;
        match self.socket.recv_from(&mut buf) {
            Ok((n, from)) => {
                let bytes = &buf[..n];
                if from == self.config.world {
                    self.handle_world(bytes);
                } else {
                    self.mrbp_datagram(Peer::Socket(from), bytes);
                }
                Ok(())
            }
            Err(e) if is_transient(&e) => Ok(()),
            Err(source) => Err(RobotError::Io {
                what: "receiving",
                source,
            }),
        }
    }

    fn handle_world(&mut self, bytes: &[u8]) {
        let message = match decode::<ToRobot>(bytes).and_then(|m| m.check().map(|()| m)) {
            Ok(m) => m.clamped(),
            Err(e) => {
                tracing::debug!("bad datagram from the world: {e}");
                self.status.bad_world_datagrams += 1;
                return;
            }
        };
        self.world_heard = WallInstant::now();
        match message {
            ToRobot::Welcome {
                id,
                time_us,
                time_scale,
                ..
            } if id == self.config.id && time_scale_ok(time_scale) => {
                if self.clock.is_none() {
                    self.clock = Some(SimClock::new(time_us, time_scale));
                }
            }
            ToRobot::Welcome { .. } => self.status.bad_world_datagrams += 1,
            ToRobot::Sense {
                time_us,
                pose,
                scan,
                sees_goal,
            } => self.sense(
                time_us,
                Pose::new(pose[0], pose[1], pose[2]),
                scan,
                sees_goal,
            ),
            ToRobot::Deliver { from, payload } => self.mrbp_datagram(Peer::Robot(from), &payload),
            ToRobot::Shutdown => self.shutdown = true,
        }
    }

    fn sense(
        &mut self,
        time_us: u64,
        pose: Pose,
        scan: Option<crate::protocol::Scan>,
        sees_goal: bool,
    ) {
        if !fresh(self.last_sense_us, time_us) {
            // An older sensing overtaken by a newer one: the clock never goes back.
            return;
        }
        let Some(clock) = &mut self.clock else {
            return;
        };
        clock.anchor(time_us);
        let now = clock.now();
        if !pose.is_finite() {
            self.status.bad_world_datagrams += 1;
            return;
        }
        self.last_sense_us = Some(time_us);
        if let Some(scan) = scan {
            self.scan = Some(scan.into());
            self.sees_goal = sees_goal;
        }
        if self.node.is_none() {
            // Robot ids are below the team size, checked at start.
            let node = Node::new(
                RobotId(self.config.id),
                self.node_config.clone(),
                self.model.clone(),
                now,
            );
            match node {
                Ok(node) => self.node = Some(node),
                Err(e) => tracing::error!("node: {e}"),
            }
        }
        let Some(scan) = self.scan.clone() else {
            self.to_world(&ToWorld::Drive { v: 0.0, w: 0.0 });
            return;
        };
        if time_us >= self.next_observe_us {
            self.next_observe_us = time_us.saturating_add(OBSERVE_PERIOD_US);
            let t = time_us as f64 * 1e-6;
            let o = observation(
                &self.model,
                pose,
                self.sees_goal,
                &scan,
                &mut self.blocked,
                t,
            );
            if let Some(node) = &mut self.node {
                node.observe(now, o);
            }
            self.drain();
        }
        let t = time_us as f64 * 1e-6;
        let (cmd, event) = self.navigator.command(t, pose, &scan);
        self.to_world(&ToWorld::Drive { v: cmd.v, w: cmd.w });
        if let Some(e) = event {
            let event = match e {
                NavEvent::Arrived => NetEvent::Arrived,
                NavEvent::Unreachable => NetEvent::Unreachable,
                NavEvent::Stuck(recovery) => NetEvent::Stuck(recovery),
                NavEvent::GaveWay => NetEvent::GaveWay,
            };
            self.note(time_us, event);
        }
        if time_us >= self.next_status_us {
            self.next_status_us = time_us.saturating_add(STATUS_PERIOD_US);
            self.send_status();
        }
    }

    fn mrbp_datagram(&mut self, from: Peer, bytes: &[u8]) {
        let (Some(node), Some(clock)) = (&mut self.node, &mut self.clock) else {
            return;
        };
        node.handle_datagram(clock.now(), from, bytes);
        self.drain();
    }

    fn timers(&mut self) {
        let (Some(node), Some(clock)) = (&mut self.node, &mut self.clock) else {
            return;
        };
        let now = clock.now();
        if node.poll_timeout().is_some_and(|due| due <= now) {
            node.handle_timeout(now);
        }
        self.drain();
    }

    /// Sends what the node transmits and acts on its events.
    fn drain(&mut self) {
        let (Some(node), Some(clock)) = (&mut self.node, &mut self.clock) else {
            return;
        };
        let now = clock.now();
        let mut out = Vec::new();
        while let Some(t) = node.poll_transmit(now) {
            out.push(t);
        }
        let mut events = Vec::new();
        while let Some(e) = node.poll_event() {
            events.push(e);
        }
        for t in out {
            let len = t.payload.len() as u32;
            match t.destination {
                Destination::Broadcast => {
                    self.status.beacon_bytes = len;
                    self.broadcast(t.payload);
                }
                Destination::Unicast(peer) => {
                    self.status.advice_bytes_max = self.status.advice_bytes_max.max(len);
                    self.status.advice_bytes_total += u64::from(len);
                    self.unicast(peer, t.payload);
                }
            }
        }
        let time_us = now.as_micros();
        for e in events {
            match e {
                Event::AllocationChanged { to, .. } => {
                    let target = self.model.lattice().point(LocationId(to as u32));
                    let route = self.routes.route(self.navigator.space(), target);
                    self.navigator.set_route(route, time_us as f64 * 1e-6);
                    self.status.allocation_changes += 1;
                    self.note(time_us, NetEvent::Allocation([target.x, target.y]));
                }
                Event::NeighbourUp(j) => self.note(time_us, NetEvent::NeighbourUp(j.0)),
                Event::NeighbourDown(j) => self.note(time_us, NetEvent::NeighbourDown(j.0)),
                Event::DegenerateUpdate => {}
                Event::RoleChanged { to, .. } => self.note(
                    time_us,
                    NetEvent::Role {
                        stage: to.stage(),
                        predecessor: to.predecessor().map(|p| p.0),
                    },
                ),
            }
        }
    }

    fn broadcast(&self, payload: Vec<u8>) {
        match &self.config.radio {
            RadioMode::Relay => self.to_world(&ToWorld::Radio { to: None, payload }),
            RadioMode::Direct { peers } => {
                for &p in peers.iter().filter(|&&p| Some(p) != self.own) {
                    self.send_raw(p, &payload);
                }
            }
        }
    }

    fn unicast(&self, peer: Peer, payload: Vec<u8>) {
        match peer {
            Peer::Robot(j) => self.to_world(&ToWorld::Radio {
                to: Some(j),
                payload,
            }),
            Peer::Socket(addr) => self.send_raw(addr, &payload),
        }
    }

    fn hello(&mut self) {
        self.to_world(&ToWorld::Hello { id: self.config.id });
        self.last_hello = WallInstant::now();
    }

    fn note(&self, time_us: u64, event: NetEvent) {
        self.to_world(&ToWorld::Note { time_us, event });
    }

    fn send_status(&mut self) {
        let s = self.status();
        self.status = s.clone();
        self.to_world(&ToWorld::Status(s));
    }

    /// The status now: the node's counters, this process's CPU time.
    fn status(&self) -> RobotStatus {
        let mut s = self.status.clone();
        if let Some(node) = &self.node {
            let c = node.counters();
            s.beacons_sent = c.beacons_sent;
            s.advice_sent = c.advice_sent;
            s.shares_sent = c.shares_sent;
            s.beacons_received = c.beacons_received;
            s.advice_received = c.advice_received;
            s.shares_received = c.shares_received;
            s.degenerate_updates = c.degenerate_updates;
            s.dropped = c.drops().map(|(r, n)| (format!("{r:?}"), n)).collect();
        }
        s.cpu_s = own_cpu_seconds();
        s.wall_s = self.started.elapsed().as_secs_f64();
        s
    }

    fn to_world(&self, message: &ToWorld) {
        self.send_raw(self.config.world, &encode(message));
    }

    /// Sends one datagram; a failed send is a lost datagram, as on a radio.
    fn send_raw(&self, to: SocketAddr, bytes: &[u8]) {
        if let Err(e) = self.socket.send_to(bytes, to) {
            tracing::debug!("send to {to} failed: {e}");
        }
    }
}

/// Whether a sensing at `time_us` is news after the last one accepted (at `last`): not
/// earlier.
fn fresh(last: Option<u64>, time_us: u64) -> bool {
    last.is_none_or(|l| time_us >= l)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sensing_earlier_than_the_last_is_stale_and_due_times_saturate() {
        assert!(fresh(None, 0));
        assert!(fresh(Some(100), 100));
        assert!(fresh(Some(100), u64::MAX));
        assert!(!fresh(Some(u64::MAX), 100));
        assert_eq!(u64::MAX.saturating_add(OBSERVE_PERIOD_US), u64::MAX);
    }
}
