//! Which method allocates the robots of a trial: MRBP, the CBBA auction, or a centralised
//! baseline.
//!
//! Every method runs in the same world with the same navigation, so its distance, time and
//! robots compare with MRBP's. A centralised baseline hands every robot its target at t = 0
//! from an assignment of the minimal chain's locations ([`mrbp_cos::optimal_assignment`] or
//! [`mrbp_cos::greedy_assignment`]) and sends no message. CBBA's robots bid for the same
//! locations in a distributed auction ([`crate::cbba_robot`]) whose bulletins travel
//! through the same radio as MRBP's messages.

use std::fmt;
use std::str::FromStr;

use mrbp_cos::{
    assign_greedily, assign_optimally, greedy_assignment, optimal_assignment, Assignment,
    AssignmentError, ChainOfSight, Point,
};
use mrbp_sites::TaskSites;
use serde::{Deserialize, Serialize};

/// How the robots of a trial are allocated.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Every robot runs its MRBP node and decides for itself.
    #[default]
    Mrbp,
    /// The minimal chain's locations assigned by the Hungarian method (least total travel).
    Optimal,
    /// Each chain location, from the start side, takes the nearest robot still free.
    Greedy,
    /// Every robot bids for the minimal chain's locations in a CBBA auction over the radio.
    Cbba,
}

impl Method {
    /// Every method, in the order reports list them.
    pub const ALL: [Method; 4] = [Method::Mrbp, Method::Cbba, Method::Optimal, Method::Greedy];

    /// The name used in files: `mrbp`, `cbba`, `optimal` or `greedy`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Mrbp => "mrbp",
            Method::Optimal => "optimal",
            Method::Greedy => "greedy",
            Method::Cbba => "cbba",
        }
    }

    /// A centralised baseline's plan for robots standing at `positions`: `None` for the
    /// distributed methods (MRBP, CBBA), else a target
    /// per robot (a robot without one stays where it is) and the link margin planned with.
    /// An assignment that cannot be made (too few robots, no chain, a chain location no
    /// robot reaches) is an error that says why: a trial in which nothing was planned is
    /// never reported as one that ran.
    pub fn baseline_targets(
        self,
        model: &ChainOfSight,
        goals: &[Point],
        positions: &[Point],
    ) -> Result<Option<BaselinePlan>, AssignmentError> {
        let assignment = match self {
            Method::Mrbp | Method::Cbba => return Ok(None),
            Method::Optimal => optimal_assignment(model, goals, positions)?,
            Method::Greedy => greedy_assignment(model, goals, positions)?,
        };
        Ok(Some(BaselinePlan::of(model, &assignment)))
    }

    /// A centralised baseline's plan for task sites: every site's places assigned (the
    /// Hungarian method, or greedily site by site); `None` for the distributed methods.
    pub fn site_targets(
        self,
        sites: &TaskSites,
        positions: &[Point],
    ) -> Result<Option<BaselinePlan>, AssignmentError> {
        let model = sites.geometry();
        let margin_m = model.params().link_margin_m;
        let places = sites.staffing_places();
        let assignment = match self {
            Method::Mrbp | Method::Cbba => return Ok(None),
            Method::Optimal => assign_optimally(model, places, margin_m, positions)?,
            Method::Greedy => assign_greedily(model, places, margin_m, positions)?,
        };
        Ok(Some(BaselinePlan::of(model, &assignment)))
    }
}

/// What a centralised baseline hands its robots at the start.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselinePlan {
    /// Per robot, its chain location, or `None` when it stays where it is.
    pub targets: Vec<Option<Point>>,
    /// The link margin the chain was planned with: less than the model's when the team
    /// cannot span a chain with the full margin.
    pub margin_m: f64,
}

impl BaselinePlan {
    fn of(model: &ChainOfSight, assignment: &Assignment) -> Self {
        BaselinePlan {
            targets: (assignment.targets.iter())
                .map(|t| t.map(|id| model.lattice().point(id)))
                .collect(),
            margin_m: assignment.margin_m,
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A method name that is none of `mrbp`, `cbba`, `optimal`, `greedy`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown method `{0}`: expected mrbp, cbba, optimal or greedy")]
pub struct UnknownMethod(pub String);

impl FromStr for Method {
    type Err = UnknownMethod;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownMethod(s.to_owned()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_through_from_str() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>(), Ok(m));
        }
        assert!("hungarian".parse::<Method>().is_err());
    }

    #[test]
    fn serde_spells_methods_as_their_names() {
        #[derive(Deserialize)]
        struct W {
            m: Method,
        }
        let w: W = toml::from_str("m = \"greedy\"").expect("a method name parses");
        assert_eq!(w.m, Method::Greedy);
        assert_eq!(Method::default(), Method::Mrbp);
    }
}
