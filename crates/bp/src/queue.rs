//! An indexed max-priority queue over message slots, the scheduler of residual BP.
//!
//! Every slot `0..n` is always in the queue with a priority (its residual); the slot with the
//! largest priority comes first, ties going to the lowest index so that a schedule is
//! deterministic. Priorities are updated in place in `O(log n)`.

/// A binary max-heap over the slots `0..n`, with the position of every slot.
#[derive(Debug, Clone)]
pub(crate) struct ResidualQueue {
    /// Slots in heap order.
    heap: Vec<usize>,
    /// `position[slot]` is the index of `slot` in `heap`.
    position: Vec<usize>,
    /// `priority[slot]`, finite and non-negative.
    priority: Vec<f32>,
}

impl ResidualQueue {
    /// A queue of the slots `0..priorities.len()` with the given priorities.
    pub(crate) fn new(priorities: Vec<f32>) -> Self {
        let n = priorities.len();
        let mut queue = Self {
            heap: (0..n).collect(),
            position: (0..n).collect(),
            priority: priorities,
        };
        for i in (0..n / 2).rev() {
            queue.sift_down(i);
        }
        queue
    }

    /// The slot with the largest priority and that priority, or `None` if there are no slots.
    pub(crate) fn peek(&self) -> Option<(usize, f32)> {
        self.heap.first().map(|&s| (s, self.priority[s]))
    }

    /// Sets the priority of `slot`.
    pub(crate) fn update(&mut self, slot: usize, priority: f32) {
        let old = self.priority[slot];
        self.priority[slot] = priority;
        let at = self.position[slot];
        if priority > old {
            self.sift_up(at);
        } else {
            self.sift_down(at);
        }
    }

    /// True when slot `x` must come before slot `y`.
    fn before(&self, x: usize, y: usize) -> bool {
        let (px, py) = (self.priority[x], self.priority[y]);
        px > py || (px == py && x < y)
    }

    fn sift_up(&mut self, mut at: usize) {
        while at > 0 {
            let parent = (at - 1) / 2;
            if !self.before(self.heap[at], self.heap[parent]) {
                break;
            }
            self.swap(at, parent);
            at = parent;
        }
    }

    fn sift_down(&mut self, mut at: usize) {
        loop {
            let (left, right) = (2 * at + 1, 2 * at + 2);
            let mut best = at;
            if left < self.heap.len() && self.before(self.heap[left], self.heap[best]) {
                best = left;
            }
            if right < self.heap.len() && self.before(self.heap[right], self.heap[best]) {
                best = right;
            }
            if best == at {
                break;
            }
            self.swap(at, best);
            at = best;
        }
    }

    fn swap(&mut self, i: usize, j: usize) {
        self.heap.swap(i, j);
        self.position[self.heap[i]] = i;
        self.position[self.heap[j]] = j;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn ties_go_to_the_lowest_slot() {
        let mut q = ResidualQueue::new(vec![1.0, 3.0, 3.0, 2.0]);
        assert_eq!(q.peek(), Some((1, 3.0)));
        q.update(1, 0.0);
        assert_eq!(q.peek(), Some((2, 3.0)));
        q.update(0, 3.0);
        assert_eq!(q.peek(), Some((0, 3.0)));
    }

    proptest! {
        /// After any sequence of updates the head is the lowest slot of the largest priority.
        #[test]
        fn head_is_always_the_maximum(
            init in proptest::collection::vec(0u8..8, 1..40),
            updates in proptest::collection::vec((0usize..40, 0u8..8), 0..60),
        ) {
            let mut prio: Vec<f32> = init.iter().map(|&p| p as f32).collect();
            let mut q = ResidualQueue::new(prio.clone());
            for (slot, p) in updates {
                let slot = slot % prio.len();
                prio[slot] = p as f32;
                q.update(slot, p as f32);
                let max = prio.iter().copied().fold(0.0f32, f32::max);
                let first = prio.iter().position(|&x| x == max);
                prop_assert_eq!(q.peek().map(|(s, _)| s), first);
            }
        }
    }
}
