//! Encoding and checked decoding of world-protocol datagrams.

use mrbp_node::wire::{TeamKey, TAG_LEN};
use serde::{de::DeserializeOwned, Serialize};
use thiserror::Error;

/// The first two bytes of every world-protocol datagram.
pub const MAGIC: [u8; 2] = *b"MW";
/// The protocol version this build speaks (2: a `stuck` event names its recovery; 3: the
/// world decides kills itself, and no datagram can order one; 4: every datagram carries its
/// sender's epoch and sequence number, and a tag under the team key when there is one; 5: a
/// sensing names which goal the robot sees, not only whether it sees one; 6: every goal it
/// sees, not only the first).
pub const VERSION: u8 = 6;
/// Bytes before the message: magic, version, epoch, sequence number.
pub const HEADER_LEN: usize = 2 + 1 + 4 + 8;

/// Who sealed a datagram: the sender's epoch (raised on every restart) and the datagram's
/// sequence number within it. The receiver's replay window checks both.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Seal {
    /// The sender's epoch.
    pub epoch: u32,
    /// The datagram's sequence number in that epoch.
    pub sequence: u64,
}
/// The largest datagram either side sends or accepts, bytes: an MRBP datagram (at most
/// 1200 bytes in the default budget, 1472 at most) with its envelope, or a 181-beam scan.
pub const MAX_DATAGRAM: usize = 2048;

/// Why a received datagram was dropped.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum DecodeError {
    /// Shorter than the header (and the tag, with a key).
    #[error("datagram of {len} bytes is shorter than its header")]
    Truncated {
        /// Its length.
        len: usize,
    },
    /// Larger than [`MAX_DATAGRAM`].
    #[error("datagram of {len} bytes exceeds {MAX_DATAGRAM}")]
    TooLong {
        /// Its length.
        len: usize,
    },
    /// Not the world protocol's magic.
    #[error("wrong magic {got:02x?}")]
    WrongMagic {
        /// The first two bytes.
        got: [u8; 2],
    },
    /// Another protocol version.
    #[error("protocol version {got}, this build speaks {VERSION}")]
    WrongVersion {
        /// The version byte.
        got: u8,
    },
    /// With a team key: the tag is not the key's tag of the datagram (forged, altered, or
    /// sent without the key).
    #[error("the tag does not match the team key")]
    BadTag,
    /// The message does not parse.
    #[error("message does not parse: {0}")]
    Payload(String),
    /// The message parses but makes no sense (a value out of range).
    #[error("message out of bounds: {0}")]
    Invalid(&'static str),
    /// Bytes left after the message.
    #[error("{0} bytes after the message")]
    TrailingBytes(usize),
}

/// The datagram carrying `message` under `seal`, tagged with `key` when there is one.
pub fn encode<T: Serialize>(message: &T, seal: Seal, key: Option<&TeamKey>) -> Vec<u8> {
    let mut out = Vec::with_capacity(96);
    out.extend_from_slice(&MAGIC);
    out.push(VERSION);
    out.extend_from_slice(&seal.epoch.to_le_bytes());
    out.extend_from_slice(&seal.sequence.to_le_bytes());
    // Postcard writes into a Vec without limit; its only errors are for types serde cannot
    // express (maps with unknown length), which the protocol's messages do not contain.
    let mut out: Vec<u8> = postcard::to_extend(message, out).unwrap_or_default();
    if let Some(key) = key {
        let tag = key.tag(&out);
        out.extend_from_slice(&tag);
    }
    out
}

/// The seal and message in `bytes`, checked: length, tag (with a key, before any other
/// byte is looked at), header, exact parse, nothing left over. Whether the seal is fresh is
/// the receiver's replay window's business ([`super::Link`]).
pub fn decode<T: DeserializeOwned>(
    bytes: &[u8],
    key: Option<&TeamKey>,
) -> Result<(Seal, T), DecodeError> {
    if bytes.len() > MAX_DATAGRAM {
        return Err(DecodeError::TooLong { len: bytes.len() });
    }
    let tag_len = if key.is_some() { TAG_LEN } else { 0 };
    if bytes.len() < HEADER_LEN + tag_len {
        return Err(DecodeError::Truncated { len: bytes.len() });
    }
    let (signed, tag) = bytes.split_at(bytes.len() - tag_len);
    if let Some(key) = key {
        if !key.verify(signed, tag) {
            return Err(DecodeError::BadTag);
        }
    }
    let got = [signed[0], signed[1]];
    if got != MAGIC {
        return Err(DecodeError::WrongMagic { got });
    }
    if signed[2] != VERSION {
        return Err(DecodeError::WrongVersion { got: signed[2] });
    }
    let epoch = u32::from_le_bytes([signed[3], signed[4], signed[5], signed[6]]);
    let mut sequence = [0u8; 8];
    sequence.copy_from_slice(&signed[7..HEADER_LEN]);
    let seal = Seal {
        epoch,
        sequence: u64::from_le_bytes(sequence),
    };
    let (message, rest) = postcard::take_from_bytes(&signed[HEADER_LEN..])
        .map_err(|e| DecodeError::Payload(e.to_string()))?;
    if !rest.is_empty() {
        return Err(DecodeError::TrailingBytes(rest.len()));
    }
    Ok((seal, message))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::{Scan, ToRobot, ToWorld};
    use proptest::prelude::*;

    const SEAL: Seal = Seal {
        epoch: 7,
        sequence: 42,
    };

    fn enc<T: Serialize>(m: &T) -> Vec<u8> {
        encode(m, SEAL, None)
    }

    fn dec<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, DecodeError> {
        decode(bytes, None).map(|(_, m)| m)
    }

    fn sense() -> ToRobot {
        ToRobot::Sense {
            time_us: 1_250_000,
            pose: [1.0, 2.0, 0.5],
            scan: Some(Scan {
                angle_min: -1.5,
                angle_increment: 0.0174,
                range_max: 8.0,
                ranges: vec![8.0; 181],
            }),
            goals_seen: [0, 1].into_iter().collect(),
        }
    }

    #[test]
    fn every_message_round_trips_and_a_scan_fits_a_datagram() {
        let bytes = enc(&sense());
        // One Ethernet frame's UDP payload: a sensing is never fragmented.
        assert!(bytes.len() <= 1472, "{} bytes", bytes.len());
        assert_eq!(decode::<ToRobot>(&bytes, None), Ok((SEAL, sense())));
        for m in [
            ToWorld::Hello { id: 3 },
            ToWorld::Drive { v: 0.5, w: -1.0 },
            ToWorld::Radio {
                to: None,
                payload: vec![7; 1200],
            },
        ] {
            assert_eq!(dec::<ToWorld>(&enc(&m)), Ok(m));
        }
    }

    #[test]
    fn a_datagram_cut_at_any_byte_is_an_error_not_a_panic() {
        let bytes = enc(&sense());
        for cut in 0..bytes.len() {
            assert!(dec::<ToRobot>(&bytes[..cut]).is_err(), "cut at {cut}");
        }
    }

    #[test]
    fn wrong_magic_version_and_trailing_bytes_are_named() {
        let mut bytes = enc(&ToWorld::Hello { id: 1 });
        bytes.push(0);
        assert_eq!(dec::<ToWorld>(&bytes), Err(DecodeError::TrailingBytes(1)));
        bytes.pop();
        bytes[2] = 9;
        assert_eq!(
            dec::<ToWorld>(&bytes),
            Err(DecodeError::WrongVersion { got: 9 })
        );
        bytes[0] = b'X';
        assert!(matches!(
            dec::<ToWorld>(&bytes),
            Err(DecodeError::WrongMagic { .. })
        ));
    }

    #[test]
    fn with_a_key_only_an_untouched_datagram_under_that_key_opens() {
        let key = TeamKey::new([3; 32]);
        let other = TeamKey::new([4; 32]);
        let m = ToWorld::Hello { id: 2 };
        let bytes = encode(&m, SEAL, Some(&key));
        assert_eq!(decode(&bytes, Some(&key)), Ok((SEAL, m.clone())));
        assert_eq!(
            decode::<ToWorld>(&bytes, Some(&other)),
            Err(DecodeError::BadTag)
        );
        assert_eq!(
            decode::<ToWorld>(&enc(&m), Some(&key)),
            Err(DecodeError::Truncated { len: 17 }),
            "unsigned: no room for a tag"
        );
        let long = ToWorld::Radio {
            to: None,
            payload: vec![1; 40],
        };
        assert_eq!(
            decode::<ToWorld>(&enc(&long), Some(&key)),
            Err(DecodeError::BadTag),
            "unsigned, long enough: its last bytes are no tag"
        );
        for i in 0..bytes.len() {
            let mut altered = bytes.clone();
            altered[i] ^= 1;
            assert_eq!(
                decode::<ToWorld>(&altered, Some(&key)),
                Err(DecodeError::BadTag),
                "byte {i} flipped"
            );
        }
        assert!(
            decode::<ToWorld>(&bytes, None).is_err(),
            "a tag is trailing bytes to a receiver without the key"
        );
    }

    #[test]
    fn out_of_bounds_values_are_refused_by_check() {
        let welcome = |time_scale| ToRobot::Welcome {
            id: 0,
            time_us: 0,
            dt_us: 50_000,
            time_scale,
            robots: 3,
        };
        assert_eq!(welcome(10.0).check(), Ok(()));
        for bad in [1e-300, 0.0, -1.0, 1e9, f64::NAN, f64::INFINITY] {
            assert!(welcome(bad).check().is_err(), "{bad}");
        }
        assert_eq!(sense().check(), Ok(()));
        let with_scan = |f: &dyn Fn(&mut Scan)| {
            let mut m = sense();
            if let ToRobot::Sense { scan: Some(s), .. } = &mut m {
                f(s);
            }
            m
        };
        for bad in [
            with_scan(&|s| s.angle_min = f64::NAN),
            with_scan(&|s| s.angle_increment = f64::INFINITY),
            with_scan(&|s| s.range_max = f64::NAN),
            with_scan(&|s| s.range_max = -1.0),
            with_scan(&|s| s.ranges = vec![1.0; 1025]),
            with_scan(&|s| s.ranges[3] = f32::NAN),
        ] {
            assert!(bad.check().is_err(), "{bad:?}");
        }
        let m = with_scan(&|s| {
            s.ranges[0] = -2.0;
            s.ranges[1] = 100.0;
        })
        .clamped();
        let ToRobot::Sense { scan: Some(s), .. } = m else {
            unreachable!()
        };
        assert_eq!((s.ranges[0], s.ranges[1]), (0.0, 8.0));
        let mut pose_nan = sense();
        if let ToRobot::Sense { pose, .. } = &mut pose_nan {
            pose[1] = f64::NAN;
        }
        assert!(pose_nan.check().is_err());
        let note = |x, y| ToWorld::Note {
            time_us: 0,
            event: crate::protocol::NetEvent::Allocation([x, y]),
        };
        assert_eq!(note(1.0, 2.0).check(), Ok(()));
        assert!(note(f64::NAN, 2.0).check().is_err());
        assert!(note(1.0, f64::NEG_INFINITY).check().is_err());
    }

    proptest! {
        #[test]
        fn random_bytes_after_a_valid_header_never_panic(tail in proptest::collection::vec(any::<u8>(), 0..400)) {
            let mut bytes = vec![MAGIC[0], MAGIC[1], VERSION];
            bytes.extend([0; 12]);
            bytes.extend(tail);
            let _ = dec::<ToWorld>(&bytes);
            let _ = dec::<ToRobot>(&bytes);
        }
    }
}
