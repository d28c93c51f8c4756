//! The physical invariants every run keeps, checked on its `poses.csv` (10 Hz): no
//! non-finite pose, no robot closer to a wall than its radius, no two robots overlapping, no
//! robot faster than its top speed. Returns the metres driven, so that a caller can tell the
//! checks saw motion.

use mrbp_cos::{GridMap, Point};
use mrbp_sim::world::clearance;

/// Checks `poses_csv` of a run on `map` with robots of `radius` m and `top_speed` m/s.
pub fn check_poses(map: &GridMap, poses_csv: &str, radius: f64, top_speed: f64) -> f64 {
    let mut last: Vec<Option<(f64, f64, f64)>> = Vec::new();
    let mut now: Vec<(f64, f64)> = Vec::new();
    let mut now_t = f64::NAN;
    let mut moved = 0.0;
    for line in poses_csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (t, robot, x, y, theta) = (v[0], v[1] as usize, v[2], v[3], v[4]);
        assert!(
            [t, x, y, theta].iter().all(|c| c.is_finite()),
            "robot {robot}: {line}"
        );
        if t != now_t {
            now.clear();
            now_t = t;
        }
        // The log rounds to 0.1 mm: allow that much.
        let c = clearance(map, Point::new(x, y), radius);
        assert!(
            c >= radius - 2e-4,
            "robot {robot} at t = {t}: {c} m from a wall"
        );
        for &(ox, oy) in &now {
            let d = ((x - ox).powi(2) + (y - oy).powi(2)).sqrt();
            assert!(
                d >= 2.0 * radius - 2e-4,
                "robots overlap at t = {t}: {d} m apart"
            );
        }
        now.push((x, y));
        if last.len() <= robot {
            last.resize(robot + 1, None);
        }
        if let Some((lt, lx, ly)) = last[robot] {
            let step = ((x - lx).powi(2) + (y - ly).powi(2)).sqrt();
            moved += step;
            assert!(
                step <= top_speed * (t - lt) + 2e-4,
                "robot {robot} moved {step} m in {} s",
                t - lt
            );
        }
        last[robot] = Some((t, x, y));
    }
    moved
}
