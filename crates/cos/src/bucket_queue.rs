//! The priority queue of both Dijkstras of this crate (cells and lattice locations): a ring
//! of buckets (Dial's algorithm), for graphs whose every edge is at least one bucket wide.
//!
//! Bucket `k` holds the tentative distances in `[k, k + 1)` bucket widths. A relaxation adds
//! at least one width, so no entry can improve another of its own bucket, and a bucket can be
//! drained in any order: pushing and popping cost O(1), against O(log n) for a binary heap.
//! The search stays label-correcting (entries carry the distance they were pushed with; the
//! caller skips one whose node has improved since), so the distances are the least fixed
//! point of the relaxation whatever the order within a bucket: a binary-heap Dijkstra's, bit
//! for bit. A ring one longest edge wide (and two buckets more) holds every entry a
//! relaxation makes; entries farther ahead (seeds far apart) wait in a heap until their
//! bucket is in reach.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A monotone queue of `(distance, index)` entries (see the module's text).
pub(crate) struct BucketQueue {
    ring: Vec<Vec<u64>>,
    /// `ring.len() - 1`: a power of two, so a bucket's slot is a mask, not a division.
    mask: usize,
    per_bucket: f32,
    /// The bucket being drained, and how far.
    current: usize,
    next: usize,
    /// Entries in the ring not popped yet.
    live: usize,
    /// Entries beyond the ring's reach.
    beyond: BinaryHeap<Reverse<u64>>,
}

impl BucketQueue {
    /// A queue for edges from `shortest` (the bucket width, positive) to `longest`.
    pub(crate) fn new(shortest: f32, longest: f32) -> BucketQueue {
        let ring_len = ((longest / shortest).ceil() as usize + 2).next_power_of_two();
        BucketQueue {
            ring: vec![Vec::new(); ring_len],
            mask: ring_len - 1,
            per_bucket: 1.0 / shortest,
            current: 0,
            next: 0,
            live: 0,
            beyond: BinaryHeap::new(),
        }
    }

    fn bucket_of(&self, d: f32) -> usize {
        (d * self.per_bucket) as usize
    }

    /// Queues `index` at distance `d`, which is not below the bucket being drained.
    #[inline(always)]
    pub(crate) fn push(&mut self, d: f32, index: usize) {
        let key = pack(d, index);
        // Not below the bucket being drained, even if rounding said so: drained with it.
        let bucket = self.bucket_of(d).max(self.current);
        if bucket - self.current < self.ring.len() {
            self.ring[bucket & self.mask].push(key);
            self.live += 1;
        } else {
            self.beyond.push(Reverse(key));
        }
    }

    /// The next entry: the bucket being drained, first in first out (its cells then come in
    /// the order their parents did, which keeps neighbouring cells close in the cache), then
    /// the next bucket that holds one. `None` once the queue is empty.
    #[inline(always)]
    pub(crate) fn pop(&mut self) -> Option<(f32, usize)> {
        let slot = self.current & self.mask;
        if let Some(&key) = self.ring[slot].get(self.next) {
            self.next += 1;
            self.live -= 1;
            return Some(unpack(key));
        }
        self.pop_from_next_bucket()
    }

    /// [`pop`](Self::pop) once the bucket being drained is empty: out of the loop's way.
    #[inline(never)]
    fn pop_from_next_bucket(&mut self) -> Option<(f32, usize)> {
        loop {
            let slot = self.current & self.mask;
            if let Some(&key) = self.ring[slot].get(self.next) {
                self.next += 1;
                self.live -= 1;
                return Some(unpack(key));
            }
            if self.live == 0 && self.beyond.is_empty() {
                return None;
            }
            self.ring[slot].clear();
            self.next = 0;
            self.current = match self.beyond.peek() {
                Some(&Reverse(key)) if self.live == 0 => self.bucket_of(unpack(key).0),
                _ => self.current + 1,
            };
            self.admit();
        }
    }

    /// The bucket of the entry last popped: every distance below `bucket` widths is settled.
    pub(crate) fn bucket(&self) -> usize {
        self.current
    }

    /// Moves into the ring the waiting entries it now reaches.
    fn admit(&mut self) {
        while let Some(&Reverse(key)) = self.beyond.peek() {
            let bucket = self.bucket_of(unpack(key).0);
            if bucket - self.current >= self.ring.len() {
                break;
            }
            self.beyond.pop();
            self.ring[bucket & self.mask].push(key);
            self.live += 1;
        }
    }
}

/// A queue entry: the distance's `f32` bits above the index (the bits of non-negative floats
/// order as the floats do).
pub(crate) fn pack(d: f32, index: usize) -> u64 {
    ((d.to_bits() as u64) << 32) | index as u64
}

/// The distance and the index of an entry [`pack`] made.
pub(crate) fn unpack(key: u64) -> (f32, usize) {
    (
        f32::from_bits((key >> 32) as u32),
        (key & 0xffff_ffff) as usize,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_come_out_bucket_by_bucket_and_far_ones_wait_their_turn() {
        let mut q = BucketQueue::new(1.0, 1.5);
        // Seeds far beyond the ring (which spans four buckets) and one in it.
        for (d, i) in [(40.2, 4), (0.5, 0), (9.0, 2), (2.5, 1), (40.7, 5), (9.9, 3)] {
            q.push(d, i);
        }
        let mut order = Vec::new();
        while let Some((d, i)) = q.pop() {
            order.push((q.bucket(), d, i));
            if i == 1 {
                q.push(3.6, 6);
            }
        }
        let buckets: Vec<usize> = order.iter().map(|&(b, _, _)| b).collect();
        assert_eq!(buckets, [0, 2, 3, 9, 9, 40, 40]);
        let indices: Vec<usize> = order.iter().map(|&(_, _, i)| i).collect();
        assert_eq!(indices, [0, 1, 6, 2, 3, 4, 5]);
    }
}
