//! One robot's MRBP node as a sans-IO state machine.
//!
//! The file is long (about 1,220 lines before its tests) because the node is one state machine
//! whose parts read and write the same state: observing, receiving beacons, advice and shared
//! beliefs, the stage rules, timers and transmissions. The pieces that stand alone (the
//! neighbour table, the wire codec, the counters, the stage rules' role, a beacon loss
//! estimate, the recruit assignment) live in files of their own.

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::sync::Arc;

use mrbp_bp::{
    advice_by, belief, cavity, normalise_in_place, AllocationModel, Distribution, Normalisation,
    SparseKernel,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::neighbour::{Neighbour, Said, Told};
use crate::recruit;
use crate::rules::MAX_STAGE;
use crate::wire::{
    self, Ack, AdviceMessage, BeaconMessage, Header, Message, Outgoing, ReplayWindow, Stamp,
    TeamKey,
};
use crate::{
    ConfigError, Counters, Destination, DropReason, Event, Instant, NodeConfig, RobotId, Role,
    Transmit,
};

/// A message waiting to be encoded by [`Node::poll_transmit`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pending {
    Beacon,
    /// A message to `to`: advice and belief when `advise`, else the belief alone.
    Message {
        to: RobotId,
        advise: bool,
    },
}

/// How long a recruit searching for a lost root's view stands at a location before it
/// crosses it off.
const SEARCH_DWELL: std::time::Duration = std::time::Duration::from_secs(2);

/// Which local evidence a node computed: with every term, or without the one that pins a
/// root to its place (a recruit's, under the chain rules).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum EvidenceTerms {
    All,
    WithoutRoot,
}

/// What a node found when it computed its belief: whether the product was degenerate, and
/// the belief's most probable state.
#[derive(Debug, Clone, Copy)]
struct BeliefFound {
    degenerate: bool,
    best: usize,
}

/// A lost root's last shared belief, as its successor searches it.
#[derive(Debug, Clone)]
struct Inherited {
    /// What is left of the belief: the places not yet tried.
    belief: Distribution,
    /// When the search ends.
    until: Instant,
    /// The location the node stands at, and since when.
    standing: Option<(usize, Instant)>,
}

impl Inherited {
    /// One step of the search, the node standing at the location `standing_at` (if at
    /// one): a location stood at for [`SEARCH_DWELL`] without the node becoming a root is
    /// crossed off, so that the belief moves on to the next place the root's view may be had
    /// from. Returns false when nothing is left to search.
    fn search(
        &mut self,
        standing_at: Option<usize>,
        now: Instant,
        allowed: Option<&[bool]>,
    ) -> bool {
        let Some(state) = standing_at else {
            self.standing = None;
            return true;
        };
        match self.standing {
            Some((s, since)) if s == state && now >= since + SEARCH_DWELL => {
                let mut weights = self.belief.as_slice().to_vec();
                weights[state] = 0.0;
                if normalise_in_place(&mut weights, allowed) == Normalisation::Degenerate {
                    return false;
                }
                self.belief = Distribution::from_normalised(weights);
                self.standing = None;
            }
            Some((s, _)) if s == state => {}
            _ => self.standing = Some((state, now)),
        }
        true
    }
}

/// A successor is replaced only by a neighbour whose score is this many times its own.
const SUCCESSOR_SWITCH: f32 = 2.0;

/// Under the nearest-successor rule, a successor is replaced only by a candidate whose
/// assignment's total travel is this many times less than its own: a recruit driving to its
/// place is not dropped for a marginally better one.
const RECRUIT_SWITCH: f32 = 1.25;

/// One robot's MRBP node (docs/model.md, section 5): neighbours from beacons, advice to one random
/// neighbour every message period, belief and allocation from what arrives; or, under the
/// [`ChainRules`](crate::ChainRules) of its configuration, advice to one chosen successor,
/// with stages from the root.
///
/// `M` is the allocation problem; `A` is the driver's address of a peer (a robot id in the
/// simulator, a socket address over UDP). The node does no I/O and reads no clock.
///
/// # Call order
///
/// 1. Feed inputs as they happen: [`handle_datagram`](Self::handle_datagram) for every
///    datagram received, [`observe`](Self::observe) for every new observation, and
///    [`handle_timeout`](Self::handle_timeout) when the time given by
///    [`poll_timeout`](Self::poll_timeout) has come (calling it early is harmless).
/// 2. After each input, drain the outputs: [`poll_transmit`](Self::poll_transmit) until
///    `None` (send each datagram), [`poll_event`](Self::poll_event) until `None`.
/// 3. Ask [`poll_timeout`](Self::poll_timeout) again and sleep until then or the next input.
///
/// The times passed in must not decrease.
///
/// # Choices the model leaves open
///
/// * An advice message addressed to another robot (overheard on a broadcast medium) is not
///   used as advice, but its sender's shared belief is: that belief is the sender's own and
///   meant for everyone. It also counts as hearing the sender.
/// * Replay windows are kept per sender for the node's lifetime, also after a neighbour is
///   dropped, so that its old datagrams cannot be replayed once it is gone.
/// * A degenerate advice message (zero everywhere, sent as uniform) also counts as a
///   [`Event::DegenerateUpdate`].
/// * Under the stage rules, the role is recomputed with the belief, from the observation and
///   the neighbour table; the successor is chosen when a message is due.
/// * The belief, the allocation and the role are recomputed once for all the datagrams taken
///   before the next [`poll_transmit`](Self::poll_transmit), [`poll_event`](Self::poll_event)
///   or [`handle_timeout`](Self::handle_timeout), as of the latest of them; an observation
///   recomputes them at once. A driver that feeds every datagram of an instant before draining
///   the outputs pays for one refresh, not one per datagram; the getters show the state of the
///   last refresh.
pub struct Node<M: AllocationModel, A: Copy + Eq + Ord> {
    id: RobotId,
    config: NodeConfig,
    key: Option<TeamKey>,
    model: Arc<M>,
    rng: ChaCha8Rng,
    neighbours: BTreeMap<RobotId, Neighbour<A>>,
    /// Every neighbour by when it times out unless heard again, soonest first: the next one
    /// to time out is the first, so [`poll_timeout`](Self::poll_timeout), asked every step,
    /// does not look over the whole table.
    heard: BTreeSet<(Instant, RobotId)>,
    replay: BTreeMap<RobotId, ReplayWindow>,
    observation: Option<M::Observation>,
    evidence: Vec<f32>,
    /// The terms `evidence` holds while its inputs (the observation and the neighbours'
    /// shared beliefs) are unchanged since it was computed; `None` once either changed. A
    /// robot among hundreds refreshes on every datagram it hears, and most carry a belief it
    /// has already folded in.
    evidence_terms: Option<EvidenceTerms>,
    belief: Distribution,
    /// What the belief's computation found, while its inputs (the evidence, the advice it
    /// uses, an inherited belief) are unchanged since; `None` once one changed.
    belief_found: Option<BeliefFound>,
    allocation: Option<usize>,
    role: Role,
    /// After losing stage `k` (until the instant given), predecessors of stage `k` or beyond
    /// are refused.
    hold_down: Option<(u32, Instant)>,
    /// The anchor this node serves while it is a root: the first the model offers that no
    /// better root serves.
    root_anchor: Option<u32>,
    /// A lost root's last shared belief, searched until the instant given (root succession).
    inherited: Option<Inherited>,
    successor: Option<RobotId>,
    message_rounds: u64,
    /// Raised whenever the belief or the role changes: a recipient told this version has
    /// heard what a message would say.
    belief_version: u64,
    /// When this node last sent a message (advice or share).
    last_message_at: Option<Instant>,
    next_beacon: Instant,
    startup_beacons_left: u32,
    next_message: Instant,
    sequence: u64,
    pending: VecDeque<Pending>,
    events: VecDeque<Event>,
    counters: Counters,
    /// No neighbour times out and no advice expires before this: a node hearing hundreds of
    /// datagrams a second does not look over its whole neighbour table for each.
    next_expiry: Instant,
    /// Datagrams arrived since the last refresh, the latest at this instant: the belief is
    /// recomputed once before the next output, not once per datagram (a robot among hundreds
    /// hears hundreds of them between two outputs).
    refresh_due: Option<Instant>,
}

impl<M: AllocationModel, A: Copy + Eq + Ord> Node<M, A> {
    /// A node that starts at `now`: its first beacon is due at once, its first advice after a
    /// random fraction of the message period.
    pub fn new(
        id: RobotId,
        config: NodeConfig,
        model: Arc<M>,
        now: Instant,
    ) -> Result<Self, ConfigError> {
        config.validate()?;
        let states = model.states();
        if states == 0 {
            return Err(ConfigError::NoStates);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let period = u64::try_from(config.message_period.as_micros()).unwrap_or(u64::MAX);
        let phase = rng.random_range(0..period.max(1));
        let belief = match model.allowed() {
            Some(allowed) => Distribution::uniform_over(allowed),
            None => Distribution::uniform(states),
        };
        Ok(Self {
            id,
            key: config.team_key.map(TeamKey::new),
            startup_beacons_left: config.startup_beacons,
            config,
            model,
            rng,
            neighbours: BTreeMap::new(),
            heard: BTreeSet::new(),
            replay: BTreeMap::new(),
            observation: None,
            evidence: vec![0.0; states],
            evidence_terms: None,
            belief,
            belief_found: None,
            allocation: None,
            role: Role::Free,
            hold_down: None,
            root_anchor: None,
            inherited: None,
            successor: None,
            message_rounds: 0,
            belief_version: 0,
            last_message_at: None,
            next_beacon: now,
            next_message: Instant::from_micros(now.as_micros().saturating_add(phase)),
            sequence: 0,
            pending: VecDeque::new(),
            events: VecDeque::new(),
            counters: Counters::default(),
            next_expiry: Instant::ZERO,
            refresh_due: None,
        })
    }

    // ----- getters -----

    /// This robot's id.
    pub fn id(&self) -> RobotId {
        self.id
    }

    /// The configuration the node runs with.
    pub fn config(&self) -> &NodeConfig {
        &self.config
    }

    /// The model the node allocates on.
    pub fn model(&self) -> &Arc<M> {
        &self.model
    }

    /// The belief `b_self` (uniform before the first observation), as of the last refresh:
    /// datagrams are taken into it when the node is next asked for an output or a timeout
    /// (see the call order on [`Node`]).
    pub fn belief(&self) -> &Distribution {
        &self.belief
    }

    /// The state the node allocates itself to (argmax of the belief), `None` before the first
    /// observation.
    pub fn allocation(&self) -> Option<usize> {
        self.allocation
    }

    /// Where the node stands in the chain ([`Role::Free`] unless the stage rules are on).
    pub fn role(&self) -> Role {
        self.role
    }

    /// The neighbour the node advises, under the successor rule.
    pub fn successor(&self) -> Option<RobotId> {
        self.successor
    }

    /// Where neighbour `j` allocates itself, as its last shared belief declares (its argmax).
    pub fn neighbour_allocation(&self, j: RobotId) -> Option<usize> {
        self.neighbours.get(&j).and_then(|n| n.allocation)
    }

    /// Whether this node knows that a chain exists: it has a stage, searches a lost root's
    /// place, or a neighbour declared a stage. A robot searching for an unknown goal stops
    /// when it does (always `false` without the stage rules).
    pub fn hears_a_chain(&self) -> bool {
        self.role.stage().is_some()
            || self.inherited.is_some()
            || self.neighbours.values().any(|n| n.stage.is_some())
    }

    /// For a free robot: the allocation of the chain's member it hears that is farthest from
    /// the root (the highest stage, ties to the lower id) when that member advises a
    /// successor this node does not hear. The chain goes on out of this node's radio range,
    /// where it may still need robots, and nobody in range will recruit this one: with a
    /// short radio, robots parked beyond the chain's end stood idle for the rest of the run.
    /// `None` for a robot in a chain, without the stage rules and
    /// [`ChainRules::rally`](crate::ChainRules::rally), or when this node hears the chain's
    /// end.
    pub fn chain_beyond_range(&self) -> Option<usize> {
        let rules = self.config.rules;
        if !(rules.stages && rules.rally) || self.role != Role::Free {
            return None;
        }
        let (_, last) = (self.neighbours.iter())
            .filter_map(|(&j, n)| n.stage.map(|s| (s, j)))
            .fold(None, |best: Option<(u32, RobotId)>, c| match best {
                Some(b) if b.0 >= c.0 => Some(b),
                _ => Some(c),
            })?;
        let n = self.neighbours.get(&last)?;
        let successor = n.successor?;
        let out_of_range = successor != self.id && !self.neighbours.contains_key(&successor);
        out_of_range.then_some(n.allocation).flatten()
    }

    /// The current neighbours, sorted by id.
    pub fn neighbours(&self) -> Vec<RobotId> {
        self.neighbours.keys().copied().collect()
    }

    /// The last advice `m_ji` from neighbour `j` (with the uniform floor mixed in).
    pub fn incoming_advice(&self, j: RobotId) -> Option<&Distribution> {
        self.neighbours.get(&j).and_then(|n| n.advice.as_ref())
    }

    /// The last belief neighbour `j` shared about itself.
    pub fn shared_belief(&self, j: RobotId) -> Option<&Distribution> {
        self.neighbours.get(&j).and_then(|n| n.belief.as_ref())
    }

    /// The local evidence `phi` the belief was last computed from, `None` before the first
    /// observation. Unnormalised.
    pub fn local_evidence(&self) -> Option<&[f32]> {
        self.observation.as_ref().map(|_| self.evidence.as_slice())
    }

    /// What the node sent, received and dropped so far.
    pub fn counters(&self) -> &Counters {
        &self.counters
    }

    // ----- inputs -----

    /// Takes one datagram that arrived at `now` from the peer at `from`. Anything that does
    /// not decode exactly, replays an old sequence number or claims this node's id is dropped
    /// and counted.
    pub fn handle_datagram(&mut self, now: Instant, from: A, bytes: &[u8]) {
        self.expire(now);
        let datagram = match wire::decode(bytes, self.key.as_ref(), self.model.states()) {
            Ok(d) => d,
            Err(e) => return self.counters.drop_one(DropReason::of_decode(&e)),
        };
        let h = datagram.header;
        if let Err(reason) = self.admit(h) {
            return self.counters.drop_one(reason);
        }
        let beacon = matches!(datagram.message, Message::Beacon(_));
        self.hear(now, h.sender, from, beacon);
        match datagram.message {
            Message::Beacon(b) => self.take_beacon(now, h.sender, b),
            Message::Advice(m) => self.take_message(now, h.sender, h.sequence, m),
        }
    }

    /// `sender` was heard at `now` from `from` (by a beacon when `beacon`): a neighbour from
    /// now on, with its deadline moved by its timeout (adaptive to its beacons' loss under
    /// the rule).
    fn hear(&mut self, now: Instant, sender: RobotId, from: A, beacon: bool) {
        let neighbour = match self.neighbours.entry(sender) {
            std::collections::btree_map::Entry::Occupied(e) => {
                let n = e.into_mut();
                self.heard.remove(&(n.deadline, sender));
                n
            }
            std::collections::btree_map::Entry::Vacant(e) => {
                self.events.push_back(Event::NeighbourUp(sender));
                let deadline = now + self.config.neighbour_timeout;
                e.insert(Neighbour::new(from, now, deadline))
            }
        };
        neighbour.address = from;
        neighbour.last_heard = now;
        if beacon {
            neighbour.beacons.heard(now, self.config.beacon_period);
        }
        let timeout = if self.config.rules.adaptive_timeout {
            (neighbour.beacons).timeout(self.config.beacon_period, self.config.neighbour_timeout)
        } else {
            self.config.neighbour_timeout
        };
        neighbour.deadline = now + timeout;
        self.next_expiry = self.next_expiry.min(neighbour.deadline);
        self.heard.insert((neighbour.deadline, sender));
    }

    /// A beacon of neighbour `sender`, heard at `now`: what it declares.
    fn take_beacon(&mut self, now: Instant, sender: RobotId, beacon: BeaconMessage) {
        self.counters.beacons_received += 1;
        let acknowledging = self.acknowledging();
        let Some(neighbour) = self.neighbours.get_mut(&sender) else {
            return;
        };
        let allocation = beacon.allocation.map(|s| s as usize);
        let successor = beacon.successor.map(RobotId);
        // Committed advice: the sender still advises this node from where it did.
        if self.config.rules.committed_advice
            && successor == Some(self.id)
            && neighbour.advice.is_some()
            && allocation.is_some_and(|a| neighbour.advised_from == Some(a))
        {
            neighbour.advice_at = now;
        }
        neighbour.successor = successor;
        neighbour.at = beacon.at.map(|s| s as usize);
        if acknowledging {
            // What it holds now: a message it dropped (with its sender, or as expired advice)
            // is acknowledged no more.
            let holds = |t: &Told| {
                (beacon.acks.iter()).any(|a| a.sender == self.id.0 && a.sequence == t.sequence)
            };
            neighbour.acked = neighbour.told.filter(holds).map(|t| t.said);
        }
        let news = (beacon.stage, allocation, beacon.anchor)
            != (neighbour.stage, neighbour.allocation, neighbour.anchor);
        if self.config.rules.stages && news {
            neighbour.stage = beacon.stage;
            neighbour.allocation = allocation;
            neighbour.anchor = beacon.anchor;
            self.refresh_due = Some(now);
        }
    }

    /// An advice message or a share from neighbour `sender`, heard at `now`: its advice when
    /// addressed to this node, and its sender's stage and belief in any case.
    fn take_message(&mut self, now: Instant, sender: RobotId, sequence: u64, m: AdviceMessage) {
        let Some(neighbour) = self.neighbours.get_mut(&sender) else {
            return;
        };
        if m.recipient == self.id {
            neighbour.last_message = Some((sequence, now));
        }
        match m.advice {
            Some(mut advice) if m.recipient == self.id => {
                advice.mix_uniform(self.config.advice_floor);
                let lambda = self.config.advice_damping;
                neighbour.advice = Some(match neighbour.advice.take() {
                    Some(old) if lambda > 0.0 => damped(&advice, &old, lambda),
                    _ => advice,
                });
                neighbour.advice_at = now;
                neighbour.advised_from = Some(m.belief.argmax());
                self.belief_found = None;
                if let Some(expiry) = self.config.rules.advice_expiry {
                    self.next_expiry = self.next_expiry.min(now + expiry);
                }
                self.counters.advice_received += 1;
            }
            None if m.recipient == self.id => self.counters.shares_received += 1,
            _ => self.counters.advice_overheard += 1,
        }
        neighbour.stage = m.stage;
        neighbour.allocation = Some(m.belief.argmax());
        let unchanged =
            (neighbour.belief.as_ref()).is_some_and(|b| b.same_support_and_values(&m.belief));
        if !unchanged {
            self.evidence_terms = None;
        }
        neighbour.belief = Some(m.belief);
        self.refresh_due = Some(now);
    }

    /// Whether a datagram with header `h` is taken: not from this node's own id, not a replay
    /// of its sender's sequence, and from a sender the replay table has room for (its
    /// sequence is then recorded).
    fn admit(&mut self, h: Header) -> Result<(), DropReason> {
        if h.sender == self.id {
            return Err(DropReason::OwnId);
        }
        let full = self.replay.len() >= self.config.max_senders;
        match self.replay.get_mut(&h.sender) {
            Some(window) => match window.check(h.epoch, h.sequence) {
                Ok(()) => window.accept(h.epoch, h.sequence),
                Err(e) => return Err(DropReason::of_replay(&e)),
            },
            None if full => return Err(DropReason::TooManySenders),
            None => {
                self.replay
                    .insert(h.sender, ReplayWindow::first(h.epoch, h.sequence));
            }
        }
        Ok(())
    }

    /// Takes a new observation of the robot (its position and what it senses) made at `now`
    /// and recomputes the belief.
    pub fn observe(&mut self, now: Instant, observation: M::Observation) {
        self.expire(now);
        let same =
            (self.observation.as_ref()).is_some_and(|o| self.model.same_evidence(o, &observation));
        if !same {
            self.evidence_terms = None;
        }
        self.observation = Some(observation);
        self.refresh(now);
    }

    /// Runs what is due at `now`: drops neighbours not heard for the timeout, queues the
    /// beacon and the advice message whose time has come.
    pub fn handle_timeout(&mut self, now: Instant) {
        self.expire(now);
        self.settle();
        while self.next_beacon <= now {
            self.pending.push_back(Pending::Beacon);
            let gap = if self.startup_beacons_left > 1 {
                self.config.startup_beacon_interval
            } else {
                self.config.beacon_period
            };
            self.startup_beacons_left = self.startup_beacons_left.saturating_sub(1);
            self.next_beacon = next_due(self.next_beacon, gap, now);
        }
        if self.next_message <= now {
            if self.observation.is_some() && !self.neighbours.is_empty() {
                match self.next_message_to_send() {
                    Some(Pending::Message { to, advise }) if self.settled(now, to, advise) => {
                        self.counters.messages_withheld += 1;
                    }
                    Some(message) => self.pending.push_back(message),
                    None => {}
                }
            }
            self.next_message = next_due(self.next_message, self.config.message_period, now);
        }
    }

    // ----- outputs -----

    /// The next datagram to send, encoded at `now` from the node's current state.
    pub fn poll_transmit(&mut self, now: Instant) -> Option<Transmit<A>> {
        self.settle();
        while let Some(pending) = self.pending.pop_front() {
            let (destination, outgoing) = match pending {
                Pending::Beacon => (Destination::Broadcast, None),
                Pending::Message { to: j, advise } => match self.neighbours.get(&j) {
                    Some(n) if now < n.deadline => (
                        Destination::Unicast(n.address),
                        Some((j, advise.then(|| self.advice_to(j)))),
                    ),
                    _ => {
                        self.counters.drop_one(DropReason::RecipientGone);
                        continue;
                    }
                },
            };
            let body = match &outgoing {
                None => Outgoing::Beacon(self.declaration()),
                Some((j, m)) => Outgoing::Advice {
                    recipient: *j,
                    stage: self.role.stage(),
                    advice: m.as_ref(),
                    belief: &self.belief,
                },
            };
            let stamp = Stamp {
                sender: self.id,
                epoch: self.config.epoch,
                sequence: self.sequence,
            };
            match wire::encode(stamp, &body, self.key.as_ref(), self.config.payload_budget) {
                Ok(encoded) => {
                    self.sequence += 1;
                    match &outgoing {
                        Some((j, advice)) => {
                            let said = self.said(advice.is_some());
                            if let Some(n) = self.neighbours.get_mut(j) {
                                n.told = Some(Told {
                                    said,
                                    sequence: stamp.sequence,
                                });
                            }
                            self.last_message_at = Some(now);
                            if advice.is_some() {
                                self.counters.advice_sent += 1;
                            } else {
                                self.counters.shares_sent += 1;
                            }
                            self.counters.mass_dropped += f64::from(encoded.advice_dropped)
                                + f64::from(encoded.belief_dropped);
                        }
                        None => self.counters.beacons_sent += 1,
                    }
                    return Some(Transmit {
                        destination,
                        payload: encoded.bytes,
                    });
                }
                Err(_) => self.counters.drop_one(DropReason::EncodeFailed),
            }
        }
        None
    }

    /// When [`handle_timeout`](Self::handle_timeout) is next due.
    pub fn poll_timeout(&self) -> Option<Instant> {
        let next = self.next_beacon.min(self.next_message);
        Some(self.first_timeout().map_or(next, |e| e.min(next)))
    }

    /// When the neighbour heard longest ago times out (none without neighbours).
    fn first_timeout(&self) -> Option<Instant> {
        debug_assert_eq!(self.heard.len(), self.neighbours.len());
        self.heard.first().map(|&(deadline, _)| deadline)
    }

    /// What the beacon declares: under the stage rules the stage, the allocation and the
    /// anchor of the sender's chain, so that every robot in range learns within a beacon
    /// period who is a root, where it stands and which goal's chain it is in;
    /// under the paper's rules nothing but the id.
    fn declaration(&self) -> BeaconMessage {
        if !self.config.rules.stages {
            return BeaconMessage::default();
        }
        BeaconMessage {
            stage: self.role.stage(),
            allocation: self.allocation.and_then(|s| u32::try_from(s).ok()),
            anchor: self.anchor(),
            successor: (self.config.rules.committed_advice)
                .then_some(self.successor)
                .flatten()
                .map(|s| s.0),
            at: (self.config.rules.nearest_successor)
                .then_some(self.observation.as_ref())
                .flatten()
                .and_then(|o| self.model.standing_state(o))
                .and_then(|s| u32::try_from(s).ok()),
            acks: self.acks(),
        }
    }

    /// The acknowledgements a beacon carries under
    /// [`ChainRules::acknowledged_quiet`](crate::ChainRules::acknowledged_quiet): the last
    /// message of each neighbour that addressed one to this node and whose content this node
    /// still holds, the latest first, at most [`MAX_ACKS`](crate::MAX_ACKS).
    fn acks(&self) -> Vec<Ack> {
        if !self.acknowledging() {
            return Vec::new();
        }
        let mut recent: Vec<(Instant, Ack)> = (self.neighbours.iter())
            .filter_map(|(id, n)| {
                let (sequence, at) = n.last_message?;
                Some((
                    at,
                    Ack {
                        sender: id.0,
                        sequence,
                    },
                ))
            })
            .collect();
        recent.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.sender.cmp(&b.1.sender)));
        recent.truncate(crate::MAX_ACKS);
        recent.into_iter().map(|(_, ack)| ack).collect()
    }

    /// The anchor of this node's chain: a root's own (the model's), a recruit's predecessor's
    /// as it declared it, none for a free robot.
    fn anchor(&self) -> Option<u32> {
        match self.role {
            Role::Root => self.root_anchor,
            Role::Recruit { predecessor, .. } => {
                self.neighbours.get(&predecessor).and_then(|n| n.anchor)
            }
            Role::Free => None,
        }
    }

    /// The next event, oldest first.
    pub fn poll_event(&mut self) -> Option<Event> {
        self.settle();
        self.events.pop_front()
    }

    // ----- helpers -----

    /// Drops every neighbour not heard for the timeout at `now`, and advice older than the
    /// expiry of the chain rules.
    fn expire(&mut self, now: Instant) {
        if now < self.next_expiry {
            return;
        }
        let dropped = self.drop_silent_neighbours(now);
        let expired = self.expire_advice(now);
        let advice_expiry = self.config.rules.advice_expiry.and_then(|e| {
            (self.neighbours.values())
                .filter(|n| n.advice.is_some())
                .map(|n| n.advice_at + e)
                .min()
        });
        self.next_expiry = (self.first_timeout().into_iter())
            .chain(advice_expiry)
            .min()
            .unwrap_or(Instant::from_micros(u64::MAX));
        if dropped || expired {
            self.refresh(now);
        }
    }

    /// Drops every neighbour whose deadline has come at `now`, in the order of their ids;
    /// whether any was.
    fn drop_silent_neighbours(&mut self, now: Instant) -> bool {
        let mut gone: Vec<RobotId> = (self.heard.iter())
            .take_while(|&&(deadline, _)| deadline <= now)
            .map(|&(_, id)| id)
            .collect();
        gone.sort_unstable();
        for id in &gone {
            let lost = self.neighbours.remove(id);
            self.belief_found = None;
            if let Some(n) = &lost {
                self.heard.remove(&(n.deadline, *id));
                if n.belief.is_some() {
                    self.evidence_terms = None;
                }
            }
            if self.root_predecessor() == Some(*id) {
                self.inherit_root(lost.and_then(|n| n.belief), now);
            }
            self.events.push_back(Event::NeighbourDown(*id));
            if self.successor == Some(*id) {
                self.successor = None;
            }
        }
        !gone.is_empty()
    }

    /// Drops advice not refreshed for the chain rules' expiry at `now`; whether any was. A
    /// root whose advice ran out while it was silent is lost as surely as one dropped: an
    /// adaptive timeout can outlast the advice.
    fn expire_advice(&mut self, now: Instant) -> bool {
        let Some(expiry) = self.config.rules.advice_expiry else {
            return false;
        };
        let (root, silent) = (self.root_predecessor(), self.config.neighbour_timeout);
        let mut lost_root = None;
        let mut expired = false;
        for (&j, n) in self.neighbours.iter_mut() {
            if n.advice.is_some() && n.advice_at + expiry <= now {
                n.advice = None;
                // No longer held, no longer acknowledged: the sender advises again.
                n.last_message = None;
                expired = true;
                if root == Some(j) && now >= n.last_heard + silent {
                    lost_root = Some(n.belief.clone());
                }
            }
        }
        if expired {
            self.belief_found = None;
        }
        if let Some(belief) = lost_root {
            self.inherit_root(belief, now);
        }
        expired
    }

    /// The root this node is a stage-1 recruit of, if it is one.
    fn root_predecessor(&self) -> Option<RobotId> {
        match self.role {
            Role::Recruit {
                predecessor,
                stage: 1,
            } => Some(predecessor),
            _ => None,
        }
    }

    /// Under root succession, searches `belief`, the lost root's last shared one, from `now`.
    fn inherit_root(&mut self, belief: Option<Distribution>, now: Instant) {
        if self.config.rules.root_succession {
            self.inherited = belief.map(|belief| Inherited {
                belief,
                until: now + crate::ROOT_SUCCESSION,
                standing: None,
            });
        }
    }

    /// The message of this period: under the successor rule, advice to the successor (or,
    /// every other period when alternating, a share to another neighbour), a share when the
    /// node has nobody to advise; otherwise advice to a random neighbour.
    fn next_message_to_send(&mut self) -> Option<Pending> {
        let rules = self.config.rules;
        if !rules.successor {
            let to = self.random_neighbour(None)?;
            return Some(Pending::Message { to, advise: true });
        }
        self.message_rounds += 1;
        self.successor = self.choose_successor();
        let share_round = rules.alternate && self.message_rounds % 2 == 0;
        match self.successor {
            Some(s) if share_round => match self.random_neighbour(Some(s)) {
                Some(to) => Some(Pending::Message { to, advise: false }),
                None => Some(Pending::Message {
                    to: s,
                    advise: true,
                }),
            },
            Some(s) => Some(Pending::Message {
                to: s,
                advise: true,
            }),
            None => {
                let to = self.random_neighbour(None)?;
                Some(Pending::Message { to, advise: false })
            }
        }
    }

    /// Whether beacons acknowledge messages: acknowledged quiet, which needs quiet.
    fn acknowledging(&self) -> bool {
        self.config.rules.quiet_when_settled && self.config.rules.acknowledged_quiet
    }

    /// What a message sent now would say.
    fn said(&self, advised: bool) -> Said {
        Said {
            version: self.belief_version,
            allocation: self.allocation,
            stage: self.role.stage(),
            advised,
        }
    }

    /// Whether a message to `to` (with advice when `advise`) would tell it nothing new under
    /// [`ChainRules::quiet_when_settled`](crate::ChainRules::quiet_when_settled): the node has
    /// sent a message within [`QUIET_REFRESH`](crate::QUIET_REFRESH), and `to` was last sent
    /// this very belief the same way; or, under
    /// [`ChainRules::acknowledged_quiet`](crate::ChainRules::acknowledged_quiet), within
    /// [`ACKNOWLEDGED_REFRESH`](crate::ACKNOWLEDGED_REFRESH), and `to` acknowledges a
    /// message of the same stage and kind (and allocation, from a robot in a chain).
    fn settled(&self, now: Instant, to: RobotId, advise: bool) -> bool {
        let rules = &self.config.rules;
        let refresh = if rules.acknowledged_quiet {
            crate::ACKNOWLEDGED_REFRESH
        } else {
            crate::QUIET_REFRESH
        };
        if !rules.quiet_when_settled || self.last_message_at.is_none_or(|t| now >= t + refresh) {
            return false;
        }
        let Some(n) = self.neighbours.get(&to) else {
            return false;
        };
        let said = self.said(advise);
        let heard = if rules.acknowledged_quiet {
            n.acked
        } else {
            n.told.map(|t| t.said)
        };
        heard.is_some_and(|h| h.covers(&said, rules.acknowledged_quiet))
    }

    /// A neighbour drawn uniformly, other than `except`.
    fn random_neighbour(&mut self, except: Option<RobotId>) -> Option<RobotId> {
        let ids: Vec<RobotId> = self
            .neighbours
            .keys()
            .copied()
            .filter(|&j| Some(j) != except)
            .collect();
        if ids.is_empty() {
            return None;
        }
        Some(ids[self.rng.random_range(0..ids.len())])
    }

    /// The neighbour to advise: the candidate whose shared belief puts most mass where this
    /// node's advice points (its `psi` row), the current successor kept unless another scores
    /// [`SUCCESSOR_SWITCH`] times as much; a random candidate when nobody's belief reaches
    /// there. Under the stage rules only a staged node whose allocation advises something
    /// has a successor, and candidates are of no stage or of the next one (and, under
    /// `anchored_successor`, are in no other anchor's chain).
    fn choose_successor(&mut self) -> Option<RobotId> {
        let stages = self.config.rules.stages;
        let state = self.allocation?;
        let psi = self.model.compatibility();
        if stages && (self.role.stage().is_none() || psi.is_uniform_row(state)) {
            return None;
        }
        if stages && self.config.rules.join_lower_anchor && self.joined_lower_anchor(state) {
            return None;
        }
        if self.config.rules.nearest_successor {
            if let Some(chosen) = self.nearest_candidate(state) {
                return Some(chosen);
            }
        }
        let psi = self.model.compatibility();
        let (columns, weights) = psi.row(state);
        let score = |n: &Neighbour<A>| -> f32 {
            n.belief.as_ref().map_or(0.0, |b| {
                columns
                    .iter()
                    .zip(weights)
                    .map(|(&c, &w)| w * b.get(c as usize))
                    .sum()
            })
        };
        let candidates: Vec<(RobotId, f32)> =
            (self.candidates()).map(|(j, n)| (j, score(n))).collect();
        let best = candidates
            .iter()
            .copied()
            .fold(None, |best: Option<(RobotId, f32)>, c| match best {
                Some(b) if b.1 >= c.1 => Some(b),
                _ => Some(c),
            })?;
        let current = self
            .successor
            .and_then(|s| candidates.iter().find(|c| c.0 == s).copied());
        match current {
            Some(c) if best.1 <= SUCCESSOR_SWITCH * c.1 || best.1 <= 0.0 => Some(c.0),
            _ if best.1 > 0.0 => Some(best.0),
            _ => Some(candidates[self.rng.random_range(0..candidates.len())].0),
        }
    }

    /// The neighbours that may be this node's successor: not its predecessor; under the stage
    /// rules of no stage or of the next one; under `anchored_successor`, in no other anchor's
    /// chain (only a known anchor other than this chain's excludes: an anchor not heard yet
    /// is no evidence of another chain).
    fn candidates(&self) -> impl Iterator<Item = (RobotId, &Neighbour<A>)> {
        let rules = self.config.rules;
        let predecessor = self.role.predecessor();
        let next = self.role.stage().map(|s| s + 1);
        let anchor = self.anchor();
        (self.neighbours.iter())
            .filter(move |(&j, n)| {
                Some(j) != predecessor
                    && (!rules.stages || n.stage.is_none() || n.stage == next)
                    && !(rules.anchored_successor
                        && matches!((anchor, n.anchor), (Some(a), Some(b)) if a != b))
            })
            .map(|(&j, n)| (j, n))
    }

    /// Whether this node's allocation `state` links to the allocation of a staged neighbour
    /// whose chain's anchor is lower than this node's
    /// ([`ChainRules::join_lower_anchor`](crate::ChainRules::join_lower_anchor)).
    fn joined_lower_anchor(&self, state: usize) -> bool {
        let Some(mine) = self.anchor() else {
            return false;
        };
        self.neighbours.values().any(|n| {
            n.stage.is_some()
                && n.anchor.is_some_and(|a| a < mine)
                && n.allocation.is_some_and(|s| self.model.linked(state, s))
        })
    }

    /// Under `nearest_successor`: of the candidates that declared where they stand, the one
    /// that the best assignment of them to the places the chain still needs from `state`
    /// ([`recruit::places_ahead`]) gives the first place ([`recruit::totals_for_first`]),
    /// the current successor kept unless another's total is [`RECRUIT_SWITCH`] times less;
    /// `None` when no candidate declared a place.
    fn nearest_candidate(&self, state: usize) -> Option<RobotId> {
        let places = recruit::places_ahead(self.model.compatibility(), state);
        if places.is_empty() {
            return None;
        }
        let from_places: Vec<_> = places.iter().map(|&p| self.model.travel_to(p)).collect();
        let travel = |at: usize| -> Vec<f32> {
            (from_places.iter())
                .map(|t| t.as_ref().and_then(|t| t.get(at)).copied().unwrap_or(0.0))
                .collect()
        };
        let mut candidates: Vec<(RobotId, Vec<f32>)> = (self.candidates())
            .filter_map(|(j, n)| n.at.map(|at| (j, travel(at))))
            .collect();
        if candidates.len() > recruit::MAX_CANDIDATES {
            let nearest = |t: &[f32]| t.iter().copied().fold(f32::INFINITY, f32::min);
            candidates.sort_by(|a, b| nearest(&a.1).total_cmp(&nearest(&b.1)).then(a.0.cmp(&b.0)));
            candidates.truncate(recruit::MAX_CANDIDATES);
            candidates.sort_by_key(|c| c.0);
        }
        let totals = recruit::totals_for_first(&candidates);
        let best =
            (totals.iter().copied()).fold(None, |best: Option<(RobotId, f32)>, c| match best {
                Some(b) if b.1 <= c.1 => Some(b),
                _ => Some(c),
            })?;
        let current = (self.successor).and_then(|s| totals.iter().find(|c| c.0 == s));
        match current {
            Some(&(s, total)) if best.1 * RECRUIT_SWITCH >= total => Some(s),
            _ => Some(best.0),
        }
    }

    /// The node's role under the stage rules: a root when its observation anchors the chain
    /// (unless it is a recruit that keeps its stage, or a better root is heard), a recruit of
    /// the lowest-staged neighbour whose advice it holds (below the stage bound, and below the
    /// stage it lost while held down), free otherwise.
    fn decide_role(&self, now: Instant, observation: &M::Observation) -> (Role, Option<u32>) {
        let rules = self.config.rules;
        if !rules.stages {
            return (Role::Free, None);
        }
        let below = match self.hold_down {
            Some((lost, until)) if now < until => lost,
            _ => self.stage_bound(),
        };
        let predecessor = self
            .neighbours
            .iter()
            .filter(|(&j, n)| n.advice.is_some() && Some(j) != self.successor)
            .filter_map(|(&j, n)| n.stage.filter(|&s| s < below).map(|s| (s, j)))
            .min();
        let keeps_stage = rules.recruits_keep_stage
            && matches!(self.role, Role::Recruit { .. })
            && predecessor.is_some();
        if self.model.is_root(observation) && !keeps_stage {
            if let Some(anchor) = self.unrivalled_anchor(observation) {
                return (Role::Root, anchor);
            }
        }
        let role = match predecessor {
            Some((stage, predecessor)) => Role::Recruit {
                predecessor,
                stage: stage + 1,
            },
            None => Role::Free,
        };
        (role, None)
    }

    /// Stages a predecessor may have: below the team's size when the node knows it (a chain
    /// has no more stages than robots), else at most twice the robots this node ever heard,
    /// and never [`MAX_STAGE`]. The count of robots heard alone refused, with a 15 m radio,
    /// the one robot near the start that heard only the last of a chain of four. Stale advice around a loop of robots counts stages up, as
    /// distance-vector routing counts to infinity; the bound breaks the loop within a few
    /// messages. It cannot be the robots heard alone: with a short radio range the end of a
    /// chain hears its predecessor and little else (a bound of one refused every recruit
    /// at stage 2 and beyond, and robots at the far end of the floor never joined).
    fn stage_bound(&self) -> u32 {
        if let Some(team) = self.config.team_size {
            return team.min(MAX_STAGE);
        }
        u32::try_from(self.replay.len()).map_or(MAX_STAGE, |heard| {
            heard.saturating_mul(2).saturating_add(1).min(MAX_STAGE)
        })
    }

    /// How long a recruit that lost its place refuses predecessors of its old stage or
    /// beyond: twice the advice expiry (twice the neighbour timeout without one), time for
    /// the robots downstream of it to learn that the chain through it is gone. Without this
    /// hold-down the freed robot is recruited by its own former successors.
    fn hold_down_time(&self) -> std::time::Duration {
        2 * self
            .config
            .rules
            .advice_expiry
            .unwrap_or(self.config.neighbour_timeout)
    }

    /// The anchor this node would serve as a root (`Some(None)`: the model has no anchors):
    /// the first the model offers for `observation` that no neighbour serves as a better
    /// root, under [`ChainRules::single_root`](crate::ChainRules::single_root); without the
    /// rule, the first. `None` when every anchor is served better. (With "the first goal in
    /// view" alone, a robot that saw both goals of a two-goal floor, placed to be the second
    /// goal's root, was outranked as the first goal's root within 0.05 s, and the second
    /// goal had no root for the rest of the run.)
    fn unrivalled_anchor(&self, observation: &M::Observation) -> Option<Option<u32>> {
        let anchors = self.model.root_anchors(observation);
        let free = |anchor: Option<u32>| !self.config.rules.single_root || !self.outranked(anchor);
        if anchors.is_empty() {
            return free(None).then_some(None);
        }
        anchors.into_iter().map(Some).find(|&a| free(a))
    }

    /// Whether a neighbour that declares itself a root of `anchor` (or of an anchor not
    /// declared yet) ranks better than this node would.
    fn outranked(&self, anchor: Option<u32>) -> bool {
        let rank = |state: Option<usize>| state.map_or(f32::INFINITY, |s| self.model.root_rank(s));
        let mine = (rank(self.allocation), self.id);
        self.neighbours.iter().any(|(&j, n)| {
            n.stage == Some(0)
                && n.anchor.is_none_or(|a| Some(a) == anchor)
                && n.allocation.is_some()
                && rank(n.allocation)
                    .total_cmp(&mine.0)
                    .then(j.cmp(&mine.1))
                    .is_lt()
        })
    }

    /// The advice the belief is made of: every neighbour's, or under the stage rules only the
    /// predecessor's (none for a root or a free robot).
    fn used_advice(&self) -> impl Iterator<Item = (RobotId, &Distribution)> {
        let only = self.config.rules.stages.then(|| self.role.predecessor());
        self.neighbours
            .iter()
            .filter(move |(&j, _)| only.is_none_or(|p| p == Some(j)))
            .filter_map(|(&j, n)| n.advice.as_ref().map(|a| (j, a)))
    }

    /// The refresh that the datagrams since the last one called for, at the time of the
    /// latest of them.
    fn settle(&mut self) {
        if let Some(at) = self.refresh_due {
            self.refresh(at);
        }
    }

    /// Recomputes the role, the local evidence, the belief and the allocation from the
    /// observation and what the neighbours sent (paper Eq. 1, 3, 4).
    fn refresh(&mut self, now: Instant) {
        self.refresh_due = None;
        if self.observation.is_none() {
            return;
        }
        self.update_role(now);
        self.update_evidence();
        let found = self.update_belief();
        if found.degenerate {
            self.degenerate();
        }
        self.allocate(found);
    }

    /// The role the stage rules give now, with its events, the hold-down of a recruit that
    /// lost its place, and one step of root succession's search.
    fn update_role(&mut self, now: Instant) {
        let Some(observation) = &self.observation else {
            return;
        };
        let (role, root_anchor) = self.decide_role(now, observation);
        self.root_anchor = root_anchor;
        if let (Some(lost), Role::Free) = (self.role.stage(), role) {
            if lost > 0 {
                self.hold_down = Some((lost, now + self.hold_down_time()));
            }
        }
        if role != self.role {
            // The advice used may be another's.
            self.belief_found = None;
            self.belief_version += 1;
            self.events.push_back(Event::RoleChanged {
                from: self.role,
                to: role,
            });
        }
        self.role = role;
        if role != Role::Free || self.inherited.as_ref().is_some_and(|h| now >= h.until) {
            self.inherited = None;
        }
        // Root succession searches the lost root's belief, place by place.
        let standing_at = self
            .allocation
            .filter(|&s| self.model.stands_at(observation, s));
        if let Some(h) = &mut self.inherited {
            if !h.search(standing_at, now, self.model.allowed()) {
                self.inherited = None;
            }
        }
    }

    /// The local evidence, computed again unless the one kept has the terms the role wants
    /// and its inputs are unchanged.
    fn update_evidence(&mut self) {
        let Some(observation) = &self.observation else {
            return;
        };
        let terms = if self.config.rules.stages && self.role != Role::Root {
            EvidenceTerms::WithoutRoot
        } else {
            EvidenceTerms::All
        };
        if self.evidence_terms == Some(terms) {
            return;
        }
        let shared: Vec<&Distribution> = (self.neighbours.values())
            .filter_map(|n| n.belief.as_ref())
            .collect();
        let (model, evidence) = (&self.model, &mut self.evidence);
        match terms {
            EvidenceTerms::WithoutRoot => {
                model.local_evidence_without_root(observation, &shared, evidence)
            }
            EvidenceTerms::All => model.local_evidence(observation, &shared, evidence),
        }
        self.evidence_terms = Some(terms);
        self.belief_found = None;
    }

    /// The belief (Eq. 1) and what its computation found, computed again unless its inputs
    /// are unchanged. An inherited belief changes as it is searched: the belief is computed
    /// again while there is one, and once more after.
    fn update_belief(&mut self) -> BeliefFound {
        if let (Some(found), None) = (self.belief_found, &self.inherited) {
            return found;
        }
        let inherited = self.inherited.as_ref().map(|h| &h.belief);
        let messages = self.used_advice().map(|(_, a)| a).chain(inherited);
        let (b, how) = belief(&self.evidence, messages, self.model.allowed());
        if !b.same_support_and_values(&self.belief) {
            self.belief_version += 1;
        }
        self.belief = b;
        let found = BeliefFound {
            degenerate: how == Normalisation::Degenerate,
            best: self.belief.argmax(),
        };
        self.belief_found = (self.inherited.is_none()).then_some(found);
        found
    }

    /// The allocation from the belief (Eq. 3), with hysteresis, and its event when it moves.
    fn allocate(&mut self, found: BeliefFound) {
        let (degenerate, best) = (found.degenerate, found.best);
        // A degenerate belief is uniform: its argmax (the lowest state) says nothing, so
        // the robot keeps the allocation it has.
        // A node searching a lost root's belief tries one place at a time: it keeps a place
        // the search has not crossed off (and that is not taken) until it has stood there.
        let searching = |current: usize| {
            self.inherited
                .as_ref()
                .is_some_and(|h| h.belief.get(current) > 0.0 && self.belief.get(current) > 0.0)
        };
        let keep = self.allocation.filter(|&current| {
            let h = self.config.allocation_hysteresis;
            degenerate
                || searching(current)
                || self.belief.get(best) <= (1.0 + h) * self.belief.get(current)
        });
        let to = keep.unwrap_or(best);
        if self.allocation != Some(to) {
            self.events.push_back(Event::AllocationChanged {
                from: self.allocation,
                to,
            });
            self.allocation = Some(to);
        }
    }

    /// The advice `m_{self, j}` (Eq. 2): the cavity product of the local evidence and every
    /// other neighbour's advice, through the compatibility kernel; under
    /// [`ChainRules::advise_from_allocation`](crate::ChainRules::advise_from_allocation)
    /// mixed with the kernel's row of the allocation, [`ALLOCATION_SHARE`] of it.
    fn advice_to(&mut self, j: RobotId) -> Distribution {
        let psi = self.model.compatibility();
        let allowed = self.model.allowed();
        let others = self.used_advice().filter(|&(k, _)| k != j).map(|(_, a)| a);
        let h = cavity(&self.evidence, others, usize::MAX);
        let (m, how) = advice_by(self.config.inference, &h, psi, allowed);
        let (m, how) = match self.allocation {
            Some(a) if self.config.rules.advise_from_allocation => {
                let (row, _) = allocation_advice(psi, a, allowed);
                let mixed = row
                    .as_slice()
                    .iter()
                    .zip(m.as_slice())
                    .map(|(&r, &c)| ALLOCATION_SHARE * r + (1.0 - ALLOCATION_SHARE) * c)
                    .collect();
                (Distribution::from_normalised(mixed), how)
            }
            _ => (m, how),
        };
        if how == Normalisation::Degenerate {
            self.degenerate();
        }
        m
    }

    fn degenerate(&mut self) {
        self.counters.degenerate_updates += 1;
        self.events.push_back(Event::DegenerateUpdate);
    }
}

/// The share of a node's advice drawn from the row of its allocation under
/// `advise_from_allocation`: the row alone left a recipient nowhere to go when a body stood
/// on the row's places (paper-5 kills re-formed 21 of 25 against 24 with half).
const ALLOCATION_SHARE: f32 = 0.5;

/// The advice of a node that stands at `state`: its `psi` row, as a distribution (the row's
/// uniform part spread over every state).
fn allocation_advice(
    psi: &SparseKernel,
    state: usize,
    allowed: Option<&[bool]>,
) -> (Distribution, Normalisation) {
    let n = psi.columns();
    let mut out = vec![psi.uniform_weight(state) / n as f32; n];
    let (columns, weights) = psi.row(state);
    for (&c, &w) in columns.iter().zip(weights) {
        out[c as usize] += w;
    }
    let how = normalise_in_place(&mut out, allowed);
    (Distribution::from_normalised(out), how)
}

/// `(1 - lambda) new + lambda old`: both are distributions over the same states (the
/// decoder checks the length against the model), so the mixture is one too.
fn damped(new: &Distribution, old: &Distribution, lambda: f32) -> Distribution {
    let mixed = new
        .as_slice()
        .iter()
        .zip(old.as_slice())
        .map(|(&n, &o)| (1.0 - lambda) * n + lambda * o)
        .collect();
    Distribution::from_normalised(mixed)
}

/// The due time one `gap` after `due`; if that is already past (the driver slept through
/// several periods), one `gap` after `now`, so that a late wake-up gives one message, not a
/// burst.
fn next_due(due: Instant, gap: std::time::Duration, now: Instant) -> Instant {
    let next = due + gap;
    if next <= now {
        now + gap
    } else {
        next
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search crosses off a place once the node has stood there for the dwell, moves
    /// on to the next, and ends when every place is crossed off.
    #[test]
    fn searching_a_lost_roots_belief_crosses_off_each_place_stood_at() {
        let t0 = Instant::from_micros(0);
        let belief = Distribution::from_weights(vec![0.5, 0.3, 0.2], None)
            .unwrap()
            .0;
        let mut h = Inherited {
            belief,
            until: t0 + crate::ROOT_SUCCESSION,
            standing: None,
        };
        assert!(h.search(Some(0), t0, None));
        // Not long enough, and walking off resets the clock.
        assert!(h.search(Some(0), t0 + SEARCH_DWELL / 2, None));
        assert!(h.search(None, t0 + SEARCH_DWELL / 2, None));
        assert!(h.search(Some(0), t0 + SEARCH_DWELL, None));
        assert_eq!(h.belief.get(0), 0.5);
        assert!(h.search(Some(0), t0 + 2 * SEARCH_DWELL, None));
        assert_eq!(h.belief.get(0), 0.0);
        assert!((h.belief.get(1) - 0.6).abs() < 1e-6);
        assert_eq!(h.belief.argmax(), 1);
        let t1 = t0 + 3 * SEARCH_DWELL;
        for state in [1, 2] {
            h.search(Some(state), t1, None);
            let done = !h.search(Some(state), t1 + SEARCH_DWELL, None);
            assert_eq!(done, state == 2, "state {state}");
        }
    }

    #[test]
    fn advice_from_an_allocation_is_its_row_and_a_uniform_row_is_uniform() {
        let rows = vec![vec![(1, 0.75), (2, 0.25)], vec![], vec![(0, 1.0)]];
        let psi = SparseKernel::from_rows(3, rows)
            .unwrap()
            .with_uniform_parts(vec![(1, 1.0)])
            .unwrap();
        let (m, how) = allocation_advice(&psi, 0, None);
        assert_eq!(how, Normalisation::Normal);
        assert_eq!(m.as_slice(), &[0.0, 0.75, 0.25]);
        let (u, _) = allocation_advice(&psi, 1, None);
        assert!(u.as_slice().iter().all(|&p| (p - 1.0 / 3.0).abs() < 1e-6));
    }

    #[test]
    fn damped_advice_keeps_lambda_of_the_old_message_and_stays_normalised() {
        let new = Distribution::from_weights(vec![1.0, 0.0], None).unwrap().0;
        let old = Distribution::from_weights(vec![0.0, 1.0], None).unwrap().0;
        let m = damped(&new, &old, 0.25);
        assert_eq!(m.as_slice(), &[0.75, 0.25]);
    }

    #[test]
    fn a_negative_hysteresis_is_refused() {
        let config = NodeConfig {
            allocation_hysteresis: -0.5,
            ..NodeConfig::default()
        };
        assert_eq!(
            config.validate(),
            Err(ConfigError::AllocationHysteresis(-0.5))
        );
    }

    #[test]
    fn a_damping_of_one_would_freeze_advice_and_is_refused() {
        let config = NodeConfig {
            advice_damping: 1.0,
            ..NodeConfig::default()
        };
        assert_eq!(config.validate(), Err(ConfigError::AdviceDamping(1.0)));
    }

    /// The evidence and the belief computed afresh from what the node holds now, as its last
    /// refresh would have computed them had it kept nothing.
    fn afresh<M: AllocationModel, A: Copy + Eq + Ord>(node: &Node<M, A>) -> (Vec<f32>, Vec<f32>) {
        let observation = node.observation.as_ref().expect("observed");
        let shared: Vec<&Distribution> = (node.neighbours.values())
            .filter_map(|n| n.belief.as_ref())
            .collect();
        let mut evidence = vec![0.0; node.model.states()];
        if node.config.rules.stages && node.role != Role::Root {
            (node.model).local_evidence_without_root(observation, &shared, &mut evidence);
        } else {
            (node.model).local_evidence(observation, &shared, &mut evidence);
        }
        let inherited = node.inherited.as_ref().map(|h| &h.belief);
        let messages = node.used_advice().map(|(_, a)| a).chain(inherited);
        let (b, _) = belief(&evidence, messages, node.model.allowed());
        (evidence, b.into_vec())
    }

    fn bits(v: &[f32]) -> Vec<u32> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// The kept evidence and belief are what computing them afresh gives, at every instant a
    /// node is not waiting to refresh: robots that move, a lossy network, a robot that
    /// stops (its neighbours drop it, and a recruit of a lost root inherits its belief).
    #[test]
    fn what_a_node_keeps_between_refreshes_is_what_it_would_compute_afresh() {
        use crate::testing::{Corridor, NetworkConfig, Swarm};
        use crate::ChainRules;
        let corridor = Arc::new(Corridor::new(16, 4).unwrap());
        let (mut checked, mut kept, mut inheriting) = (0, 0, 0);
        for seed in 0..6u64 {
            let positions = [14, 1, 3, 8, 9, 5];
            let configs = (0..positions.len() as u64)
                .map(|i| NodeConfig {
                    seed: seed * 100 + i,
                    rules: ChainRules::TUNED,
                    ..NodeConfig::default()
                })
                .collect();
            let network = NetworkConfig {
                loss: 0.2,
                seed,
                ..NetworkConfig::default()
            };
            let mut s = Swarm::new(corridor.clone(), configs, network).unwrap();
            for (i, &p) in positions.iter().enumerate() {
                s.observe(i, corridor.observe(p, 15));
            }
            for tick in 1..=400u64 {
                s.drive(Instant::from_micros(tick * 100_000));
                if tick % 50 == 0 {
                    let i = (tick / 50) as usize % positions.len();
                    let moved = (positions[i] + tick as usize / 50) % 16;
                    s.observe(i, corridor.observe(moved, 15));
                }
                if tick == 200 {
                    s.stop(0);
                }
                for (i, node) in s.nodes().iter().enumerate() {
                    if !s.is_running(i) || node.refresh_due.is_some() {
                        continue;
                    }
                    let (evidence, b) = afresh(node);
                    assert_eq!(
                        bits(&node.evidence),
                        bits(&evidence),
                        "seed {seed}, {tick}, {i}"
                    );
                    assert_eq!(
                        bits(node.belief.as_slice()),
                        bits(&b),
                        "seed {seed}, {tick}, {i}"
                    );
                    checked += 1;
                    kept += usize::from(node.evidence_terms.is_some());
                    inheriting += usize::from(node.inherited.is_some());
                }
            }
        }
        assert!(
            checked > 3000 && kept > 1000 && inheriting > 0,
            "{checked} checks, {kept} kept, {inheriting} inheriting"
        );
    }

    /// A shared belief heard again unchanged leaves the evidence as it is; a changed one has
    /// it computed again; new advice has the belief computed again, not the evidence.
    #[test]
    fn only_a_changed_shared_belief_has_the_evidence_computed_again() {
        use crate::testing::Corridor;
        let model = Arc::new(Corridor::new(16, 4).unwrap());
        let observation = model.observe(2, 12);
        let mut node = Node::new(RobotId(0), NodeConfig::default(), model, Instant::ZERO).unwrap();
        node.observe(Instant::ZERO, observation);
        let peak = |at: usize| {
            let mut w = vec![0.0; 16];
            w[at] = 1.0;
            Distribution::from_weights(w, None).unwrap().0
        };
        // From robot 1: its belief peaked at `own`, with advice to this node peaked at
        // `advised` (or to robot 2, none for this node).
        let message = |sequence: u64, own: usize, advised: Option<usize>| {
            let stamp = Stamp {
                sender: RobotId(1),
                epoch: 0,
                sequence,
            };
            let advice = advised.map(peak);
            let body = Outgoing::Advice {
                recipient: RobotId(if advised.is_some() { 0 } else { 2 }),
                stage: None,
                advice: advice.as_ref(),
                belief: &peak(own),
            };
            wire::encode(stamp, &body, None, 1200).unwrap().bytes
        };
        let share = |sequence: u64, own: usize| message(sequence, own, None);
        let now = Instant::from_micros(1000);
        node.handle_datagram(now, 1, &share(1, 9));
        assert_eq!(node.evidence_terms, None);
        node.settle();
        let first = node.evidence.clone();
        assert!(node.evidence_terms.is_some() && node.belief_found.is_some());
        node.handle_datagram(now, 1, &share(2, 9));
        assert!(node.evidence_terms.is_some(), "the same belief again");
        node.settle();
        assert_eq!(bits(&node.evidence), bits(&first));
        node.handle_datagram(now, 1, &share(3, 10));
        assert_eq!(node.evidence_terms, None, "another belief");
        node.settle();
        assert_ne!(bits(&node.evidence), bits(&first));
        assert_eq!(bits(&node.evidence), bits(&afresh(&node).0));
        // Advice with the same shared belief: the evidence stays, the belief is computed again.
        let before = node.belief.clone();
        node.handle_datagram(now, 1, &message(4, 10, Some(3)));
        assert!(node.evidence_terms.is_some() && node.belief_found.is_none());
        node.settle();
        assert_ne!(node.belief, before);
        assert_eq!(bits(node.belief.as_slice()), bits(&afresh(&node).1));
    }
}
