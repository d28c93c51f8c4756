//! How long a team stood idle: no chain standing and no robot going anywhere.

use mrbp_cos::Point;

/// A robot that has moved less than this from where a span began has gone nowhere (a parked
/// robot holding its place drifts a few centimetres; one turning on the spot does not move).
pub const IDLE_MOVE_M: f64 = 0.25;

/// The longest span in which no chain stood and no live robot moved [`IDLE_MOVE_M`] from
/// where it stood when the span began: a team stranded without a root, waiting for advice
/// nobody sends, with every robot parked. A run that says `ok` with a long idle span did
/// not fail by bad luck in driving; it stopped trying.
///
/// ```
/// use mrbp_cos::Point;
/// use mrbp_sim::trial::IdleTeam;
///
/// let mut idle = IdleTeam::default();
/// let parked = [Point::new(1.0, 1.0), Point::new(5.0, 1.0)];
/// for k in 0..=100 {
///     idle.sample(k as f64 * 0.1, &parked, false);
/// }
/// assert!((idle.longest_s() - 10.0).abs() < 1e-9);
/// // A robot drives off: the span ends.
/// idle.sample(10.1, &[Point::new(1.0, 1.0), Point::new(5.5, 1.0)], false);
/// idle.sample(11.0, &[Point::new(1.0, 1.0), Point::new(5.5, 1.0)], false);
/// assert!((idle.longest_s() - 10.0).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IdleTeam {
    /// When the current span began and where the live robots stood then; `None` while a
    /// chain stands.
    span: Option<(f64, Vec<Point>)>,
    longest_s: f64,
}

impl IdleTeam {
    /// A sample at `t` seconds: the live robots' positions (in a fixed order while the same
    /// robots live) and whether a chain stands.
    pub fn sample(&mut self, t: f64, positions: &[Point], chain_stands: bool) {
        if chain_stands {
            self.span = None;
            return;
        }
        let moved = match &self.span {
            Some((_, from)) => {
                from.len() != positions.len()
                    || from
                        .iter()
                        .zip(positions)
                        .any(|(a, b)| a.distance(*b) >= IDLE_MOVE_M)
            }
            None => true,
        };
        if moved {
            self.span = Some((t, positions.to_vec()));
        } else if let Some((since, _)) = &self.span {
            self.longest_s = self.longest_s.max(t - since);
        }
    }

    /// The longest idle span so far, seconds.
    pub fn longest_s(&self) -> f64 {
        self.longest_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_standing_chain_ends_the_span_and_a_death_starts_a_new_one() {
        let mut idle = IdleTeam::default();
        let two = [Point::new(0.0, 0.0), Point::new(3.0, 0.0)];
        idle.sample(0.0, &two, false);
        idle.sample(4.0, &two, false);
        idle.sample(5.0, &two, true);
        idle.sample(6.0, &two, false);
        idle.sample(8.0, &two, false);
        assert_eq!(idle.longest_s(), 4.0);
        // One robot died: the team that is left starts a span of its own.
        idle.sample(9.0, &two[..1], false);
        idle.sample(12.0, &two[..1], false);
        assert_eq!(idle.longest_s(), 4.0);
        idle.sample(14.0, &two[..1], false);
        assert_eq!(idle.longest_s(), 5.0);
        // A robot that drifts less than the threshold is still idle.
        idle.sample(15.0, &[Point::new(0.2, 0.0)], false);
        assert_eq!(idle.longest_s(), 6.0);
    }
}
