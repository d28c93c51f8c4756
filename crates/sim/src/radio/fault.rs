//! Faults of the medium that hold for a window of time: partitions, extra loss, extra delay.

/// A fault active for sends in `[from_us, to_us)` (microseconds of simulated time).
#[derive(Debug, Clone, PartialEq)]
pub enum RadioFault {
    /// Robots in different groups cannot hear each other; robots in no group hear everyone.
    Partition {
        /// Disjoint sets of robot indices.
        groups: Vec<Vec<usize>>,
        /// First microsecond of the fault.
        from_us: u64,
        /// First microsecond after it.
        to_us: u64,
    },
    /// Every copy is additionally dropped with this probability.
    Drop {
        /// Probability in `[0, 1]` (values outside are clamped).
        probability: f64,
        /// First microsecond of the fault.
        from_us: u64,
        /// First microsecond after it.
        to_us: u64,
    },
    /// Every copy is delivered this much later.
    Delay {
        /// Extra microseconds.
        extra_us: u64,
        /// First microsecond of the fault.
        from_us: u64,
        /// First microsecond after it.
        to_us: u64,
    },
}

impl RadioFault {
    /// Whether the fault holds at `now_us`.
    pub fn active(&self, now_us: u64) -> bool {
        let (from, to) = match self {
            Self::Partition { from_us, to_us, .. }
            | Self::Drop { from_us, to_us, .. }
            | Self::Delay { from_us, to_us, .. } => (*from_us, *to_us),
        };
        (from..to).contains(&now_us)
    }

    /// Whether this fault, if active, separates `a` from `b`.
    pub fn separates(&self, a: usize, b: usize) -> bool {
        match self {
            Self::Partition { groups, .. } => {
                let group = |r: usize| groups.iter().position(|g| g.contains(&r));
                matches!((group(a), group(b)), (Some(x), Some(y)) if x != y)
            }
            _ => false,
        }
    }
}
