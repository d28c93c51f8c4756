//! Direct mode's radio: the scenario's `[radio]` loss, duplication, latency, jitter and
//! reordering applied by the sender, from a generator seeded by the scenario's seed and the
//! robot's id, before the datagrams go onto real sockets. It is the simulator's own
//! [`Radio`] medium, with this robot the only sender, so that a run over UDP can be as lossy
//! as a simulated one. Range is not applied: a sender does not know where its receivers are
//! (the world relay, which does, applies it).

use std::net::SocketAddr;

use mrbp_cos::Point;
use mrbp_sim::radio::{Destination, Radio, RadioConfig, RadioCounters, RadioError};

/// One robot's side of the direct-mode medium.
#[derive(Debug)]
pub struct DirectRadio {
    radio: Radio,
    peers: Vec<SocketAddr>,
    me: usize,
    /// Every robot at one point: range is not judged here.
    nowhere: Vec<Point>,
}

impl DirectRadio {
    /// Robot `me` among `peers` (every robot's address, `me`'s included), with `config`'s
    /// faults drawn from `seed`.
    pub fn new(
        config: RadioConfig,
        peers: Vec<SocketAddr>,
        me: usize,
        seed: u64,
    ) -> Result<Self, RadioError> {
        let config = RadioConfig {
            range_m: None,
            ..config
        };
        let radio = Radio::new(config, peers.len(), seed)?;
        Ok(Self {
            radio,
            nowhere: vec![Point::default(); peers.len()],
            peers,
            me,
        })
    }

    /// Hands a datagram to the medium at sim time `now_us`: to every other robot, or to the
    /// robot at `to`. `false` when `to` is no robot's address (the caller sends it as it is).
    pub fn send(&mut self, now_us: u64, to: Option<SocketAddr>, payload: Vec<u8>) -> bool {
        let destination = match to {
            None => Destination::Broadcast,
            Some(addr) => match self.peers.iter().position(|&p| p == addr) {
                Some(j) if j != self.me => Destination::Unicast(j),
                _ => return false,
            },
        };
        // `me` and every index are robots of this medium, and `nowhere` has one point each.
        self.radio
            .send(now_us, self.me, destination, payload, &self.nowhere)
            .is_ok()
    }

    /// The next copy due by `now_us` and the address it goes to.
    pub fn poll(&mut self, now_us: u64) -> Option<(SocketAddr, Vec<u8>)> {
        let d = self.radio.poll(now_us)?;
        Some((self.peers[d.to], d.payload.to_vec()))
    }

    /// When the next copy falls due, sim microseconds.
    pub fn next_due_us(&self) -> Option<u64> {
        self.radio.next_delivery_us()
    }

    /// What the medium did so far.
    pub fn counters(&self) -> RadioCounters {
        self.radio.counters()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn peers() -> Vec<SocketAddr> {
        (0..4)
            .map(|k| SocketAddr::from(([127, 0, 0, 1], 4000 + k)))
            .collect()
    }

    #[test]
    fn loss_takes_its_share_of_the_copies_and_the_seed_fixes_which() {
        let config = RadioConfig {
            loss: 0.3,
            ..RadioConfig::default()
        };
        let run = |seed| {
            let mut radio = DirectRadio::new(config.clone(), peers(), 1, seed).unwrap();
            for k in 0..1000 {
                assert!(radio.send(k * 1000, None, vec![k as u8]));
            }
            let got: Vec<(SocketAddr, Vec<u8>)> =
                std::iter::from_fn(|| radio.poll(u64::MAX)).collect();
            got
        };
        let a = run(7);
        let share = a.len() as f64 / 3000.0;
        assert!((share - 0.7).abs() < 0.03, "{share} of the copies arrived");
        assert!(a.iter().all(|(to, _)| *to != peers()[1]), "never to itself");
        assert_eq!(a, run(7));
        assert_ne!(a, run(8));
    }

    #[test]
    fn latency_holds_a_copy_back_and_strangers_are_not_robots() {
        let config = RadioConfig {
            latency_s: 0.05,
            ..RadioConfig::default()
        };
        let mut radio = DirectRadio::new(config, peers(), 0, 1).unwrap();
        assert!(radio.send(1_000, Some(peers()[2]), vec![9]));
        assert_eq!(radio.poll(50_999), None);
        assert_eq!(radio.next_due_us(), Some(51_000));
        assert_eq!(radio.poll(51_000), Some((peers()[2], vec![9])));
        let stranger = SocketAddr::from(([127, 0, 0, 1], 9999));
        assert!(!radio.send(2_000, Some(stranger), vec![1]));
        assert!(
            !radio.send(2_000, Some(peers()[0]), vec![1]),
            "not to itself"
        );
    }
}
