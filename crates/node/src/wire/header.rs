//! The fixed 22-byte header every datagram opens with.
//!
//! Layout, little-endian: magic `b"MR"` (2 bytes), version (1), kind (1), sender id (4),
//! epoch (4), sequence number (8), payload length (2). The payload length must match the
//! bytes that follow the header (less the tag, when a team key is configured), so a header
//! cannot lie about its length.

use thiserror::Error;

use crate::RobotId;

/// The two bytes every MRBP datagram starts with.
pub const MAGIC: [u8; 2] = *b"MR";
/// The wire version this crate writes and accepts. Version 2 added the sender's stage to
/// the advice message and made its advice optional (a message that only shares the belief);
/// version 3 gave the beacon a payload, the sender's stage and allocation; version 4 added
/// the anchor of the sender's chain to the beacon; version 5 the successor the sender
/// advises and the state it stands at; version 6 the messages the sender received lately
/// (acknowledgements). A datagram of another version is dropped as
/// [`HeaderError::WrongVersion`], never read as this one.
pub const VERSION: u8 = 6;
/// Bytes of the header.
pub const HEADER_LEN: usize = 22;

/// What a datagram carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kind {
    /// "I am here": the sender's id, and the stage, allocation and anchor it declares.
    Beacon,
    /// An advice message to one recipient, with the sender's own belief.
    Advice,
}

impl Kind {
    fn code(self) -> u8 {
        match self {
            Kind::Beacon => 0,
            Kind::Advice => 1,
        }
    }

    fn from_code(code: u8) -> Option<Self> {
        match code {
            0 => Some(Kind::Beacon),
            1 => Some(Kind::Advice),
            _ => None,
        }
    }
}

/// The parsed header of a datagram.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Header {
    /// What the payload is.
    pub kind: Kind,
    /// Who sent it.
    pub sender: RobotId,
    /// The sender's epoch: raised on every restart so that old datagrams cannot be replayed
    /// into a fresh sequence space.
    pub epoch: u32,
    /// The sender's sequence number within its epoch.
    pub sequence: u64,
}

/// Why a header was rejected.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum HeaderError {
    /// Fewer bytes than a header.
    #[error("{len} bytes, a header needs {HEADER_LEN}")]
    Truncated {
        /// Bytes received.
        len: usize,
    },
    /// The first two bytes are not [`MAGIC`].
    #[error("magic {found:02x?} is not MRBP's")]
    WrongMagic {
        /// The bytes found.
        found: [u8; 2],
    },
    /// A version this crate does not speak.
    #[error("version {found}, expected {VERSION}")]
    WrongVersion {
        /// The version found.
        found: u8,
    },
    /// An unknown message kind.
    #[error("unknown kind {found}")]
    UnknownKind {
        /// The kind code found.
        found: u8,
    },
    /// The payload length field disagrees with the bytes received.
    #[error("header says {claimed} payload bytes, {actual} follow")]
    LengthMismatch {
        /// Length in the header.
        claimed: u16,
        /// Bytes actually present.
        actual: usize,
    },
}

impl Header {
    /// Appends the header for a payload of `payload_len` bytes to `out`.
    pub(crate) fn write(&self, payload_len: u16, out: &mut Vec<u8>) {
        out.extend_from_slice(&MAGIC);
        out.push(VERSION);
        out.push(self.kind.code());
        out.extend_from_slice(&self.sender.0.to_le_bytes());
        out.extend_from_slice(&self.epoch.to_le_bytes());
        out.extend_from_slice(&self.sequence.to_le_bytes());
        out.extend_from_slice(&payload_len.to_le_bytes());
    }

    /// Parses the header at the front of `bytes` and returns it with the payload that
    /// follows (all the remaining bytes, whose length must match the header's).
    pub(crate) fn parse(bytes: &[u8]) -> Result<(Header, &[u8]), HeaderError> {
        let (head, payload) = bytes
            .split_first_chunk::<HEADER_LEN>()
            .ok_or(HeaderError::Truncated { len: bytes.len() })?;
        let magic = [head[0], head[1]];
        if magic != MAGIC {
            return Err(HeaderError::WrongMagic { found: magic });
        }
        if head[2] != VERSION {
            return Err(HeaderError::WrongVersion { found: head[2] });
        }
        let kind = Kind::from_code(head[3]).ok_or(HeaderError::UnknownKind { found: head[3] })?;
        let u32_at =
            |i: usize| u32::from_le_bytes([head[i], head[i + 1], head[i + 2], head[i + 3]]);
        let mut seq = [0u8; 8];
        seq.copy_from_slice(&head[12..20]);
        let claimed = u16::from_le_bytes([head[20], head[21]]);
        if usize::from(claimed) != payload.len() {
            return Err(HeaderError::LengthMismatch {
                claimed,
                actual: payload.len(),
            });
        }
        let header = Header {
            kind,
            sender: RobotId(u32_at(4)),
            epoch: u32_at(8),
            sequence: u64::from_le_bytes(seq),
        };
        Ok((header, payload))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_header_round_trips_with_its_payload() {
        let h = Header {
            kind: Kind::Advice,
            sender: RobotId(7),
            epoch: 3,
            sequence: 1 << 40,
        };
        let mut out = Vec::new();
        h.write(2, &mut out);
        assert_eq!(out.len(), HEADER_LEN);
        out.extend_from_slice(&[9, 9]);
        assert_eq!(Header::parse(&out), Ok((h, &[9u8, 9][..])));
    }

    #[test]
    fn unknown_kind_is_named() {
        let mut out = Vec::new();
        let h = Header {
            kind: Kind::Beacon,
            sender: RobotId(1),
            epoch: 0,
            sequence: 0,
        };
        h.write(0, &mut out);
        out[3] = 9;
        assert_eq!(
            Header::parse(&out),
            Err(HeaderError::UnknownKind { found: 9 })
        );
    }
}
