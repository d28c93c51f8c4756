//! Flooding against residual BP on a frustrated grid (a 4 x 4 spin glass with couplings of
//! strength 1 and random signs): the classic case where synchronous updates oscillate.

mod common;

use mrbp_bp::{loopy_bp, LoopyOptions, Schedule};

fn options(schedule: Schedule, damping: f32) -> LoopyOptions {
    LoopyOptions {
        schedule,
        damping,
        tolerance: 1e-6,
        max_iterations: 500,
    }
}

/// Seeds whose grids undamped flooding never settles within 500 iterations but residual BP
/// does. Of seeds 0 to 9, flooding converges on 0 and 8 only; residual BP on all but 3.
const OSCILLATING: [u64; 7] = [1, 2, 4, 5, 6, 7, 9];

#[test]
fn residual_bp_converges_on_a_frustrated_grid_where_flooding_oscillates() {
    for seed in OSCILLATING {
        let mrf = common::spin_glass(4, 1.0, seed);
        let flood = loopy_bp(&mrf, &options(Schedule::Flooding, 0.0)).unwrap();
        assert!(!flood.converged, "seed {seed}: flooding converged");
        // Not slow convergence but a swing: messages still move by a tenth every iteration.
        assert!(flood.residual > 0.1, "seed {seed}: {}", flood.residual);
        let residual = loopy_bp(&mrf, &options(Schedule::Residual, 0.0)).unwrap();
        assert!(
            residual.converged,
            "seed {seed}: residual BP did not converge"
        );
        assert!(residual.iterations < 300, "seed {seed}");
    }
}

/// Seed 3 is the grid where residual BP alone keeps cycling; damping by one half settles it.
#[test]
fn damping_settles_the_grid_residual_bp_alone_cannot() {
    let mrf = common::spin_glass(4, 1.0, 3);
    assert!(
        !loopy_bp(&mrf, &options(Schedule::Residual, 0.0))
            .unwrap()
            .converged
    );
    let damped = loopy_bp(&mrf, &options(Schedule::Residual, 0.5)).unwrap();
    assert!(damped.converged && damped.residual <= 1e-6);
}

#[test]
fn residual_bp_is_deterministic() {
    let mrf = common::spin_glass(4, 1.0, 5);
    let a = loopy_bp(&mrf, &options(Schedule::Residual, 0.0)).unwrap();
    let b = loopy_bp(&mrf, &options(Schedule::Residual, 0.0)).unwrap();
    assert_eq!(a, b);
}
