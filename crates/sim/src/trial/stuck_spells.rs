//! How long robots went without progress, from their navigators' `stuck` events.

use std::collections::BTreeMap;

use crate::nav::NavConfig;

/// Spells without progress. A navigator says `stuck` after [`NavConfig::stuck_after_s`]
/// without progress, backs off for [`NavConfig::backoff_s`] and tries again; a robot that
/// says `stuck` again within that cycle (and a second of slack) never got going, and its
/// spell goes on. A spell lasts from `stuck_after_s` before its first event to its last.
///
/// ```
/// use mrbp_sim::nav::NavConfig;
/// use mrbp_sim::trial::StuckSpells;
///
/// let mut spells = StuckSpells::new(&NavConfig::default());
/// spells.stuck(2, 30.0);
/// spells.stuck(2, 39.0); // 9 s later: stuck again right after backing off
/// spells.stuck(2, 80.0); // a new spell
/// assert_eq!(spells.longest_s(), 9.0 + 8.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct StuckSpells {
    stuck_after_s: f64,
    /// Events this far apart belong to one spell.
    same_spell_s: f64,
    /// Per robot, the current spell: its first and its last event.
    open: BTreeMap<usize, (f64, f64)>,
    /// Per robot, the seconds of all its spells.
    total: BTreeMap<usize, f64>,
    longest_s: f64,
}

impl StuckSpells {
    /// No spell yet, for robots navigating with `nav`.
    pub fn new(nav: &NavConfig) -> Self {
        Self {
            stuck_after_s: nav.stuck_after_s,
            same_spell_s: nav.stuck_after_s + nav.longest_recovery_s() + 1.0,
            open: BTreeMap::new(),
            total: BTreeMap::new(),
            longest_s: 0.0,
        }
    }

    /// Robot `robot` said `stuck` at `t` seconds.
    pub fn stuck(&mut self, robot: usize, t: f64) {
        let total = self.total.entry(robot).or_insert(0.0);
        let spell = match self.open.get_mut(&robot) {
            Some(spell) if t - spell.1 <= self.same_spell_s => {
                *total += t - spell.1;
                spell
            }
            _ => {
                *total += self.stuck_after_s;
                self.open.insert(robot, (t, t));
                self.open.get_mut(&robot).expect("just inserted")
            }
        };
        spell.1 = t;
        self.longest_s = self.longest_s.max(spell.1 - spell.0 + self.stuck_after_s);
    }

    /// Seconds robot `robot` spent stuck over all its spells; 0 when it never was.
    pub fn total_s(&self, robot: usize) -> f64 {
        self.total.get(&robot).copied().unwrap_or(0.0)
    }

    /// The longest spell so far, seconds; 0 when no robot was ever stuck.
    pub fn longest_s(&self) -> f64 {
        self.longest_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spells_are_per_robot_and_end_when_the_robot_got_going() {
        let mut spells = StuckSpells::new(&NavConfig::default());
        assert_eq!(spells.longest_s(), 0.0);
        // Robot 0 stuck once: 8 s without progress.
        spells.stuck(0, 10.0);
        assert_eq!(spells.longest_s(), 8.0);
        // Robot 1 at nearly the same time does not extend robot 0's spell.
        spells.stuck(1, 15.0);
        assert_eq!(spells.longest_s(), 8.0);
        // Robot 0 again 9.05 s later (the stuck-backoff cycle): one spell of 17.05 s.
        spells.stuck(0, 19.05);
        assert!((spells.longest_s() - 17.05).abs() < 1e-9);
        // 30 s later it is a new spell, shorter than the longest.
        spells.stuck(0, 49.05);
        assert!((spells.longest_s() - 17.05).abs() < 1e-9);
        // Robot 0 spent both spells stuck, robot 1 its one, robot 2 none.
        assert!((spells.total_s(0) - (17.05 + 8.0)).abs() < 1e-9);
        assert_eq!(spells.total_s(1), 8.0);
        assert_eq!(spells.total_s(2), 0.0);
    }

    #[test]
    fn a_spell_lasts_through_the_longest_recovery() {
        // Stuck, then a 3 s wait, then 8 s more without progress: one spell.
        let nav = NavConfig::default();
        let mut spells = StuckSpells::new(&nav);
        spells.stuck(0, 10.0);
        spells.stuck(0, 10.0 + nav.longest_recovery_s() + nav.stuck_after_s);
        assert!(spells.longest_s() > 2.0 * nav.stuck_after_s);
    }
}
