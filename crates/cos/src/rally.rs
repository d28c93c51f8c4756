//! The pull toward a chain out of radio range: a factor of a free robot's local evidence.

use crate::{ChainOfSight, LocationId};

/// Width of the pull around the chain member's place, metres: wide enough that the places
/// beside it (its own is ruled out by its shared belief) stay near the peak.
pub const RALLY_SIGMA_M: f64 = 1.0;

/// The factor's floor far from the place, so that the distance factor `D` still orders the
/// places there and a place ruled out near the member leaves another.
pub const RALLY_FLOOR: f32 = 1e-3;

/// `R(x) = max(exp(-|x - p|^2 / (2 sigma^2)), floor)` for every location `x`, `p` the
/// place of location `toward` (docs/model.md, section 13): a free robot whose evidence holds
/// it drives to the chain it hears but cannot reach, until it hears the chain's end.
///
/// ```
/// use mrbp_cos::{floor, rally_factor, ChainOfSight, CosParams, LocationId, Point, RALLY_FLOOR};
///
/// let model = ChainOfSight::build(floor(), Point::new(2.0, 10.0), CosParams::default(), None)?;
/// let r = rally_factor(&model, LocationId(7));
/// assert_eq!(r[7], 1.0);
/// assert!(r.iter().all(|&x| (RALLY_FLOOR..=1.0).contains(&x)));
/// # Ok::<(), mrbp_cos::CosError>(())
/// ```
pub fn rally_factor(model: &ChainOfSight, toward: LocationId) -> Vec<f32> {
    let lattice = model.lattice();
    let p = lattice.point(toward);
    let s2 = 2.0 * RALLY_SIGMA_M * RALLY_SIGMA_M;
    (lattice.points().iter())
        .map(|x| ((-x.distance(p).powi(2) / s2).exp() as f32).max(RALLY_FLOOR))
        .collect()
}
