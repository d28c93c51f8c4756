//! What a robot makes of its sensing: the observation its MRBP node takes (SPEC section 3).
//!
//! The simulator's trial runner and a robot process over UDP both build observations here,
//! so the two drivers hand their nodes the same thing.

use mrbp_cos::{ChainOfSight, CosObservation, LocationId, Point};

use crate::world::{LaserScan, Pose};

/// How far from a location a laser hit on something not on the map rules that location out,
/// beyond the body's radius: a robot that has arrived stands within the navigator's arrival
/// tolerance (0.15 m) of its location, and the laser sees its near side, one radius closer.
const OCCUPIED_MARGIN_M: f64 = 0.2;

/// The node's observation: where the robot is, whether it sees the goal, and the locations
/// its laser finds occupied now.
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

/// The locations `M(x)` rules out: those with a laser hit on something that is not on the
/// map (another robot, an obstacle) within a body's radius plus 0.2 m, except the ones the
/// robot itself stands on (as near to its own position) when the hit is farther than a
/// body's radius from them.
///
/// A hit is on the map when the beam, continued a little, enters an occupied cell: such hits
/// are walls, which the lattice already keeps its distance from, and must not rule out the
/// locations in doorways and along corridors. Beams with a non-finite range (a scan from a
/// broken sender) are skipped. Ascending, without repeats.
pub fn blocked_locations(model: &ChainOfSight, pose: Pose, scan: &LaserScan) -> Vec<LocationId> {
    let map = model.map();
    let lattice = model.lattice();
    let reach = model.params().robot_radius_m + OCCUPIED_MARGIN_M;
    let rings = (reach / lattice.spacing_m()).ceil() as i64;
    let beyond = 0.5 * map.resolution();
    let mut blocked = Vec::new();
    for (hit, _, (dx, dy)) in scan.hits(pose) {
        let past = Point::new(hit.x + beyond * dx, hit.y + beyond * dy);
        if !map.is_free_point(past) {
            continue;
        }
        // The robot stands on the locations around itself: what it sees beside it does not
        // rule those out (another robot brushing past would otherwise chase it away), unless
        // the hit is within a body's radius of the location: a body stands on it.
        let own = pose.position();
        let body = model.params().robot_radius_m;
        blocked.extend(
            lattice
                .around(lattice.coarse_near(hit), rings)
                .into_iter()
                .filter(|&id| {
                    let p = lattice.point(id);
                    let d = p.distance(hit);
                    d < body || (d < reach && p.distance(own) >= reach)
                }),
        );
    }
    blocked.sort_unstable();
    blocked.dedup();
    blocked
}

#[cfg(test)]
mod tests {
    use super::*;
    use mrbp_cos::{CosParams, GridMap};

    /// A 10 x 4 m room walled all round, the start at its left end.
    fn room() -> ChainOfSight {
        let (w, h) = (100usize, 40usize);
        let cells = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                x == 0 || y == 0 || x == w - 1 || y == h - 1
            })
            .collect();
        let map = GridMap::new(w, h, 0.1, Point::default(), cells).unwrap();
        ChainOfSight::build(map, Point::new(1.0, 2.0), CosParams::default(), None).unwrap()
    }

    /// One beam straight ahead reading `range`.
    fn scan(range: f32) -> LaserScan {
        LaserScan {
            angle_min: 0.0,
            angle_increment: 0.0,
            range_max: 8.0,
            ranges: vec![range],
        }
    }

    #[test]
    fn a_hit_in_free_space_rules_out_the_locations_around_it() {
        let model = room();
        let pose = Pose::new(1.0, 2.0, 0.0);
        let blocked = blocked_locations(&model, pose, &scan(3.0));
        assert!(!blocked.is_empty());
        let hit = Point::new(4.0, 2.0);
        for id in &blocked {
            let d = model.lattice().point(*id).distance(hit);
            assert!(d < 0.4 + 1e-9, "location {id:?} is {d} m from the hit");
        }
    }

    #[test]
    fn a_hit_right_beside_the_robot_does_not_rule_out_where_it_stands() {
        let model = room();
        let pose = Pose::new(4.0, 2.0, 0.0);
        let own = model.lattice().nearest(pose.position()).unwrap();
        assert!(!blocked_locations(&model, pose, &scan(0.25)).contains(&own));
    }

    #[test]
    fn a_location_beside_the_robot_with_a_body_on_it_is_ruled_out() {
        // A dead robot's body 0.35 m ahead; the location at (4.25, 1.75) is 0.36 m from the
        // robot (it would be the robot's own) but 0.1 m from the hit: a body stands on it.
        let model = room();
        let pose = Pose::new(3.9, 1.85, 0.0);
        let under = model.lattice().nearest(Point::new(4.25, 1.75)).unwrap();
        assert!(blocked_locations(&model, pose, &scan(0.35)).contains(&under));
    }

    #[test]
    fn a_hit_on_a_wall_rules_out_nothing() {
        let model = room();
        let pose = Pose::new(1.0, 2.0, 0.0);
        // The east wall's inner face is at x = 9.9 m.
        assert!(blocked_locations(&model, pose, &scan(8.9)).is_empty());
    }

    #[test]
    fn a_beam_that_hits_nothing_or_is_not_a_number_rules_out_nothing() {
        let model = room();
        let pose = Pose::new(1.0, 2.0, 0.0);
        assert!(blocked_locations(&model, pose, &scan(8.0)).is_empty());
        assert!(blocked_locations(&model, pose, &scan(f32::NAN)).is_empty());
    }
}
