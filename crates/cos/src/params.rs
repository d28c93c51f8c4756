//! The parameters of the chain-of-sight model, with the defaults of docs/model.md.

/// How `psi` treats a location that itself sees the start (docs/model.md, section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum PsiRule {
    /// A departure from the paper (docs/model.md, section 7): such a location has no predecessor to ask for, so its row advises
    /// nothing: it is uniform over all of `L`, stored as a uniform kernel row (an index, not
    /// `|L|` entries).
    #[default]
    SeesStartUniform,
    /// The paper's literal rule: its target is the start itself.
    Paper,
}

/// Which location a `psi` row points to (its target `t(l)`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum PsiTarget {
    /// The paper's: among the locations `l` links to, the one nearest the start by geodesic
    /// distance. Greedy: a chain grown by following it from the goal may need more robots
    /// than the minimal chain (it heads for the start's door even where the start is seen
    /// better from elsewhere).
    #[default]
    Geodesic,
    /// Among the locations `l` links to, those fewest planning links from the start, and of
    /// them the nearest by geodesic distance: following targets from any location reaches
    /// the start in as few links as any chain from there can.
    FewestLinks,
}

/// How a neighbour's shared belief `b_k` rules out locations in the occupancy factor `O`
/// (paper Eq. 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum OccupancyRule {
    /// The paper's `1 - b_k(x)`: a spread belief (a message's Gaussian spans a few dozen
    /// locations) rules out little anywhere.
    #[default]
    Belief,
    /// `1 - b_k(x) / max b_k`: the location `k` most believes in is ruled out completely and
    /// the others in proportion, so that "locations which are already assigned to other
    /// robots" (paper Sec. V) are avoided however spread `k`'s belief is.
    Claim,
}

/// Everything the model depends on besides the map and the start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CosParams {
    /// Distance between neighbouring locations, metres (rounded to whole cells).
    pub spacing_m: f64,
    /// Farthest distance at which two points see each other, metres.
    pub sight_range_m: f64,
    /// How far a parked robot may stand from its location, metres: a planning link (psi's
    /// targets, the minimal chain, the baselines) holds only when every point within this
    /// margin of one location sees every point within it of the other
    /// ([`sees_with_margin`](crate::sees_with_margin)). 0: the paper's links, at the very
    /// edge of sight.
    pub link_margin_m: f64,
    /// Robot radius: obstacles are inflated by it, metres.
    pub robot_radius_m: f64,
    /// Width of the goal attraction `G` around a robot that sees the goal, metres.
    pub sigma_goal_m: f64,
    /// Width of a `psi` row around its target, metres (cut at 3 sigma).
    pub sigma_psi_m: f64,
    /// `eps` of the distance factor: the farthest reachable location gets this weight.
    pub distance_floor: f64,
    /// The rule for rows of locations that see the start.
    pub psi_rule: PsiRule,
    /// Which location a row points to.
    pub psi_target: PsiTarget,
    /// How neighbours' shared beliefs enter the occupancy factor.
    pub occupancy: OccupancyRule,
    /// Weight of the backward half of `psi` (0: the paper's kernel). The paper's `psi`
    /// points one way: a robot at `l` advises the others to go to `l`'s target, one stage
    /// toward the start. With weight `w`, each row is `(1 - w)` that advice and `w` times
    /// "go where your target is me", the stage toward the goal (the transposed kernel,
    /// row-normalised). A pairwise Markov random field's potential is the same seen from
    /// either robot, and the forward kernel alone is not: with it, a robot that sees the
    /// start advises nothing at all, so nobody is asked to hold the stage before it.
    pub psi_backward: f64,
}

impl Default for CosParams {
    fn default() -> Self {
        Self {
            spacing_m: 0.5,
            sight_range_m: 8.0,
            link_margin_m: 0.2,
            robot_radius_m: 0.2,
            sigma_goal_m: 0.5,
            sigma_psi_m: 0.5,
            distance_floor: 0.01,
            psi_rule: PsiRule::SeesStartUniform,
            psi_target: PsiTarget::Geodesic,
            occupancy: OccupancyRule::Belief,
            psi_backward: 0.0,
        }
    }
}
