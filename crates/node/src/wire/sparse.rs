//! Distributions on the wire: sparse, quantised, inside a byte limit.
//!
//! A distribution over `L` states travels as its largest masses only. The encoder sorts the
//! states by mass, keeps the largest prefix whose encoding fits the limit, quantises each kept
//! mass to a `u16` relative to the largest (`q = round(65535 p / p_max)`, so states below
//! `p_max / 131070` are never sent), and writes the kept states in index order as
//! `(varint(index - previous - 1), q as u16 little-endian)`. It reports the probability mass it
//! did not send. The decoder rebuilds a normalised [`Distribution`] and rejects anything that
//! does not describe one over exactly the expected number of states.

use mrbp_bp::{normalise_in_place, Distribution};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::varint;

/// Fewest bytes an entry takes: a one-byte index delta and a two-byte mass.
const MIN_ENTRY_BYTES: usize = 3;
/// Quantisation levels of a mass.
const LEVELS: f32 = u16::MAX as f32;

/// A distribution as postcard carries it: states, entry count and the packed entries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct SparseWire<'a> {
    /// Number of states the distribution ranges over.
    pub states: u32,
    /// Number of packed entries.
    pub count: u32,
    /// `count` entries of `(varint index delta, u16 mass)`.
    pub entries: &'a [u8],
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

/// The states of one distribution that can be sent, largest mass first.
#[derive(Debug, Clone)]
pub(crate) struct RankedMasses {
    states: u32,
    /// `(state, quantised mass, mass)`, by decreasing mass then increasing state.
    ranked: Vec<(u32, u16, f32)>,
    /// `lens[k]`: encoded bytes of the first `k` ranked states.
    lens: Vec<usize>,
}

/// One distribution packed into a limit.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Packed {
    pub states: u32,
    pub count: u32,
    pub entries: Vec<u8>,
    /// Probability mass of the states that were not sent.
    pub dropped_mass: f32,
}

impl Packed {
    /// Bytes the packed distribution takes inside the postcard payload.
    #[cfg(test)]
    pub fn wire_len(&self) -> usize {
        wire_len(self.states, self.count, self.entries.len())
    }

    /// The postcard view of this packing.
    pub fn as_wire(&self) -> SparseWire<'_> {
        SparseWire {
            states: self.states,
            count: self.count,
            entries: &self.entries,
        }
    }
}

impl RankedMasses {
    /// Ranks the sendable states of `d`, keeping at most as many as `max_bytes` could hold.
    pub fn new(d: &Distribution, max_bytes: usize) -> Self {
        let p = d.as_slice();
        let states = u32::try_from(p.len()).unwrap_or(u32::MAX);
        let p_max = p.iter().copied().fold(0.0f32, f32::max);
        let scale = if p_max > 0.0 { LEVELS / p_max } else { 0.0 };
        // Masses below half a level round to zero: skip them before rounding anything.
        let threshold = p_max * (0.5 / LEVELS);
        let mut ranked: Vec<(u32, u16, f32)> = p
            .iter()
            .enumerate()
            .filter(|&(_, &w)| w >= threshold && w > 0.0)
            .map(|(i, &w)| {
                // `w <= p_max`, so `q` is in [1, LEVELS] and the cast cannot truncate.
                let q = (w * scale).round().clamp(1.0, LEVELS);
                (i as u32, q as u16, w)
            })
            .collect();
        let by_mass =
            |a: &(u32, u16, f32), b: &(u32, u16, f32)| b.2.total_cmp(&a.2).then(a.0.cmp(&b.0));
        let keep = max_bytes / MIN_ENTRY_BYTES;
        if ranked.len() > keep && keep > 0 {
            ranked.select_nth_unstable_by(keep - 1, by_mass);
            ranked.truncate(keep);
        } else if keep == 0 {
            ranked.clear();
        }
        ranked.sort_unstable_by(by_mass);
        let lens = prefix_lens(states, &ranked);
        Self {
            states,
            ranked,
            lens,
        }
    }

    /// Bytes needed to send every ranked state.
    pub fn full_len(&self) -> usize {
        self.lens[self.ranked.len()]
    }

    /// Packs the largest prefix of the ranking whose encoding takes at most `limit` bytes;
    /// `None` if not even one entry fits.
    pub fn pack(&self, limit: usize) -> Option<Packed> {
        // `lens` grows with the prefix (a split gap never takes fewer bytes than the whole).
        let lo = self
            .lens
            .partition_point(|&len| len <= limit)
            .saturating_sub(1);
        if lo == 0 {
            return None;
        }
        let mut kept: Vec<(u32, u16, f32)> = self.ranked[..lo].to_vec();
        kept.sort_unstable_by_key(|e| e.0);
        let mut entries = Vec::with_capacity(lo * MIN_ENTRY_BYTES);
        let mut previous: Option<u32> = None;
        let mut sent = 0.0f64;
        for &(index, q, w) in &kept {
            varint::write(delta(previous, index), &mut entries);
            entries.extend_from_slice(&q.to_le_bytes());
            previous = Some(index);
            sent += f64::from(w);
        }
        Some(Packed {
            states: self.states,
            count: lo as u32,
            entries,
            dropped_mass: (1.0 - sent).max(0.0) as f32,
        })
    }
}

/// Encoded bytes of every prefix of `ranked`, adding one state at a time: a new state splits
/// the gap between its neighbours in index order, so only their costs change.
fn prefix_lens(states: u32, ranked: &[(u32, u16, f32)]) -> Vec<usize> {
    let gap_len = |before: Option<u32>, after: u32| varint::len(delta(before, after));
    let mut placed = std::collections::BTreeSet::new();
    let mut bytes = 0usize;
    let mut lens = Vec::with_capacity(ranked.len() + 1);
    lens.push(wire_len(states, 0, 0));
    for (k, &(index, _, _)) in ranked.iter().enumerate() {
        let before = placed.range(..index).next_back().copied();
        let after = placed.range(index..).next().copied();
        bytes += 2 + gap_len(before, index);
        if let Some(after) = after {
            bytes = bytes + gap_len(Some(index), after) - gap_len(before, after);
        }
        placed.insert(index);
        lens.push(wire_len(states, k as u32 + 1, bytes));
    }
    lens
}

/// Gap to the previous index, minus one (indices strictly increase); the first index as is.
fn delta(previous: Option<u32>, index: u32) -> u32 {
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
    let mut p = vec![0.0f32; expected];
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
        p[index as usize] = f32::from(q);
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
    // Masses are finite u16 values with a positive sum, so normalisation is exact and normal.
    let _ = normalise_in_place(&mut p, None);
    Ok(Distribution::from_normalised(p))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn peaked(states: usize, centre: usize, sigma: f32, floor: f32) -> Distribution {
        let w = (0..states)
            .map(|i| {
                let d = (i as f32 - centre as f32) / sigma;
                (-0.5 * d * d).exp() + floor
            })
            .collect();
        Distribution::from_weights(w, None).unwrap().0
    }

    #[test]
    fn a_small_distribution_round_trips_within_quantisation() {
        let d = peaked(50, 20, 3.0, 0.0);
        let packed = RankedMasses::new(&d, 1000).pack(1000).unwrap();
        let back = unpack(&packed.as_wire(), 50).unwrap();
        assert!(back.max_abs_diff(&d) < 1e-4);
        assert!(packed.dropped_mass < 1e-4);
    }

    #[test]
    fn the_packing_never_exceeds_its_limit_and_drops_the_smallest_masses() {
        let d = peaked(10_000, 5_000, 40.0, 0.0);
        for limit in [4, 10, 64, 300, 577] {
            let ranked = RankedMasses::new(&d, limit);
            if let Some(packed) = ranked.pack(limit) {
                assert!(packed.wire_len() <= limit, "limit {limit}");
                let back = unpack(&packed.as_wire(), 10_000).unwrap();
                assert_eq!(back.argmax(), 5_000);
                assert!(packed.dropped_mass > 0.0);
            }
        }
    }

    #[test]
    fn a_limit_below_one_entry_packs_nothing() {
        let d = peaked(10, 3, 1.0, 0.0);
        assert!(RankedMasses::new(&d, 5).pack(5).is_none());
    }

    #[test]
    fn states_that_differ_from_the_model_are_rejected() {
        let d = peaked(10, 3, 1.0, 0.0);
        let packed = RankedMasses::new(&d, 100).pack(100).unwrap();
        assert_eq!(
            unpack(&packed.as_wire(), 11),
            Err(SparseError::StatesMismatch {
                found: 10,
                expected: 11
            })
        );
    }
}
