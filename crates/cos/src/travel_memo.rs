//! The lattice-graph distances from the places chains need, kept once per model for every
//! robot that asks.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

/// The most distances a memo keeps, summed over its places (128 MB of `f32`): past it, it
/// starts again empty. Each entry is a function of the model and the place alone, so what
/// is forgotten is computed again the same, bit for bit.
const MAX_KEPT: usize = 32_000_000;

/// The geodesic distance on the lattice graph from a location to every location, by
/// location. Robots choosing successors ask for the same few places again and again (the
/// chain's places ahead), and the robots of one simulated team share one model.
#[derive(Debug, Default)]
pub(crate) struct TravelMemo(Mutex<BTreeMap<u32, Arc<Vec<f32>>>>);

impl Clone for TravelMemo {
    /// A copy starts empty: it is a memo, not part of the model.
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl TravelMemo {
    /// The distances from `place`, from the memo or from `compute`.
    pub(crate) fn get_or_compute(
        &self,
        place: u32,
        compute: impl FnOnce() -> Vec<f32>,
    ) -> Arc<Vec<f32>> {
        if let Some(known) = (self.0.lock().ok()).and_then(|m| m.get(&place).cloned()) {
            return known;
        }
        let distances = Arc::new(compute());
        // A poisoned lock only loses the memo: the answer is still returned.
        if let Ok(mut memo) = self.0.lock() {
            if (memo.len() + 1) * distances.len() > MAX_KEPT {
                memo.clear();
            }
            memo.insert(place, distances.clone());
        }
        distances
    }
}
