//! One test per attack on the decoder and the node: each is dropped, counted under its reason,
//! and never panics.

mod support;

use std::sync::Arc;

use mrbp_bp::Distribution;
use mrbp_node::testing::Corridor;
use mrbp_node::wire::{
    decode, encode, BeaconMessage, DecodeError, HeaderError, Outgoing, SparseError, Stamp, TeamKey,
    HEADER_LEN, VERSION,
};
use mrbp_node::{DropReason, Instant, Node, NodeConfig, RobotId};
use support::{advice_datagram, STATES};

const KEY: [u8; 32] = [5; 32];

fn advice_bytes(sender: u32, epoch: u32, sequence: u64, key: Option<&TeamKey>) -> Vec<u8> {
    let stamp = Stamp {
        sender: RobotId(sender),
        epoch,
        sequence,
    };
    advice_datagram(stamp, 3, 5, key)
}

fn plain(sequence: u64) -> Vec<u8> {
    advice_bytes(1, 0, sequence, None)
}

/// Sets the header's payload length to the bytes that follow it.
fn fix_length(bytes: &mut [u8]) {
    let len = (bytes.len() - HEADER_LEN) as u16;
    bytes[20..22].copy_from_slice(&len.to_le_bytes());
}

fn node(key: Option<[u8; 32]>) -> Node<Corridor, u32> {
    let model = Arc::new(Corridor::new(STATES, 4).expect("valid corridor"));
    let config = NodeConfig {
        team_key: key,
        ..NodeConfig::default()
    };
    Node::new(RobotId(0), config, model, Instant::ZERO).expect("valid config")
}

#[test]
fn truncated() {
    let bytes = plain(0);
    assert_eq!(
        decode(&bytes[..10], None, STATES),
        Err(DecodeError::Header(HeaderError::Truncated { len: 10 }))
    );
}

#[test]
fn buffer_cut_at_every_byte_is_rejected_without_panic() {
    let key = TeamKey::new(KEY);
    for (bytes, key) in [
        (plain(0), None),
        (advice_bytes(1, 0, 0, Some(&key)), Some(&key)),
    ] {
        assert!(decode(&bytes, key, STATES).is_ok());
        for cut in 0..bytes.len() {
            assert!(decode(&bytes[..cut], key, STATES).is_err(), "cut at {cut}");
        }
    }
}

#[test]
fn length_that_lies() {
    let mut bytes = plain(0);
    bytes[20] = bytes[20].wrapping_add(1);
    assert!(matches!(
        decode(&bytes, None, STATES),
        Err(DecodeError::Header(HeaderError::LengthMismatch { .. }))
    ));
}

#[test]
fn wrong_magic() {
    let mut bytes = plain(0);
    bytes[0] = b'X';
    assert!(matches!(
        decode(&bytes, None, STATES),
        Err(DecodeError::Header(HeaderError::WrongMagic { .. }))
    ));
}

#[test]
fn wrong_version() {
    let mut bytes = plain(0);
    bytes[2] = 99;
    assert_eq!(
        decode(&bytes, None, STATES),
        Err(DecodeError::Header(HeaderError::WrongVersion { found: 99 }))
    );
}

#[test]
fn bad_tag() {
    let key = TeamKey::new(KEY);
    let mut bytes = advice_bytes(1, 0, 0, Some(&key));
    let last = bytes.len() - 1;
    bytes[last] ^= 0x01;
    assert_eq!(decode(&bytes, Some(&key), STATES), Err(DecodeError::BadTag));
}

#[test]
fn tampered_payload_under_a_key_fails_the_tag_before_parsing() {
    let key = TeamKey::new(KEY);
    let mut bytes = advice_bytes(1, 0, 0, Some(&key));
    bytes[0] = b'X';
    assert_eq!(decode(&bytes, Some(&key), STATES), Err(DecodeError::BadTag));
}

#[test]
fn untagged_datagram_to_a_keyed_node_is_dropped() {
    let mut n = node(Some(KEY));
    n.handle_datagram(Instant::ZERO, 1, &plain(0));
    assert!(n.neighbours().is_empty());
    assert_eq!(n.counters().dropped_total(), 1);
}

#[test]
fn wrong_key() {
    let mut n = node(Some(KEY));
    let other = TeamKey::new([6; 32]);
    n.handle_datagram(Instant::ZERO, 1, &advice_bytes(1, 0, 0, Some(&other)));
    assert_eq!(n.counters().dropped(DropReason::BadTag), 1);
    assert!(n.neighbours().is_empty());
}

#[test]
fn replayed_sequence() {
    let mut n = node(None);
    n.handle_datagram(Instant::ZERO, 1, &plain(4));
    n.handle_datagram(Instant::ZERO, 1, &plain(4));
    assert_eq!(n.counters().dropped(DropReason::Replayed), 1);
    assert_eq!(n.counters().advice_received, 1);
    n.handle_datagram(Instant::ZERO, 1, &plain(3));
    assert_eq!(
        n.counters().advice_received,
        2,
        "out of order within the window passes"
    );
}

#[test]
fn sequence_older_than_the_window() {
    let mut n = node(None);
    n.handle_datagram(Instant::ZERO, 1, &plain(100));
    n.handle_datagram(Instant::ZERO, 1, &plain(30));
    assert_eq!(n.counters().dropped(DropReason::Replayed), 1);
}

#[test]
fn old_epoch() {
    let mut n = node(None);
    n.handle_datagram(Instant::ZERO, 1, &advice_bytes(1, 5, 0, None));
    n.handle_datagram(Instant::ZERO, 1, &advice_bytes(1, 4, 99, None));
    assert_eq!(n.counters().dropped(DropReason::OldEpoch), 1);
}

#[test]
fn own_id_echoed_back() {
    let mut n = node(None);
    n.handle_datagram(Instant::ZERO, 1, &advice_bytes(0, 0, 0, None));
    assert_eq!(n.counters().dropped(DropReason::OwnId), 1);
    assert!(n.neighbours().is_empty());
}

#[test]
fn huge_l() {
    // The model has 16 states; the datagram claims a distribution over 10^9.
    let big = {
        let mut w = vec![0.0; 64];
        w[3] = 1.0;
        Distribution::from_weights(w, None).expect("finite").0
    };
    let body = Outgoing::Advice {
        recipient: RobotId(0),
        stage: None,
        advice: Some(&big),
        belief: &big,
    };
    let stamp = Stamp {
        sender: RobotId(1),
        epoch: 0,
        sequence: 0,
    };
    let mut bytes = encode(stamp, &body, None, 1200).expect("fits").bytes;
    // Payload: recipient (1 byte), stage (none, 1 byte), the advice's presence (1 byte), then
    // the advice's states varint (64 = 1 byte): make it 10^9 as a 5-byte varint.
    let at = HEADER_LEN + 3;
    assert_eq!(bytes[at], 64);
    let huge = [0x80, 0x94, 0xeb, 0xdc, 0x03];
    bytes.splice(at..at + 1, huge);
    fix_length(&mut bytes);
    assert!(matches!(
        decode(&bytes, None, STATES),
        Err(DecodeError::Distribution {
            field: "advice",
            source: SparseError::StatesMismatch {
                found: 1_000_000_000,
                ..
            }
        })
    ));
}

#[test]
fn index_beyond_l() {
    let mut bytes = plain(0);
    // Recipient, stage (none), presence, then the advice: states (16), count, blob length,
    // then the first entry's index.
    let at = HEADER_LEN + 6;
    assert!(bytes[at] < 16);
    bytes[at] = 40;
    assert!(matches!(
        decode(&bytes, None, STATES),
        Err(DecodeError::Distribution {
            field: "advice",
            source: SparseError::IndexOutOfRange { .. } | SparseError::TooManyEntries { .. }
        })
    ));
}

#[test]
fn nan_bit_pattern_in_a_mass_still_decodes_to_a_finite_distribution() {
    // Masses are u16 levels, not floats: the bytes of an f16/f32 NaN are just a large level.
    // The payload opens with the recipient, the stage (none) and the advice's presence.
    let mut bytes = plain(0);
    let at = HEADER_LEN + 7;
    bytes[at] = 0xff;
    bytes[at + 1] = 0x7f;
    let d = decode(&bytes, None, STATES).expect("still a valid datagram");
    let mrbp_node::wire::Message::Advice(m) = d.message else {
        panic!("an advice datagram decoded as {:?}", d.message);
    };
    let advice = m.advice.expect("the advice is there");
    assert!(advice.as_slice().iter().all(|p| p.is_finite() && *p >= 0.0));
    let sum: f32 = advice.as_slice().iter().sum();
    assert!((sum - 1.0).abs() < 1e-4);
}

#[test]
fn all_masses_zero() {
    let d = Distribution::from_weights(vec![1.0, 0.0, 0.0, 0.0], None)
        .expect("finite")
        .0;
    let body = Outgoing::Advice {
        recipient: RobotId(0),
        stage: None,
        advice: Some(&d),
        belief: &d,
    };
    let stamp = Stamp {
        sender: RobotId(1),
        epoch: 0,
        sequence: 0,
    };
    let mut bytes = encode(stamp, &body, None, 1200).expect("fits").bytes;
    // recipient, stage (none), presence, states, count (1), blob length (3), index, mass
    // (2 bytes).
    let at = HEADER_LEN + 7;
    bytes[at] = 0;
    bytes[at + 1] = 0;
    assert!(matches!(
        decode(&bytes, None, 4),
        Err(DecodeError::Distribution {
            field: "advice",
            source: SparseError::ZeroMass
        })
    ));
}

#[test]
fn trailing_garbage() {
    let mut bytes = plain(0);
    bytes.push(0);
    fix_length(&mut bytes);
    assert!(matches!(
        decode(&bytes, None, STATES),
        Err(DecodeError::TrailingBytes { .. })
    ));
}

#[test]
fn older_datagrams_are_not_read_as_this_version() {
    assert_eq!(VERSION, 6);
    for old in [2, 3, 4, 5] {
        let mut bytes = plain(0);
        bytes[2] = old;
        assert_eq!(
            decode(&bytes, None, STATES),
            Err(DecodeError::Header(HeaderError::WrongVersion {
                found: old
            }))
        );
    }
}

#[test]
fn beacon_carrying_an_advice_payload() {
    let mut bytes = plain(0);
    bytes[3] = 0;
    assert!(matches!(
        decode(&bytes, None, STATES),
        Err(DecodeError::TrailingBytes { .. } | DecodeError::Payload { .. })
    ));
}

#[test]
fn beacon_declaring_an_allocation_beyond_l() {
    let stamp = Stamp {
        sender: RobotId(1),
        epoch: 0,
        sequence: 0,
    };
    let beacon = BeaconMessage {
        stage: Some(0),
        allocation: Some(STATES as u32),
        anchor: None,
        successor: None,
        at: None,
        acks: Vec::new(),
    };
    let bytes = encode(stamp, &Outgoing::Beacon(beacon), None, 1200)
        .expect("fits")
        .bytes;
    assert_eq!(
        decode(&bytes, None, STATES),
        Err(DecodeError::AllocationOutOfRange {
            allocation: STATES as u32,
            states: STATES
        })
    );
    let mut n = node(None);
    n.handle_datagram(Instant::ZERO, 1, &bytes);
    assert_eq!(n.counters().dropped(DropReason::BadPayload), 1);
    assert!(n.neighbours().is_empty());
}

#[test]
fn forged_sender_ids_cannot_grow_the_replay_table_without_bound() {
    let model = Arc::new(Corridor::new(STATES, 4).expect("valid corridor"));
    let config = NodeConfig {
        max_senders: 8,
        ..NodeConfig::default()
    };
    let mut n: Node<Corridor, u32> =
        Node::new(RobotId(0), config, model, Instant::ZERO).expect("valid config");
    for sender in 1..=20 {
        n.handle_datagram(Instant::ZERO, sender, &advice_bytes(sender, 0, 0, None));
    }
    assert_eq!(n.neighbours().len(), 8);
    assert_eq!(n.counters().dropped(DropReason::TooManySenders), 12);
}

#[test]
fn random_bytes_never_panic() {
    let mut n = node(None);
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    for len in 0..400usize {
        let bytes: Vec<u8> = (0..len)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                x as u8
            })
            .collect();
        n.handle_datagram(Instant::ZERO, 1, &bytes);
    }
    assert_eq!(n.counters().dropped_total(), 400);
}
