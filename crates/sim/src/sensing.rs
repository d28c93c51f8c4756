//! What a robot makes of its sensing: the observation its MRBP node takes (docs/model.md, section 3).
//!
//! The simulator's trial runner and a robot process over UDP both build observations here,
//! so the two drivers hand their nodes the same thing.

use std::collections::BTreeMap;

use mrbp_cos::{ChainOfSight, CosObservation, GoalsInView, LocationId, Point};

use crate::world::{LaserScan, Pose};

/// How far from a location a laser hit on something not on the map rules that location out,
/// beyond the body's radius: a robot that has arrived stands within the navigator's arrival
/// tolerance (0.15 m) of its location, and the laser sees its near side, one radius closer.
const OCCUPIED_MARGIN_M: f64 = 0.2;

/// How near the centre of a body the laser sees a location may lie before it is ruled out,
/// metres: the distance robots keep between their centres (two 0.2 m radii and 5 cm), so
/// that no robot could stand on it. (At 0.35 m a robot beside a dead body kept choosing
/// places on its far side and spent up to 60 s stuck in front of it; at 0.5 m the places
/// beside a dead root from which its successor sees the goal were ruled out too.) The body's
/// centre is taken one radius behind the hit, along the beam.
const BODY_KEEP_OUT_M: f64 = 0.45;

/// Seconds a location the laser ruled out stays ruled out ([`BlockedMemory`]).
pub const BLOCKED_HOLD_S: f64 = 3.0;

/// The node's observation: where the robot is, which goals it sees, and the locations
/// its laser finds occupied now or found occupied in the last [`BLOCKED_HOLD_S`] (`memory`,
/// one per robot, at time `t_s`). The geodesic distances of the `previous` observation are
/// reused when the robot has not moved since.
pub fn observation(
    model: &ChainOfSight,
    previous: Option<&CosObservation>,
    pose: Pose,
    goals: GoalsInView,
    scan: &LaserScan,
    memory: &mut BlockedMemory,
    t_s: f64,
) -> CosObservation {
    let blocked = memory.remember(t_s, blocked_locations(model, pose, scan));
    model.observe_after(previous, pose.position(), goals, blocked)
}

/// The locations one robot's laser ruled out recently. A robot beside a body sees a
/// different side of it as it turns, so each scan alone rules out a different few of the
/// locations under it; remembered for a few seconds, they stay ruled out together and the
/// robot's allocation settles instead of hopping between them.
///
/// ```
/// use mrbp_cos::LocationId;
/// use mrbp_sim::sensing::BlockedMemory;
///
/// let mut memory = BlockedMemory::new(3.0);
/// assert_eq!(memory.remember(0.0, vec![LocationId(4)]), vec![LocationId(4)]);
/// assert_eq!(memory.remember(2.0, vec![LocationId(7)]), vec![LocationId(4), LocationId(7)]);
/// assert_eq!(memory.remember(3.5, vec![]), vec![LocationId(7)]);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BlockedMemory {
    hold_s: f64,
    /// When each remembered location was last seen occupied.
    seen_at: BTreeMap<LocationId, f64>,
}

impl BlockedMemory {
    /// A memory that keeps what it saw for `hold_s` seconds (0: only the current scan).
    pub fn new(hold_s: f64) -> Self {
        Self {
            hold_s,
            seen_at: BTreeMap::new(),
        }
    }

    /// Notes the locations ruled out at `t_s` and returns every location seen occupied
    /// within the hold time, ascending.
    pub fn remember(&mut self, t_s: f64, blocked: Vec<LocationId>) -> Vec<LocationId> {
        for id in blocked {
            self.seen_at.insert(id, t_s);
        }
        let hold = self.hold_s;
        self.seen_at
            .retain(|_, &mut seen| t_s - seen < hold || seen >= t_s);
        self.seen_at.keys().copied().collect()
    }
}

/// The locations `M(x)` rules out: those with a laser hit on something that is not on the
/// map (another robot, an obstacle) within a body's radius plus 0.2 m, or within
/// 0.45 m of the body behind the hit (the far side of a robot, which the laser
/// does not see), except the ones the robot itself stands on (as near to its own position)
/// when the hit is farther than a body's radius from them.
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
        let centre = Point::new(hit.x + body * dx, hit.y + body * dy);
        blocked.extend(
            lattice
                .around(lattice.coarse_near(hit), rings)
                .into_iter()
                .filter(|&id| {
                    // By squared distances where they decide (`closer_than`): three hypots a
                    // location were 3% of a 40-robot run.
                    let p = lattice.point(id);
                    let behind = || p.closer_than(centre, BODY_KEEP_OUT_M);
                    p.closer_than(hit, body)
                        || ((p.closer_than(hit, reach) || behind()) && !p.closer_than(own, reach))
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
    fn a_location_on_the_far_side_of_a_body_is_ruled_out() {
        // A body whose near side is 1 m ahead. A location half a metre past the hit is out of
        // reach of the hit itself, but 0.3 m from the body's centre: no robot can arrive on
        // it. One a metre past is free.
        let model = room();
        let lattice = model.lattice();
        let far = lattice.nearest(Point::new(3.8, 2.3)).unwrap();
        let p = lattice.point(far);
        let pose = Pose::new(p.x - 1.5, p.y, 0.0);
        let hit = Point::new(p.x - 0.5, p.y);
        assert!(
            p.distance(hit) > 0.4,
            "the old rule alone would not rule it out"
        );
        let blocked = blocked_locations(&model, pose, &scan(1.0));
        assert!(blocked.contains(&far), "{blocked:?}");
        let clear = lattice.nearest(Point::new(p.x + 0.5, p.y)).unwrap();
        assert!(lattice.point(clear).distance(hit) > 0.9);
        assert!(!blocked.contains(&clear), "{blocked:?}");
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
