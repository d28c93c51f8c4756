//! The medium itself: the queue of datagrams in flight and the rules of who hears what.

use super::config::Checked;
use super::{RadioConfig, RadioCounters, RadioError, RadioFault};
use mrbp_cos::Point;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;
use std::sync::Arc;

/// Who a datagram is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Destination {
    /// Every other robot (each in range gets its own copy).
    Broadcast,
    /// One robot, by index.
    Unicast(usize),
}

/// A datagram handed to its receiver.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Delivery {
    /// When it arrived, microseconds.
    pub at_us: u64,
    /// Sender's index.
    pub from: usize,
    /// Receiver's index.
    pub to: usize,
    /// The bytes, as sent: shared by every copy of a broadcast.
    pub payload: Arc<[u8]>,
}

/// A copy in flight, ordered by delivery time and then by queueing order.
#[derive(Debug, Clone, PartialEq, Eq)]
struct InFlight {
    seq: u64,
    delivery: Delivery,
}

impl Ord for InFlight {
    fn cmp(&self, other: &Self) -> Ordering {
        (self.delivery.at_us, self.seq).cmp(&(other.delivery.at_us, other.seq))
    }
}

impl PartialOrd for InFlight {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The radio medium between `robots` robots. Call order: `send` whenever a
/// node transmits, `poll` until it returns `None` each time the simulation's clock moves.
#[derive(Debug, Clone)]
pub struct Radio {
    cfg: Checked,
    rng: ChaCha8Rng,
    queue: BinaryHeap<Reverse<InFlight>>,
    seq: u64,
    alive: Vec<bool>,
    faults: Vec<RadioFault>,
    counters: RadioCounters,
}

impl Radio {
    /// A medium for `robots` robots, every random choice drawn from `seed`.
    pub fn new(config: RadioConfig, robots: usize, seed: u64) -> Result<Self, RadioError> {
        Ok(Self {
            cfg: config.check()?,
            rng: ChaCha8Rng::seed_from_u64(seed),
            queue: BinaryHeap::new(),
            seq: 0,
            alive: vec![true; robots],
            faults: Vec::new(),
            counters: RadioCounters::default(),
        })
    }

    // ---- getters ----

    /// Running totals.
    pub fn counters(&self) -> RadioCounters {
        self.counters
    }

    /// Copies still in flight.
    pub fn in_flight(&self) -> usize {
        self.queue.len()
    }

    /// When the next copy arrives, if any is in flight.
    pub fn next_delivery_us(&self) -> Option<u64> {
        self.queue.peek().map(|Reverse(f)| f.delivery.at_us)
    }

    // ---- commands ----

    /// Add a fault; it applies to datagrams sent while it is active.
    pub fn add_fault(&mut self, fault: RadioFault) {
        self.faults.push(fault);
    }

    /// Kill robot `i`: from now on it neither sends nor receives (copies already in flight
    /// to it are dropped on arrival).
    pub fn kill(&mut self, i: usize) -> Result<(), RadioError> {
        self.check_robot(i)?;
        self.alive[i] = false;
        Ok(())
    }

    /// Hand a datagram from robot `from` to the medium at `now_us`; `positions[i]` is where
    /// robot `i` stands (range is judged at send time). Each copy is decided at once: dropped
    /// (dead receiver, out of range, partitioned, lost) or queued for `latency + jitter
    /// (+ reorder delay) (+ fault delay)`, perhaps twice.
    pub fn send(
        &mut self,
        now_us: u64,
        from: usize,
        to: Destination,
        payload: Vec<u8>,
        positions: &[Point],
    ) -> Result<(), RadioError> {
        let robots = self.alive.len();
        self.check_robot(from)?;
        if positions.len() != robots {
            return Err(RadioError::WrongPositionCount {
                got: positions.len(),
                robots,
            });
        }
        if let Destination::Unicast(j) = to {
            self.check_robot(j)?;
        }
        self.counters.sent += 1;
        if !self.alive[from] {
            self.counters.dropped_dead_sender += 1;
            return Ok(());
        }
        self.counters.bytes_sent += payload.len() as u64;
        let payload: Arc<[u8]> = payload.into();
        match to {
            Destination::Unicast(j) => self.send_copy(now_us, from, j, &payload, positions),
            Destination::Broadcast => {
                for j in (0..robots).filter(|&j| j != from) {
                    self.send_copy(now_us, from, j, &payload, positions);
                }
            }
        }
        Ok(())
    }

    // ---- outputs ----

    /// The next copy due by `now_us`, in order of delivery time, then of queueing. Copies to
    /// a robot that died in flight are dropped here.
    pub fn poll(&mut self, now_us: u64) -> Option<Delivery> {
        while self.next_delivery_us().is_some_and(|t| t <= now_us) {
            let Reverse(f) = self.queue.pop()?;
            if self.alive[f.delivery.to] {
                self.counters.delivered += 1;
                return Some(f.delivery);
            }
            self.counters.dropped_dead_receiver += 1;
        }
        None
    }

    // ---- helpers ----

    fn check_robot(&self, robot: usize) -> Result<(), RadioError> {
        if robot < self.alive.len() {
            Ok(())
        } else {
            Err(RadioError::UnknownRobot {
                robot,
                robots: self.alive.len(),
            })
        }
    }

    fn send_copy(&mut self, now: u64, from: usize, to: usize, payload: &Arc<[u8]>, at: &[Point]) {
        self.counters.copies += 1;
        if !self.alive[to] {
            self.counters.dropped_dead_receiver += 1;
            return;
        }
        if self
            .cfg
            .range_m
            .is_some_and(|r| !at[from].within(at[to], r))
        {
            self.counters.dropped_range += 1;
            return;
        }
        let active = || self.faults.iter().filter(|f| f.active(now));
        if active().any(|f| f.separates(from, to)) {
            self.counters.dropped_partition += 1;
            return;
        }
        let mut keep = 1.0 - self.cfg.loss;
        let mut extra = 0u64;
        for f in active() {
            match f {
                RadioFault::Drop { probability, .. } => keep *= 1.0 - probability.clamp(0.0, 1.0),
                RadioFault::Delay { extra_us, .. } => extra = extra.saturating_add(*extra_us),
                RadioFault::Partition { .. } => {}
            }
        }
        if self.chance(1.0 - keep) {
            self.counters.dropped_loss += 1;
            return;
        }
        let copies = if self.chance(self.cfg.duplicate) {
            2
        } else {
            1
        };
        self.counters.duplicated += copies - 1;
        for _ in 0..copies {
            let mut delay = self.cfg.latency_us.saturating_add(extra);
            delay = delay.saturating_add(self.uniform_us(self.cfg.jitter_us));
            if self.chance(self.cfg.reorder) {
                delay = delay.saturating_add(self.uniform_us(self.cfg.reorder_delay_us));
            }
            self.seq += 1;
            self.queue.push(Reverse(InFlight {
                seq: self.seq,
                delivery: Delivery {
                    at_us: now.saturating_add(delay),
                    from,
                    to,
                    payload: payload.clone(),
                },
            }));
        }
    }

    /// True with probability `p` (no draw when `p` is zero).
    fn chance(&mut self, p: f64) -> bool {
        p > 0.0 && self.rng.random::<f64>() < p
    }

    /// Uniform in `[0, max]` microseconds (no draw when `max` is zero).
    fn uniform_us(&mut self, max: u64) -> u64 {
        if max == 0 {
            0
        } else {
            self.rng.random_range(0..=max)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize) -> Vec<Point> {
        (0..n).map(|i| Point::new(i as f64, 0.0)).collect()
    }

    #[test]
    fn copies_arrive_in_delivery_time_order_with_ties_in_send_order() {
        let mut radio = Radio::new(RadioConfig::default(), 3, 1).unwrap();
        let at = line(3);
        radio
            .send(10, 0, Destination::Unicast(2), vec![1], &at)
            .unwrap();
        radio
            .send(5, 1, Destination::Unicast(2), vec![2], &at)
            .unwrap();
        radio
            .send(10, 1, Destination::Unicast(2), vec![3], &at)
            .unwrap();
        assert_eq!(radio.poll(2_004), None);
        let got: Vec<u8> = std::iter::from_fn(|| radio.poll(2_010))
            .map(|d| d.payload[0])
            .collect();
        assert_eq!(got, vec![2, 1, 3]);
    }

    #[test]
    fn a_dead_robot_neither_sends_nor_receives_even_in_flight() {
        let mut radio = Radio::new(RadioConfig::default(), 3, 1).unwrap();
        let at = line(3);
        radio
            .send(0, 0, Destination::Broadcast, vec![0], &at)
            .unwrap();
        radio.kill(2).unwrap();
        radio
            .send(0, 2, Destination::Broadcast, vec![0], &at)
            .unwrap();
        let got: Vec<usize> = std::iter::from_fn(|| radio.poll(u64::MAX))
            .map(|d| d.to)
            .collect();
        assert_eq!(got, vec![1]);
        let c = radio.counters();
        assert_eq!((c.dropped_dead_receiver, c.dropped_dead_sender), (1, 1));
        assert!(radio.kill(3).is_err());
    }
}
