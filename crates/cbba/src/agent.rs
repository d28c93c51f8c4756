//! One agent of the auction, sans-IO: scores, datagrams and time go in; bulletins to
//! broadcast, timeouts and the task it should do come out.

use std::collections::VecDeque;
use std::time::Duration;

use thiserror::Error;

use crate::consensus::{beats, decide, Decision};
use crate::{Bulletin, BulletinError, Claim};

/// How an agent bids and talks.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentConfig {
    /// Tasks one agent may hold at once (the bundle's length limit): 1 for a robot that
    /// stands at one place.
    pub capacity: usize,
    /// Time between two bulletins when nothing changed.
    pub heartbeat: Duration,
    /// Least time between two bulletins, however often the claims change.
    pub min_gap: Duration,
    /// A winner with no news for this long is taken for lost, and its tasks are bid for
    /// again.
    pub lost_after: Duration,
}

impl Default for AgentConfig {
    /// One task each; a bulletin every 0.5 s at least and every 0.1 s at most; a winner
    /// silent for 3 s is lost.
    fn default() -> Self {
        Self {
            capacity: 1,
            heartbeat: Duration::from_millis(500),
            min_gap: Duration::from_millis(100),
            lost_after: Duration::from_secs(3),
        }
    }
}

/// An agent that cannot be set up.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum AgentConfigError {
    /// Its id is not one of the team's.
    #[error("agent {id} is not one of a team of {agents}")]
    Id {
        /// The id.
        id: u32,
        /// The team's size.
        agents: usize,
    },
    /// It may hold no task.
    #[error("an agent's capacity must be at least 1")]
    Capacity,
    /// Its heartbeat is not longer than its least gap, or its loss timeout is shorter than
    /// two heartbeats (a single lost bulletin would lose an agent).
    #[error("timing: heartbeat {heartbeat:?} must exceed min_gap {min_gap:?}, and lost_after {lost_after:?} be at least two heartbeats")]
    Timing {
        /// The heartbeat.
        heartbeat: Duration,
        /// The least gap.
        min_gap: Duration,
        /// The loss timeout.
        lost_after: Duration,
    },
}

/// What the agent tells its driver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Event {
    /// The task the agent should do now (its bundle's first) changed; `None`: none.
    Assigned(Option<usize>),
}

/// Counts of the agent's traffic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct AgentCounters {
    /// Bulletins it sent.
    pub sent: u64,
    /// Bulletins it took in.
    pub received: u64,
    /// Datagrams it refused (malformed, forged, for another team).
    pub refused: u64,
    /// Times it took a winner for lost and freed its tasks.
    pub losses: u64,
}

/// One agent of a consensus-based bundle auction (Choi, Brunet and How 2009).
///
/// Call order, as for any sans-IO machine: feed it [`set_scores`](Self::set_scores) when its
/// value for the tasks changes, [`handle_datagram`](Self::handle_datagram) for every
/// bulletin heard, [`handle_timeout`](Self::handle_timeout) when
/// [`poll_timeout`](Self::poll_timeout) is due; then broadcast everything
/// [`poll_transmit`](Self::poll_transmit) gives and act on [`poll_event`](Self::poll_event).
///
/// The bundle phase adds, while the bundle has room, the task of the highest score that
/// the agent's bid would win; the consensus phase merges each neighbour's bulletin task by
/// task ([`decide`]) and releases the bundle from the first task the agent was outbid on.
/// Bids, once placed, stand until outbid or released: scores only decide new bids.
#[derive(Debug, Clone)]
pub struct Agent {
    id: u32,
    config: AgentConfig,
    claims: Vec<Claim>,
    heard_us: Vec<Option<u64>>,
    scores: Vec<Option<f64>>,
    bundle: Vec<usize>,
    assigned: Option<usize>,
    changed: bool,
    last_sent_us: Option<u64>,
    next_heartbeat_us: u64,
    events: VecDeque<Event>,
    counters: AgentCounters,
}

impl Agent {
    /// Agent `id` of a team of `agents` bidding on `tasks` tasks, started at `now_us`.
    pub fn new(
        id: u32,
        agents: usize,
        tasks: usize,
        config: AgentConfig,
        now_us: u64,
    ) -> Result<Self, AgentConfigError> {
        if id as usize >= agents {
            return Err(AgentConfigError::Id { id, agents });
        }
        if config.capacity == 0 {
            return Err(AgentConfigError::Capacity);
        }
        if config.heartbeat <= config.min_gap || config.lost_after < 2 * config.heartbeat {
            return Err(AgentConfigError::Timing {
                heartbeat: config.heartbeat,
                min_gap: config.min_gap,
                lost_after: config.lost_after,
            });
        }
        let mut heard_us = vec![None; agents];
        heard_us[id as usize] = Some(now_us);
        Ok(Self {
            id,
            config,
            claims: vec![Claim::NONE; tasks],
            heard_us,
            scores: vec![None; tasks],
            bundle: Vec::new(),
            assigned: None,
            changed: true,
            last_sent_us: None,
            next_heartbeat_us: now_us,
            events: VecDeque::new(),
            counters: AgentCounters::default(),
        })
    }

    // ---- getters ----

    /// Its id.
    pub fn id(&self) -> u32 {
        self.id
    }

    /// Per task, who it believes wins it.
    pub fn claims(&self) -> &[Claim] {
        &self.claims
    }

    /// The tasks it holds, in the order it took them.
    pub fn bundle(&self) -> &[usize] {
        &self.bundle
    }

    /// Its traffic so far.
    pub fn counters(&self) -> AgentCounters {
        self.counters
    }

    // ---- inputs ----

    /// Its value for each task now (`None`: it cannot do the task); higher is better.
    /// Non-finite or non-positive scores count as `None`.
    pub fn set_scores(&mut self, scores: &[Option<f64>]) {
        for (slot, s) in self.scores.iter_mut().zip(scores) {
            *slot = s.filter(|v| v.is_finite() && *v > 0.0);
        }
        self.build_bundle();
    }

    /// A datagram from agent `from` arrived at `now_us`. A datagram that is not a bulletin
    /// of this team is refused (and counted); the agent is unchanged then.
    pub fn handle_datagram(
        &mut self,
        now_us: u64,
        from: u32,
        bytes: &[u8],
    ) -> Result<(), BulletinError> {
        let bulletin = Bulletin::decode(bytes, from, self.claims.len(), self.heard_us.len())
            .inspect_err(|_| self.counters.refused += 1)?;
        self.counters.received += 1;
        self.merge(now_us, &bulletin);
        Ok(())
    }

    /// Time passed to `now_us`: winners silent for too long are lost, and a heartbeat may
    /// be due.
    pub fn handle_timeout(&mut self, now_us: u64) {
        let lost_after = self.config.lost_after.as_micros() as u64;
        let silent =
            |heard: Option<u64>| heard.is_none_or(|t| now_us.saturating_sub(t) > lost_after);
        let mut freed = false;
        for claim in &mut self.claims {
            if let Some(w) = claim.winner {
                if w != self.id && silent(self.heard_us[w as usize]) {
                    *claim = Claim::NONE;
                    freed = true;
                }
            }
        }
        if freed {
            self.counters.losses += 1;
            self.changed = true;
            self.build_bundle();
        }
        if now_us >= self.next_heartbeat_us {
            self.changed = true;
        }
    }

    // ---- outputs ----

    /// The bulletin to broadcast now, if one is due.
    pub fn poll_transmit(&mut self, now_us: u64) -> Option<Vec<u8>> {
        let gap = self.config.min_gap.as_micros() as u64;
        let ready = self.last_sent_us.is_none_or(|t| now_us >= t + gap);
        if !(self.changed || now_us >= self.next_heartbeat_us) || !ready {
            return None;
        }
        self.changed = false;
        self.last_sent_us = Some(now_us);
        self.next_heartbeat_us = now_us + self.config.heartbeat.as_micros() as u64;
        self.heard_us[self.id as usize] = Some(now_us);
        self.counters.sent += 1;
        let bulletin = Bulletin {
            sender: self.id,
            claims: self.claims.clone(),
            heard_us: self.heard_us.clone(),
        };
        Some(bulletin.encode())
    }

    /// When the agent next wants [`handle_timeout`](Self::handle_timeout) (and then
    /// [`poll_transmit`](Self::poll_transmit)): a pending change after the least gap, else
    /// the heartbeat.
    pub fn poll_timeout(&self) -> u64 {
        let gap = self.config.min_gap.as_micros() as u64;
        match (self.changed, self.last_sent_us) {
            (true, Some(t)) => (t + gap).min(self.next_heartbeat_us),
            (true, None) => 0,
            (false, _) => self.next_heartbeat_us,
        }
    }

    /// The next event.
    pub fn poll_event(&mut self) -> Option<Event> {
        self.events.pop_front()
    }

    // ---- the two phases ----

    /// The consensus phase for one bulletin, then the bundle rebuilt.
    fn merge(&mut self, now_us: u64, b: &Bulletin) {
        let (i, k) = (self.id, b.sender);
        let before = self.claims.clone();
        for (mine, &theirs) in self.claims.iter_mut().zip(&b.claims) {
            let newer = |m: u32| {
                let m = m as usize;
                b.heard_us[m].is_some_and(|t| self.heard_us[m].is_none_or(|s| t > s))
            };
            match decide(i, k, theirs, *mine, newer) {
                Decision::Update => *mine = theirs,
                Decision::Reset => *mine = Claim::NONE,
                Decision::Leave => {}
            }
        }
        for (m, (mine, theirs)) in self.heard_us.iter_mut().zip(&b.heard_us).enumerate() {
            if m as u32 != i {
                *mine = (*mine).max(*theirs);
            }
        }
        self.heard_us[k as usize] = Some(now_us);
        // Released from the first task it no longer holds: the later bids were made
        // counting on the earlier ones, so they go too.
        if let Some(p) = self
            .bundle
            .iter()
            .position(|&j| self.claims[j].winner != Some(i))
        {
            for &j in &self.bundle[p + 1..] {
                if self.claims[j].winner == Some(i) {
                    self.claims[j] = Claim::NONE;
                }
            }
            self.bundle.truncate(p);
        }
        if self.claims != before {
            self.changed = true;
        }
        self.build_bundle();
    }

    /// The bundle phase: add, while there is room, the best-scored task its bid wins.
    fn build_bundle(&mut self) {
        while self.bundle.len() < self.config.capacity {
            let mut best: Option<(usize, f64)> = None;
            for (j, score) in self.scores.iter().enumerate() {
                let Some(c) = *score else { continue };
                let mine = Claim {
                    winner: Some(self.id),
                    bid: c,
                };
                let free = !self.bundle.contains(&j) && beats(mine, self.claims[j]);
                if free && best.is_none_or(|(_, b)| c > b) {
                    best = Some((j, c));
                }
            }
            let Some((j, c)) = best else { break };
            self.claims[j] = Claim {
                winner: Some(self.id),
                bid: c,
            };
            self.bundle.push(j);
            self.changed = true;
        }
        let assigned = self.bundle.first().copied();
        if assigned != self.assigned {
            self.assigned = assigned;
            self.events.push_back(Event::Assigned(assigned));
        }
    }
}
