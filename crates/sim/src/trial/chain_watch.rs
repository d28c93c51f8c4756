//! Watching the chain of sight over a run: when it forms, how long it holds, when it
//! re-forms after a kill (docs/model.md, section 9).

/// How long a chain of the robots' positions must stand without a break to count, seconds.
pub const HOLD_S: f64 = 5.0;

/// The state of one watched chain: formation (or, after a kill, recovery) is the start of
/// the first interval of at least [`HOLD_S`] during which a chain stood.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ChainWatch {
    streak_start: Option<Streak>,
    formed: Option<Formation>,
    standing_time_after: f64,
    time_after: f64,
    last_t: Option<f64>,
    last_standing: bool,
}

/// The start of the current unbroken interval of a standing chain.
#[derive(Debug, Clone, PartialEq)]
struct Streak {
    t: f64,
    messages: u64,
    robots: Vec<usize>,
}

/// A chain that stood for [`HOLD_S`].
#[derive(Debug, Clone, PartialEq)]
pub struct Formation {
    /// Start of the interval, seconds.
    pub at_s: f64,
    /// Advice messages sent until then.
    pub messages: u64,
    /// The chain's robots from start to goal, as it stood at `at_s`.
    pub robots: Vec<usize>,
}

impl ChainWatch {
    /// Takes the chain found at time `t` (`None`: no chain) with `messages` sent so far.
    /// Returns the formation when this sample completes it.
    pub fn sample(&mut self, t: f64, messages: u64, chain: Option<&[usize]>) -> Option<&Formation> {
        if let (Some(last), Some(_)) = (self.last_t, &self.formed) {
            let dt = t - last;
            self.time_after += dt;
            if self.last_standing {
                self.standing_time_after += dt;
            }
        }
        self.last_t = Some(t);
        self.last_standing = chain.is_some();
        let Some(robots) = chain else {
            self.streak_start = None;
            return None;
        };
        let streak = self.streak_start.get_or_insert_with(|| Streak {
            t,
            messages,
            robots: robots.to_vec(),
        });
        if self.formed.is_none() && t - streak.t >= HOLD_S - 1e-9 {
            self.formed = Some(Formation {
                at_s: streak.t,
                messages: streak.messages,
                robots: streak.robots.clone(),
            });
            return self.formed.as_ref();
        }
        None
    }

    /// The formation, once a chain has stood for [`HOLD_S`].
    pub fn formed(&self) -> Option<&Formation> {
        self.formed.as_ref()
    }

    /// Share of the time since formation during which a chain stood (0 before formation).
    pub fn held_fraction(&self) -> f64 {
        if self.time_after > 0.0 {
            self.standing_time_after / self.time_after
        } else if self.formed.is_some() {
            1.0
        } else {
            0.0
        }
    }

    /// Whether a chain stood at the last sample.
    pub fn standing(&self) -> bool {
        self.last_standing
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_counts_only_after_standing_for_the_hold_time_and_dates_from_its_start() {
        let mut w = ChainWatch::default();
        assert!(w.sample(0.0, 1, Some(&[0])).is_none());
        assert!(w.sample(4.0, 2, None).is_none(), "broken before 5 s");
        assert!(w.sample(6.0, 3, Some(&[1, 0])).is_none());
        assert!(w.sample(10.9, 4, Some(&[1, 0])).is_none());
        let f = w.sample(11.0, 5, Some(&[1])).cloned().unwrap();
        assert_eq!((f.at_s, f.messages, f.robots), (6.0, 3, vec![1, 0]));
        assert!(
            w.sample(12.0, 5, Some(&[1])).is_none(),
            "formation is reported once"
        );
    }

    #[test]
    fn held_fraction_counts_the_time_a_chain_stood_after_formation() {
        let mut w = ChainWatch::default();
        for t in 0..=5 {
            w.sample(t as f64, 0, Some(&[0]));
        }
        w.sample(6.0, 0, None);
        w.sample(8.0, 0, Some(&[0]));
        w.sample(9.0, 0, Some(&[0]));
        // After formation at t = 5: 5..6 standing, 6..8 not, 8..9 standing.
        assert!(
            (w.held_fraction() - 0.5).abs() < 1e-12,
            "{}",
            w.held_fraction()
        );
    }
}
