//! What the robots believed over a run, for the viewer (the paper's Fig. 4 at every moment):
//! each live robot's belief, local evidence and last advice from each neighbour, sampled at a
//! fixed period and quantised to one byte per location.

use crate::plan_in_place::BeliefSnapshot;

/// Values over the locations, one byte each, scaled so that the largest is 255: a heat map
/// keeps its shape, and a run of thousands of samples stays a few megabytes. The scale is
/// lost on purpose; every picture of these is normalised to its own peak anyway.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Heat(Vec<u8>);

impl Heat {
    /// `values` (non-negative) quantised against their largest; all zeros (or none finite
    /// and positive) give all zeros.
    pub fn of(values: &[f32]) -> Self {
        let peak = values
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0f32, f32::max);
        if peak <= 0.0 {
            return Self(vec![0; values.len()]);
        }
        let scale = 255.0 / peak;
        Self(
            values
                .iter()
                .map(|&v| {
                    if v.is_finite() {
                        (v.max(0.0) * scale).round().min(255.0) as u8
                    } else {
                        0
                    }
                })
                .collect(),
        )
    }

    /// One byte per location, in the lattice's order.
    pub fn as_bytes(&self) -> &[u8] {
        &self.0
    }
}

/// One robot's beliefs at one moment.
#[derive(Debug, Clone, PartialEq)]
pub struct BeliefFrame {
    /// Simulated time, seconds.
    pub t: f64,
    /// The robot.
    pub robot: u32,
    /// Its belief.
    pub belief: Heat,
    /// Its local evidence `phi` (empty before its first observation).
    pub evidence: Heat,
    /// The last advice from each neighbour, by neighbour id.
    pub advice: Vec<(u32, Heat)>,
}

impl BeliefFrame {
    /// `snapshot` taken at `t`, quantised.
    pub fn new(t: f64, snapshot: &BeliefSnapshot) -> Self {
        Self {
            t,
            robot: snapshot.robot,
            belief: Heat::of(&snapshot.belief),
            evidence: Heat::of(&snapshot.local_evidence),
            advice: snapshot
                .incoming
                .iter()
                .map(|(j, m)| (*j, Heat::of(m)))
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_peak_becomes_255_and_the_rest_keeps_its_proportion() {
        let heat = Heat::of(&[0.0, 0.5, 2.0, 1.0]);
        assert_eq!(heat.as_bytes(), &[0, 64, 255, 128]);
    }

    #[test]
    fn nothing_positive_is_all_zeros_and_bad_values_are_zero() {
        assert_eq!(Heat::of(&[0.0, 0.0]).as_bytes(), &[0, 0]);
        assert_eq!(Heat::of(&[f32::NAN, -1.0, 4.0]).as_bytes(), &[0, 0, 255]);
        assert!(Heat::of(&[]).as_bytes().is_empty());
    }
}
