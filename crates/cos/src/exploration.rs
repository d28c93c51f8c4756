//! What one robot has seen of the floor while nobody knows where the goal is, and the
//! exploration factor `E` it multiplies into its local evidence (docs/model.md, section 13).
//!
//! A location is explored once the robot has seen it (within sight range, in line of sight)
//! from somewhere it stood: had the goal been there, the robot would have seen it. `E` is 1
//! on unexplored locations and [`EXPLORED_FACTOR`] on explored ones, so that `D * E` puts a
//! robot's peak on the nearest location it has not seen, and the occupancy term `O` sends
//! its neighbours to other ones.
//!
//! Robots that start together see the same things and would search together. As in
//! coordinated frontier exploration (Burgard et al. 2005), a robot counts as explored what
//! will be seen from the places its neighbours are heading for (their allocations, which
//! their shared beliefs declare): it looks elsewhere. Each robot defers only to neighbours
//! of lower id, so that two robots never keep pushing each other off the same place.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::{ChainOfSight, LocationId, Point};

/// `E` on a location the robot has already seen. Small enough that the nearest unseen
/// location beats the nearest seen one unless it is almost the farthest reachable
/// (`D` falls from 1 to its floor with the distance).
pub const EXPLORED_FACTOR: f32 = 0.05;

/// One robot's explored locations, as the factor `E`.
#[derive(Debug, Clone)]
pub struct Exploration {
    /// `E` per location; shared with the observations that carry it until the robot sees more.
    factor: Arc<Vec<f32>>,
    explored: usize,
    /// Where the robot last looked from: a robot that moved less than half a lattice
    /// spacing since sees nothing new worth the rays.
    last_looked_from: Option<Point>,
    /// The locations seen from each location another robot headed for, computed once.
    seen_from: BTreeMap<LocationId, Vec<u32>>,
    /// The last factor with others' places counted, and the places it was made for.
    beside: Option<(Vec<LocationId>, Arc<Vec<f32>>)>,
}

impl Exploration {
    /// Nothing explored yet on `model`'s lattice.
    pub fn new(model: &ChainOfSight) -> Self {
        Self {
            factor: Arc::new(vec![1.0; model.lattice().len()]),
            explored: 0,
            last_looked_from: None,
            seen_from: BTreeMap::new(),
            beside: None,
        }
    }

    /// The robot stands at `position`: every location it sees from there is explored.
    pub fn look_from(&mut self, model: &ChainOfSight, position: Point) {
        let lattice = model.lattice();
        let half_spacing = 0.5 * lattice.spacing_m();
        if self
            .last_looked_from
            .is_some_and(|p| p.distance(position) < half_spacing)
        {
            return;
        }
        self.last_looked_from = Some(position);
        let newly: Vec<u32> = seen(model, position)
            .filter(|&i| self.factor[i as usize] == 1.0)
            .collect();
        if newly.is_empty() {
            return;
        }
        let factor = Arc::make_mut(&mut self.factor);
        for i in newly {
            factor[i as usize] = EXPLORED_FACTOR;
            self.explored += 1;
        }
        self.beside = None;
    }

    /// `E` with every location seen from `others` (the places other robots are heading for)
    /// counted as explored too.
    pub fn factor_beside(&mut self, model: &ChainOfSight, others: &[LocationId]) -> Arc<Vec<f32>> {
        if others.is_empty() {
            return self.factor.clone();
        }
        if let Some((places, factor)) = &self.beside {
            if places == others {
                return factor.clone();
            }
        }
        let mut factor = self.factor.as_ref().clone();
        for &place in others {
            let seen = self
                .seen_from
                .entry(place)
                .or_insert_with(|| seen(model, model.lattice().point(place)).collect());
            for &i in seen.iter() {
                factor[i as usize] = EXPLORED_FACTOR;
            }
        }
        let factor = Arc::new(factor);
        self.beside = Some((others.to_vec(), factor.clone()));
        factor
    }

    /// `E`, one entry per location.
    pub fn factor(&self) -> &Arc<Vec<f32>> {
        &self.factor
    }

    /// How many locations are explored.
    pub fn explored(&self) -> usize {
        self.explored
    }
}

/// The locations seen from `position` (within sight range, in line of sight), by index.
fn seen(model: &ChainOfSight, position: Point) -> impl Iterator<Item = u32> + '_ {
    let lattice = model.lattice();
    let rings = (model.params().sight_range_m / lattice.spacing_m()).ceil() as i64 + 1;
    lattice
        .around(lattice.coarse_near(position), rings)
        .into_iter()
        .filter(move |id| model.sees(position, lattice.point(*id)))
        .map(|id| id.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{floor, CosParams};

    #[test]
    fn a_robot_explores_what_it_sees_and_not_behind_walls() {
        let model = ChainOfSight::build(floor(), Point::new(2.0, 10.0), CosParams::default(), None)
            .expect("the floor's model");
        let mut e = Exploration::new(&model);
        let here = Point::new(2.0, 10.0);
        e.look_from(&model, here);
        assert!(e.explored() > 0);
        let lattice = model.lattice();
        for (i, p) in lattice.points().iter().enumerate() {
            let seen = model.sees(here, *p);
            assert_eq!(
                e.factor()[i] == EXPLORED_FACTOR,
                seen,
                "location {i} at {p:?}"
            );
        }
        // A step shorter than half a spacing looks again at nothing.
        let before = e.explored();
        e.look_from(&model, Point::new(2.0 + 0.2 * lattice.spacing_m(), 10.0));
        assert_eq!(e.explored(), before);
        // Observations that share the factor keep the old one when the robot sees more.
        let shared = e.factor().clone();
        e.look_from(&model, Point::new(10.0, 10.0));
        assert!(e.explored() > before);
        assert_eq!(shared.iter().filter(|&&f| f < 1.0).count(), before);
        // Where another robot is going counts as explored too, on top of its own.
        let there = lattice.nearest(Point::new(25.0, 10.0)).unwrap();
        let beside = e.factor_beside(&model, &[there]);
        for (i, p) in lattice.points().iter().enumerate() {
            let expected = e.factor()[i] < 1.0 || model.sees(lattice.point(there), *p);
            assert_eq!(beside[i] < 1.0, expected, "location {i}");
        }
        assert!(Arc::ptr_eq(&beside, &e.factor_beside(&model, &[there])));
        let alone = e.factor_beside(&model, &[]);
        assert!(Arc::ptr_eq(e.factor(), &alone));
    }
}
