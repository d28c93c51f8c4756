//! The `[mrbp]` table of a scenario: the model's and the protocol's parameters.
//!
//! The file is a little over 500 lines because every parameter of docs/model.md has its
//! field, default, check and translation into the crate that uses it (the model, the node,
//! the world, the navigator) here, in one table a user reads once.

use std::time::Duration;

use mrbp_cos::{Clearance, CosParams, FreeSpace, GridMap, OccupancyRule, PsiRule, PsiTarget};
use mrbp_node::{ChainRules, NodeConfig};

use crate::nav::{LocalController, NavConfig, Recovery};
use crate::world::WorldConfig;
use serde::{Deserialize, Serialize};

/// Clearance routes keep from walls beyond a robot's radius, metres.
pub const NAV_MARGIN_M: f64 = 0.05;

/// Which psi rule a run uses (docs/model.md, section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PsiRuleName {
    /// A location that sees the start advises nothing (the model's choice, docs/model.md, section 4).
    #[default]
    SeesStartUniform,
    /// The paper's literal rule: such a location's target is the start itself.
    Paper,
}

/// Which location a `psi` row points to (see [`mrbp_cos::PsiTarget`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PsiTargetName {
    /// The paper's: the linked location nearest the start by geodesic distance.
    #[default]
    Geodesic,
    /// The linked location fewest planning links from the start (then nearest by geodesic).
    FewestLinks,
}

/// How neighbours' shared beliefs rule out locations (see [`mrbp_cos::OccupancyRule`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OccupancyName {
    /// The paper's `1 - b_k(x)`.
    #[default]
    Belief,
    /// `1 - b_k(x) / max b_k`: a neighbour's most believed location is ruled out.
    Claim,
}

/// How advice folds the sender's states (Eq. 2; see [`mrbp_bp::Inference`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InferenceName {
    /// The paper's sum over the sender's states.
    #[default]
    SumProduct,
    /// The maximum instead of the sum.
    MaxProduct,
}

/// A named set of defaults for the `[mrbp]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// The model's values as first specified (docs/model.md, section 6): the faithful model of the paper.
    Paper,
    /// The first-specified model with the parameters tuned to hold the chain (see [`MrbpParams::tuned`]).
    #[default]
    Tuned,
    /// The paper's parameters with `sigma_goal_m` 0.25 and the tuned navigation: the paper's
    /// broadcast advice, no chain rule, the geodesic psi target (the defaults before the
    /// chain rules; see [`MrbpParams::broadcast`]).
    Broadcast,
}

impl Variant {
    /// The name a scenario file and `run.json` use.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Paper => "paper",
            Variant::Tuned => "tuned",
            Variant::Broadcast => "broadcast",
        }
    }
}

/// MRBP's parameters. In a scenario every key is optional: `variant` picks the defaults
/// (the tuned ones unless `variant = "paper"`), and the keys given override them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "MrbpTable")]
pub struct MrbpParams {
    /// The set of defaults the other values started from.
    pub variant: Variant,
    /// Spacing of the location lattice, metres (docs/model.md: every `stride`-th free cell; 0.5 m).
    pub spacing_m: f64,
    /// Sight range, metres: how far a robot sees the goal and another location.
    pub sight_range: f64,
    /// Radius of a robot's body, metres.
    pub robot_radius_m: f64,
    /// Width of the goal attraction `G` around a robot that sees the goal, metres.
    pub sigma_goal_m: f64,
    /// Width of the compatibility `psi` around a location's target, metres.
    pub sigma_psi_m: f64,
    /// Floor `eps` of the travel-distance factor `D`.
    pub distance_floor: f64,
    /// The psi rule.
    pub psi_rule: PsiRuleName,
    /// Which location a `psi` row points to.
    pub psi_target: PsiTargetName,
    /// How neighbours' shared beliefs enter the occupancy factor `O`.
    pub occupancy: OccupancyName,
    /// Sum-product (the paper's) or max-product advice.
    pub inference: InferenceName,
    /// Weight of `psi`'s backward half, toward the goal (0: the paper's kernel; see
    /// [`mrbp_cos::CosParams::psi_backward`]).
    pub psi_backward: f64,
    /// Seconds between beacons.
    pub beacon_period_s: f64,
    /// Seconds between advice messages.
    pub message_period_s: f64,
    /// Seconds without hearing a neighbour before it is dropped.
    pub neighbour_timeout_s: f64,
    /// Uniform floor `eps_m` mixed into every received advice message.
    pub advice_floor: f64,
    /// Weight of a neighbour's previous advice kept when its next one arrives (0: none).
    pub advice_damping: f64,
    /// How much more probable a location must be than the current allocation before a
    /// robot re-allocates (0: always the argmax, as in the paper).
    pub allocation_hysteresis: f64,
    /// How far a parked robot may stand off its location, metres: planning links hold with
    /// this margin (see [`mrbp_cos::CosParams::link_margin_m`]); the navigator drives back
    /// to a location it has drifted farther from.
    pub link_margin_m: f64,
    /// Chain rule: real advice only to one chosen successor ([`ChainRules::successor`]).
    pub successor_advice: bool,
    /// Chain rule: every other message shares the belief with another neighbour
    /// ([`ChainRules::alternate`]).
    pub alternate_successor: bool,
    /// Chain rule: seconds after which advice not refreshed is dropped (0: never).
    pub advice_expiry_s: f64,
    /// Chain rule: stages from the root ([`ChainRules::stages`]).
    pub stages: bool,
    /// Chain rule: a recruit that glimpses the goal keeps its stage
    /// ([`ChainRules::recruits_keep_stage`]).
    pub recruits_keep_stage: bool,
    /// Chain rule: one root among roots that hear each other ([`ChainRules::single_root`]).
    pub single_root: bool,
    /// Chain rule: a root's recruit takes the place of a lost root
    /// ([`ChainRules::root_succession`]).
    pub root_succession: bool,
    /// Half of each advice is the compatibility row of the sender's allocation
    /// ([`ChainRules::advise_from_allocation`]).
    pub advise_from_allocation: bool,
    /// Chain rule: no candidate successor belongs to another anchor's chain
    /// ([`ChainRules::anchored_successor`]).
    pub anchored_successor: bool,
    /// Chain rule: beacons declare the successor, whose advice they keep fresh
    /// ([`ChainRules::committed_advice`]).
    pub committed_advice: bool,
    /// Each neighbour's timeout adapts to the loss of its beacons
    /// ([`ChainRules::adaptive_timeout`]).
    pub adaptive_timeout: bool,
    /// Chain rule: a robot advises the candidate an assignment to the places the chain still
    /// needs gives the next place ([`ChainRules::nearest_successor`]).
    pub nearest_successor: bool,
    /// Chain rule: a free robot drives toward a chain that goes on out of its range
    /// ([`ChainRules::rally`]).
    pub rally: bool,
    /// A robot withholds a message that would tell its recipient nothing new
    /// ([`ChainRules::quiet_when_settled`]).
    pub quiet_when_settled: bool,
    /// With `quiet_when_settled`: beacons acknowledge messages, and a message is withheld
    /// while its recipient acknowledged one of the same allocation, stage and kind
    /// ([`ChainRules::acknowledged_quiet`]).
    pub acknowledged_quiet: bool,
    /// Chain rule: a chain that links to the chain of a lower anchor needs no more robots
    /// ([`ChainRules::join_lower_anchor`]).
    pub join_lower_anchor: bool,
    /// A robot that sees no goal and hears of no chain searches for the goal as a team whose
    /// goal is not known does (docs/model.md, section 13), also when the goal is known.
    pub search_without_root: bool,
    /// A root whose place needs more robots than the team has goes to the nearest place
    /// that sees the goal with the link margin and from which the team suffices
    /// (`mrbp_cos::ChainOfSight::root_place_factor`).
    pub root_place: bool,
}

impl Default for MrbpParams {
    fn default() -> Self {
        Self::of(Variant::default())
    }
}

impl MrbpParams {
    /// The values of the model as first specified: the paper's model as the project first wrote it down.
    pub fn paper() -> Self {
        Self {
            variant: Variant::Paper,
            spacing_m: 0.5,
            sight_range: 8.0,
            robot_radius_m: 0.2,
            sigma_goal_m: 0.5,
            sigma_psi_m: 0.5,
            distance_floor: 0.01,
            psi_rule: PsiRuleName::SeesStartUniform,
            psi_target: PsiTargetName::Geodesic,
            occupancy: OccupancyName::Belief,
            inference: InferenceName::SumProduct,
            psi_backward: 0.0,
            beacon_period_s: 0.5,
            message_period_s: 1.0,
            neighbour_timeout_s: 1.5,
            advice_floor: 1e-3,
            advice_damping: 0.0,
            allocation_hysteresis: 0.0,
            link_margin_m: 0.2,
            successor_advice: false,
            alternate_successor: false,
            advice_expiry_s: 0.0,
            stages: false,
            recruits_keep_stage: false,
            single_root: false,
            root_succession: false,
            advise_from_allocation: false,
            anchored_successor: false,
            committed_advice: false,
            adaptive_timeout: false,
            nearest_successor: false,
            rally: false,
            quiet_when_settled: false,
            acknowledged_quiet: false,
            join_lower_anchor: false,
            search_without_root: false,
            root_place: false,
        }
    }

    /// The tuned values: the first-specified model with one parameter changed, chosen on the paper
    /// scenarios in the simulator. `sigma_goal_m` 0.5 -> 0.25: the paper's goal attraction
    /// "assures that a robot does not move if it sees the goal", but at 0.5 m a Gaussian is
    /// outvoted by two or three neighbours' advice (each peaked message multiplies a location
    /// by ~10^4 against the floor), the robot that sees the goal walks off, and the team
    /// collapses toward the start. Narrower still (0.1 m) pins every robot that merely
    /// glimpses the goal, and they jam in the corridor. The measurements are in the issue
    /// notes of the simulator.
    ///
    /// And the chain rules ([`ChainRules::TUNED`]), which answer the paper's own open issues:
    /// advice to one successor (alternating with shares), expiring after 5 s, stages from
    /// the root, recruits that keep their stage, one root, root succession, advice from the
    /// allocation; and `psi` rows that point to the linked location fewest links from the
    /// start. Their measurements are in the README and `docs/model.md`.
    pub fn tuned() -> Self {
        let rules = ChainRules::TUNED;
        Self {
            variant: Variant::Tuned,
            sigma_goal_m: 0.25,
            psi_target: PsiTargetName::FewestLinks,
            successor_advice: rules.successor,
            alternate_successor: rules.alternate,
            advice_expiry_s: rules.advice_expiry.map_or(0.0, |e| e.as_secs_f64()),
            stages: rules.stages,
            recruits_keep_stage: rules.recruits_keep_stage,
            single_root: rules.single_root,
            root_succession: rules.root_succession,
            advise_from_allocation: rules.advise_from_allocation,
            anchored_successor: rules.anchored_successor,
            committed_advice: rules.committed_advice,
            adaptive_timeout: rules.adaptive_timeout,
            nearest_successor: rules.nearest_successor,
            rally: rules.rally,
            quiet_when_settled: rules.quiet_when_settled,
            acknowledged_quiet: rules.acknowledged_quiet,
            join_lower_anchor: rules.join_lower_anchor,
            search_without_root: true,
            root_place: true,
            ..Self::paper()
        }
    }

    /// The paper's parameters with `sigma_goal_m` 0.25 (and, by its variant, the tuned
    /// navigation): every robot advises a random neighbour and multiplies all advice it
    /// holds, as in the paper, with no chain rule and the geodesic psi target.
    pub fn broadcast() -> Self {
        Self {
            variant: Variant::Broadcast,
            sigma_goal_m: 0.25,
            ..Self::paper()
        }
    }

    /// The defaults of a variant.
    pub fn of(variant: Variant) -> Self {
        match variant {
            Variant::Paper => Self::paper(),
            Variant::Tuned => Self::tuned(),
            Variant::Broadcast => Self::broadcast(),
        }
    }
}

/// The `[mrbp]` table as written: every key optional.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct MrbpTable {
    variant: Option<Variant>,
    spacing_m: Option<f64>,
    sight_range: Option<f64>,
    robot_radius_m: Option<f64>,
    sigma_goal_m: Option<f64>,
    sigma_psi_m: Option<f64>,
    distance_floor: Option<f64>,
    psi_rule: Option<PsiRuleName>,
    psi_target: Option<PsiTargetName>,
    occupancy: Option<OccupancyName>,
    inference: Option<InferenceName>,
    psi_backward: Option<f64>,
    beacon_period_s: Option<f64>,
    message_period_s: Option<f64>,
    neighbour_timeout_s: Option<f64>,
    advice_floor: Option<f64>,
    advice_damping: Option<f64>,
    allocation_hysteresis: Option<f64>,
    link_margin_m: Option<f64>,
    successor_advice: Option<bool>,
    alternate_successor: Option<bool>,
    advice_expiry_s: Option<f64>,
    stages: Option<bool>,
    recruits_keep_stage: Option<bool>,
    single_root: Option<bool>,
    root_succession: Option<bool>,
    advise_from_allocation: Option<bool>,
    anchored_successor: Option<bool>,
    committed_advice: Option<bool>,
    adaptive_timeout: Option<bool>,
    nearest_successor: Option<bool>,
    rally: Option<bool>,
    quiet_when_settled: Option<bool>,
    acknowledged_quiet: Option<bool>,
    join_lower_anchor: Option<bool>,
    search_without_root: Option<bool>,
    root_place: Option<bool>,
}

impl From<MrbpTable> for MrbpParams {
    fn from(t: MrbpTable) -> Self {
        let d = MrbpParams::of(t.variant.unwrap_or_default());
        MrbpParams {
            variant: d.variant,
            spacing_m: t.spacing_m.unwrap_or(d.spacing_m),
            sight_range: t.sight_range.unwrap_or(d.sight_range),
            robot_radius_m: t.robot_radius_m.unwrap_or(d.robot_radius_m),
            sigma_goal_m: t.sigma_goal_m.unwrap_or(d.sigma_goal_m),
            sigma_psi_m: t.sigma_psi_m.unwrap_or(d.sigma_psi_m),
            distance_floor: t.distance_floor.unwrap_or(d.distance_floor),
            psi_rule: t.psi_rule.unwrap_or(d.psi_rule),
            psi_target: t.psi_target.unwrap_or(d.psi_target),
            occupancy: t.occupancy.unwrap_or(d.occupancy),
            inference: t.inference.unwrap_or(d.inference),
            psi_backward: t.psi_backward.unwrap_or(d.psi_backward),
            beacon_period_s: t.beacon_period_s.unwrap_or(d.beacon_period_s),
            message_period_s: t.message_period_s.unwrap_or(d.message_period_s),
            neighbour_timeout_s: t.neighbour_timeout_s.unwrap_or(d.neighbour_timeout_s),
            advice_floor: t.advice_floor.unwrap_or(d.advice_floor),
            advice_damping: t.advice_damping.unwrap_or(d.advice_damping),
            allocation_hysteresis: t.allocation_hysteresis.unwrap_or(d.allocation_hysteresis),
            link_margin_m: t.link_margin_m.unwrap_or(d.link_margin_m),
            successor_advice: t.successor_advice.unwrap_or(d.successor_advice),
            alternate_successor: t.alternate_successor.unwrap_or(d.alternate_successor),
            advice_expiry_s: t.advice_expiry_s.unwrap_or(d.advice_expiry_s),
            stages: t.stages.unwrap_or(d.stages),
            recruits_keep_stage: t.recruits_keep_stage.unwrap_or(d.recruits_keep_stage),
            single_root: t.single_root.unwrap_or(d.single_root),
            root_succession: t.root_succession.unwrap_or(d.root_succession),
            advise_from_allocation: t.advise_from_allocation.unwrap_or(d.advise_from_allocation),
            anchored_successor: t.anchored_successor.unwrap_or(d.anchored_successor),
            committed_advice: t.committed_advice.unwrap_or(d.committed_advice),
            adaptive_timeout: t.adaptive_timeout.unwrap_or(d.adaptive_timeout),
            nearest_successor: t.nearest_successor.unwrap_or(d.nearest_successor),
            rally: t.rally.unwrap_or(d.rally),
            quiet_when_settled: t.quiet_when_settled.unwrap_or(d.quiet_when_settled),
            acknowledged_quiet: t.acknowledged_quiet.unwrap_or(d.acknowledged_quiet),
            join_lower_anchor: t.join_lower_anchor.unwrap_or(d.join_lower_anchor),
            search_without_root: t.search_without_root.unwrap_or(d.search_without_root),
            root_place: t.root_place.unwrap_or(d.root_place),
        }
    }
}

/// A value of the `[mrbp]` table that cannot work.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("mrbp.{field}: {reason}")]
pub struct ParamError {
    /// The key, e.g. `sight_range`.
    pub field: &'static str,
    /// What is wrong with its value.
    pub reason: String,
}

impl ParamError {
    fn new(field: &'static str, reason: String) -> Self {
        Self { field, reason }
    }
}

impl MrbpParams {
    /// Checks every value; the error names the key and says why.
    pub fn check(&self) -> Result<(), ParamError> {
        let positive = [
            ("spacing_m", self.spacing_m),
            ("sight_range", self.sight_range),
            ("robot_radius_m", self.robot_radius_m),
            ("sigma_goal_m", self.sigma_goal_m),
            ("sigma_psi_m", self.sigma_psi_m),
            ("beacon_period_s", self.beacon_period_s),
            ("message_period_s", self.message_period_s),
            ("neighbour_timeout_s", self.neighbour_timeout_s),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ParamError::new(
                    name,
                    format!("must be a positive number, got {value}"),
                ));
            }
        }
        for (name, value) in [
            ("distance_floor", self.distance_floor),
            ("advice_floor", self.advice_floor),
            ("advice_damping", self.advice_damping),
            ("psi_backward", self.psi_backward),
        ] {
            if !(0.0..1.0).contains(&value) {
                return Err(ParamError::new(
                    name,
                    format!("must lie in [0, 1), got {value}"),
                ));
            }
        }
        if !(self.allocation_hysteresis.is_finite() && self.allocation_hysteresis >= 0.0) {
            return Err(ParamError::new(
                "allocation_hysteresis",
                format!(
                    "must be a non-negative number, got {}",
                    self.allocation_hysteresis
                ),
            ));
        }
        for (name, value) in [
            ("link_margin_m", self.link_margin_m),
            ("advice_expiry_s", self.advice_expiry_s),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ParamError::new(
                    name,
                    format!("must be a non-negative number, got {value}"),
                ));
            }
        }
        if 2.0 * self.link_margin_m >= self.sight_range {
            return Err(ParamError::new(
                "link_margin_m",
                format!(
                    "{} m leaves no sight range of {} m for a link",
                    self.link_margin_m, self.sight_range
                ),
            ));
        }
        if self.neighbour_timeout_s < self.beacon_period_s {
            return Err(ParamError::new(
                "neighbour_timeout_s",
                format!(
                    "{} s is shorter than the beacon period {} s: every neighbour would time out",
                    self.neighbour_timeout_s, self.beacon_period_s
                ),
            ));
        }
        Ok(())
    }
}

impl MrbpParams {
    /// The chain-of-sight model's parameters.
    pub fn cos_params(&self) -> CosParams {
        CosParams {
            spacing_m: self.spacing_m,
            sight_range_m: self.sight_range,
            link_margin_m: self.link_margin_m,
            robot_radius_m: self.robot_radius_m,
            sigma_goal_m: self.sigma_goal_m,
            sigma_psi_m: self.sigma_psi_m,
            distance_floor: self.distance_floor,
            psi_rule: match self.psi_rule {
                PsiRuleName::SeesStartUniform => PsiRule::SeesStartUniform,
                PsiRuleName::Paper => PsiRule::Paper,
            },
            psi_target: match self.psi_target {
                PsiTargetName::Geodesic => PsiTarget::Geodesic,
                PsiTargetName::FewestLinks => PsiTarget::FewestLinks,
            },
            occupancy: match self.occupancy {
                OccupancyName::Belief => OccupancyRule::Belief,
                OccupancyName::Claim => OccupancyRule::Claim,
            },
            psi_backward: self.psi_backward,
        }
    }

    /// The bodies and sensors of the world for these parameters (the defaults for
    /// the rest).
    pub fn world_config(&self) -> WorldConfig {
        WorldConfig {
            radius_m: self.robot_radius_m,
            sight_range_m: self.sight_range,
            ..WorldConfig::default()
        }
    }

    /// The free space navigation plans over: obstacles inflated by the body's radius plus
    /// [`NAV_MARGIN_M`], so that routes keep off the walls.
    pub fn nav_free_space(&self, map: &GridMap) -> FreeSpace {
        FreeSpace::inflate(map, self.nav_radius_m())
    }

    /// [`nav_free_space`](Self::nav_free_space) from `map`'s clearance, computed once
    /// elsewhere (the chain-of-sight model keeps one): the same free space, one distance
    /// transform fewer.
    pub fn nav_free_space_from(&self, map: &GridMap, clearance: &Clearance) -> FreeSpace {
        FreeSpace::from_clearance(map, clearance, self.nav_radius_m())
    }

    fn nav_radius_m(&self) -> f64 {
        self.robot_radius_m + NAV_MARGIN_M
    }

    /// Navigation's parameters: the defaults, with an arrived robot held within the link
    /// margin (and never less than the arrival tolerance); the `paper` variant drives with
    /// the Player-style wavefront and VFH alone: no wall cost, no DWB, no detours.
    pub fn nav_config(&self) -> NavConfig {
        let d = NavConfig::default();
        // The paper's robots ran Player's wavefront and VFH alone: no detours, no giving way.
        let recoveries = match self.variant {
            Variant::Paper => 0.0,
            Variant::Tuned | Variant::Broadcast => 1.0,
        };
        NavConfig {
            hold_tolerance_m: self.link_margin_m.max(d.arrive_tolerance_m),
            detour_s: recoveries * d.detour_s,
            give_way_s: recoveries * d.give_way_s,
            wall_cost: d.wall_cost.filter(|_| self.variant != Variant::Paper),
            recoveries: match self.variant {
                Variant::Paper => vec![Recovery::BackUp],
                Variant::Tuned | Variant::Broadcast => d.recoveries.clone(),
            },
            local: match self.variant {
                Variant::Paper => LocalController::Vfh,
                Variant::Tuned | Variant::Broadcast => d.local,
            },
            ..d
        }
    }

    /// A robot node's configuration, with its own seed.
    pub fn node_config(&self, seed: u64) -> NodeConfig {
        NodeConfig {
            beacon_period: Duration::from_secs_f64(self.beacon_period_s),
            neighbour_timeout: Duration::from_secs_f64(self.neighbour_timeout_s),
            message_period: Duration::from_secs_f64(self.message_period_s),
            advice_floor: self.advice_floor as f32,
            advice_damping: self.advice_damping as f32,
            allocation_hysteresis: self.allocation_hysteresis as f32,
            rules: self.chain_rules(),
            seed,
            inference: match self.inference {
                InferenceName::SumProduct => mrbp_bp::Inference::SumProduct,
                InferenceName::MaxProduct => mrbp_bp::Inference::MaxProduct,
            },
            ..NodeConfig::default()
        }
    }

    /// The node configuration of a robot staffing task sites: these parameters' timing and
    /// damping, the paper's rules (the chain rules are about chains: a site has no root), and
    /// the advice of a silent neighbour dropped after the advice expiry (5 s when it is off).
    pub fn site_node_config(&self, seed: u64) -> NodeConfig {
        let expiry = (self.advice_expiry_s > 0.0).then_some(self.advice_expiry_s);
        NodeConfig {
            rules: ChainRules {
                advice_expiry: Some(Duration::from_secs_f64(expiry.unwrap_or(5.0))),
                ..ChainRules::PAPER
            },
            ..self.node_config(seed)
        }
    }

    /// The chain rules these parameters switch on.
    pub fn chain_rules(&self) -> ChainRules {
        ChainRules {
            successor: self.successor_advice,
            alternate: self.alternate_successor,
            advice_expiry: (self.advice_expiry_s > 0.0)
                .then(|| Duration::from_secs_f64(self.advice_expiry_s)),
            stages: self.stages,
            recruits_keep_stage: self.recruits_keep_stage,
            single_root: self.single_root,
            root_succession: self.root_succession,
            advise_from_allocation: self.advise_from_allocation,
            anchored_successor: self.anchored_successor,
            committed_advice: self.committed_advice,
            adaptive_timeout: self.adaptive_timeout,
            nearest_successor: self.nearest_successor,
            rally: self.rally,
            quiet_when_settled: self.quiet_when_settled,
            acknowledged_quiet: self.acknowledged_quiet,
            join_lower_anchor: self.join_lower_anchor,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_variant_is_spec_and_passes_the_check() {
        let p = MrbpParams::paper();
        assert_eq!(p.sight_range, 8.0);
        assert_eq!(p.neighbour_timeout_s, 3.0 * p.beacon_period_s);
        assert!(p.check().is_ok());
    }

    #[test]
    fn a_negative_sight_range_is_named() {
        let p = MrbpParams {
            sight_range: -1.0,
            ..MrbpParams::default()
        };
        assert!(MrbpParams::tuned().check().is_ok());
        assert_eq!(p.check().unwrap_err().field, "sight_range");
    }

    #[test]
    fn keys_given_override_the_variant_and_the_rest_come_from_it() {
        let p: MrbpParams = toml::from_str("variant = \"paper\"\nsight_range = 6.0").unwrap();
        assert_eq!(
            p,
            MrbpParams {
                sight_range: 6.0,
                ..MrbpParams::paper()
            }
        );
        let q: MrbpParams = toml::from_str("").unwrap();
        assert_eq!(q, MrbpParams::tuned());
        assert_ne!(
            MrbpParams::tuned().sigma_goal_m,
            MrbpParams::paper().sigma_goal_m
        );
    }

    #[test]
    fn written_params_read_back_equal() {
        let p = MrbpParams {
            advice_floor: 0.25,
            ..MrbpParams::paper()
        };
        let text = toml::to_string(&p).unwrap();
        assert_eq!(toml::from_str::<MrbpParams>(&text).unwrap(), p);
    }

    #[test]
    fn unknown_keys_are_rejected() {
        let err = toml::from_str::<MrbpParams>("sight_rang = 3.0").unwrap_err();
        assert!(err.to_string().contains("sight_rang"), "{err}");
    }
}
