//! The world's table of robot processes: who said hello from where, what they last asked.

use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::time::{Duration, Instant as WallInstant};

use mrbp_node::wire::ReplayWindow;
use mrbp_sim::world::VelocityCommand;

use crate::protocol::RobotStatus;

/// One robot's process as the world knows it.
#[derive(Debug, Clone, Default)]
pub struct Client {
    /// Where its datagrams come from (its latest hello).
    pub addr: Option<SocketAddr>,
    /// When it was last heard, wall clock.
    pub heard: Option<WallInstant>,
    /// Its last command and the sim time it came.
    pub command: Option<(VelocityCommand, u64)>,
    /// Its last status report.
    pub status: Option<RobotStatus>,
    /// The epochs and sequence numbers accepted from it (its replay window).
    pub window: Option<ReplayWindow>,
}

/// What an accepted hello was.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Joined {
    /// The robot's first hello, or one more from its address.
    Known,
    /// A new life of the robot, from another address, took over from a silent one.
    TakenOver,
}

/// Why a hello was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refused {
    /// The id is outside the team.
    Stranger,
    /// The robot was heard lately from another address.
    Taken,
    /// From another address, but not in a newer epoch than the robot's: no new life.
    OldLife,
}

/// Every robot's client, by id, and the reverse map from addresses.
#[derive(Debug, Clone)]
pub struct Clients {
    clients: Vec<Client>,
    by_addr: BTreeMap<SocketAddr, usize>,
}

impl Clients {
    /// A table for `robots` robots, none connected.
    pub fn new(robots: usize) -> Self {
        Self {
            clients: vec![Client::default(); robots],
            by_addr: BTreeMap::new(),
        }
    }

    /// Robot `id` said hello from `addr` in `epoch`: that is its address from now on. A
    /// restarted process (another address, a newer epoch) takes over its id once the old
    /// address has been silent for `silence`. Refused for an id outside the team, one heard
    /// from another address within `silence` (nobody takes over a live robot's stream), or
    /// another address in an epoch not newer than the robot's.
    pub fn hello(
        &mut self,
        id: u32,
        addr: SocketAddr,
        epoch: u32,
        now: WallInstant,
        silence: Duration,
    ) -> Result<Joined, Refused> {
        let i = id as usize;
        let Some(client) = self.clients.get_mut(i) else {
            return Err(Refused::Stranger);
        };
        let joined = match client.addr {
            Some(a) if a != addr => {
                let live = client
                    .heard
                    .is_some_and(|h| now.saturating_duration_since(h) <= silence);
                if live {
                    return Err(Refused::Taken);
                }
                if client.window.is_some_and(|w| epoch <= w.epoch()) {
                    return Err(Refused::OldLife);
                }
                // A new life: its sequence numbers start again.
                client.window = None;
                self.by_addr.remove(&a);
                Joined::TakenOver
            }
            _ => Joined::Known,
        };
        client.addr = Some(addr);
        self.by_addr.insert(addr, i);
        client.heard = Some(now);
        Ok(joined)
    }

    /// Marks every joined robot heard at `now`: the run starts, and nobody's silence while
    /// the world waited for the others counts against it.
    pub fn heard_all(&mut self, now: WallInstant) {
        for c in self.clients.iter_mut().filter(|c| c.addr.is_some()) {
            c.heard = Some(now);
        }
    }

    /// The robot whose address `addr` is.
    pub fn at(&self, addr: SocketAddr) -> Option<usize> {
        self.by_addr.get(&addr).copied()
    }

    /// Robot `i`'s entry. Panics if `i` is not a robot.
    pub fn get(&self, i: usize) -> &Client {
        &self.clients[i]
    }

    /// Robot `i`'s entry, to change. Panics if `i` is not a robot.
    pub fn get_mut(&mut self, i: usize) -> &mut Client {
        &mut self.clients[i]
    }

    /// Robots that have said hello.
    pub fn joined(&self) -> usize {
        self.clients.iter().filter(|c| c.addr.is_some()).count()
    }

    /// Every robot's last status, in id order.
    pub fn statuses(&self) -> impl Iterator<Item = Option<&RobotStatus>> {
        self.clients.iter().map(|c| c.status.as_ref())
    }

    /// MRBP messages (advice and shares) sent over the team, as last reported: what the
    /// simulator counts as a message.
    pub fn messages(&self) -> u64 {
        self.statuses().flatten().fold(0, |acc: u64, s| {
            acc.saturating_add(s.node.advice_sent)
                .saturating_add(s.node.shares_sent)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SILENCE: Duration = Duration::from_secs(2);

    #[test]
    fn a_live_robot_keeps_its_address_a_silent_one_can_be_taken_over() {
        let t0 = WallInstant::now();
        let mut c = Clients::new(2);
        assert_eq!(c.hello(0, addr(4000), 10, t0, SILENCE), Ok(Joined::Known));
        c.get_mut(0).window = Some(ReplayWindow::first(10, 0));
        assert_eq!(
            c.hello(0, addr(4000), 10, t0, SILENCE),
            Ok(Joined::Known),
            "again, same address"
        );
        assert_eq!(
            c.hello(0, addr(5000), 11, t0 + Duration::from_secs(1), SILENCE),
            Err(Refused::Taken)
        );
        assert_eq!(c.get(0).addr, Some(addr(4000)));
        assert_eq!(c.at(addr(4000)), Some(0));
        assert_eq!(c.at(addr(5000)), None);
        assert_eq!(
            c.hello(2, addr(5000), 11, t0, SILENCE),
            Err(Refused::Stranger)
        );
        let later = t0 + Duration::from_secs(3);
        assert_eq!(
            c.hello(0, addr(5000), 10, later, SILENCE),
            Err(Refused::OldLife),
            "silent, but the same life"
        );
        assert_eq!(
            c.hello(0, addr(5000), 11, later, SILENCE),
            Ok(Joined::TakenOver),
            "a restart"
        );
        assert_eq!(c.get(0).window, None, "the new life's numbers start afresh");
        assert_eq!(c.at(addr(5000)), Some(0));
        assert_eq!(c.at(addr(4000)), None);
    }

    fn addr(port: u16) -> SocketAddr {
        SocketAddr::from(([127, 0, 0, 1], port))
    }

    #[test]
    fn the_start_of_the_run_resets_every_joined_robots_silence() {
        let t0 = WallInstant::now();
        let mut c = Clients::new(3);
        assert!(c.hello(0, addr(4000), 1, t0, SILENCE).is_ok());
        assert!(c
            .hello(1, addr(4001), 1, t0 + Duration::from_millis(10), SILENCE)
            .is_ok());
        let start = t0 + Duration::from_secs(5);
        c.heard_all(start);
        assert_eq!(c.get(0).heard, Some(start));
        assert_eq!(c.get(1).heard, Some(start));
        assert_eq!(
            c.get(2).heard,
            None,
            "a robot that never joined stays unheard"
        );
    }

    #[test]
    fn forged_huge_message_counts_saturate() {
        let mut c = Clients::new(2);
        for i in 0..2 {
            let mut status = RobotStatus::default();
            status.node.advice_sent = u64::MAX;
            c.get_mut(i).status = Some(status);
        }
        assert_eq!(c.messages(), u64::MAX);
    }
}
