//! The sim clock as a robot process reads it: the world's time, advanced by the wall clock
//! between two sensings.

use std::time::{Duration, Instant as WallInstant};

use mrbp_node::Instant;

/// How far the clock runs past the world's last reading, sim microseconds (two world steps).
pub const MAX_AHEAD_US: u64 = 100_000;

/// The world's clock as last heard, run forward at the time scale in between, but never more
/// than [`MAX_AHEAD_US`] past the last word from the world: a world that falls behind its
/// time scale (a loaded machine) holds the robot back with it. Never goes backwards, so the
/// node's "times must not decrease" rule holds across re-anchoring.
#[derive(Debug, Clone)]
pub struct SimClock {
    anchor_sim_us: u64,
    anchor_wall: WallInstant,
    scale: f64,
    last: u64,
}

impl SimClock {
    /// A clock at `sim_us` now, running `scale` sim seconds per wall second.
    pub fn new(sim_us: u64, scale: f64) -> Self {
        Self {
            anchor_sim_us: sim_us,
            anchor_wall: WallInstant::now(),
            scale,
            last: sim_us,
        }
    }

    /// The world said its time is `sim_us`: the clock reads that now (or stays where it is,
    /// if it had run past it, until the world catches up).
    pub fn anchor(&mut self, sim_us: u64) {
        self.anchor_sim_us = sim_us;
        self.anchor_wall = WallInstant::now();
    }

    /// Sim time now.
    pub fn now(&mut self) -> Instant {
        let t = self.reading().max(self.last);
        self.last = t;
        Instant::from_micros(t)
    }

    /// Wall time until the sim clock reaches `due` (zero if it has).
    pub fn wall_until(&mut self, due: Instant) -> Duration {
        let now = self.now();
        let sim = due.saturating_duration_since(now);
        sim.div_f64(self.scale)
    }

    fn reading(&self) -> u64 {
        let wall = self.anchor_wall.elapsed().as_secs_f64();
        let ahead = ((wall * self.scale * 1e6) as u64).min(MAX_AHEAD_US);
        self.anchor_sim_us + ahead
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clock_runs_at_its_scale_and_never_goes_back_when_anchored_earlier_or_far_ahead() {
        let mut c = SimClock::new(1_000_000, 1.0);
        std::thread::sleep(Duration::from_millis(20));
        let t = c.now().as_micros();
        assert!(t >= 1_020_000, "{t}");
        c.anchor(1_000_000);
        assert!(c.now().as_micros() >= t, "never backwards");
        let wait = c.wall_until(Instant::from_micros(t + 50_000));
        assert!(wait <= Duration::from_millis(50), "{wait:?}");
        std::thread::sleep(Duration::from_millis(150));
        assert_eq!(
            c.now().as_micros(),
            1_000_000 + MAX_AHEAD_US,
            "held back by the world"
        );
    }
}
