//! The sim clock as a robot process reads it: the world's time, advanced by the wall clock
//! between two sensings.

use std::time::{Duration, Instant as WallInstant};

use mrbp_node::Instant;

/// How far the clock runs past the world's last reading, sim microseconds (two world steps).
pub const MAX_AHEAD_US: u64 = 100_000;

/// The slowest time scale either side accepts, sim seconds per wall second.
pub const MIN_TIME_SCALE: f64 = 1e-3;
/// The fastest time scale either side accepts, sim seconds per wall second.
pub const MAX_TIME_SCALE: f64 = 1e4;

/// Whether `scale` is a time scale either side runs at: a number in
/// [[`MIN_TIME_SCALE`], [`MAX_TIME_SCALE`]].
pub fn time_scale_ok(scale: f64) -> bool {
    (MIN_TIME_SCALE..=MAX_TIME_SCALE).contains(&scale)
}

/// The world's clock as last heard, run forward at the time scale in between, but never more
/// than `MAX_AHEAD_US` (100 ms) past the last word from the world: a world that falls behind its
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
    /// A clock at `sim_us` now, running `scale` sim seconds per wall second (brought into
    /// [[`MIN_TIME_SCALE`], [`MAX_TIME_SCALE`]]; a scale that is not a number runs at 1).
    pub fn new(sim_us: u64, scale: f64) -> Self {
        let scale = if scale.is_nan() {
            1.0
        } else {
            scale.clamp(MIN_TIME_SCALE, MAX_TIME_SCALE)
        };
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
        Duration::try_from_secs_f64(sim.as_secs_f64() / self.scale).unwrap_or(Duration::MAX)
    }

    fn reading(&self) -> u64 {
        let wall = self.anchor_wall.elapsed().as_secs_f64();
        let ahead = ((wall * self.scale * 1e6) as u64).min(MAX_AHEAD_US);
        self.anchor_sim_us.saturating_add(ahead)
    }
}

/// An epoch for a process starting now: seconds since 1970, so that a process started
/// later (a restart) seals its datagrams in a newer epoch. Launchers that restart a process
/// within the same second give epochs explicitly.
pub fn epoch_now() -> u32 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| u32::try_from(d.as_secs()).unwrap_or(u32::MAX))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_sane_time_scales_are_accepted_and_a_clock_never_panics_on_its_scale() {
        for ok in [MIN_TIME_SCALE, 1.0, 10.0, MAX_TIME_SCALE] {
            assert!(time_scale_ok(ok), "{ok}");
        }
        for bad in [1e-300, 0.0, -1.0, 1e5, f64::INFINITY, f64::NAN] {
            assert!(!time_scale_ok(bad), "{bad}");
        }
        for scale in [1e-300, f64::MIN_POSITIVE, f64::NAN, f64::INFINITY, 0.0] {
            let mut c = SimClock::new(u64::MAX - 10, scale);
            let _ = c.wall_until(Instant::from_micros(u64::MAX));
            let _ = c.now();
            let mut c = SimClock::new(0, scale);
            let _ = c.wall_until(Instant::from_micros(u64::MAX));
        }
    }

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
