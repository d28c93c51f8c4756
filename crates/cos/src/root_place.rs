//! Where a root stands when the chain from its place needs more robots than the team has
//! (the root-place rule, docs/model.md, section 6).
//!
//! A root's goal term is a Gaussian around its own position: it stays where it first saw the
//! goal. Seen from the edge of a door, the chain from there may need one robot more than the
//! team holds, while a place a few metres into the goal's room needs one fewer; the chain then
//! never forms and the team stands idle. Under this rule such a root's goal term is 1 on the
//! places within reach that see the goal with the link margin and from which the team
//! suffices, and small elsewhere: its belief, whose argmax is still its allocation, moves it
//! to the nearest of them.

use crate::{ChainOfSight, CosObservation, Point};

/// How far (geodesic metres) a root looks for a place from which its team suffices.
pub const ROOT_PLACE_REACH_M: f32 = 12.0;

/// The goal term of the places a root would rather not stand on: they still carry the
/// distance factor's order, so a root with no better place stays where it is.
pub const OTHER_PLACES: f32 = 1e-3;

/// What the rule needs to know beyond the map: the goals' positions (a root knows the
/// position of the goal it sees) and the team's size.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RootPlaces {
    pub goals: Vec<Point>,
    pub team: usize,
}

impl ChainOfSight {
    /// The model with the root-place rule: `goals` are the task's goals in order (a robot's
    /// observation says which it sees), `team` the robots of the team.
    pub fn with_root_places(mut self, goals: Vec<Point>, team: usize) -> ChainOfSight {
        self.root_places = Some(RootPlaces { goals, team });
        self
    }

    /// The robots a chain needs whose root stands at location `root`: the root and the
    /// places the compatibility kernel walks to from there, up to one more than `team`.
    pub fn robots_needed_from(&self, root: usize, team: usize) -> usize {
        self.psi().peaks_from(root, team).len() + 1
    }

    /// Under the root-place rule, the goal term of a root observed by `observation` whose
    /// place needs more robots than the team has: 1 on the locations within
    /// [`ROOT_PLACE_REACH_M`] that see the goal with the link margin and from which the team
    /// suffices, [`OTHER_PLACES`] elsewhere. `None` (the Gaussian around the root stays) when
    /// the rule is off, the robot sees no goal, its place suffices, or no place within reach
    /// does.
    pub fn root_place_factor(&self, observation: &CosObservation) -> Option<Vec<f32>> {
        let rule = self.root_places.as_ref()?;
        let goal = *rule.goals.get(observation.goal_seen()? as usize)?;
        let lattice = self.lattice();
        let here = lattice.nearest(observation.position())?.index();
        if self.robots_needed_from(here, rule.team) <= rule.team {
            return None;
        }
        let margin = self.params().link_margin_m;
        let mut factor = vec![OTHER_PLACES; lattice.len()];
        let mut any = false;
        let reach = observation.distance();
        for (x, (&p, g)) in lattice.points().iter().zip(&mut factor).enumerate() {
            if reach[x] <= ROOT_PLACE_REACH_M
                && self.robots_needed_from(x, rule.team) <= rule.team
                && self.links_to_fixed(p, goal, margin)
            {
                *g = 1.0;
                any = true;
            }
        }
        any.then_some(factor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{floor, CosParams};

    /// The doorway of `scenarios/edge/root-by-a-door.toml`, 7.9 m from the goal: the chain
    /// from there needs six robots, from a place a few metres into the goal's room five.
    #[test]
    fn a_root_in_the_doorway_is_drawn_only_to_places_that_see_the_goal_and_suffice() {
        let goal = Point::new(38.5, 2.0);
        let model = ChainOfSight::build(floor(), Point::new(2.0, 10.0), CosParams::default(), None)
            .unwrap()
            .with_root_places(vec![goal], 5);
        let door = Point::new(37.74, 9.86);
        let observation = model.observe(door, Some(0), Vec::new());
        let factor = model
            .root_place_factor(&observation)
            .expect("the doorway needs six");
        let lattice = model.lattice();
        let margin = model.params().link_margin_m;
        let mut drawn = 0;
        for (x, &g) in factor.iter().enumerate() {
            if g == 1.0 {
                drawn += 1;
                let p = lattice.point(crate::LocationId(x as u32));
                assert!(model.links_to_fixed(p, goal, margin), "{p:?}");
                assert!(model.robots_needed_from(x, 5) <= 5);
                assert!(observation.distance()[x] <= ROOT_PLACE_REACH_M);
            } else {
                assert_eq!(g, OTHER_PLACES);
            }
        }
        assert!(drawn > 0);
        // A team of six suffices from the doorway; a robot that sees no goal is no root.
        let six = model.clone().with_root_places(vec![goal], 6);
        assert_eq!(
            six.root_place_factor(&six.observe(door, Some(0), Vec::new())),
            None
        );
        assert_eq!(
            model.root_place_factor(&model.observe(door, None, Vec::new())),
            None
        );
    }
}
