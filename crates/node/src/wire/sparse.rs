//! Distributions on the wire: sparse, quantised, inside a byte limit.
//!
//! A distribution over `L` states travels as its largest masses only (chosen by the select
//! module, fitted to a limit by the pack module). Each kept mass is quantised to a `u16`
//! relative to the largest (`q = round(65535 p / p_max)`, so states below `p_max / 131070`
//! are never sent), and the kept states are written in index order as
//! `(varint(index - previous - 1), q as u16 little-endian)`. The decoder ([`unpack`]) rebuilds
//! a normalised [`Distribution`] in one pass over the entries and one write of the output
//! vector, and rejects anything that does not describe one over exactly the expected number
//! of states.

use mrbp_bp::Distribution;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::varint;

/// Fewest bytes an entry takes: a one-byte index delta and a two-byte mass.
pub(crate) const MIN_ENTRY_BYTES: usize = 3;
/// Quantisation levels of a mass.
pub(crate) const LEVELS: f32 = u16::MAX as f32;

/// A distribution as postcard carries it: states, entry count and the packed entries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct SparseWire<'a> {
    /// Number of states the distribution ranges over.
    pub states: u32,
    /// Number of packed entries.
    pub count: u32,
    /// `count` entries of `(varint index delta, u16 mass)`.
    #[serde(serialize_with = "as_bytes")]
    pub entries: &'a [u8],
}

/// Writes a byte slice as one block: postcard lays it out as a `&[u8]` sequence (a varint
/// length, then the bytes) but copies it at once instead of a byte at a time.
fn as_bytes<S: serde::Serializer>(bytes: &&[u8], serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_bytes(bytes)
}

/// Why a sparse distribution was rejected.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SparseError {
    /// The distribution ranges over another number of states than the model has.
    #[error("distribution over {found} states, the model has {expected}")]
    StatesMismatch {
        /// States claimed on the wire.
        found: u32,
        /// States of the model.
        expected: usize,
    },
    /// No entries: a distribution needs some mass.
    #[error("no entries")]
    NoEntries,
    /// More entries than states, or than the bytes can hold.
    #[error("{count} entries cannot fit {states} states in {bytes} bytes")]
    TooManyEntries {
        /// Claimed entry count.
        count: u32,
        /// Claimed states.
        states: u32,
        /// Bytes of packed entries.
        bytes: usize,
    },
    /// The entries end inside an entry.
    #[error("entry {entry} is cut short")]
    Truncated {
        /// Index of the entry that is cut.
        entry: u32,
    },
    /// An index is not below the number of states.
    #[error("entry {entry} names state {index}, beyond the {states} states")]
    IndexOutOfRange {
        /// Index of the entry.
        entry: u32,
        /// The state it names.
        index: u64,
        /// Number of states.
        states: u32,
    },
    /// Bytes are left after the last entry.
    #[error("{extra} bytes after the last entry")]
    TrailingBytes {
        /// Bytes left over.
        extra: usize,
    },
    /// Every mass is zero.
    #[error("every mass is zero")]
    ZeroMass,
}

/// Bytes postcard uses for a [`SparseWire`] with `count` entries in `entry_bytes` bytes.
pub(crate) fn wire_len(states: u32, count: u32, entry_bytes: usize) -> usize {
    let blob = u32::try_from(entry_bytes).unwrap_or(u32::MAX);
    varint::len(states) + varint::len(count) + varint::len(blob) + entry_bytes
}

/// Gap to the previous index, minus one (indices strictly increase); the first index as is.
pub(crate) fn delta(previous: Option<u32>, index: u32) -> u32 {
    match previous {
        None => index,
        Some(p) => index - p - 1,
    }
}

/// Rebuilds the distribution a [`SparseWire`] describes over exactly `expected` states.
pub(crate) fn unpack(wire: &SparseWire<'_>, expected: usize) -> Result<Distribution, SparseError> {
    if wire.states as usize != expected || expected == 0 {
        return Err(SparseError::StatesMismatch {
            found: wire.states,
            expected,
        });
    }
    if wire.count == 0 {
        return Err(SparseError::NoEntries);
    }
    let bytes = wire.entries;
    if wire.count > wire.states || wire.count as usize * MIN_ENTRY_BYTES > bytes.len() {
        return Err(SparseError::TooManyEntries {
            count: wire.count,
            states: wire.states,
            bytes: bytes.len(),
        });
    }
    // `count` is bounded by the datagram's bytes, not by the claimed states.
    let mut entries: Vec<(u32, u16)> = Vec::with_capacity(wire.count as usize);
    let mut at = 0usize;
    let mut previous: Option<u64> = None;
    let mut total = 0u64;
    for entry in 0..wire.count {
        let (d, used) = varint::read(&bytes[at..]).ok_or(SparseError::Truncated { entry })?;
        at += used;
        let index = previous.map_or(u64::from(d), |p| p + 1 + u64::from(d));
        if index >= u64::from(wire.states) {
            return Err(SparseError::IndexOutOfRange {
                entry,
                index,
                states: wire.states,
            });
        }
        let mass = bytes
            .get(at..at + 2)
            .ok_or(SparseError::Truncated { entry })?;
        let q = u16::from_le_bytes([mass[0], mass[1]]);
        at += 2;
        // `index < states`, a `u32`.
        entries.push((index as u32, q));
        total += u64::from(q);
        previous = Some(index);
    }
    if at != bytes.len() {
        return Err(SparseError::TrailingBytes {
            extra: bytes.len() - at,
        });
    }
    if total == 0 {
        return Err(SparseError::ZeroMass);
    }
    // Levels are finite and their sum is positive, so every probability is finite, in [0, 1],
    // and they sum to 1 within f32 rounding. Indices strictly increase: each is written once.
    let inv = 1.0 / total as f64;
    let (support, values) = entries
        .into_iter()
        .map(|(index, q)| (index, (f64::from(q) * inv) as f32))
        .unzip();
    Ok(Distribution::from_sparse_normalised(
        expected, support, values,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Entries `(index, level)` by increasing index, packed as the encoder writes them.
    fn wire_bytes(entries: &[(u32, u16)]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut previous = None;
        for &(index, q) in entries {
            varint::write(delta(previous, index), &mut out);
            out.extend_from_slice(&q.to_le_bytes());
            previous = Some(index);
        }
        out
    }

    #[test]
    fn levels_become_probabilities_in_proportion() {
        let bytes = wire_bytes(&[(0, 1), (5, 3), (300, 4)]);
        let wire = SparseWire {
            states: 400,
            count: 3,
            entries: &bytes,
        };
        let d = unpack(&wire, 400).unwrap();
        assert_eq!((d.get(0), d.get(5), d.get(300)), (0.125, 0.375, 0.5));
        assert_eq!(d.as_slice().iter().filter(|&&p| p > 0.0).count(), 3);
    }

    #[test]
    fn states_that_differ_from_the_model_are_rejected() {
        let bytes = wire_bytes(&[(3, 9)]);
        let wire = SparseWire {
            states: 10,
            count: 1,
            entries: &bytes,
        };
        assert_eq!(
            unpack(&wire, 11),
            Err(SparseError::StatesMismatch {
                found: 10,
                expected: 11
            })
        );
    }
}
