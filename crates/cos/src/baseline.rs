//! Centralised baselines: a minimal chain's locations (with several goals, the tree's)
//! assigned to robots optimally (Hungarian method on geodesic travel distance) or greedily
//! (each chain location, from the start side, takes the nearest robot still free). Robots
//! left over stay where they are.

use pathfinding::kuhn_munkres::kuhn_munkres;
use pathfinding::matrix::Matrix;
use thiserror::Error;

use crate::{minimal_chain_with_margin, ChainOfSight, LocationId, Point};

/// Costs of unreachable pairs, centimetres: larger than any path on a real map.
const UNREACHABLE_CM: i64 = 1 << 40;

/// No assignment could be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AssignmentError {
    /// No chain of sight through the lattice links the start to every goal.
    #[error("no chain of sight through the locations links the start to every goal of {goals:?}")]
    NoChain {
        /// The goals `[x, y]`, metres.
        goals: Vec<[f64; 2]>,
    },
    /// The minimal chain needs more robots than there are.
    #[error("the minimal chain needs {needed} robots, the team has {have}")]
    TooFewRobots {
        /// Robots in the minimal chain.
        needed: usize,
        /// Robots given.
        have: usize,
    },
    /// Some chain location cannot be reached by any robot left for it.
    #[error("chain location {0} is unreachable for the robots")]
    Unreachable(u32),
}

/// Robots assigned to a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// The places assigned: the chain's locations from the start side, or the places given
    /// to [`assign_optimally`] and [`assign_greedily`].
    pub chain: Vec<LocationId>,
    /// The link margin the chain was planned with: the model's, or the largest of its half
    /// and zero with which the team can span a chain when it cannot with the full margin.
    pub margin_m: f64,
    /// Per robot: its chain location, or `None` when it stays where it is.
    pub targets: Vec<Option<LocationId>>,
    /// Per robot: geodesic metres it travels (0 for robots that stay).
    pub distance_m: Vec<f64>,
    /// Sum of `distance_m`.
    pub total_m: f64,
}

/// The optimal assignment of the minimal chain's locations to robots: the least total
/// geodesic travel (lattice geodesic, integer centimetres), by the Hungarian method.
pub fn optimal_assignment(
    model: &ChainOfSight,
    goals: &[Point],
    robots: &[Point],
) -> Result<Assignment, AssignmentError> {
    let (chain, margin_m) = chain_the_team_spans(model, goals, robots.len())?;
    assign_optimally(model, chain, margin_m, robots)
}

/// The Hungarian method on any places (for instance task sites' places, in order): each
/// place gets one robot, the total geodesic travel least. `margin_m` is reported as given.
pub fn assign_optimally(
    model: &ChainOfSight,
    places: Vec<LocationId>,
    margin_m: f64,
    robots: &[Point],
) -> Result<Assignment, AssignmentError> {
    let costs = travel_costs(model, &places, robots);
    if places.is_empty() {
        return finish(places, margin_m, robots.len(), &[], &costs).check();
    }
    if places.len() > robots.len() {
        return Err(AssignmentError::TooFewRobots {
            needed: places.len(),
            have: robots.len(),
        });
    }
    // kuhn_munkres maximises: negate the costs. Rows are places (<= robots).
    let negated: Vec<i64> = (0..places.len())
        .flat_map(|k| costs.iter().map(move |c| -c[k]))
        .collect();
    let weights = Matrix::from_vec(places.len(), robots.len(), negated).map_err(|_| {
        AssignmentError::TooFewRobots {
            needed: places.len(),
            have: robots.len(),
        }
    })?;
    let (_, robot_of) = kuhn_munkres(&weights);
    finish(places, margin_m, robots.len(), &robot_of, &costs).check()
}

/// The greedy baseline: each location of the chain, in order from the start side, takes the
/// nearest (geodesic) robot not yet taken, ties to the lower index.
pub fn greedy_assignment(
    model: &ChainOfSight,
    goals: &[Point],
    robots: &[Point],
) -> Result<Assignment, AssignmentError> {
    let (places, margin_m) = chain_the_team_spans(model, goals, robots.len())?;
    assign_greedily(model, places, margin_m, robots)
}

/// The greedy rule on any places, in their order: each takes the nearest robot not yet
/// taken. `margin_m` is reported as given.
pub fn assign_greedily(
    model: &ChainOfSight,
    places: Vec<LocationId>,
    margin_m: f64,
    robots: &[Point],
) -> Result<Assignment, AssignmentError> {
    let costs = travel_costs(model, &places, robots);
    let mut taken = vec![false; robots.len()];
    let mut robot_of = Vec::with_capacity(places.len());
    for (k, _) in places.iter().enumerate() {
        let r = (0..robots.len())
            .filter(|&r| !taken[r])
            .min_by_key(|&r| (costs[r][k], r))
            .ok_or(AssignmentError::TooFewRobots {
                needed: places.len(),
                have: robots.len(),
            })?;
        taken[r] = true;
        robot_of.push(r);
    }
    finish(places, margin_m, robots.len(), &robot_of, &costs).check()
}

/// Each robot's geodesic cost in centimetres to each place.
fn travel_costs(model: &ChainOfSight, places: &[LocationId], robots: &[Point]) -> Vec<Vec<i64>> {
    robots
        .iter()
        .map(|&p| {
            let d = model
                .lattice_graph()
                .from_point(model.lattice(), model.free_space(), p);
            places
                .iter()
                .map(|id| {
                    let m = d[id.index()];
                    if m.is_finite() {
                        (m as f64 * 100.0).round() as i64
                    } else {
                        UNREACHABLE_CM
                    }
                })
                .collect()
        })
        .collect()
}

/// The chain a team of `robots` robots is asked to form: the minimal chain with the model's
/// link margin, or, when the team is too small for it, with half that margin, or none (the
/// largest margin the team can span), and that margin. The baselines assign its locations;
/// CBBA's robots bid for them.
pub fn chain_the_team_spans(
    model: &ChainOfSight,
    goals: &[Point],
    robots: usize,
) -> Result<(Vec<LocationId>, f64), AssignmentError> {
    let full = model.params().link_margin_m;
    let mut shortest = None;
    for margin in [full, full / 2.0, 0.0] {
        if let Some(chain) = minimal_chain_with_margin(model, goals, margin) {
            if chain.len() <= robots {
                return Ok((chain, margin));
            }
            shortest.get_or_insert(chain.len());
        }
        if margin == 0.0 {
            break;
        }
    }
    match shortest {
        Some(needed) => Err(AssignmentError::TooFewRobots {
            needed,
            have: robots,
        }),
        None => Err(AssignmentError::NoChain {
            goals: goals.iter().map(|g| [g.x, g.y]).collect(),
        }),
    }
}

struct Draft {
    assignment: Assignment,
    unreachable: Option<u32>,
}

impl Draft {
    fn check(self) -> Result<Assignment, AssignmentError> {
        match self.unreachable {
            Some(id) => Err(AssignmentError::Unreachable(id)),
            None => Ok(self.assignment),
        }
    }
}

fn finish(
    chain: Vec<LocationId>,
    margin_m: f64,
    robots: usize,
    robot_of: &[usize],
    costs: &[Vec<i64>],
) -> Draft {
    let mut targets = vec![None; robots];
    let mut distance_m = vec![0.0; robots];
    let mut unreachable = None;
    for (k, &r) in robot_of.iter().enumerate() {
        targets[r] = Some(chain[k]);
        if costs[r][k] >= UNREACHABLE_CM {
            unreachable.get_or_insert(chain[k].0);
        }
        distance_m[r] = costs[r][k] as f64 / 100.0;
    }
    let total_m = distance_m.iter().sum();
    Draft {
        assignment: Assignment {
            chain,
            margin_m,
            targets,
            distance_m,
            total_m,
        },
        unreachable,
    }
}
