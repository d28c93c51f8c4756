//! The goals a robot sees at once: on a floor of several goals a robot may see two, and the
//! one a root serves is the first that no better root serves already (docs/model.md,
//! section 12).

use serde::{Deserialize, Serialize};

/// The indices of the goals in a robot's view, ascending and without repeats.
///
/// ```
/// use mrbp_cos::GoalsInView;
///
/// let both: GoalsInView = [1, 0, 1].into_iter().collect();
/// assert_eq!(both.as_slice(), &[0, 1]);
/// assert_eq!(both.first(), Some(0));
/// assert_eq!(GoalsInView::from(Some(2)).as_slice(), &[2]);
/// assert!(GoalsInView::from(None).is_empty());
/// ```
///
/// Read from a datagram, the indices are sorted and deduplicated as they are read.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(from = "Vec<u32>", into = "Vec<u32>")]
pub struct GoalsInView(Vec<u32>);

impl GoalsInView {
    /// No goal in view.
    pub fn none() -> GoalsInView {
        GoalsInView(Vec::new())
    }

    /// The lowest index in view.
    pub fn first(&self) -> Option<u32> {
        self.0.first().copied()
    }

    /// Whether no goal is in view.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The indices, ascending.
    pub fn as_slice(&self) -> &[u32] {
        &self.0
    }

    /// Whether every index is below `goals` (a sensing from the network is checked so).
    pub fn all_below(&self, goals: usize) -> bool {
        self.0.iter().all(|&g| (g as usize) < goals)
    }
}

impl From<Option<u32>> for GoalsInView {
    fn from(goal: Option<u32>) -> GoalsInView {
        GoalsInView(goal.into_iter().collect())
    }
}

impl FromIterator<u32> for GoalsInView {
    fn from_iter<I: IntoIterator<Item = u32>>(goals: I) -> GoalsInView {
        let mut v: Vec<u32> = goals.into_iter().collect();
        v.sort_unstable();
        v.dedup();
        GoalsInView(v)
    }
}

impl From<Vec<u32>> for GoalsInView {
    fn from(goals: Vec<u32>) -> GoalsInView {
        goals.into_iter().collect()
    }
}

impl From<GoalsInView> for Vec<u32> {
    fn from(goals: GoalsInView) -> Vec<u32> {
        goals.0
    }
}
