//! Packing one distribution's largest masses into a byte limit.
//!
//! A [`Packing`] holds the candidates [`largest`] chose, in index order, and what sending all
//! of them costs. [`Packing::pack`] sends them all when they fit; otherwise it sends the
//! largest number `m` of the best-ranked candidates whose encoding fits, found by binary
//! search: adding a state never shrinks the encoding (it costs two bytes of mass and splits a
//! gap into two, which never takes fewer varint bytes than the whole), so the length grows
//! with `m`. Each length is one pass over the few hundred candidates; nothing touches the
//! distribution's other states.

use mrbp_bp::Distribution;

use super::select::{largest, Candidate};
use super::sparse::{delta, wire_len, SparseWire, LEVELS, MIN_ENTRY_BYTES};
use super::varint;

/// The sendable states of one distribution and the cost of sending all of them.
#[derive(Debug, Clone)]
pub(crate) struct Packing {
    states: u32,
    /// Candidates by increasing index.
    candidates: Vec<Candidate>,
    /// Scale from a mass to its quantisation level.
    scale: f32,
    /// Encoded bytes of every candidate.
    full_len: usize,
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

impl Packing {
    /// Chooses the sendable states of `d`, at most as many as `max_bytes` could hold.
    pub fn new(d: &Distribution, max_bytes: usize) -> Self {
        let p = d.as_slice();
        let states = u32::try_from(p.len()).unwrap_or(u32::MAX);
        let selected = largest(p, max_bytes / MIN_ENTRY_BYTES);
        let scale = if selected.p_max > 0.0 {
            LEVELS / selected.p_max
        } else {
            0.0
        };
        let candidates = selected.candidates;
        let entry_bytes = entry_bytes(&candidates, |_| true);
        let full_len = wire_len(states, candidates.len() as u32, entry_bytes);
        Self {
            states,
            candidates,
            scale,
            full_len,
        }
    }

    /// Bytes needed to send every candidate.
    pub fn full_len(&self) -> usize {
        self.full_len
    }

    /// Packs the most best-ranked candidates whose encoding takes at most `limit` bytes;
    /// `None` if not even one entry fits.
    pub fn pack(&self, limit: usize) -> Option<Packed> {
        if self.full_len <= limit {
            return self.write(self.candidates.len(), |_| true);
        }
        let mut order: Vec<u64> = self.candidates.iter().map(Candidate::rank_key).collect();
        order.sort_unstable();
        // The `m` best are those whose key is at most the `m`-th best key.
        let within = |m: usize| {
            let last = order[m - 1];
            move |c: &Candidate| c.rank_key() <= last
        };
        let fits = |m: usize| {
            let bytes = entry_bytes(&self.candidates, within(m));
            wire_len(self.states, m as u32, bytes) <= limit
        };
        // Invariant: `fits(lo)` (or `lo == 0`) and `!fits(hi)`; `hi = len` does not fit.
        let (mut lo, mut hi) = (0usize, order.len());
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if fits(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        if lo == 0 {
            return None;
        }
        self.write(lo, within(lo))
    }

    /// Writes the `count` candidates that `keep` admits, in index order.
    fn write(&self, count: usize, keep: impl Fn(&Candidate) -> bool) -> Option<Packed> {
        if count == 0 {
            return None;
        }
        let mut entries = Vec::with_capacity(count * MIN_ENTRY_BYTES + count / 4);
        let mut previous: Option<u32> = None;
        let mut sent = 0.0f64;
        for c in self.candidates.iter().filter(|c| keep(c)) {
            varint::write(delta(previous, c.index), &mut entries);
            // `0 < mass <= p_max`, so the level is in (0, 65535.5]: adding a half and
            // truncating rounds it (the cast saturates at `u16::MAX`), and a candidate's mass
            // is at least half a level, so it never rounds to 0.
            let q = ((c.mass * self.scale + 0.5) as u16).max(1);
            entries.extend_from_slice(&q.to_le_bytes());
            previous = Some(c.index);
            sent += f64::from(c.mass);
        }
        Some(Packed {
            states: self.states,
            count: count as u32,
            entries,
            // The distribution sums to 1 (within f32 rounding), so the rest was not sent.
            dropped_mass: (1.0 - sent).max(0.0) as f32,
        })
    }
}

/// Bytes of the entries for the candidates (by index) that `keep` admits.
fn entry_bytes(candidates: &[Candidate], keep: impl Fn(&Candidate) -> bool) -> usize {
    let mut previous: Option<u32> = None;
    let mut bytes = 0usize;
    for c in candidates.iter().filter(|c| keep(c)) {
        bytes += 2 + varint::len(delta(previous, c.index));
        previous = Some(c.index);
    }
    bytes
}

#[cfg(test)]
mod tests {
    use super::super::sparse::unpack;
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
        let packed = Packing::new(&d, 1000).pack(1000).unwrap();
        let back = unpack(&packed.as_wire(), 50).unwrap();
        assert!(back.max_abs_diff(&d) < 1e-4);
        assert!(packed.dropped_mass < 1e-4);
    }

    #[test]
    fn the_packing_never_exceeds_its_limit_and_drops_the_smallest_masses() {
        let d = peaked(10_000, 5_000, 40.0, 0.0);
        for limit in [4, 10, 64, 300, 577] {
            let packing = Packing::new(&d, limit);
            if let Some(packed) = packing.pack(limit) {
                assert!(packed.wire_len() <= limit, "limit {limit}");
                let back = unpack(&packed.as_wire(), 10_000).unwrap();
                assert_eq!(back.argmax(), 5_000);
                assert!(packed.dropped_mass > 0.0);
            }
        }
    }

    #[test]
    fn the_largest_prefix_that_fits_is_sent_and_one_more_would_not_fit() {
        // Spread-out states (large gaps) so that the index deltas cost varying bytes.
        let w: Vec<f32> = (0..5_000)
            .map(|i| {
                if i % 37 == 0 {
                    1.0 + (i % 11) as f32
                } else {
                    0.0
                }
            })
            .collect();
        let d = Distribution::from_weights(w, None).unwrap().0;
        let packing = Packing::new(&d, 2_000);
        for limit in [8, 50, 101, 257, 400] {
            let packed = packing.pack(limit).unwrap();
            assert!(packed.wire_len() <= limit);
            let one_more = packing.pack_exactly(packed.count as usize + 1);
            assert!(one_more.wire_len() > limit, "limit {limit}");
        }
    }

    #[test]
    fn dropped_mass_is_the_mass_of_the_states_left_out() {
        let d = peaked(3_000, 1_500, 30.0, 0.0);
        let packed = Packing::new(&d, 120).pack(120).unwrap();
        let back = unpack(&packed.as_wire(), 3_000).unwrap();
        let left_out: f64 = (0..3_000)
            .filter(|&i| back.get(i) == 0.0)
            .map(|i| f64::from(d.get(i)))
            .sum();
        assert!((f64::from(packed.dropped_mass) - left_out).abs() < 1e-5);
    }

    #[test]
    fn a_limit_below_one_entry_packs_nothing() {
        let d = peaked(10, 3, 1.0, 0.0);
        assert!(Packing::new(&d, 5).pack(5).is_none());
    }

    impl Packing {
        /// The `m` best candidates, whatever their length.
        fn pack_exactly(&self, m: usize) -> Packed {
            let mut order: Vec<u64> = self.candidates.iter().map(Candidate::rank_key).collect();
            order.sort_unstable();
            let last = order[m - 1];
            self.write(m, |c| c.rank_key() <= last).unwrap()
        }
    }
}
