//! Whole datagrams: header, postcard payload and tag, in and out.
//!
//! `encode` never writes more than the byte budget: the two distributions of an advice
//! message share it (each gets what it needs if both fit; otherwise the smaller need is met
//! when it is under half and the other takes the rest; otherwise each gets half) and the
//! mass each had to leave out is reported. `decode` verifies the tag before it parses a byte,
//! then the header, then the payload, and accepts only distributions over the model's states.

use mrbp_bp::Distribution;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::auth::{TeamKey, TAG_LEN};
use super::header::{Header, HeaderError, Kind, HEADER_LEN};
use super::pack::{Packed, Packing};
use super::sparse::{unpack, SparseError, SparseWire};
use super::varint;
use crate::RobotId;

/// Who sends, in which epoch, with which sequence number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stamp {
    /// The sender.
    pub sender: RobotId,
    /// The sender's epoch.
    pub epoch: u32,
    /// The sender's sequence number.
    pub sequence: u64,
}

/// A message to send, borrowing its distributions.
#[derive(Debug, Clone)]
pub enum Outgoing<'a> {
    /// A beacon, broadcast: what the sender declares to every robot in range.
    Beacon(BeaconMessage),
    /// Advice `m_{sender, recipient}` (or none: the sender only shares its belief), the
    /// sender's belief and its stage in the chain.
    Advice {
        /// Whom the message is for.
        recipient: RobotId,
        /// The sender's stage: 0 for a root, one more than its predecessor's for a recruit,
        /// `None` for a robot in no chain (and always under the paper's rules).
        stage: Option<u32>,
        /// The advice message; `None` when the sender shares its belief without advising.
        advice: Option<&'a Distribution>,
        /// The sender's own belief, shared.
        belief: &'a Distribution,
    },
}

/// What a beacon declares besides the sender's id. All are `None` under the paper's rules,
/// whose beacon says only "I am here".
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct BeaconMessage {
    /// The sender's stage in the chain, as in [`AdviceMessage::stage`].
    pub stage: Option<u32>,
    /// The sender's allocation, a state of the model (below the model's state count).
    pub allocation: Option<u32>,
    /// The anchor of the sender's chain (for chain-of-sight, which goal its root sees): a
    /// root's own, a recruit's predecessor's. Only roots of the same anchor compete.
    pub anchor: Option<u32>,
    /// The robot the sender advises now (its successor), so that the successor knows between
    /// two advice messages that the advice it holds still stands (the committed-advice rule).
    pub successor: Option<u32>,
    /// The state nearest where the sender stands (for chain-of-sight: the location nearest
    /// its position), below the model's state count: a chain recruits the nearest robot.
    pub at: Option<u32>,
    /// The messages (advice or shares) the sender received lately, one per neighbour that
    /// sent it one: the feedback a sender needs to stop repeating what was heard (the
    /// acknowledged-quiet rule). Empty under the paper's rules.
    pub acks: Vec<Ack>,
}

/// "Your message with this sequence number reached me": the last message addressed to the
/// acknowledging robot by `sender`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Ack {
    /// The robot that sent the message.
    pub sender: u32,
    /// The sequence number of its datagram.
    pub sequence: u64,
}

/// A decoded message.
#[derive(Debug, Clone, PartialEq)]
pub enum Message {
    /// A beacon.
    Beacon(BeaconMessage),
    /// An advice message.
    Advice(AdviceMessage),
}

/// The content of an advice datagram.
#[derive(Debug, Clone, PartialEq)]
pub struct AdviceMessage {
    /// Whom the message is for.
    pub recipient: RobotId,
    /// The sender's stage in the chain (`None`: in no chain).
    pub stage: Option<u32>,
    /// The advice, normalised (before the receiver's uniform floor); `None` when the sender
    /// only shares its belief.
    pub advice: Option<Distribution>,
    /// The sender's shared belief.
    pub belief: Distribution,
}

/// A datagram that decoded in full.
#[derive(Debug, Clone, PartialEq)]
pub struct Datagram {
    /// Its header.
    pub header: Header,
    /// Its message.
    pub message: Message,
}

/// Bytes ready to send, and what the budget cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Encoded {
    /// The datagram.
    pub bytes: Vec<u8>,
    /// Probability mass of the advice that did not fit (0 for a beacon).
    pub advice_dropped: f32,
    /// Probability mass of the belief that did not fit (0 for a beacon).
    pub belief_dropped: f32,
}

/// Why a message could not be encoded.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum EncodeError {
    /// The budget cannot hold the header, the tag and one entry of each distribution.
    #[error("a budget of {budget} bytes cannot hold this message")]
    BudgetTooSmall {
        /// The budget.
        budget: usize,
    },
    /// The budget is beyond what the header's 16-bit payload length can describe.
    #[error("a budget of {budget} bytes exceeds the {max} a datagram may have")]
    BudgetTooLarge {
        /// The budget.
        budget: usize,
        /// The largest budget allowed.
        max: usize,
    },
}

/// Why a datagram was dropped.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum DecodeError {
    /// Too short to hold a header and the tag the team key requires.
    #[error("{len} bytes cannot hold a header and a tag")]
    TooShortForTag {
        /// Bytes received.
        len: usize,
    },
    /// The tag does not match the team key.
    #[error("the authentication tag does not match")]
    BadTag,
    /// The header is malformed.
    #[error("header: {0}")]
    Header(#[from] HeaderError),
    /// The postcard payload does not parse.
    #[error("{kind:?} payload: {source}")]
    Payload {
        /// Kind of the datagram.
        kind: Kind,
        /// What postcard found.
        source: postcard::Error,
    },
    /// Bytes are left after the payload.
    #[error("{extra} bytes after the {kind:?} payload")]
    TrailingBytes {
        /// Kind of the datagram.
        kind: Kind,
        /// Bytes left over.
        extra: usize,
    },
    /// A beacon's allocation is not a state of the model.
    #[error("field `allocation`: state {allocation} of a model with {states}")]
    AllocationOutOfRange {
        /// The state the beacon declared.
        allocation: u32,
        /// The model's state count.
        states: usize,
    },
    /// A distribution of the payload is malformed.
    #[error("field `{field}`: {source}")]
    Distribution {
        /// Which distribution: `advice` or `belief`.
        field: &'static str,
        /// What is wrong with it.
        source: SparseError,
    },
}

/// Largest budget: the header's payload length is a `u16`.
pub const MAX_BUDGET: usize = HEADER_LEN + TAG_LEN + u16::MAX as usize;

#[derive(Serialize, Deserialize)]
struct AdviceWire<'a> {
    recipient: u32,
    stage: Option<u32>,
    #[serde(borrow)]
    advice: Option<SparseWire<'a>>,
    #[serde(borrow)]
    belief: SparseWire<'a>,
}

/// Bytes of the payload's fixed fields: the recipient, the stage and the advice's presence.
fn fixed_len(recipient: RobotId, stage: Option<u32>) -> usize {
    varint::len(recipient.0) + 1 + stage.map_or(0, varint::len) + 1
}

/// Encodes `body` into one datagram of at most `budget` bytes, tagged under `key` if given.
pub fn encode(
    stamp: Stamp,
    body: &Outgoing<'_>,
    key: Option<&TeamKey>,
    budget: usize,
) -> Result<Encoded, EncodeError> {
    if budget > MAX_BUDGET {
        return Err(EncodeError::BudgetTooLarge {
            budget,
            max: MAX_BUDGET,
        });
    }
    let tag_len = if key.is_some() { TAG_LEN } else { 0 };
    let room = budget
        .checked_sub(HEADER_LEN + tag_len)
        .ok_or(EncodeError::BudgetTooSmall { budget })?;
    let (kind, payload, advice_dropped, belief_dropped) = match *body {
        Outgoing::Beacon(ref beacon) => {
            let payload = postcard::to_allocvec(beacon).expect("postcard writes into a Vec");
            if payload.len() > room {
                return Err(EncodeError::BudgetTooSmall { budget });
            }
            (Kind::Beacon, payload, 0.0, 0.0)
        }
        Outgoing::Advice {
            recipient,
            stage,
            advice,
            belief,
        } => {
            let too_small = EncodeError::BudgetTooSmall { budget };
            let room = room
                .checked_sub(fixed_len(recipient, stage))
                .ok_or(too_small.clone())?;
            let (a, b) = match advice {
                Some(advice) => {
                    let (a, b) = pack_pair(advice, belief, room).ok_or(too_small)?;
                    (Some(a), b)
                }
                None => (
                    None,
                    Packing::new(belief, room).pack(room).ok_or(too_small)?,
                ),
            };
            let wire = AdviceWire {
                recipient: recipient.0,
                stage,
                advice: a.as_ref().map(Packed::as_wire),
                belief: b.as_wire(),
            };
            // Serialising into a Vec cannot fail: the types hold no maps or unsized sequences.
            let payload = postcard::to_allocvec(&wire).expect("postcard writes into a Vec");
            let advice_dropped = a.as_ref().map_or(0.0, |a| a.dropped_mass);
            (Kind::Advice, payload, advice_dropped, b.dropped_mass)
        }
    };
    // `room` bounds the payload and the budget bounds `room` by `u16::MAX`.
    let payload_len =
        u16::try_from(payload.len()).map_err(|_| EncodeError::BudgetTooSmall { budget })?;
    let header = Header {
        kind,
        sender: stamp.sender,
        epoch: stamp.epoch,
        sequence: stamp.sequence,
    };
    let mut bytes = Vec::with_capacity(HEADER_LEN + payload.len() + tag_len);
    header.write(payload_len, &mut bytes);
    bytes.extend_from_slice(&payload);
    if let Some(key) = key {
        let tag = key.tag(&bytes);
        bytes.extend_from_slice(&tag);
    }
    debug_assert!(bytes.len() <= budget);
    Ok(Encoded {
        bytes,
        advice_dropped,
        belief_dropped,
    })
}

/// Decodes one datagram: tag first (when `key` is given), then header, then payload, whose
/// distributions must range over exactly `states` states.
pub fn decode(bytes: &[u8], key: Option<&TeamKey>, states: usize) -> Result<Datagram, DecodeError> {
    let signed = match key {
        Some(key) => {
            if bytes.len() < HEADER_LEN + TAG_LEN {
                return Err(DecodeError::TooShortForTag { len: bytes.len() });
            }
            let (signed, tag) = bytes.split_at(bytes.len() - TAG_LEN);
            if !key.verify(signed, tag) {
                return Err(DecodeError::BadTag);
            }
            signed
        }
        None => bytes,
    };
    let (header, payload) = Header::parse(signed)?;
    let message = match header.kind {
        Kind::Beacon => Message::Beacon(decode_beacon(payload, states)?),
        Kind::Advice => Message::Advice(decode_advice(payload, states)?),
    };
    Ok(Datagram { header, message })
}

fn decode_beacon(payload: &[u8], states: usize) -> Result<BeaconMessage, DecodeError> {
    let kind = Kind::Beacon;
    let (beacon, rest) = postcard::take_from_bytes::<BeaconMessage>(payload)
        .map_err(|source| DecodeError::Payload { kind, source })?;
    if !rest.is_empty() {
        return Err(DecodeError::TrailingBytes {
            kind,
            extra: rest.len(),
        });
    }
    for state in [beacon.allocation, beacon.at].into_iter().flatten() {
        if state as usize >= states {
            return Err(DecodeError::AllocationOutOfRange {
                allocation: state,
                states,
            });
        }
    }
    Ok(beacon)
}

fn decode_advice(payload: &[u8], states: usize) -> Result<AdviceMessage, DecodeError> {
    let kind = Kind::Advice;
    let (wire, rest) = postcard::take_from_bytes::<AdviceWire<'_>>(payload)
        .map_err(|source| DecodeError::Payload { kind, source })?;
    if !rest.is_empty() {
        return Err(DecodeError::TrailingBytes {
            kind,
            extra: rest.len(),
        });
    }
    let field = |field| move |source| DecodeError::Distribution { field, source };
    let advice = match &wire.advice {
        Some(a) => Some(unpack(a, states).map_err(field("advice"))?),
        None => None,
    };
    Ok(AdviceMessage {
        recipient: RobotId(wire.recipient),
        stage: wire.stage,
        advice,
        belief: unpack(&wire.belief, states).map_err(field("belief"))?,
    })
}

/// Packs two distributions into `room` bytes between them (see the module docs).
fn pack_pair(a: &Distribution, b: &Distribution, room: usize) -> Option<(Packed, Packed)> {
    let packing_a = Packing::new(a, room);
    let packing_b = Packing::new(b, room);
    let (need_a, need_b) = (packing_a.full_len(), packing_b.full_len());
    let half = room / 2;
    let (limit_a, limit_b) = if need_a + need_b <= room {
        (need_a, need_b)
    } else if need_a <= half {
        (need_a, room - need_a)
    } else if need_b <= half {
        (room - need_b, need_b)
    } else {
        (room - half, half)
    };
    Some((packing_a.pack(limit_a)?, packing_b.pack(limit_b)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A belief as MRBP makes them: a 2-D Gaussian bump (sigma 1.5 lattice cells) on a
    /// 316-wide lattice of `states` locations, over a uniform floor holding 0.1% of the mass.
    pub(crate) fn peaked_2d(states: usize) -> Distribution {
        let width = 316usize;
        let (cx, cy) = (150.0f32, 100.0f32);
        let floor = 1e-3 / states as f32;
        let mut w: Vec<f32> = (0..states)
            .map(|i| {
                let (x, y) = ((i % width) as f32, (i / width) as f32);
                let d2 = (x - cx).powi(2) + (y - cy).powi(2);
                (-d2 / (2.0 * 1.5 * 1.5)).exp()
            })
            .collect();
        let sum: f32 = w.iter().sum();
        for v in &mut w {
            *v = *v / sum * (1.0 - 1e-3) + floor;
        }
        Distribution::from_weights(w, None).unwrap().0
    }

    fn stamp() -> Stamp {
        Stamp {
            sender: RobotId(3),
            epoch: 1,
            sequence: 9,
        }
    }

    #[test]
    fn a_peaked_belief_over_100k_states_loses_under_one_percent_in_1200_bytes() {
        let d = peaked_2d(100_000);
        let body = Outgoing::Advice {
            recipient: RobotId(4),
            stage: Some(2),
            advice: Some(&d),
            belief: &d,
        };
        let key = TeamKey::new([1; 32]);
        let e = encode(stamp(), &body, Some(&key), 1200).unwrap();
        assert!(e.bytes.len() <= 1200);
        assert!(
            e.advice_dropped <= 0.01,
            "advice dropped {}",
            e.advice_dropped
        );
        assert!(
            e.belief_dropped <= 0.01,
            "belief dropped {}",
            e.belief_dropped
        );
        let back = decode(&e.bytes, Some(&key), 100_000).unwrap();
        let Message::Advice(m) = back.message else {
            panic!("an advice datagram decoded as {:?}", back.message);
        };
        assert_eq!(m.advice.unwrap().argmax(), d.argmax());
        assert_eq!(m.stage, Some(2));
    }

    #[test]
    fn a_small_need_is_met_in_full_and_the_other_takes_the_rest() {
        let narrow = Distribution::from_weights(vec![0.0, 1.0, 0.0, 0.0], None)
            .unwrap()
            .0;
        let broad = peaked_2d(100_000);
        let body = Outgoing::Advice {
            recipient: RobotId(4),
            stage: None,
            advice: Some(&narrow),
            belief: &broad,
        };
        let e = encode(stamp(), &body, None, 400).unwrap();
        assert_eq!(e.advice_dropped, 0.0);
        assert!(
            e.bytes.len() > 380 && e.bytes.len() <= 400,
            "{}",
            e.bytes.len()
        );
    }

    #[test]
    fn a_share_without_advice_gives_the_belief_the_whole_budget_and_decodes_as_none() {
        let broad = peaked_2d(100_000);
        let body = Outgoing::Advice {
            recipient: RobotId(4),
            stage: Some(7),
            advice: None,
            belief: &broad,
        };
        let e = encode(stamp(), &body, None, 1200).unwrap();
        assert!(e.bytes.len() <= 1200);
        let Message::Advice(m) = decode(&e.bytes, None, 100_000).unwrap().message else {
            panic!("a share decoded as a beacon");
        };
        assert_eq!((m.advice, m.stage), (None, Some(7)));
        assert_eq!(m.belief.argmax(), broad.argmax());
    }

    #[test]
    fn a_beacon_is_a_header_five_options_a_list_and_a_tag() {
        let key = TeamKey::new([2; 32]);
        let bare = encode(
            stamp(),
            &Outgoing::Beacon(BeaconMessage::default()),
            Some(&key),
            1200,
        );
        assert_eq!(bare.unwrap().bytes.len(), HEADER_LEN + 6 + TAG_LEN);
        let declared = BeaconMessage {
            stage: Some(2),
            allocation: Some(9),
            anchor: Some(3),
            successor: Some(4),
            at: Some(8),
            acks: vec![Ack {
                sender: 4,
                sequence: 300,
            }],
        };
        let e = encode(
            stamp(),
            &Outgoing::Beacon(declared.clone()),
            Some(&key),
            1200,
        )
        .unwrap();
        // Five options of one-byte varints, a list of one: its length, a one-byte sender and
        // a two-byte sequence.
        assert_eq!(e.bytes.len(), HEADER_LEN + 10 + 4 + TAG_LEN);
        let d = decode(&e.bytes, Some(&key), 10).unwrap();
        assert_eq!(d.message, Message::Beacon(declared));
        assert_eq!(d.header.sequence, 9);
    }
}
