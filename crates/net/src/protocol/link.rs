//! One end of the world link: it seals what it sends (epoch, sequence number, and a tag
//! under the team key when there is one) and opens what it receives, counting every
//! datagram it refuses by the reason.

use std::net::SocketAddr;

use mrbp_node::wire::{ReplayError, ReplayWindow, TeamKey};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

use super::{decode, encode, DecodeError, Seal, ToRobot, ToWorld};

/// A message of the world protocol: it knows whether its decoded values make sense.
pub trait WorldMessage: Serialize + DeserializeOwned {
    /// Whether the decoded message makes sense; one that does not is refused as malformed.
    fn check(&self) -> Result<(), DecodeError>;
}

impl WorldMessage for ToWorld {
    fn check(&self) -> Result<(), DecodeError> {
        ToWorld::check(self)
    }
}

impl WorldMessage for ToRobot {
    fn check(&self) -> Result<(), DecodeError> {
        ToRobot::check(self)
    }
}

/// Datagrams one end of the world link refused, by reason (in run.json).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rejections {
    /// Did not decode, or decoded to values out of range.
    pub malformed: u64,
    /// With a team key: a tag that is not the key's (forged, altered, or unsigned).
    pub bad_tag: u64,
    /// A sequence number already accepted, or too far behind to be checked.
    pub replayed: u64,
    /// An epoch older than the sender's latest (a datagram from a previous life).
    pub old_epoch: u64,
    /// With a control token: a control message (shutdown) without it.
    pub no_token: u64,
}

impl Rejections {
    /// Every refused datagram, saturating.
    pub fn total(&self) -> u64 {
        [
            self.malformed,
            self.bad_tag,
            self.replayed,
            self.old_epoch,
            self.no_token,
        ]
        .iter()
        .fold(0u64, |a, &b| a.saturating_add(b))
    }
}

/// One end of the world link.
#[derive(Clone)]
pub struct Link {
    key: Option<TeamKey>,
    epoch: u32,
    next_sequence: u64,
    rejected: Rejections,
}

impl Link {
    /// An end that seals in `epoch` (raise it on every restart), under `key` if given, and
    /// with a key accepts only datagrams tagged under it.
    pub fn new(key: Option<TeamKey>, epoch: u32) -> Self {
        Self {
            key,
            epoch,
            next_sequence: 0,
            rejected: Rejections::default(),
        }
    }

    /// The datagram carrying `message`, with the next sequence number.
    pub fn seal<T: Serialize>(&mut self, message: &T) -> Vec<u8> {
        let seal = Seal {
            epoch: self.epoch,
            sequence: self.next_sequence,
        };
        self.next_sequence += 1;
        encode(message, seal, self.key.as_ref())
    }

    /// The seal and checked message of `bytes`, or `None` (counted) when it does not decode,
    /// fails the tag or makes no sense. Whether it is fresh is [`admit`](Self::admit)'s call.
    /// `from` names the sender in the debug log.
    pub fn open<T: WorldMessage>(&mut self, bytes: &[u8], from: SocketAddr) -> Option<(Seal, T)> {
        let opened =
            decode::<T>(bytes, self.key.as_ref()).and_then(|(s, m)| m.check().map(|()| (s, m)));
        if let Err(e) = &opened {
            tracing::debug!("bad datagram from {from}: {e}");
            match e {
                DecodeError::BadTag => self.rejected.bad_tag += 1,
                _ => self.rejected.malformed += 1,
            }
        }
        opened.ok()
    }

    /// Whether `seal` is fresh for the sender whose window is `window` (`None`: nothing
    /// heard from it yet); if so, the window moves past it. A replay or an old epoch is
    /// counted and refused.
    pub fn admit(&mut self, window: &mut Option<ReplayWindow>, seal: Seal) -> bool {
        let checked = window.map_or(Ok(()), |w| w.check(seal.epoch, seal.sequence));
        match checked {
            Ok(()) => {
                match window {
                    Some(w) => w.accept(seal.epoch, seal.sequence),
                    None => *window = Some(ReplayWindow::first(seal.epoch, seal.sequence)),
                }
                true
            }
            Err(ReplayError::OldEpoch { .. }) => {
                self.rejected.old_epoch += 1;
                false
            }
            Err(ReplayError::Replayed { .. } | ReplayError::TooOld { .. }) => {
                self.rejected.replayed += 1;
                false
            }
        }
    }

    /// Counts a message that decoded but cannot be taken (a welcome for another id, a pose
    /// that is not finite).
    pub fn refuse_malformed(&mut self) {
        self.rejected.malformed += 1;
    }

    /// Counts a control message refused for its missing or wrong token.
    pub fn refuse_control(&mut self) {
        self.rejected.no_token += 1;
    }

    /// What this end refused so far.
    pub fn rejected(&self) -> &Rejections {
        &self.rejected
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FROM: SocketAddr = SocketAddr::V4(std::net::SocketAddrV4::new(
        std::net::Ipv4Addr::LOCALHOST,
        4000,
    ));

    #[test]
    fn forged_replayed_and_old_epoch_datagrams_are_all_refused_and_counted() {
        let key = TeamKey::new([9; 32]);
        let mut robot_old = Link::new(Some(key.clone()), 1);
        let mut robot = Link::new(Some(key.clone()), 2);
        let mut stranger = Link::new(Some(TeamKey::new([8; 32])), 3);
        let mut unsigned = Link::new(None, 3);
        let mut world = Link::new(Some(key), 1);
        let mut window = None;

        let old = robot_old.seal(&ToWorld::Hello { id: 0 });
        let first = robot.seal(&ToWorld::Hello { id: 0 });
        let second = robot.seal(&ToWorld::Drive { v: 0.1, w: 0.0 });
        let (seal, _) = world.open::<ToWorld>(&first, FROM).expect("genuine");
        assert!(world.admit(&mut window, seal));
        let (seal, _) = world.open::<ToWorld>(&second, FROM).expect("genuine");
        assert!(world.admit(&mut window, seal));
        for _ in 0..100 {
            let (seal, _) = world
                .open::<ToWorld>(&second, FROM)
                .expect("a replay is well formed");
            assert!(!world.admit(&mut window, seal), "replayed");
            let (seal, _) = world.open::<ToWorld>(&old, FROM).expect("well formed");
            assert!(!world.admit(&mut window, seal), "older epoch");
            let forged = stranger.seal(&ToWorld::Hello { id: 0 });
            assert!(world.open::<ToWorld>(&forged, FROM).is_none());
            let bare = unsigned.seal(&ToWorld::Hello { id: 0 });
            assert!(world.open::<ToWorld>(&bare, FROM).is_none());
            assert!(world.open::<ToWorld>(b"MW junk", FROM).is_none());
        }
        let r = world.rejected();
        assert_eq!(
            (r.replayed, r.old_epoch, r.bad_tag, r.malformed),
            (100, 100, 100, 200),
            "an unsigned hello and junk, both shorter than a header and a tag, are malformed"
        );
        let (seal, _) = world
            .open::<ToWorld>(&robot.seal(&ToWorld::Drive { v: 0.0, w: 0.0 }), FROM)
            .expect("genuine");
        assert!(world.admit(&mut window, seal), "fresh datagrams still pass");
    }

    #[test]
    fn without_a_key_malformed_and_out_of_range_messages_are_counted() {
        let mut world = Link::new(None, 1);
        let mut robot = Link::new(None, 1);
        assert!(world.open::<ToWorld>(&[0; 40], FROM).is_none());
        let bad = robot.seal(&ToWorld::Note {
            time_us: 0,
            event: super::super::NetEvent::Allocation([f64::NAN, 0.0]),
        });
        assert!(world.open::<ToWorld>(&bad, FROM).is_none());
        assert_eq!(world.rejected().malformed, 2);
        assert_eq!(world.rejected().total(), 2);
    }
}
