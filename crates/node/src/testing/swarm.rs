//! N nodes over an in-memory network, driven on a simulated clock.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::Arc;
use std::time::Duration;

use mrbp_bp::AllocationModel;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{NetworkConfig, NetworkStats};
use crate::{ConfigError, Destination, Event, Instant, Node, NodeConfig, RobotId};

/// A datagram on its way: due time, a tie-breaking serial number, recipient, sender, bytes.
type InFlight = Reverse<(Instant, u64, usize, RobotId, Vec<u8>)>;

/// A team of nodes (node `i` has id `RobotId(i)` and address `RobotId(i)`) on an in-memory
/// network with seeded faults. Everything is a function of the configurations' seeds: a run
/// repeats bit for bit.
pub struct Swarm<M: AllocationModel> {
    nodes: Vec<Node<M, RobotId>>,
    running: Vec<bool>,
    groups: Vec<u32>,
    network: NetworkConfig,
    rng: ChaCha8Rng,
    now: Instant,
    in_flight: BinaryHeap<InFlight>,
    serial: u64,
    events: Vec<(Instant, RobotId, Event)>,
    stats: NetworkStats,
}

impl<M: AllocationModel> Swarm<M> {
    /// One node per configuration, all started at time zero.
    pub fn new(
        model: Arc<M>,
        configs: Vec<NodeConfig>,
        network: NetworkConfig,
    ) -> Result<Self, ConfigError> {
        let nodes = configs
            .into_iter()
            .enumerate()
            .map(|(i, c)| Node::new(RobotId(i as u32), c, model.clone(), Instant::ZERO))
            .collect::<Result<Vec<_>, _>>()?;
        let n = nodes.len();
        Ok(Self {
            nodes,
            running: vec![true; n],
            groups: vec![0; n],
            rng: ChaCha8Rng::seed_from_u64(network.seed),
            network,
            now: Instant::ZERO,
            in_flight: BinaryHeap::new(),
            serial: 0,
            events: Vec::new(),
            stats: NetworkStats::default(),
        })
    }

    /// The simulated time.
    pub fn now(&self) -> Instant {
        self.now
    }

    /// Node `i`.
    pub fn node(&self, i: usize) -> &Node<M, RobotId> {
        &self.nodes[i]
    }

    /// Every node, stopped ones included.
    pub fn nodes(&self) -> &[Node<M, RobotId>] {
        &self.nodes
    }

    /// Whether node `i` still runs.
    pub fn is_running(&self, i: usize) -> bool {
        self.running[i]
    }

    /// Every event so far, with its time and node.
    pub fn events(&self) -> &[(Instant, RobotId, Event)] {
        &self.events
    }

    /// What the network did so far.
    pub fn network_stats(&self) -> NetworkStats {
        self.stats
    }

    /// The allocation of every running node; `None` for stopped or unallocated ones.
    pub fn allocations(&self) -> Vec<Option<usize>> {
        self.nodes
            .iter()
            .zip(&self.running)
            .map(|(n, &r)| if r { n.allocation() } else { None })
            .collect()
    }

    /// Advice messages sent by all nodes so far.
    pub fn advice_sent(&self) -> u64 {
        self.nodes.iter().map(|n| n.counters().advice_sent).sum()
    }

    /// Gives node `i` an observation now.
    pub fn observe(&mut self, i: usize, observation: M::Observation) {
        let now = self.now;
        self.nodes[i].observe(now, observation);
        self.flush(i);
    }

    /// Stops node `i` for good: it neither sends nor receives again.
    pub fn stop(&mut self, i: usize) {
        self.running[i] = false;
    }

    /// Splits the network: a datagram passes only between nodes with the same group label.
    pub fn partition(&mut self, groups: &[u32]) {
        for (g, &label) in self.groups.iter_mut().zip(groups) {
            *g = label;
        }
    }

    /// Heals every partition.
    pub fn heal(&mut self) {
        self.groups.fill(0);
    }

    /// Runs until the simulated clock reaches `until`; returns the steps taken.
    pub fn drive(&mut self, until: Instant) -> usize {
        let mut steps = 0;
        while self.step(until) {
            steps += 1;
        }
        self.now = self.now.max(until);
        steps
    }

    /// Runs at most `max_steps` steps (one step is one instant at which something happens);
    /// returns the steps taken, fewer if nothing is left to happen.
    pub fn drive_bounded(&mut self, max_steps: usize) -> usize {
        let end = Instant::from_micros(u64::MAX);
        (0..max_steps).take_while(|_| self.step(end)).count()
    }

    /// Runs until `done` holds (checked after every step) or the clock reaches `until`;
    /// returns the time `done` first held.
    pub fn drive_until(
        &mut self,
        until: Instant,
        mut done: impl FnMut(&Self) -> bool,
    ) -> Option<Instant> {
        if done(self) {
            return Some(self.now);
        }
        while self.step(until) {
            if done(self) {
                return Some(self.now);
            }
        }
        self.now = self.now.max(until);
        None
    }

    /// Advances to the next instant at which a datagram lands or a timer fires, if it is not
    /// after `until`, and runs everything due then.
    fn step(&mut self, until: Instant) -> bool {
        let next_datagram = self.in_flight.peek().map(|Reverse(f)| f.0);
        let next_timer = self
            .nodes
            .iter()
            .zip(&self.running)
            .filter(|(_, &r)| r)
            .filter_map(|(n, _)| n.poll_timeout())
            .min();
        let next = match (next_datagram, next_timer) {
            (Some(a), Some(b)) => a.min(b),
            (a, b) => match a.or(b) {
                Some(t) => t,
                None => return false,
            },
        };
        if next > until {
            return false;
        }
        self.now = self.now.max(next);
        let now = self.now;
        while let Some(Reverse((due, ..))) = self.in_flight.peek() {
            if *due > now {
                break;
            }
            // The peek above saw an entry, so the pop returns it.
            let Some(Reverse((_, _, to, from, bytes))) = self.in_flight.pop() else {
                break;
            };
            if self.running[to] {
                self.stats.delivered += 1;
                self.nodes[to].handle_datagram(now, from, &bytes);
                self.flush(to);
            }
        }
        for i in 0..self.nodes.len() {
            if self.running[i] && self.nodes[i].poll_timeout().is_some_and(|t| t <= now) {
                self.nodes[i].handle_timeout(now);
                self.flush(i);
            }
        }
        true
    }

    /// Sends what node `i` wants to send and records its events.
    fn flush(&mut self, i: usize) {
        let now = self.now;
        let from = RobotId(i as u32);
        while let Some(t) = self.nodes[i].poll_transmit(now) {
            match t.destination {
                Destination::Broadcast => {
                    for to in 0..self.nodes.len() {
                        if to != i {
                            self.route(from, to, &t.payload);
                        }
                    }
                }
                Destination::Unicast(RobotId(to)) => {
                    if let Some(to) = usize::try_from(to).ok().filter(|&to| to < self.nodes.len()) {
                        self.route(from, to, &t.payload);
                    }
                }
            }
        }
        while let Some(e) = self.nodes[i].poll_event() {
            self.events.push((now, from, e));
        }
    }

    /// Puts one copy of a datagram on its way to node `to`, or loses it.
    fn route(&mut self, from: RobotId, to: usize, payload: &[u8]) {
        self.stats.sent += 1;
        if !self.running[to] || self.groups[to] != self.groups[from.0 as usize] {
            self.stats.cut += 1;
            return;
        }
        if self.rng.random_bool(self.network.loss.clamp(0.0, 1.0)) {
            self.stats.lost += 1;
            return;
        }
        let copies = if self.rng.random_bool(self.network.duplicate.clamp(0.0, 1.0)) {
            self.stats.duplicated += 1;
            2
        } else {
            1
        };
        for _ in 0..copies {
            let jitter = self.network.jitter.as_micros() as u64;
            let extra = if jitter > 0 {
                self.rng.random_range(0..=jitter)
            } else {
                0
            };
            let due = self.now + self.network.latency + Duration::from_micros(extra);
            self.serial += 1;
            self.in_flight
                .push(Reverse((due, self.serial, to, from, payload.to_vec())));
        }
    }
}
