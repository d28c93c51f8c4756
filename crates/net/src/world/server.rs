//! The world server's loop: receive until the next step is due, step, sense, measure.

use std::net::{SocketAddr, UdpSocket};
use std::sync::Arc;
use std::time::{Duration, Instant as WallInstant};

use mrbp_cos::{ChainOfSight, GoalsInView, Point};
use mrbp_node::wire::TeamKey;
use mrbp_sim::radio::{self, Radio};
use mrbp_sim::trial::{Counts, Measurement, Progress, SAMPLE_PERIOD_S};
use mrbp_sim::world::{SweepCache, VelocityCommand, World};
use mrbp_sim::{derive_seed, Scenario};

use super::clients::{Clients, Joined, Refused};
use super::ProcessFaults;
use super::{
    ServerStats, WorldConfig, WorldOutcome, WorldServerError, ROBOT_SILENCE, START_TIMEOUT,
};
use crate::clock::time_scale_ok;
use crate::cpu::own_cpu_seconds;
use crate::progress::{Tick, WorldLine};
use crate::protocol::{Link, NetEvent, RobotStatus, Seal, ToRobot, ToWorld, MAX_DATAGRAM};
use crate::transient::is_transient;

/// Sim microseconds a velocity command stays in force without a new one (a watchdog).
const COMMAND_HOLD_US: u64 = 500_000;
/// Wall time the server keeps listening for last statuses after the shutdown.
const LAST_WORDS: Duration = Duration::from_millis(400);

/// A bound world server, ready to run.
pub struct WorldServer<'a> {
    scenario: &'a Scenario,
    config: WorldConfig,
    socket: UdpSocket,
    /// The world's end of the link to the robots.
    link: Link,
    world: World,
    radio: Radio,
    clients: Clients,
    measurement: Measurement,
    process_faults: ProcessFaults,
    stats: ServerStats,
    scan_period: u64,
    /// Each robot's last sweep of the map, reused while it stands still.
    sweeps: Vec<SweepCache>,
}

impl<'a> WorldServer<'a> {
    /// Binds the socket and places the bodies at the scenario's poses.
    pub fn bind(
        scenario: &'a Scenario,
        model: Arc<ChainOfSight>,
        config: WorldConfig,
    ) -> Result<Self, WorldServerError> {
        if !time_scale_ok(config.time_scale) {
            return Err(WorldServerError::TimeScale(config.time_scale));
        }
        if let Some(d) = config.duration_s.filter(|d| !(d.is_finite() && *d > 0.0)) {
            return Err(WorldServerError::Duration(d));
        }
        let params = &scenario.mrbp;
        let body = params.world_config();
        let world = World::new(scenario.map.clone(), body, &scenario.poses)?;
        let n = world.len();
        let radio = Radio::new(
            scenario.radio.clone(),
            n,
            derive_seed(scenario.seed, "radio", 0),
        )?;
        let socket = UdpSocket::bind(config.listen).map_err(|source| WorldServerError::Bind {
            addr: config.listen,
            cause: source,
        })?;
        let wc = world.config();
        let scan_period = (1.0 / (wc.laser.rate_hz * wc.dt_s)).round().max(1.0) as u64;
        Ok(Self {
            scenario,
            socket,
            link: Link::new(config.team_key.map(TeamKey::new), config.epoch),
            radio,
            clients: Clients::new(n),
            measurement: Measurement::new(scenario, model, &world, config.frame_period_s),
            process_faults: ProcessFaults::new(&config.freezes, &config.restarts),
            stats: ServerStats {
                radio: if config.relay { "relay" } else { "direct" }.into(),
                time_scale: config.time_scale,
                ..ServerStats::default()
            },
            scan_period,
            sweeps: vec![SweepCache::default(); scenario.poses.len()],
            world,
            config,
        })
    }

    /// Where the server listens.
    pub fn local_addr(&self) -> Result<SocketAddr, WorldServerError> {
        self.socket
            .local_addr()
            .map_err(|source| WorldServerError::Io {
                what: "reading the local address",
                cause: source,
            })
    }

    /// Runs to the end: waits for the robots, steps the world for the run's duration, shuts
    /// the robots down and returns what was measured. `line` gets every progress line;
    /// `watch` the run so far at every sample (frames and events, no beliefs: those are in
    /// the robots' processes), for a live view.
    pub fn run(
        mut self,
        mut line: impl FnMut(&WorldLine),
        mut watch: impl FnMut(&Progress<'_>),
    ) -> Result<WorldOutcome, WorldServerError> {
        self.wait_for_robots()?;
        // Nobody was heard from while the world only listened for hellos: the silence of a
        // robot that joined early is not a death.
        self.clients.heard_all(WallInstant::now());
        line(&WorldLine::Started {
            joined: self.clients.joined() as u32,
        });
        let duration = self.config.duration_s.unwrap_or(self.scenario.duration_s);
        let dt = self.world.config().dt_s;
        let period = Duration::from_secs_f64(dt / self.config.time_scale);
        let steps = (duration / dt).round() as u64;
        let tick_every = (0.5 / dt).round().max(1.0) as u64;
        let sample_every = (SAMPLE_PERIOD_S / dt).round().max(1.0) as u64;
        let began = WallInstant::now();
        let mut due = began;
        for k in 0..steps {
            self.receive_until(due)?;
            for fault in self.step() {
                line(&fault);
            }
            if k % tick_every == 0 {
                line(&WorldLine::Tick(self.tick()));
            }
            if k % sample_every == 0 || k + 1 == steps {
                watch(&Progress {
                    t: self.world.time(),
                    frames: self.measurement.frames(),
                    events: self.measurement.events(),
                    beliefs: &[],
                });
            }
            due += period;
            let now = WallInstant::now();
            if now > due + period {
                // Behind by more than a step: count it and do not try to catch up in a burst.
                self.stats.late_steps += 1;
                due = now;
            }
        }
        self.stats.wall_s = began.elapsed().as_secs_f64();
        self.shutdown()?;
        let outcome = self.finish();
        line(&WorldLine::Finished {
            success: outcome.report.success,
        });
        Ok(outcome)
    }

    fn wait_for_robots(&mut self) -> Result<(), WorldServerError> {
        let began = WallInstant::now();
        while self.clients.joined() < self.world.len() && began.elapsed() < START_TIMEOUT {
            self.receive_until(WallInstant::now() + Duration::from_millis(100))?;
        }
        Ok(())
    }

    /// Tells every robot the run is over, again and again while their last statuses come in
    /// (a robot whose receive buffer is full would miss a single word).
    fn shutdown(&mut self) -> Result<(), WorldServerError> {
        let until = WallInstant::now() + LAST_WORDS;
        while WallInstant::now() < until {
            for i in 0..self.world.len() {
                let token = self.config.control_token;
                self.send(i, &ToRobot::Shutdown { token });
            }
            self.receive_until(WallInstant::now() + Duration::from_millis(50))?;
        }
        Ok(())
    }

    /// Handles datagrams until `deadline`.
    fn receive_until(&mut self, deadline: WallInstant) -> Result<(), WorldServerError> {
        let mut buf = [0u8; MAX_DATAGRAM + 1];
        loop {
            let now = WallInstant::now();
            if now >= deadline {
                return Ok(());
            }
            let wait = (deadline - now).max(Duration::from_micros(100));
            self.socket
                .set_read_timeout(Some(wait))
                .map_err(|source| WorldServerError::Io {
                    what: "setting the read timeout",
                    cause: source,
                })?;
            match self.socket.recv_from(&mut buf) {
                Ok((n, from)) => {
                    self.stats.datagrams_received += 1;
                    self.datagram(from, &buf[..n]);
                }
                Err(e) if is_transient(&e) => {}
                Err(source) => {
                    return Err(WorldServerError::Io {
                        what: "receiving",
                        cause: source,
                    })
                }
            }
        }
    }

    fn datagram(&mut self, from: SocketAddr, bytes: &[u8]) {
        let Some((seal, message)) = self.link.open::<ToWorld>(bytes, from) else {
            return;
        };
        let now = WallInstant::now();
        match message {
            ToWorld::Hello { id } => self.hello(id, from, seal, now),
            message => {
                let Some(i) = self.clients.at(from) else {
                    self.stats.stranger_datagrams += 1;
                    return;
                };
                if !self.link.admit(&mut self.clients.get_mut(i).window, seal) {
                    return;
                }
                self.clients.get_mut(i).heard = Some(now);
                self.handle_robot(i, message);
            }
        }
    }

    /// A hello: registers (or re-registers) the robot's address, and welcomes it.
    fn hello(&mut self, id: u32, from: SocketAddr, seal: Seal, now: WallInstant) {
        let i = id as usize;
        if i >= self.world.len() || !self.world.alive(i) {
            self.stats.stranger_datagrams += 1;
            return;
        }
        match self.clients.hello(id, from, seal.epoch, now, ROBOT_SILENCE) {
            Ok(Joined::Known) => {}
            Ok(Joined::TakenOver) => self.stats.takeovers += 1,
            Err(Refused::Stranger) => {
                self.stats.stranger_datagrams += 1;
                return;
            }
            Err(Refused::Taken | Refused::OldLife) => {
                self.stats.refused_hellos += 1;
                return;
            }
        }
        if !self.link.admit(&mut self.clients.get_mut(i).window, seal) {
            return;
        }
        let welcome = ToRobot::Welcome {
            id,
            time_us: self.world.time_us(),
            dt_us: (self.world.config().dt_s * 1e6).round() as u64,
            time_scale: self.config.time_scale,
            robots: self.world.len() as u32,
        };
        self.send(i, &welcome);
    }

    fn handle_robot(&mut self, i: usize, message: ToWorld) {
        let now_us = self.world.time_us();
        match message {
            ToWorld::Drive { v, w } => {
                self.clients.get_mut(i).command = Some((VelocityCommand::new(v, w), now_us));
            }
            ToWorld::Status(s) => self.clients.get_mut(i).status = Some(s),
            ToWorld::Note { time_us, event } => self.note(i, time_us, event),
            ToWorld::Radio { to, payload } => {
                if !self.config.relay {
                    self.stats.misrouted_datagrams += 1;
                    return;
                }
                let to = match to {
                    None => radio::Destination::Broadcast,
                    Some(j) => radio::Destination::Unicast(j as usize),
                };
                let positions = self.world.positions();
                if self.radio.send(now_us, i, to, payload, &positions).is_err() {
                    self.stats.misrouted_datagrams += 1;
                }
            }
            ToWorld::Hello { .. } => {}
        }
    }

    fn note(&mut self, i: usize, time_us: u64, event: NetEvent) {
        // A robot's clock may run a little ahead of the world's; never log the future.
        let t = time_us.min(self.world.time_us()) as f64 * 1e-6;
        match event {
            NetEvent::Allocation([x, y]) => self.measurement.allocation(t, i, Point::new(x, y)),
            event => self.measurement.log(t, Some(i), event.kind()),
        }
    }

    fn kill(&mut self, i: usize) {
        if !self.world.alive(i) {
            return;
        }
        self.world.kill(i);
        // `i` is a robot of this radio.
        let _ = self.radio.kill(i);
        self.measurement.killed(self.world.time(), i);
    }

    /// The state now, for the progress line.
    fn tick(&self) -> Tick {
        let ids = |robots: &[usize]| robots.iter().map(|&r| r as u32).collect();
        Tick {
            t: self.world.time(),
            chain: self.measurement.chain().map(ids),
            formed: self.measurement.formed(),
            recovered: self.measurement.recovered(),
            messages: self.clients.messages(),
        }
    }

    /// One step: the faults due, radio deliveries, commands (a robot silent for longer than
    /// a command holds stands still), physics, sensing, measurements. Returns the faults'
    /// lines: the robots killed (their processes must die too), and the process faults for
    /// the launcher to carry out.
    fn step(&mut self) -> Vec<WorldLine> {
        let t = self.world.time();
        let mut lines = Vec::new();
        for victim in self.measurement.kills_due(&self.world) {
            self.kill(victim);
            let robot = victim as u32;
            lines.push(WorldLine::Killed { robot, t });
        }
        for f in self.process_faults.due(&self.world, &mut self.measurement) {
            lines.push(match f.for_s {
                Some(for_s) => WorldLine::Freeze {
                    robot: f.robot,
                    t,
                    for_s,
                },
                None => WorldLine::Restart { robot: f.robot, t },
            });
            self.stats.process_faults.push(f);
        }
        let now_us = self.world.time_us();
        while let Some(d) = self.radio.poll(now_us) {
            self.send(
                d.to,
                &ToRobot::Deliver {
                    from: d.from as u32,
                    payload: d.payload.to_vec(),
                },
            );
        }
        let n = self.world.len();
        let mut commands = vec![VelocityCommand::STOP; n];
        for (i, cmd) in commands.iter_mut().enumerate() {
            if let Some((command, at)) = self.clients.get(i).command {
                if now_us.saturating_sub(at) <= COMMAND_HOLD_US {
                    *cmd = command;
                }
            }
        }
        let report = self.world.step(&commands);
        let step = self.world.steps();
        for i in 0..n {
            if !self.world.alive(i) || self.clients.get(i).addr.is_none() {
                continue;
            }
            let scan_due = (step + i as u64) % self.scan_period == 0;
            let scan = scan_due.then(|| self.world.scan_reusing(i, &mut self.sweeps[i]).into());
            let p = self.world.pose(i);
            let sense = ToRobot::Sense {
                time_us: self.world.time_us(),
                pose: [p.x, p.y, p.theta],
                goals_seen: match scan_due {
                    true => self.world.goals_seen(i, &self.scenario.goals),
                    false => GoalsInView::none(),
                },
                scan,
            };
            let len = self.send(i, &sense);
            if scan_due {
                self.stats.sense_bytes = self.stats.sense_bytes.max(len);
            }
        }
        let messages = self.clients.messages();
        self.measurement.after_step(&self.world, &report, messages);
        lines
    }

    /// Sends `message` to robot `i`, if it has said hello; returns the datagram's length.
    fn send(&mut self, i: usize, message: &ToRobot) -> usize {
        let Some(addr) = self.clients.get(i).addr else {
            return 0;
        };
        let bytes = self.link.seal(message);
        match self.socket.send_to(&bytes, addr) {
            Ok(_) => self.stats.datagrams_sent += 1,
            Err(e) => tracing::debug!("send to robot {i} at {addr} failed: {e}"),
        }
        bytes.len()
    }

    fn finish(mut self) -> WorldOutcome {
        let statuses: Vec<_> = self.clients.statuses().map(|s| s.cloned()).collect();
        let reported = statuses.iter().flatten();
        let mut counts = Counts::default();
        for st in reported.clone() {
            add_status(&mut counts, st);
        }
        if self.config.relay {
            let r = self.radio.counters();
            counts.datagrams_delivered = r.delivered;
            counts.datagrams_dropped_by_radio = r.dropped_total();
            counts.bytes_sent = r.bytes_sent;
        } else {
            // Counters come from the robots: a forged one saturates, it does not overflow.
            counts.datagrams_delivered = reported.clone().fold(0u64, |acc, st| {
                acc.saturating_add(st.node.beacons_received)
                    .saturating_add(st.node.advice_received)
            });
            counts.datagrams_dropped_by_radio = reported
                .clone()
                .fold(0u64, |acc, st| acc.saturating_add(st.radio_dropped));
        }
        self.stats.cpu_s = own_cpu_seconds();
        if let Some(m) = crate::resident_set() {
            (self.stats.rss_bytes, self.stats.peak_rss_bytes) = (m.now, m.peak);
        }
        self.stats.rejected = self.link.rejected().clone();
        let (report, records) = self.measurement.finish(
            self.scenario,
            &self.world,
            self.config.method.name(),
            self.clients.messages(),
            counts,
        );
        WorldOutcome {
            report,
            statuses,
            server: self.stats,
            records,
        }
    }
}

/// Adds one robot's reported counters to the run's, saturating (a robot's word is not
/// trusted to be small).
fn add_status(counts: &mut Counts, st: &RobotStatus) {
    counts.beacons_sent = counts.beacons_sent.saturating_add(st.node.beacons_sent);
    counts.degenerate_updates = counts
        .degenerate_updates
        .saturating_add(st.node.degenerate_updates);
    counts.allocation_changes = counts
        .allocation_changes
        .saturating_add(st.allocation_changes);
    counts.datagrams_dropped_by_nodes = counts
        .datagrams_dropped_by_nodes
        .saturating_add(st.node.dropped_total());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forged_huge_counters_saturate_instead_of_overflowing() {
        let node = serde_json::from_value(serde_json::json!({
            "beacons_sent": u64::MAX,
            "degenerate_updates": u64::MAX,
            "dropped": { "Truncated": u64::MAX, "BadTag": u64::MAX },
        }))
        .expect("counters as a robot could forge them");
        let st = RobotStatus {
            node,
            allocation_changes: u64::MAX,
            ..RobotStatus::default()
        };
        let mut counts = Counts::default();
        add_status(&mut counts, &st);
        add_status(&mut counts, &st);
        assert_eq!(counts.beacons_sent, u64::MAX);
        assert_eq!(counts.degenerate_updates, u64::MAX);
        assert_eq!(counts.allocation_changes, u64::MAX);
        assert_eq!(counts.datagrams_dropped_by_nodes, u64::MAX);
    }
}
