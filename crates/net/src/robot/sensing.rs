//! What a robot makes of its sensing: the observation its node takes.

use mrbp_cos::{ChainOfSight, CosObservation, LocationId, Point};
use mrbp_sim::world::{LaserScan, Pose};

/// The node's observation from a pose, whether the goal is seen, and a laser scan: the same
/// as the simulator's trial runner hands its nodes.
pub fn observation(
    model: &ChainOfSight,
    pose: Pose,
    sees_goal: bool,
    scan: &LaserScan,
) -> CosObservation {
    model.observe(
        pose.position(),
        sees_goal,
        blocked_locations(model, pose, scan),
    )
}

/// Lattice locations within a body's radius of a laser hit: something stands there now.
/// Walls never block a location this way, since locations keep the radius from walls.
/// Beams with a non-finite range (a scan from a broken sender) are skipped.
pub fn blocked_locations(model: &ChainOfSight, pose: Pose, scan: &LaserScan) -> Vec<LocationId> {
    let radius = model.params().robot_radius_m;
    let lattice = model.lattice();
    let mut blocked = Vec::new();
    for (k, &range) in scan.ranges.iter().enumerate() {
        let range = f64::from(range);
        if !range.is_finite() || range >= scan.range_max {
            continue;
        }
        let a = pose.theta + scan.angle(k);
        let hit = Point::new(pose.x + range * a.cos(), pose.y + range * a.sin());
        if let Some(id) = lattice.nearest(hit) {
            if lattice.point(id).distance(hit) < radius {
                blocked.push(id);
            }
        }
    }
    blocked
}
